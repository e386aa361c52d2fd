"""The 3D heap's surface angle (pile_geometry.heap_angle_3d) on synthetic cones of known angle: spheres
filling a cone, its apex flattened or not, the axis off the origin; numpy only (no YADE)."""
import math
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'py'))
from yade_rolling import pile_geometry as pg   # noqa: E402


def cone(angle_deg, height=0.1, r=0.002, seed=1, centre=(0.0, 0.0), flat_top=0.0, fill=0.9):
    """Random spheres of radius r inside a cone of the given slope and height (cut flat at flat_top of
    its height), the outermost ones touching its surface: (x, y, z, radii)."""
    rng = np.random.default_rng(seed)
    t = math.tan(math.radians(angle_deg))
    base = height / t
    n = int(fill * (math.pi * base ** 2 * height / 3) / (4.0 / 3.0 * math.pi * r ** 3) * 0.6)
    rho = base * np.sqrt(rng.uniform(0, 1, n))
    phi = rng.uniform(0, 2 * math.pi, n)
    zmax = np.minimum(height - t * rho, height * (1 - flat_top)) - r
    keep = zmax > r
    z = r + rng.uniform(0, 1, n) ** 0.3 * (zmax - r)   # denser towards the surface, as a real heap's is full
    x, y = centre[0] + rho * np.cos(phi), centre[1] + rho * np.sin(phi)
    return x[keep], y[keep], z[keep], np.full(keep.sum(), r)


class HeapAngle(unittest.TestCase):
    def test_cones_of_known_angle(self):
        # the fit through each ring's highest sphere: within 0.5 deg of the cone's angle from 20 to 40 deg
        for angle in (20.0, 25.0, 30.0, 35.0, 40.0):
            got, h, _ = pg.heap_angle_3d(*cone(angle))
            self.assertAlmostEqual(got, angle, delta=0.5, msg=(angle, got))
            self.assertAlmostEqual(h, 0.1, delta=0.004)    # the apex, to a sphere's size

    def test_flat_top_and_an_axis_off_the_origin(self):
        # a heap whose top was cut flat at 70 % of its height (a slumped column), centred at (0.3, -0.2):
        # the flank's angle is kept (the band 20-60 % of the height lies on the flank)
        x, y, z, r = cone(30.0, flat_top=0.3, centre=(0.3, -0.2))
        got, h, _ = pg.heap_angle_3d(x, y, z, r, band=(0.2, 0.6))
        self.assertAlmostEqual(got, 30.0, delta=0.5)
        self.assertAlmostEqual(h, 0.07, delta=0.004)

    def test_scatter_over_seeds_is_small(self):
        # the measurement's own noise: the same cone, five random fillings, spread below 0.5 deg
        angles = [pg.heap_angle_3d(*cone(30.0, seed=s))[0] for s in range(5)]
        self.assertLess(max(angles) - min(angles), 0.5, angles)

    def test_too_few_rings(self):
        got, h, _ = pg.heap_angle_3d([0.0, 0.001], [0.0, 0.0], [0.001, 0.001], [0.001, 0.001])
        self.assertIsNone(got)


if __name__ == '__main__':
    unittest.main()
