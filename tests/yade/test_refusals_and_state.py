"""What the laws refuse and what state they keep: a rejected value leaves the object as it was; an
Ip2 paired with another class's Law2, and a contact that is not a sphere contact, are refused; clumps;
the stored spring torque is objective and its energy is not lost when the contact opens."""
import math
import unittest

import yade
import yade.wrapper as W
from yade import utils

from yade_rolling.models import MODELS, ROLLING_MODELS, check_engines, geometry_functors

O = yade.Omega()


def _raises(test, exc, words, fn, *a, **kw):
    with test.assertRaises(exc) as ctx:
        fn(*a, **kw)
    for w in words:
        test.assertIn(w, str(ctx.exception))


def _two_spheres(ig2, ip2, law2, r=0.01, overlap=1e-4, young=1e7, dynamic=True, mat=None, shape=None):
    """Two spheres along x touching with `overlap` [m], no gravity."""
    O.reset()
    mat = O.materials.append(mat or W.RollingMat(young=young, poisson=0.3, frictionAngle=0.5, density=2000, rollingFriction=0.2))
    ids = []
    for x in (0.0, 2 * r - overlap):
        b = utils.sphere((x, 0, 0), r, material=mat)
        if shape is not None:
            b.shape = shape(radius=r)
        b.dynamic = dynamic
        ids.append(O.bodies.append(b))
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb()]), W.InteractionLoop([ig2], [ip2], [law2]),
                 W.NewtonIntegrator(damping=0, gravity=(0, 0, 0))]
    O.dt = 1e-6
    return ids


def _loaded_epsd_pair(test, twisting=False, energy=False):
    """Two fixed spheres with type C whose spring (and twisting spring) is loaded below its cap by 200
    steps of relative rotation of sphere 1 (0.05 rad/s about y, and about x with twisting)."""
    mat = W.RollingMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2000, rollingFriction=0.2, twistingFriction=0.2)
    ids = _two_spheres(W.Ig2_Sphere_Sphere_ScGeom(), W.Ip2_RollingMat_RollingMat_EpsdPhys(twisting=twisting), W.Law2_ScGeom_EpsdPhys_Epsd(),
                       dynamic=False, mat=mat)
    O.trackEnergy = energy
    O.bodies[ids[0]].state.angVel = (0.05 if twisting else 0, 0.05, 0)   # M^k along -y, below the cap
    for _ in range(200):
        O.step()
    O.bodies[ids[0]].state.angVel = (0, 0, 0)
    O.step()
    ph = O.interactions[0, 1].phys
    test.assertFalse(ph.fullyMobilised)
    test.assertGreater(ph.springTorque.norm(), 0)
    return ids, ph


class RejectedValueIsNotKept(unittest.TestCase):
    """1. A rejected assignment leaves the object as it was."""

    def test_material(self):
        for attr, good, bad in (('rollingFriction', 0.25, -1), ('viscousRollingFriction', 0.3, -1), ('rollingDamping', 0.4, float('nan')),
                                ('plasticDamping', 0.5, 1.5), ('twistingFriction', 0.1, -2), ('twistingDamping', 0.2, float('inf')),
                                ('normalDamping', 0.3, 1.0)):
            m = W.RollingMat()
            setattr(m, attr, good)
            _raises(self, ValueError, [attr], setattr, m, attr, bad)
            self.assertEqual(getattr(m, attr), good, attr)
            # and the others are untouched too
            self.assertEqual(m.rollingFriction, 0.25 if attr == 'rollingFriction' else 0.0)

    def test_functors(self):
        ip2 = W.Ip2_RollingMat_RollingMat_EpsdPhys()
        _raises(self, ValueError, ['rollingStiffness'], setattr, ip2, 'stiffnessRule', 'given')
        self.assertEqual((ip2.stiffnessRule, ip2.rollingStiffness), ('auto', 0.0))
        _raises(self, ValueError, ['stiffnessRule'], setattr, ip2, 'stiffnessRule', 'bogus')
        self.assertEqual(ip2.stiffnessRule, 'auto')
        ip2.stiffnessRule = 'factor'
        ip2.stiffnessFactor = 3.0
        _raises(self, ValueError, ['stiffnessFactor'], setattr, ip2, 'stiffnessFactor', float('nan'))
        self.assertEqual((ip2.stiffnessRule, ip2.stiffnessFactor), ('factor', 3.0))
        _raises(self, ValueError, ['twistStiffnessFactor'], setattr, ip2, 'twistStiffnessFactor', 0.0)
        self.assertEqual(ip2.twistStiffnessFactor, 0.5)
        # the functor still computes with the kept rule: k_r = 3 k_n mu_r^2 R_r^2
        _two_spheres(W.Ig2_Sphere_Sphere_ScGeom(), ip2, W.Law2_ScGeom_EpsdPhys_Epsd())
        O.step()
        ph = O.interactions[0, 1].phys
        self.assertAlmostEqual(ph.kr / (3.0 * ph.kn * 0.2 ** 2 * ph.rollingRadius ** 2), 1.0, places=12)
        law = W.Law2_ScGeom_ViscousRollingPhys_ViscousRolling()
        _raises(self, ValueError, ['rollingSpeed'], setattr, law, 'rollingSpeed', 'fast')
        self.assertEqual(law.rollingSpeed, 'objective')
        law.rollingSpeed = 'radiusWeighted'
        _raises(self, ValueError, ['omegaThreshold'], setattr, law, 'omegaThreshold', -1.0)
        self.assertEqual((law.rollingSpeed, law.omegaThreshold), ('radiusWeighted', 1e-12))


