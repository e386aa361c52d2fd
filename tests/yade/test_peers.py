"""The cross-code benchmarks' plumbing (issue 16): the LIGGGHTS input states our parameters, and a tiny
run goes through when LIGGGHTS is installed (`bash scripts/run.sh peers` installs it; skipped, with the
reason, when it is not)."""
import math
import tempfile
import unittest

from yade_rolling import peers
from yade_rolling.models import Params


class LiggghtsInput(unittest.TestCase):
    def test_input_states_our_parameters(self):
        p = Params(dim='3D')
        text = peers.liggghts_input('epsd', p, 10.0, 0.01, 5e-6, 9, 'out.txt')
        self.assertIn('kn peratomtypepair 1 50000.0', text)            # k_n = E r = 1e7 x 0.005
        self.assertIn('kt peratomtypepair 1 15000.0', text)            # k_t = 0.3 k_n
        self.assertIn('coefficientRollingFriction peratomtypepair 1 0.2', text)
        self.assertIn('coefficientRollingViscousDamping peratomtypepair 1 0.3', text)
        self.assertIn('vector %r 0.0 %r' % (-math.sin(math.radians(10)), -math.cos(math.radians(10))), text)
        self.assertIn('run 2000', text)
        self.assertIn('rollingStiffness scalar 3.0', peers.liggghts_input('epsd3', p, 0.0, 0.01, 5e-6, 9, 'o.txt'))
        with self.assertRaisesRegex(ValueError, 'epsd2'):
            peers.liggghts_input('sds', p, 0.0, 0.01, 5e-6, 9, 'o.txt')

    def test_lammps_input_takes_rolling_stiffness_per_r2(self):
        p = Params(dim='3D')
        kr, cr = peers.epsd_rolling(p)
        self.assertAlmostEqual(kr, 2.25 * 5e4 * 0.04 * 0.005 ** 2, delta=1e-15)
        text = peers.lammps_input(p, 0.0, 0.01, 5e-6, 9, 'o.txt', kr=kr, cr=cr)
        # LAMMPS's sds works on the rolling displacement R theta: k_r / R^2 and C_r / R^2
        self.assertIn('rolling sds %r %r 0.2' % (kr / 0.005 ** 2, cr / 0.005 ** 2), text)
        self.assertIn('hooke 50000.0 0.0 tangential linear_history 15000.0 0.0 0.8', text)

    @unittest.skipUnless(peers.lammps_exe(), 'lmp is not installed: bash scripts/run.sh peers installs it')
    def test_tiny_lammps_run(self):
        p = Params(dim='3D')
        kr, cr = peers.epsd_rolling(p)
        t, x, v, w = peers.run_lammps(p, 0.0, 0.01, 5e-6, 9, tempfile.mkdtemp(), kr=kr, cr=cr)
        self.assertGreater(len(t), 200)
        self.assertAlmostEqual(x[-1] - x[0], 0.01, delta=0.001)
        self.assertLess(v[-1], v[0])

    @unittest.skipUnless(peers.liggghts_exe(), 'liggghts is not installed: bash scripts/run.sh peers installs it')
    def test_tiny_run(self):
        t, x, v, w = peers.run_liggghts('cdt', Params(dim='3D'), 0.0, 0.01, 5e-6, 9, tempfile.mkdtemp())
        self.assertGreater(len(t), 200)
        self.assertAlmostEqual(v[0], 1.0, delta=0.01)            # launched at v0 = 1 m/s along x
        self.assertAlmostEqual(x[-1] - x[0], 0.01, delta=0.001)   # and moving along x for 0.01 s
        self.assertLess(v[-1], v[0])                              # slowed by friction and rolling resistance


if __name__ == '__main__':
    unittest.main()
