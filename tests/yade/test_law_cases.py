"""The laws in the cases a scene meets beside the benchmarks: unlike materials, B's speeds between two
spheres, A's limiter, C's f > 0, the normal dashpot's restitution, save/load with energy and
non-default options, the derived quantities' checks, and GlobalStiffnessTimeStepper reading k_r. Each
against numbers computed by hand or independently."""
import math
import os
import tempfile
import unittest

import yade
import yade.wrapper as W
from yade import utils

from yade_rolling import scenarios
from yade_rolling.models import Params, functors

O = yade.Omega()


def pair(ip2, law2, r1=0.01, r2=0.01, overlap=1e-4, mats=None, dynamic=False):
    """Two spheres along x (n = +x) overlapping by `overlap` [m], no gravity, dt = 1e-6 s."""
    O.reset()
    mats = mats or [W.RollingMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2000, rollingFriction=0.2, viscousRollingFriction=0.5)]
    ids = [O.materials.append(m) for m in mats]
    b1 = utils.sphere((0, 0, 0), r1, material=ids[0])
    b2 = utils.sphere((r1 + r2 - overlap, 0, 0), r2, material=ids[-1])
    for b in (b1, b2):
        b.dynamic = dynamic
    O.bodies.append([b1, b2])
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb()]), W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom()], [ip2], [law2]),
                 W.NewtonIntegrator(damping=0, gravity=(0, 0, 0))]
    O.dt = 1e-6
    return b1.id, b2.id


class UnlikeMaterials(unittest.TestCase):
    def test_mixing_rules(self):
        m1 = W.RollingMat(young=1e7, poisson=0.3, frictionAngle=0.4, density=2000, rollingFriction=0.1, rollingDamping=0.5, plasticDamping=0.2)
        m2 = W.RollingMat(young=3e7, poisson=0.2, frictionAngle=0.6, density=2000, rollingFriction=0.3, rollingDamping=0.2, plasticDamping=0.7)
        pair(W.Ip2_RollingMat_RollingMat_EpsdPhys(), W.Law2_ScGeom_EpsdPhys_Epsd(), mats=[m1, m2], dynamic=True)
        O.step()
        ph = O.interactions[0, 1].phys
        # by hand: E r = 1e5 and 3e5 N/m in series-harmonic mean, 2 (1e5)(3e5)/(4e5) = 1.5e5 N/m;
        # E nu r = 3e4 and 6e4: 4e4 N/m; the smaller friction angle; the smaller of each rolling coefficient
        self.assertAlmostEqual(ph.kn, 1.5e5, delta=1e-6)
        self.assertAlmostEqual(ph.ks, 4e4, delta=1e-6)
        self.assertAlmostEqual(ph.tangensOfFrictionAngle, math.tan(0.4), places=15)
        self.assertEqual((ph.rollingFriction, ph.rollingDamping, ph.plasticDamping), (0.1, 0.2, 0.2))
        # k_r = 2.25 k_n mu_r^2 R_r^2 = 2.25 x 1.5e5 x 0.01 x 2.5e-5 = 0.084375 N m/rad
        self.assertAlmostEqual(ph.kr, 0.084375, delta=1e-15)


class ViscousSpeedsBetweenTwoSpheres(unittest.TestCase):
    def test_three_definitions(self):
        # r1 = 10 mm, r2 = 20 mm, omega_1 = (0, 2, 0), omega_2 = (0, -3, 0) rad/s, n = x; R_r = 1/150 m
        #  objective      R_r |omega_t|           = 5/150           = 0.033333 m/s
        #  radiusWeighted |r1 w1 - r2 w2|         = |0.02 + 0.06|   = 0.08 m/s
        #  slidingRot.    |(r1 w1 + r2 w2) x n|   = |0.02 - 0.06|   = 0.04 m/s
        for speed, V in (('objective', 5.0 / 150), ('radiusWeighted', 0.08), ('slidingRotational', 0.04)):
            pair(W.Ip2_RollingMat_RollingMat_ViscousRollingPhys(), W.Law2_ScGeom_ViscousRollingPhys_ViscousRolling(rollingSpeed=speed), r1=0.01, r2=0.02)
            O.bodies[0].state.angVel = (0, 2, 0)
            O.bodies[1].state.angVel = (0, -3, 0)
            O.step()
            ph = O.interactions[0, 1].phys
            fn = ph.normalForce.norm()
            M = ph.rollingTorque
            self.assertAlmostEqual(M.norm() / (0.5 * ph.rollingRadius * fn * V), 1.0, places=12, msg=speed)
            self.assertLess(M[1], 0, speed)   # against omega_1 - omega_2 = (0, 5, 0)


