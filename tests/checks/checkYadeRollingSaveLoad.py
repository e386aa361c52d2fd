# yade-rolling's laws in YADE's own checks: a scene of type C contacts saved mid-run and loaded goes on
# as the unsaved one does (the contacts' spring torques are state: lost in a save, the pile would
# slump), on both contact families.
import math
import os
import tempfile

import yade.wrapper as W
from yade import utils
from yade_rolling.models import Params, functors, material


def pile(family):
    O.reset()
    p = Params(young=4e7, mu_s=0.8, mu_r=0.2, eta_r=0.3, family=family)
    mat = O.materials.append(material(p))
    r = p.radius
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    # a leaning stack, each sphere just touching the one below: it rolls, and the springs load
    O.bodies.append([utils.sphere((0.3 * r * i, 0, r + math.sqrt(4 - 0.09) * r * i), r, material=mat) for i in range(3)])
    ip2, law2 = functors('C', p)
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()]),
                 W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Wall_Sphere_ScGeom()], [ip2], [law2]),
                 W.NewtonIntegrator(damping=0.1, gravity=(0, 0, -9.81))]
    O.dt = 2e-6


def state():
    return [tuple(b.state.pos) + tuple(b.state.angVel) for b in O.bodies]


for family in ('linear', 'hertz'):
    pile(family)
    O.run(3000, True)
    path = os.path.join(tempfile.mkdtemp(), 'pile.yade.gz')
    O.save(path)
    springs = [tuple(I.phys.springTorque) for I in O.interactions if I.isReal]
    O.run(2000, True)
    straight = state()
    O.load(path)
    if [tuple(I.phys.springTorque) for I in O.interactions if I.isReal] != springs or not any(any(s) for s in springs):
        raise YadeCheckError('yade-rolling save/load (%s): the spring torques did not survive O.save/O.load' % family)  # noqa: F821
    O.run(2000, True)
    diff = max(abs(a - b) for x, y in zip(straight, state()) for a, b in zip(x, y))
    # (the collider rebuilds its state on load: round-off, not a lost state, which moves the pile by mm)
    if not (math.isfinite(diff) and diff < 1e-9):
        raise YadeCheckError('yade-rolling save/load (%s): the loaded scene went elsewhere (%g)' % (family, diff))  # noqa: F821
O.reset()
