"""Cases 1 and 2 against the analytic answers, for discs and spheres (issue: models, benchmarks).

Tolerance 0.5 % on stop time and distance (A and C): the time step is ~2e-5 s against a 0.27-0.51 s
stop, so sampling and integration errors are ~1e-4; the equilibrium overlap (~1e-7 m) changes the
lever arm by 2e-5 relative. 0.5 % is the issue's acceptance level and fails for any wrong term of
the analytic answer (the slip-phase term alone is ~10 % of the distance).
"""
import math
import unittest

from yade_rolling import analytic, scenarios
from yade_rolling.models import Params

TOL = 0.005


class Case1FlatWall(unittest.TestCase):
    def check_stop(self, model, dim):
        r = scenarios.rolling_on_wall(model, Params(dim=dim), slope_deg=0, t_after=0.15)
        for key in ('t_stop', 'distance'):
            err = r.error(key)
            self.assertIsNotNone(err, '%s %s never stopped' % (model, dim))
            self.assertLess(abs(err), TOL, '%s %s %s: measured %g, analytic %g' % (model, dim, key, r.measured[key], r.analytic[key]))
        return r

    def test_A_sphere(self):
        r = self.check_stop('A', '3D')
        # A chatters after the stop: residual spin of the order of mu_r R f_n dt / I_r, never exactly zero
        self.assertGreater(r.measured['chatter_omega'], 0)

    def test_A_disc(self):
        self.check_stop('A', '2D')

    def test_C_sphere(self):
        r = self.check_stop('C', '3D')
        # C rests: after the stop it rolls back by about r theta_m and stays; no drift
        self.assertLess(abs(r.measured['creep_speed']), 1e-4)

    def test_C_disc(self):
        self.check_stop('C', '2D')

    def test_D_sphere_single_particle_equals_A(self):
        # against a fixed wall the particle's own omega is the relative omega: D reduces to A, bit
        # for bit (the same products in the same order)
        d = self.check_stop('D', '3D')
        a = scenarios.rolling_on_wall('A', Params(dim='3D'), slope_deg=0, t_after=0.15)
        for key in ('x', 'v', 'omega', 'M_r'):
            self.assertEqual(d.series[key], a.series[key], key)

    def test_B_never_stops_and_decays_exponentially(self):
        p = Params(dim='3D', mu_rv=2.0)
        r = scenarios.rolling_on_wall('B', p, slope_deg=0, t_after=0.0)
        self.assertIsNone(r.measured['t_stop'], 'type B must not stop in finite time')
        rate, expected = r.measured['decay_rate'], r.analytic['decay_rate']
        # log-linear fit over the rolling phase; 2 % covers the slip-phase tail and the fit window
        self.assertLess(abs(rate - expected) / expected, 0.02, 'decay rate %g vs %g' % (rate, expected))


class Case2Slope(unittest.TestCase):
    def test_C_holds_A_creeps(self):
        rc = scenarios.rolling_on_wall('C', Params(dim='3D'), slope_deg=10, t_after=0.4)
        ra = scenarios.rolling_on_wall('A', Params(dim='3D'), slope_deg=10, t_after=0.4)
        for r in (rc, ra):
            for key in ('t_stop', 'distance'):
                self.assertLess(abs(r.error(key)), TOL, '%s %s: %g vs %g' % (r.model, key, r.measured[key], r.analytic[key]))
        self.assertTrue(rc.analytic['holds'])
        self.assertTrue(rc.measured['holds'], 'C must hold on 10 deg < arctan(0.2): creep %g m/s' % rc.measured['creep_speed'])
        # A creeps back down the slope: a negative mean drift clearly above C's
        self.assertLess(ra.measured['creep_speed'], -10 * max(abs(rc.measured['creep_speed']), 1e-7))

    def test_C_disc_slope(self):
        r = scenarios.rolling_on_wall('C', Params(dim='2D'), slope_deg=10, t_after=0.2)
        for key in ('t_stop', 'distance'):
            self.assertLess(abs(r.error(key)), TOL)

    def test_B_rolls_back(self):
        r = scenarios.rolling_on_wall('B', Params(dim='3D'), slope_deg=10, t_after=0.3)
        self.assertFalse(r.measured['holds'])
        self.assertLess(r.series['v'][-1], -0.05, 'type B must roll back down the slope')

    def test_C_does_not_hold_above_critical(self):
        r = scenarios.rolling_on_wall('C', Params(dim='3D', mu_r=0.1), slope_deg=10, t_after=0.2)
        self.assertFalse(r.analytic['holds'])
        self.assertTrue(r.measured['finite'])
        # it stops, then rolls back down: the net torque about the contact, g (sin 10 - 0.1 cos 10)
        # m r, gives a = -(5/7) g (sin a - mu_r cos a) = -0.527 m/s^2 once the spring is at its cap
        self.assertIsNotNone(r.measured['t_stop'])
        t, v = r.series['t'], r.series['v']
        late = [(ti, vi) for ti, vi in zip(t, v) if ti > r.measured['t_stop'] + 0.05]
        a = (late[-1][1] - late[0][1]) / (late[-1][0] - late[0][0])
        expected = -5.0 / 7.0 * 9.81 * (math.sin(math.radians(10)) - 0.1 * math.cos(math.radians(10)))
        self.assertLess(abs(a / expected - 1), 0.01, 'rolls down at %g m/s^2, expected %g' % (a, expected))


class Case0CriticalAngle(unittest.TestCase):
    def test_C_and_A_recover_mu_r(self):
        for model in ('C', 'A'):
            r = scenarios.critical_angle(model, Params(dim='3D', mu_r=0.2), iterations=9)
            err = abs(r.measured['tan_beta'] - 0.2) / 0.2
            # bisection resolution ~0.2 deg over [0, 22.6 deg] after 9 halvings plus the 0.25 % roll criterion
            self.assertLess(err, 0.02, '%s: tan(beta) = %s' % (model, r.measured['tan_beta']))


if __name__ == '__main__':
    unittest.main()
