"""Periodic cells: every class, the normal dashpot and twisting in a cell whose
velocity gradient is not zero. A pair across the periodic boundary must behave as the same pair
inside the cell: its image moves with the cell's velocity (Cell.intrShiftVel), which the shear
increment gets from YADE's ScGeom and the normal dashpot's approach speed must add too."""
import math
import unittest

import yade
import yade.wrapper as W
from yade import utils

from yade_rolling.models import MODELS, ROLLING_MODELS

O = yade.Omega()
L, R, OVERLAP = 0.1, 0.01, 1e-4
# compression along x, extension along y, shear of z along x: the image of a pair across x moves at
# velGrad * (L, 0, 0) = (-0.1, 0, 0.05) m/s relative to the cell's inside, 5 x the pair's own approach
VELGRAD = ((-1.0, 0, 0), (0, 0.5, 0), (0.5, 0, 0.5))


def pair(model, x1, twisting=False, beta=0.3, steps=250, velgrad=VELGRAD, spins=((0.3, 2.0, -0.5), (-0.2, -1.0, 0.4)), dynamic=True):
    """Two spheres along x, particle 1 at x1 and particle 2 one diameter (less OVERLAP) further, put
    back into the cell (so across the boundary when x1 is near L), with spins of their own and no
    velocity but the cell's (NewtonIntegrator adds velGrad * pos when velGrad is switched on: with
    homoDeform = 2, State.vel includes the mean field). Returns the contact's state and the forces on
    both after `steps` (the contact opens after about 350)."""
    O.reset()
    O.periodic = True
    O.cell.setBox(L, L, L)
    O.cell.velGrad = velgrad
    mat = O.materials.append(W.RollingMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2000, rollingFriction=0.2,
                                          viscousRollingFriction=0.2, twistingFriction=0.2, normalDamping=beta))
    x2 = x1 + 2 * R - OVERLAP
    ids = []
    for x, spin in zip((x1, x2 - L if x2 > L else x2), spins):
        b = utils.sphere((x, 0.05, 0.05), R, material=mat)
        b.state.angVel = spin
        b.dynamic = dynamic
        ids.append(O.bodies.append(b))
    ip2name, law2name, _ = MODELS[model]
    ip2 = getattr(W, ip2name)(twisting=twisting) if model in ROLLING_MODELS else getattr(W, ip2name)()
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb()]),
                 W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom()], [ip2], [getattr(W, law2name)()]),
                 W.NewtonIntegrator(damping=0, gravity=(0, 0, 0))]
    O.dt = 1e-6
    O.trackEnergy = True
    O.run(steps, True)
    I = O.interactions[ids[0], ids[1]]
    ph = I.phys
    out = dict(cellDist=tuple(I.cellDist), normalForce=tuple(ph.normalForce), shearForce=tuple(ph.shearForce),
               force1=tuple(O.forces.f(ids[0])), force2=tuple(O.forces.f(ids[1])),
               torque1=tuple(O.forces.t(ids[0])), torque2=tuple(O.forces.t(ids[1])),
               spin1=tuple(O.bodies[ids[0]].state.angVel), spin2=tuple(O.bodies[ids[1]].state.angVel),
               energy=dict(O.energy.items()))
    if hasattr(ph, 'rollingTorque'):
        out['rollingTorque'] = tuple(ph.rollingTorque)
    return out


class AcrossTheBoundary(unittest.TestCase):
    def compare(self, inside, across, what):
        self.assertEqual(inside['cellDist'], (0, 0, 0))
        self.assertEqual(across['cellDist'][0] != 0, True, across['cellDist'])   # the pair does cross the boundary
        scale = max(abs(v) for v in inside['force1'])
        self.assertGreater(scale, 0)
        for key in ('normalForce', 'shearForce', 'force1', 'force2', 'torque1', 'torque2', 'rollingTorque', 'spin1', 'spin2'):
            if key not in inside:
                continue
            ref = max(max(abs(v) for v in inside[key]), 1e-300)
            worst = max(abs(a - b) for a, b in zip(inside[key], across[key])) / ref
            # round-off of positions near 0.03 m against near 0.1 m, over 250 steps (measured up to 1.4e-9,
            # D's torque; a dashpot missing the cell's velocity would be wrong by its order, 1e-1)
            self.worst = max(getattr(self, 'worst', 0.0), worst)
            self.assertLess(worst, 1e-8, '%s: %s inside %s, across %s' % (what, key, inside[key], across[key]))
        # the contact's energy terms (the kinetic energy is not: it includes the mean field, which depends
        # on where the pair is in the cell)
        for key, e in inside['energy'].items():
            if key not in ('kinetic', 'gravWork') and abs(e) > 1e-14:
                self.assertAlmostEqual(across['energy'].get(key, 0.0) / e, 1.0, delta=1e-8, msg='%s: energy %s' % (what, key))

    def test_every_class_with_dashpot_and_twisting(self):
        for model in ROLLING_MODELS:
            for twisting in ((False, True) if model != 'D' else (False,)):
                inside, across = pair(model, 0.03, twisting), pair(model, L - 0.005, twisting)
                self.compare(inside, across, '%s twisting=%s' % (model, twisting))
                # the dashpot acts: the normal force on particle 1 is not the elastic one alone
                elastic = math.sqrt(sum(v * v for v in inside['normalForce']))
                normal = -sum(f * n for f, n in zip(inside['force1'], (1, 0, 0)))
                self.assertGreater(abs(normal - elastic) / elastic, 1e-3, model)
                self.assertGreater(inside['energy'].get('normDampDissip', 0.0), 0.0, model)
        print('periodic: inside against across the boundary, largest relative difference %.3g' % self.worst)

    def test_rigid_rotation_of_the_cell_does_no_work(self):
        # a spinning cell (velGrad antisymmetric) carries a pair with it: NewtonIntegrator gives both spheres
        # the cell's velocity and spin (non-dynamic ones too: they follow the cell and nothing else, so the
        # pair stays in its overlap), nothing moves relative to the contact, so neither the dashpot nor
        # the rolling torque does work, inside the cell or across its boundary
        spin = ((0, -2.0, 0), (2.0, 0, 0), (0, 0, 0))
        for model in ROLLING_MODELS:
            for x1 in (0.03, L - 0.005):
                e = pair(model, x1, steps=100, velgrad=spin, spins=((0, 0, 0), (0, 0, 0)), dynamic=False)['energy']
                elastic = e['elastPotential']
                self.assertGreater(elastic, 0)
                for key in ('normDampDissip', 'rollDissip', 'rollElastic'):
                    if model == 'D' and key == 'rollDissip':
                        # D's documented weakness: its torque opposes each particle's own spin, so it resists
                        # the rigid co-rotation (here the cell's spin) that the pair classes leave alone
                        self.assertGreater(e[key], 1e-3 * elastic, e)
                        continue
                    self.assertLess(abs(e.get(key, 0.0)), 1e-9 * elastic, '%s x1=%g %s: %s' % (model, x1, key, e))

    def test_yade_linear_law_is_the_reference(self):
        # without rolling resistance or dashpot, the same comparison holds for YADE's own law: what the
        # test asserts of ours is what YADE's geometry gives its law
        self.compare(pair('none', 0.03, beta=0.0), pair('none', L - 0.005, beta=0.0), 'CundallStrack')


if __name__ == '__main__':
    unittest.main()
