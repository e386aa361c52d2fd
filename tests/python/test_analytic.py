"""The closed forms against the reference's printed values (no YADE needed)."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'py'))
from yade_rolling import analytic  # noqa: E402


class ReferenceValues(unittest.TestCase):
    # the reference prints 4 significant digits: agree to half a unit in the last one
    def test_case1(self):
        self.assertAlmostEqual(analytic.stop_time(1.0, 0.2), 0.5097, delta=5e-5)
        self.assertAlmostEqual(analytic.stop_distance(1.0, 0.8, 0.2, '2D'), 0.1784, delta=5e-5)
        self.assertAlmostEqual(analytic.stop_distance(1.0, 0.8, 0.2, '3D'), 0.1884, delta=5e-5)

    def test_case2(self):
        a = math.radians(10)
        self.assertAlmostEqual(analytic.stop_time(1.0, 0.2, slope=a), 0.2750, delta=1e-4)
        self.assertAlmostEqual(analytic.stop_distance(1.0, 0.8, 0.2, '2D', slope=a), 0.0996, delta=5e-5)
        self.assertAlmostEqual(analytic.stop_distance(1.0, 0.8, 0.2, '3D', slope=a), 0.1042, delta=5e-5)
        self.assertTrue(analytic.holds_on_slope(0.2, a))
        self.assertFalse(analytic.holds_on_slope(0.17, a))

    def test_slip_phase_ends_in_rolling(self):
        # at t1 the contact point is at rest: v1 = r omega1 with omega1 from the net torque about the centre
        for dim, k in (('2D', 2.0), ('3D', 2.5)):
            t1, v1 = analytic.slip_phase(1.0, 0.8, 0.2, dim)
            r_omega1 = analytic.G * (0.8 - 0.2) * k * t1
            self.assertAlmostEqual(v1, r_omega1, places=12)

    def test_rolling_deceleration_and_decay(self):
        self.assertAlmostEqual(analytic.rolling_deceleration(0.2, '3D'), 0.2 * 9.81 / 1.4, places=12)
        self.assertAlmostEqual(analytic.viscous_decay_rate(1.0, 0.005, '2D'), 9.81 / 1.5, places=12)
        with self.assertRaises(ValueError):
            analytic.kappa('1D')


if __name__ == '__main__':
    unittest.main()