class ConstantTorqueLimiter(unittest.TestCase):
    def test_limiter_caps_at_the_one_step_torque(self):
        for limit in (False, True):
            p = Params(limiter=limit)
            _, b = scenarios.particle_on_wall('A', p)
            O.bodies[b].state.angVel = (0, 1e-3, 0)      # slow: I_r |omega| / dt (2e-6 N m) is below the cap (5e-6 N m)
            O.dt = 1e-5
            O.step()
            I = [i for i in O.interactions if i.isReal][0]
            ph = I.phys
            cap = ph.rollingFriction * ph.rollingRadius * ph.normalForce.norm()
            one_step = ph.rollingInertia * 1e-3 / O.dt
            self.assertLess(one_step, cap)
            self.assertAlmostEqual(ph.rollingTorque.norm() / (one_step if limit else cap), 1.0, places=6, msg='limitToStep=%s' % limit)


class PlasticDamping(unittest.TestCase):
    def test_dashpot_at_full_mobilisation_is_f_times_C_r(self):
        for f in (0.0, 0.5, 1.0):
            mat = W.RollingMat(young=1e7, poisson=0.3, frictionAngle=0.5, density=2000, rollingFriction=0.2, rollingDamping=0.4, plasticDamping=f)
            pair(W.Ip2_RollingMat_RollingMat_EpsdPhys(), W.Law2_ScGeom_EpsdPhys_Epsd(), mats=[mat], dynamic=True)
            O.step()   # the contact exists (C_r made with dynamic bodies); now a relative spin held fixed
            for i in (0, 1):
                O.bodies[i].dynamic = False
                O.bodies[i].state.angVel = (0, 500.0 * (1 - 2 * i), 0)
            for _ in range(100):   # k_r omega dt = 2.25e-4 N m per step against a cap of 0.01 N m: mobilised after 45
                O.step()
            ph = O.interactions[0, 1].phys
            self.assertTrue(ph.fullyMobilised)
            self.assertGreater(ph.dampingCoefficient, 0)
            w_t = yade.Vector3(0, 1000.0, 0)
            dashpot = ph.rollingTorque - ph.springTorque
            self.assertLess((dashpot + f * ph.dampingCoefficient * w_t).norm(), 1e-12 * max(1e-30, ph.dampingCoefficient * 1000), 'f=%g' % f)


def clamped_dashpot_restitution(beta, steps=200000):
    """Restitution of a linear spring-dashpot with the force never tensile, by RK4 on the
    dimensionless contact x'' = -2 beta x' - x (force clamped at 0 from below), independent of YADE."""
    x, v, h = 0.0, -1.0, 10.0 / steps

    def acc(x, v):
        return max(-2 * beta * v - x, 0.0) if x < 0 else 0.0   # x < 0: overlap; push only
    t = 0.0
    while True:
        k1x, k1v = v, acc(x, v)
        k2x, k2v = v + 0.5 * h * k1v, acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v)
        k3x, k3v = v + 0.5 * h * k2v, acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v)
        k4x, k4v = v + h * k3v, acc(x + h * k3x, v + h * k3v)
        x, v = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x), v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        t += h
        if x >= 0 and t > h:
            return v


