"""The cross-code benchmarks' plumbing (issue 16): the LIGGGHTS input states our parameters, and a tiny
run goes through when LIGGGHTS is installed (`bash scripts/run.sh peers` installs it; skipped, with the
reason, when it is not)."""
import importlib.util
import math
import os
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


def peers_cost():
    """scripts/peers_cost.py as a module (a script of the checkout, not of the package)."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'scripts', 'peers_cost.py')
    spec = importlib.util.spec_from_file_location('peers_cost', path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class CostInputs(unittest.TestCase):
    def test_packing_and_inputs(self):
        pc = peers_cost()
        pts = [(0.0, 0.0, 0.005, 0.005), (0.00999, 0.0, 0.005, 0.005)]
        data = os.path.join(tempfile.mkdtemp(), 'p.data')
        lo, hi = pc.data_file(pts, data, 'test')
        text = open(data).read()
        self.assertIn('2 atoms', text)
        self.assertIn('2 1 0.01 1056.0 0.00999 0.0 0.005', text)        # id type diameter density x y z
        self.assertAlmostEqual(lo[0], -0.005 + 1e-6, delta=1e-12)         # bench_step.py's box, flush with the spheres
        lig = pc.liggghts_input(data, lo, hi, 'epsd', 1e-5, 100)
        self.assertEqual(lig.count('wall/gran'), 6)
        self.assertIn('rolling_friction epsd', lig)
        self.assertNotIn('rolling_friction', pc.liggghts_input(data, lo, hi, 'none', 1e-5, 100))
        lmp = pc.lammps_input(data, lo, hi, 'sds', 1e-5, 100)
        self.assertEqual(lmp.count('wall/gran granular'), 3)
        self.assertIn('rolling sds', lmp)
        self.assertNotIn('rolling', pc.lammps_input(data, lo, hi, 'none', 1e-5, 100))

    def test_tiny_exported_scene_runs(self):
        # the export and the inputs go through each installed code: two touching spheres in their box, a few steps
        pc = peers_cost()
        pts = [(0.0, 0.0, 0.005, 0.005), (0.00999, 0.0, 0.005, 0.005)]
        work = tempfile.mkdtemp()
        ran = 0
        for code, exe, make, model in (('LIGGGHTS', peers.liggghts_exe(), pc.liggghts_input, 'epsd'),
                                       ('LAMMPS', peers.lammps_exe(), pc.lammps_input, 'sds')):
            if exe is None:
                print('%s is not installed: its tiny run is skipped (bash scripts/run.sh peers installs it)' % code)
                continue
            data = os.path.join(work, code + '.data')
            lo, hi = pc.data_file(pts, data, code)
            inp = os.path.join(work, code + '.in')
            with open(inp, 'w') as f:
                f.write(make(data, lo, hi, model, 1e-6, 10))
            per_step = pc.loop_time(exe, inp, 1, work)
            self.assertGreater(per_step, 0)
            self.assertLess(per_step, 0.1)
            ran += 1
        if not ran:
            self.skipTest('neither liggghts nor lmp is installed: bash scripts/run.sh peers installs them')


if __name__ == '__main__':
    unittest.main()
