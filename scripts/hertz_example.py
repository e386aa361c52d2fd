# Type C rolling resistance on Hertz-Mindlin contacts, written the way a YADE user writes a scene:
# spheres poured onto a box floor, Hertz-Mindlin normal and shear forces (YADE's own, with its
# damping), Ai's EPSD rolling resistance on top. Prints the heap's height and kinetic energy.
#   yade -n -x scripts/hertz_example.py [spheres=300] [time=1.0]
import math, os, random, sys
from yade import utils
from yade_rolling.models import check_engines, stable_dt

args = dict(a.split("=", 1) for a in sys.argv[1:] if "=" in a)
n, t_end = int(args.get('spheres', 300)), float(args.get("time", 1.0))
# poisson is Poisson's ratio for Hertz-Mindlin (the linear family reads it as k_s/k_n)
mat = O.materials.append(RollingMat(young=5e7, poisson=0.25, frictionAngle=math.atan(0.5), density=2500,
                                    rollingFriction=0.3, rollingDamping=0.3))
O.bodies.append(utils.box((0, 0, -0.005), (0.05, 0.05, 0.005), fixed=True, material=mat))
random.seed(1)
for i in range(n):
    r = 0.002 * (1 + 0.2 * random.random())
    O.bodies.append(utils.sphere((random.uniform(-0.01, 0.01), random.uniform(-0.01, 0.01), 0.005 + 0.0045 * i), r, material=mat))
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Box_Sphere_ScGeom()],
                    # the normal/shear part is YADE's Ip2_FrictMat_FrictMat_MindlinPhys and
                    # Law2_ScGeom_MindlinPhys_Mindlin, held as `hertz` (set their options there)
                    [Ip2_RollingMat_RollingMat_EpsdMindlinPhys(hertz=Ip2_FrictMat_FrictMat_MindlinPhys(en=0.5, es=0.5))],
                    [Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin()]),
    NewtonIntegrator(damping=0, gravity=(0, 0, -9.81)),
    PyRunner(iterPeriod=2000, command='report()'),
]
check_engines()
O.dt = 0.3 * utils.PWaveTimeStep()


def report():
    spheres = [b for b in O.bodies if isinstance(b.shape, Sphere)]
    top = max(b.state.pos[2] + b.shape.radius for b in spheres)
    ke = sum(0.5 * b.state.mass * b.state.vel.squaredNorm() for b in spheres)
    print('t = %.3f s: heap top %.4f m, kinetic energy %.3g J, %d contacts' % (O.time, top, ke, O.interactions.countReal()), flush=True)


O.run(int(t_end / O.dt), True)
report()
print('stable steps of the scene:', {k: '%.3g' % v for k, v in stable_dt().items()})
os._exit(0)