class NormalDashpotInAScene(unittest.TestCase):
    def test_restitution_of_a_drop_on_the_wall(self):
        e_target = 0.5
        beta = -math.log(e_target) / math.sqrt(math.pi ** 2 + math.log(e_target) ** 2)
        # the dashpot may not pull (no tensile normal force): the restitution is that of the clamped
        # oscillator, computed independently here; 0.5 exactly only without the clamp
        e_expected = clamped_dashpot_restitution(beta)
        for model in ('A', 'C'):
            p = Params()
            O.reset()
            mat = O.materials.append(W.RollingMat(young=p.young, poisson=p.poisson, frictionAngle=0.5, density=p.density, normalDamping=beta))
            O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
            b = O.bodies.append(utils.sphere((0, 0, p.radius + 1e-6), p.radius, material=mat))
            ip2, law2 = functors(model, p)
            O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()]),
                         W.InteractionLoop([W.Ig2_Wall_Sphere_ScGeom()], [ip2], [law2]), W.NewtonIntegrator(damping=0, gravity=(0, 0, 0))]
            O.bodies[b].state.vel = (0, 0, -0.5)
            m = O.bodies[b].state.mass
            O.dt = 2 * math.pi * math.sqrt(m / (p.young * p.radius)) / 2000   # 2000 steps per oscillation period
            O.run(3000, True)
            e = O.bodies[b].state.vel[2] / 0.5
            self.assertTrue(len([i for i in O.interactions if i.isReal]) == 0, 'still in contact')
            print('restitution %s: %.5f, clamped oscillator %.5f, unclamped target %.2f' % (model, e, e_expected, e_target))
            # the step resolves the contact to ~(w dt)^2 = 1e-5; 1e-3 covers the contact's start and end falling between steps
            self.assertAlmostEqual(e, e_expected, delta=1e-3)


class SaveLoadWithOptions(unittest.TestCase):
    def run_pile(self, model, law_kw, ip2_kw):
        O.reset()
        p = Params(mu_r=0.3, eta_r=0.3, law2=law_kw, ip2=ip2_kw)
        from yade_rolling.models import material
        mat = O.materials.append(material(p))
        O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
        for i in range(5):
            O.bodies.append(utils.sphere((0.002 * (i % 2), 0.001 * i, 0.005 + 0.0098 * i), 0.005, material=mat))
            O.bodies[-1].state.angVel = (3.0 * i, -2.0, 1.0)
        ip2, law2 = functors(model, p)
        O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()]),
                     W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Wall_Sphere_ScGeom()], [ip2], [law2]),
                     W.NewtonIntegrator(damping=0, gravity=(0, 0, -9.81))]
        O.dt = 2e-6
        O.trackEnergy = True

    def test_energy_and_non_default_options_survive(self):
        for model, law_kw, ip2_kw in (('B', dict(rollingSpeed='radiusWeighted'), {}), ('C', {}, dict(stiffnessRule='shear'))):
            self.run_pile(model, law_kw, ip2_kw)
            O.run(3000, True)
            f = os.path.join(tempfile.mkdtemp(), 'options.yade.gz')
            O.save(f)
            O.run(2000, True)
            ref = [tuple(b.state.pos) + tuple(b.state.angVel) for b in O.bodies] + [dict(O.energy.items())]
            O.load(f)
            law = O.engines[2].lawDispatcher.functors[0]
            if model == 'B':
                self.assertEqual(law.rollingSpeed, 'radiusWeighted')
            else:
                self.assertEqual(O.engines[2].physDispatcher.functors[0].stiffnessRule, 'shear')
                ph = [i.phys for i in O.interactions if i.isReal][0]
                self.assertAlmostEqual(ph.kr / (ph.ks * ph.rollingRadius ** 2), 1.0, places=12)
            self.assertTrue(O.trackEnergy)
            O.run(2000, True)
            got = [tuple(b.state.pos) + tuple(b.state.angVel) for b in O.bodies] + [dict(O.energy.items())]
            self.assertEqual(got[:-1], ref[:-1], model)
            for k, v in ref[-1].items():
                self.assertAlmostEqual(got[-1][k], v, delta=1e-12 * max(1e-12, abs(v)), msg='%s %s' % (model, k))


