"""The triaxial record's derived angles (yade_rolling.strength, no YADE needed) on synthetic curves
whose angles are known."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'py'))
from yade_rolling.strength import summary  # noqa: E402


def rows(volumetric, sin_phi=0.4, n=151, end=0.3):
    return [dict(axial=end * i / (n - 1), volumetric=volumetric(end * i / (n - 1)), sin_phi=sin_phi, coordination=4.0, mobilised=None)
            for i in range(n)]


class Summary(unittest.TestCase):
    def test_known_dilatancy_angle(self):
        # de_v = -k de_1 throughout: sin psi = k / (2 + k)
        k = 0.5
        s = summary(rows(lambda e: -k * e))
        self.assertAlmostEqual(s['psi_max_deg'], math.degrees(math.asin(k / (2 + k))), places=9)
        self.assertAlmostEqual(s['phi_cs_deg'], math.degrees(math.asin(0.4)), places=9)

    def test_collapse_is_outside_the_formula(self):
        # a start that contracts faster than 2 de_1 (lateral contraction, as type A at mu_r = 0.5
        # measured) is skipped, not clipped to 90 degrees; the dilation after it is what counts
        s = summary(rows(lambda e: 3 * e if e < 0.02 else 0.06 - 0.2 * (e - 0.02)))
        self.assertAlmostEqual(s['psi_max_deg'], math.degrees(math.asin(0.2 / 2.2)), places=6)
        only = summary(rows(lambda e: 3 * e))
        self.assertIsNone(only['psi_max_deg'])


if __name__ == '__main__':
    unittest.main()
