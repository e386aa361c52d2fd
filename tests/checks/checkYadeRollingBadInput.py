# yade-rolling's laws in YADE's own checks: bad input is a ValueError naming the parameter, and the
# object keeps its value (a material's attribute, a live contact's state), never a NaN run on silently.
import yade.wrapper as W
from yade import utils
from yade_rolling.models import Params, functors, material

mat = W.RollingMat(rollingFriction=0.2)
for name, bad in (('rollingFriction', float('nan')), ('rollingFriction', -1.0), ('rollingDamping', -1.0), ('plasticDamping', 2.0)):
    before = getattr(mat, name)
    try:
        setattr(mat, name, bad)
    except ValueError as e:
        if name not in str(e) or getattr(mat, name) != before:
            raise YadeCheckError('yade-rolling: RollingMat.%s = %r: %s, value now %r' % (name, bad, e, getattr(mat, name)))  # noqa: F821
    else:
        raise YadeCheckError('yade-rolling: RollingMat.%s = %r was accepted' % (name, bad))  # noqa: F821
O.reset()
p = Params(young=4e7, mu_r=0.2, eta_r=0.3)
m = O.materials.append(material(p))
O.bodies.append([utils.sphere((0, 0, 0), p.radius, material=m), utils.sphere((0, 0, 2 * p.radius - 1e-5), p.radius, material=m)])
ip2, law2 = functors('C', p)
O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb()]), W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom()], [ip2], [law2]),
             W.NewtonIntegrator()]
O.dt = 1e-6
O.step()
phys = O.interactions[0, 1].phys
try:
    phys.rollingFriction = float('nan')
except ValueError as e:
    if 'rollingFriction' not in str(e) or phys.rollingFriction != 0.2:
        raise YadeCheckError('yade-rolling: EpsdPhys.rollingFriction = nan: %s, value now %r' % (e, phys.rollingFriction))  # noqa: F821
else:
    raise YadeCheckError('yade-rolling: a NaN rolling friction was accepted on a live contact')  # noqa: F821
O.reset()