class DerivedQuantitiesChecked(unittest.TestCase):
    """Parameters inside their documented ranges whose derived quantities
    overflow: the contact is refused once, when it is made, with the quantity, its value and its inputs
    named, before any NaN reaches the bodies."""

    def test_overflowing_inputs_are_named(self):
        # c k_n mu_r^2 R_r^2 overflows in k_r; E r overflows in k_n's harmonic mean; the twisting factor times k_s R_r^2
        for kw, ip2kw, law, words in ((dict(rollingFriction=1e3), dict(stiffnessRule='factor', stiffnessFactor=1e308), 'Epsd', ['k_r', 'inf', 'rollingFriction=1000']),
                                      (dict(young=1e307), {}, 'ConstantTorque', ['k_n', 'young=1']),
                                      ({}, dict(twisting=True, twistStiffnessFactor=1e308), 'ViscousRolling', ['k_tw', 'twistStiffnessFactor'])):
            mat = W.RollingMat(**dict(dict(young=1e7, poisson=0.3, frictionAngle=0.5, density=2000), **kw))
            phys = {'Epsd': 'EpsdPhys', 'ConstantTorque': 'ConstantTorquePhys', 'ViscousRolling': 'ViscousRollingPhys'}[law]
            pair(getattr(W, 'Ip2_RollingMat_RollingMat_' + phys)(**ip2kw), getattr(W, 'Law2_ScGeom_%s_%s' % (phys, law))(), mats=[mat], dynamic=True)
            with self.assertRaises(ValueError) as ctx:
                O.step()   # the step that makes the contact raises, before anything moves
            self.assertEqual(O.iter, 0)
            for w in words + ['#0+#1']:
                self.assertIn(w, str(ctx.exception), kw)
            for b in O.bodies:
                self.assertTrue(all(math.isfinite(c) for c in tuple(b.state.pos) + tuple(b.state.vel) + tuple(b.state.angVel)), kw)
        # in range and finite: accepted
        pair(W.Ip2_RollingMat_RollingMat_EpsdPhys(), W.Law2_ScGeom_EpsdPhys_Epsd())
        O.step()
        O.step()
        self.assertTrue(O.interactions[0, 1].isReal)


class TimeStepperSeesRollingStiffness(unittest.TestCase):
    def dt_with(self, k_r):
        pair(W.Ip2_RollingMat_RollingMat_EpsdPhys(stiffnessRule='given', rollingStiffness=k_r), W.Law2_ScGeom_EpsdPhys_Epsd(), dynamic=True)
        O.engines = O.engines[:3] + [W.GlobalStiffnessTimeStepper(timestepSafetyCoefficient=0.8, timeStepUpdateInterval=1, defaultDt=1e-3)] + O.engines[3:]
        O.dt = 1e-3
        O.run(3, True)
        return O.dt

    def test_rotational_limit_scales_with_k_r(self):
        # k_r large enough that the rotational stiffness governs: sphere m = 8.4e-3 kg, I = 3.4e-7 kg m^2,
        # k_n = 1e5 N/m, k_s r^2 = 3 N m/rad: translational sqrt(m/k_n) = 2.9e-4 s, rotational
        # sqrt(I/k_r) = 1.8e-5 s at k_r = 1000 N m/rad. Quadrupling k_r halves the step (to the
        # shear term's 0.1 %) if and only if the stepper reads k_r.
        dt1, dt4 = self.dt_with(1000.0), self.dt_with(4000.0)
        self.assertAlmostEqual(dt1 / dt4, 2.0, delta=0.01)
        # and it is the rotational limit: far below the step without a rolling spring
        self.assertLess(dt1, 0.2 * self.dt_with(1e-12))


if __name__ == '__main__':
    unittest.main()
