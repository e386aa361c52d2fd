"""The pile geometry through its Python binding (ctypes), on piles and packings of known answer.
Plain Debian python (no YADE); YADE_ROLLING_PILE_GEOMETRY names the built library."""
import math
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'py'))
from yade_rolling import pile_geometry as pg  # noqa: E402


def lattice(r, rows, cols):
    """Hexagonal packing of discs of radius r, centred on x = 0, bottom row at z = r."""
    x = np.array([2 * r * i + (j % 2) * r - r * cols for j in range(rows) for i in range(cols)])
    z = np.array([r + math.sqrt(3) * r * j for j in range(rows) for i in range(cols)])
    return x, z


class Surface(unittest.TestCase):
    def test_hexagonal_heap_has_60_degrees(self):
        # each row one disc shorter at both ends: flanks at exactly 60 deg
        r = 0.004
        x = np.array([r * j + 2 * r * i for j in range(20) for i in range(40 - j)])
        z = np.array([r + math.sqrt(3) * r * j for j in range(20) for i in range(40 - j)])
        angle, (xs, zs) = pg.angle_of_repose(x, z, np.full(len(x), r))
        self.assertAlmostEqual(angle, 60.0, delta=0.5)
        self.assertAlmostEqual(zs.max(), z.max() + r, delta=1e-9)     # the top: the highest disc's top

    def test_heap_cut_at_30_degrees(self):
        # a hexagonal packing clipped by the lines z = tan(30 deg) (L - |x|): a staircase whose mean slope is 30 deg
        r, L = 0.003, 0.3
        x, z = lattice(r, 40, 110)
        keep = z <= math.tan(math.radians(30)) * (L - np.abs(x))
        angle, _ = pg.angle_of_repose(x[keep], z[keep], np.full(keep.sum(), r))
        self.assertAlmostEqual(angle, 30.0, delta=1.0)


class PackingFraction(unittest.TestCase):
    def test_hexagonal_core(self):
        r = 0.004
        x, z = lattice(r, 20, 20)
        phi, n = pg.packing_fraction(x, z, np.full(len(x), r), (-0.05, 0.05, 0.03, 0.1))
        self.assertGreater(n, 50)
        self.assertAlmostEqual(phi, math.pi / (2 * math.sqrt(3)), delta=1e-9)   # 0.9069

    def test_bidisperse_square_lattice(self):
        # discs of two sizes on a square lattice of pitch a: the cells tile it, so phi = mean(pi r^2) / a^2
        a = 0.01
        x = np.array([a * i for j in range(12) for i in range(12)])
        z = np.array([a * j for j in range(12) for i in range(12)])
        r = np.array([0.0045 if (i + j) % 2 else 0.003 for j in range(12) for i in range(12)])
        phi, n = pg.packing_fraction(x, z, r, (0.015, 0.095, 0.015, 0.095))
        self.assertEqual(n, 64)
        self.assertAlmostEqual(phi, math.pi * (0.0045 ** 2 + 0.003 ** 2) / 2 / a ** 2, delta=1e-9)


if __name__ == '__main__':
    unittest.main()
