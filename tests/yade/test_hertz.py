"""The four classes on Hertz-Mindlin contacts (issue 14): the contact family is a choice of its own
(Params.family), the rolling arithmetic the linear family's (one goImpl per class over the family).

Tolerances as for the linear family (tests/yade/test_cases.py: 0.5 % on Case 1/2 stop time and
distance, 2 % on Case 0's mu_r): the stop time v0/(mu_r g) does not depend on the normal law."""
import math
import unittest

import yade
import yade.wrapper as W
from yade import utils

from yade_rolling import scenarios
from yade_rolling.models import HERTZ_MODELS, Params, ROLLING_MODELS, check_engines, functors, material

O = yade.Omega()
TOL = 0.005


def column(model, damping=None, mu_r=0.0, n=6, r=0.005):
    """n spheres dropped in a column on a box floor, alternately offset so that they roll off each
    other: normal and shear forces, rolling and collisions. Hertz-Mindlin functors of `model`."""
    O.reset()
    p = Params(family='hertz', young=1e7, poisson=0.3, mu_r=mu_r, eta_r=0.3)
    mat = O.materials.append(material(p))
    O.bodies.append(utils.box((0, 0, -r), (0.1, 0.1, r), fixed=True, material=mat))
    z = 0.999 * r
    for i in range(n):
        # touching from the start (an overlap of 1e-3 r), offset so that they push each other sideways
        x, y = 0.3 * r * (i % 2), 0.1 * r * (i % 3)
        if i:
            dx, dy = x - prev[0], y - prev[1]
            z = prev[2] + math.sqrt((1.999 * r) ** 2 - dx * dx - dy * dy)
        prev = (x, y, z)
        O.bodies.append(utils.sphere(prev, r, material=mat))
    ip2, law2 = functors(model, p)
    hertz_ip2 = ip2 if model == 'none' else ip2.hertz
    if damping:
        hertz_ip2.betan, hertz_ip2.betas = damping, damping
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Box_Aabb()]),
                 W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Box_Sphere_ScGeom()], [ip2], [law2]),
                 W.NewtonIntegrator(damping=0, gravity=(0, 0, -9.81))]
    O.dt = 2e-6
    return p


def trajectory(steps=3000):
    O.run(steps, True)
    return [tuple(b.state.pos) + tuple(b.state.vel) + tuple(b.state.angVel) for b in O.bodies]


class HertzFamily(unittest.TestCase):
    def test_no_rolling_resistance_is_mindlin_bit_for_bit(self):
        # mu_r = 0 (and mu_rv = 0): each class adds a zero torque to Law2_ScGeom_MindlinPhys_Mindlin's
        # forces, applied by Mindlin's own code: the same trajectory, bit for bit, with and without its damping
        for damping in (None, 0.2):
            column('none', damping)
            ref = trajectory()
            self.assertGreater(len([i for i in O.interactions if i.isReal]), 3)
            for model in ROLLING_MODELS:
                column(model, damping)
                O.materials[0].viscousRollingFriction = 0
                got = trajectory()
                self.assertEqual(got, ref, '%s, betan %s' % (model, damping))
        # (and the comparison can fail: with mu_r = 0.2, type C's torque changes the trajectory)
        column('C', None, mu_r=0.2)
        self.assertNotEqual(trajectory(), ref)

    def test_engines_pair_and_families_do_not_mix(self):
        column('C', mu_r=0.2)
        check_engines(O)
        # Hertz Ip2 with the linear family's Law2: refused before the run, and by the functors
        p = Params(family='hertz')
        ip2 = functors('C', p)[0]
        O.engines[2].lawDispatcher.functors = [W.Law2_ScGeom_EpsdPhys_Epsd()]
        O.engines[2].physDispatcher.functors = [ip2]
        with self.assertRaises(ValueError) as ctx:
            check_engines(O)
        self.assertIn('Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin', str(ctx.exception))
        with self.assertRaises(ValueError):
            for _ in range(3):
                O.step()

    def test_refused_options(self):
        for ip2kw, words in ((dict(twisting=True), 'twisting'), ):
            column('A', mu_r=0.2)
            for k, v in ip2kw.items():
                setattr(O.engines[2].physDispatcher.functors[0], k, v)
            with self.assertRaises(ValueError) as ctx:
                for _ in range(3):
                    O.step()
            self.assertIn(words, str(ctx.exception))
        column('C', mu_r=0.2)
        O.engines[2].physDispatcher.functors[0].hertz.krot = 1.0
        with self.assertRaises(ValueError) as ctx:
            for _ in range(3):
                O.step()
        self.assertIn('krot', str(ctx.exception))

    def test_type_C_stiffness_follows_the_contact(self):
        # k_r = 2.25 k_n mu_r^2 R_r^2 with the Hertz tangent k_n of this step, C_r with it
        column('C', mu_r=0.2)
        O.run(2000, True)
        checked = 0
        for I in O.interactions:
            if not I.isReal or I.phys.kn <= 0:
                continue
            ph = I.phys
            self.assertAlmostEqual(ph.kr / (2.25 * ph.kn * 0.04 * ph.rollingRadius ** 2), 1.0, delta=1e-12)
            self.assertAlmostEqual(ph.dampingCoefficient / (0.3 * 2 * math.sqrt(ph.rollingInertia * ph.kr)), 1.0, delta=1e-12)
            checked += 1
        self.assertGreater(checked, 3)

    def test_save_load_resumes_same_trajectory(self):
        import tempfile, os
        column('C', mu_r=0.2)
        O.run(1000, True)
        f = os.path.join(tempfile.mkdtemp(), 'h.yade')
        O.save(f)
        ref = trajectory(1000)
        O.load(f)
        self.assertEqual(trajectory(1000), ref)