class MismatchedIp2AndLaw2(unittest.TestCase):
    """2. A rolling Ip2 whose phys no Law2 of its class handles: a Python error, never a dead process."""

    def test_every_wrong_pair(self):
        for ipk in ROLLING_MODELS:
            for lawk in ROLLING_MODELS + ('none',):
                if ipk == lawk:
                    continue
                ip2, law2 = getattr(W, MODELS[ipk][0])(), getattr(W, MODELS[lawk][1])()
                _two_spheres(W.Ig2_Sphere_Sphere_ScGeom(), ip2, law2, dynamic=False)
                _raises(self, ValueError, [MODELS[ipk][0], MODELS[ipk][1]], check_engines, O)
                # run anyway: the step that meets it raises, before anything moves; the scene is still there
                _raises(self, ValueError, [MODELS[ipk][0], MODELS[ipk][1]], O.step)
                self.assertEqual((len(O.bodies), O.iter), (2, 0))
        # the right pairs pass both
        for k in ROLLING_MODELS:
            _two_spheres(W.Ig2_Sphere_Sphere_ScGeom(), getattr(W, MODELS[k][0])(), getattr(W, MODELS[k][1])())
            check_engines(O)
            O.step()
            O.step()
            self.assertTrue(O.interactions[0, 1].isReal)


class Clumps(unittest.TestCase):
    """3. A contact on a clump member takes the clump's mass and inertia."""

    def test_rolling_inertia_and_dashpot_of_a_two_sphere_clump(self):
        r, a, rho, E = 0.01, 0.0105, 2000.0, 1e7
        O.reset()
        mat = O.materials.append(W.RollingMat(young=E, poisson=0.3, frictionAngle=0.5, density=rho, rollingFriction=0.2,
                                              rollingDamping=0.3, normalDamping=0.2))
        O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
        O.bodies.appendClumped([utils.sphere((-a, 0, r - 1e-5), r, material=mat), utils.sphere((a, 0, r - 1e-5), r, material=mat)])
        O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()]),
                     W.InteractionLoop([W.Ig2_Wall_Sphere_ScGeom()], [W.Ip2_RollingMat_RollingMat_EpsdPhys()], [W.Law2_ScGeom_EpsdPhys_Epsd()]),
                     W.NewtonIntegrator(damping=0, gravity=(0, 0, -9.81))]
        O.dt = 1e-7
        O.step()
        m = rho * 4 / 3 * math.pi * r ** 3
        # by hand: the clump's largest centroidal inertia 2 (2/5 m r^2 + m a^2), about y or z, plus the
        # clump's mass 2m times the squared arm from its centre to the contact point perpendicular to a
        # rolling axis in the floor's plane: its normal part r^2 whole, its tangential part a^2 half (the
        # mean over the plane's directions: a^2 + r^2 rolling about y, r^2 about x); before, a^2 + r^2
        I_r = 2 * (0.4 * m * r * r + m * a * a) + 2 * m * (r * r + 0.5 * a * a)
        members = [i.phys for i in O.interactions if i.isReal]
        self.assertEqual(len(members), 2)
        for ph in members:
            self.assertAlmostEqual(ph.rollingInertia / I_r, 1.0, places=9)   # a member alone: 1.4 m r^2
            self.assertAlmostEqual(ph.normalDampingCoefficient / (2 * 0.2 * math.sqrt(ph.kn * 2 * m)), 1.0, places=12)
            self.assertAlmostEqual(ph.dampingCoefficient / (0.3 * 2 * math.sqrt(I_r * ph.kr)), 1.0, places=9)