class HertzCases(unittest.TestCase):
    def test_case1_stop_A_C(self):
        # C's spring is loaded elastically before it slips at the cap, by theta_m = mu_r R_r f_n / k_r.
        # On Hertz at this load (E = 1e7 Pa, f_n = m g) the tangent k_n is 1.3e3 N/m, 37 times the
        # linear family's E r, so theta_m is 37 times larger (1.8e-3 rad) and C stops 0.5 % early:
        # with a stiffer material (E = 1e9 Pa: k_n 21.5 times larger) C is within the linear family's
        # 0.5 %; at E = 1e7 the tolerance is 1 %, A and D (no spring) keep 0.5 %.
        # (D against a wall is A bit for bit: tests/yade/test_cases.py; not run again here)
        for model, young, tol in (('A', 1e7, TOL), ('C', 1e7, 2 * TOL), ('C', 1e9, TOL)):
            r = scenarios.rolling_on_wall(model, Params(family='hertz', dim='3D', young=young), slope_deg=0, t_after=0.15)
            for key in ('t_stop', 'distance'):
                err = r.error(key)
                print('hertz case 1 %s E=%g %s: measured %.6g, analytic %.6g, error %.3f %%'
                      % (model, young, key, r.measured[key], r.analytic[key], 100 * err))
                self.assertLess(abs(err), tol)

    def test_case1_B_never_stops(self):
        r = scenarios.rolling_on_wall('B', Params(family='hertz', dim='3D', mu_rv=2.0), slope_deg=0, t_after=0.0)
        self.assertIsNone(r.measured['t_stop'])
        rate, expected = r.measured['decay_rate'], r.analytic['decay_rate']
        print('hertz case 1 B: decay rate %.5g, analytic %.5g' % (rate, expected))
        self.assertLess(abs(rate - expected) / expected, 0.02)

    def test_case2_C_holds_A_creeps(self):
        rc = scenarios.rolling_on_wall('C', Params(family='hertz', dim='3D'), slope_deg=10, t_after=0.4)
        ra = scenarios.rolling_on_wall('A', Params(family='hertz', dim='3D'), slope_deg=10, t_after=0.4)
        for r in (rc, ra):
            for key in ('t_stop', 'distance'):
                print('hertz case 2 %s %s: error %.3f %%' % (r.model, key, 100 * r.error(key)))
                self.assertLess(abs(r.error(key)), TOL)
        self.assertTrue(rc.measured['holds'], 'C must hold below arctan mu_r on Hertz: creep %g' % rc.measured['creep_speed'])
        self.assertLess(ra.measured['creep_speed'], -10 * max(abs(rc.measured['creep_speed']), 1e-7))

    def test_case0_recovers_mu_r(self):
        # type C, the class with the elastic phase the normal law changes (A's torque does not depend on it)
        for model in ('C',):
            r = scenarios.critical_angle(model, Params(family='hertz', dim='3D', mu_r=0.2), iterations=9)
            err = abs(r.measured['tan_beta'] - 0.2) / 0.2
            print('hertz case 0 %s: tan(beta) %.4f' % (model, r.measured['tan_beta']))
            self.assertLess(err, 0.02)


if __name__ == '__main__':
    unittest.main()