class StoredTorqueIsObjective(unittest.TestCase):
    """4. Type C's M^k turns with the contact: with the pair's twist about n, and with the normal."""

    def loaded_pair(self):
        ids, ph = _loaded_epsd_pair(self)
        return ids, yade.Vector3(ph.springTorque)

    def test_twist_of_the_pair_about_the_normal(self):
        ids, M0 = self.loaded_pair()
        w, n = 40.0, 5000                                 # the pair turns together about n = x by 0.2 rad
        for i in ids:
            O.bodies[i].state.angVel = (w, 0, 0)
        for _ in range(n):
            O.step()
        M = O.interactions[0, 1].phys.springTorque
        angle = w * O.dt * n
        expected = yade.Vector3(0, M0[1] * math.cos(angle), M0[1] * math.sin(angle))
        self.assertLess((M - expected).norm() / M0.norm(), 1e-6, (M, expected))   # not turned before the fix
        self.assertAlmostEqual(M.norm() / M0.norm(), 1.0, places=12)

    def test_turn_about_an_axis_in_the_tangent_plane(self):
        ids, M0 = self.loaded_pair()
        # the pair turns rigidly about z through its midpoint: n and M^k (along y) turn together
        mid = 0.5 * (O.bodies[ids[0]].state.pos + O.bodies[ids[1]].state.pos)
        O.engines = O.engines[:3] + [W.RotationEngine(ids=ids, rotationAxis=(0, 0, 1), angularVelocity=2.0, rotateAroundZero=True, zeroPoint=mid),
                                     O.engines[3]]
        n = 20000
        for _ in range(n):
            O.step()
        I = O.interactions[0, 1]
        M = I.phys.springTorque
        normal = I.geom.normal
        angle = math.atan2(normal[1], normal[0])
        expected = M0[1] * yade.Vector3(-math.sin(angle), math.cos(angle), 0)
        self.assertGreater(angle, 0.03)
        self.assertLess((M - expected).norm() / M0.norm(), 1e-6, (M, expected))
        self.assertAlmostEqual(M.norm() / M0.norm(), 1.0, places=10)


class SpringEnergyIsNotLost(unittest.TestCase):
    """5. The rolling and twisting springs' energy moves to rollDissip/twistDissip when the cap falls
    or the contact opens; the springs' ledger (stored + dissipated) is exact."""

    def loaded(self, twisting=False):
        return _loaded_epsd_pair(self, twisting, energy=True)

    def test_cap_falls(self):
        ids, ph = self.loaded()
        e = dict(O.energy.items())
        stored, dissipated = e['rollElastic'], e.get('rollDissip', 0.0)
        self.assertGreater(stored, 0)
        self.assertAlmostEqual(stored / (ph.springTorque.squaredNorm() / (2 * ph.kr)), 1.0, places=12)
        cap0 = ph.rollingFriction * ph.rollingRadius * ph.normalForce.norm()
        # move sphere 2 away until f_n, so the cap, is a quarter of the spring torque's magnitude
        O.bodies[ids[1]].state.pos += yade.Vector3(1e-4 * (1 - 0.25 * ph.springTorque.norm() / cap0), 0, 0)
        O.step()
        self.assertTrue(ph.fullyMobilised)
        e = dict(O.energy.items())
        self.assertLess(e['rollElastic'], 0.1 * stored)
        self.assertAlmostEqual((e['rollElastic'] + e['rollDissip'] - dissipated) / stored, 1.0, places=9)

    def test_contact_opens(self):
        for twisting in (False, True):
            ids, ph = self.loaded(twisting)
            e = dict(O.energy.items())
            stored = e['rollElastic'] + (e['twistElastic'] if twisting else 0)
            before = e.get('rollDissip', 0.0) + (e.get('twistDissip', 0.0) if twisting else 0)
            self.assertGreater(stored, 0)
            O.bodies[ids[1]].state.pos += yade.Vector3(2e-4, 0, 0)
            O.step()
            self.assertFalse(O.interactions.has(0, 1) and O.interactions[0, 1].isReal)
            e = dict(O.energy.items())
            after = e.get('rollDissip', 0.0) + (e.get('twistDissip', 0.0) if twisting else 0)
            self.assertEqual(e.get('rollElastic', 0.0), 0.0)
            self.assertAlmostEqual((after - before) / stored, 1.0, places=9, msg='twisting=%s' % twisting)


# 6. The normal dashpot in a periodic cell adds the cell's velocity across
# the boundary to its approach speed: tests/yade/test_periodic.py


class OnlySphereContacts(unittest.TestCase):
    """7. Grid geometries (ScGeom subclasses) and grid nodes (Sphere subclasses) are not sphere
    contacts: refused, by one list that check_engines and the functors share."""

    def test_one_list(self):
        self.assertIn('Ig2_Wall_Sphere_ScGeom', geometry_functors())
        self.assertNotIn('Ig2_GridNode_GridNode_GridNodeGeom6D', geometry_functors())

    def test_grid_geometry_refused(self):
        args = (W.Ip2_RollingMat_RollingMat_EpsdPhys(), W.Law2_ScGeom_EpsdPhys_Epsd())
        _two_spheres(W.Ig2_GridNode_GridNode_GridNodeGeom6D(), *args, shape=W.GridNode)
        _raises(self, ValueError, ['Ig2_GridNode_GridNode_GridNodeGeom6D'], check_engines, O)
        _raises(self, ValueError, ['GridNode', 'sphere contacts'], O.step)
        # a Sphere-Sphere functor dispatched on grid nodes makes an ScGeom between non-spheres
        _two_spheres(W.Ig2_Sphere_Sphere_ScGeom(), *args, shape=W.GridNode)
        _raises(self, ValueError, ['GridNode-GridNode'], O.step)
        self.assertEqual(O.iter, 0)


if __name__ == '__main__':
    unittest.main()
