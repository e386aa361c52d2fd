"""The cross-code benchmarks' plumbing: the LIGGGHTS and LAMMPS inputs state our parameters, tiny runs go
through both codes, and reduced cases of the Hertz-Mindlin comparison agree with LIGGGHTS. The codes are
Debian's liggghts and lammps, installed by scripts/setup_yade.sh: never skipped (a missing code fails)."""
import importlib.util
import math
import os
import tempfile
import unittest

import yade.wrapper as W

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

    def test_tiny_lammps_run(self):
        p = Params(dim='3D')
        kr, cr = peers.epsd_rolling(p)
        t, x, v, w = peers.run_lammps(p, 0.0, 0.01, 5e-6, 9, tempfile.mkdtemp(), kr=kr, cr=cr)
        self.assertGreater(len(t), 200)
        self.assertAlmostEqual(x[-1] - x[0], 0.01, delta=0.001)
        self.assertLess(v[-1], v[0])

    def test_tiny_run(self):
        t, x, v, w = peers.run_liggghts('cdt', Params(dim='3D'), 0.0, 0.01, 5e-6, 9, tempfile.mkdtemp())
        self.assertGreater(len(t), 200)
        self.assertAlmostEqual(v[0], 1.0, delta=0.01)            # launched at v0 = 1 m/s along x
        self.assertAlmostEqual(x[-1] - x[0], 0.01, delta=0.001)   # and moving along x for 0.01 s
        self.assertLess(v[-1], v[0])                              # slowed by friction and rolling resistance


class HertzInLiggghts(unittest.TestCase):
    """The Hertz-Mindlin family beside LIGGGHTS's `model hertz` (reduced bench/peers_hertz.py,
    records/peers_hertz.json): the sphere of Cases 1 and 2, no dashpots."""
    base = dict(radius=0.005, density=1056, young=4e7, poisson=0.3, mu_s=0.8, mu_r=0.2, family='hertz')

    def test_input_is_hertz_with_the_wall_corrected(self):
        p = Params(eta_r=0.3, **self.base)
        text = peers.liggghts_input('epsd', p, 11.0, 0.01, 1e-5, 9, 'o.txt', rest=True)
        self.assertIn('model hertz tangential history rolling_friction epsd', text)
        # LIGGGHTS's wall has R* = r, YADE's Mindlin R* = r/2: E / sqrt(2) gives the same k_no
        self.assertIn('youngsModulus peratomtype %r' % (4e7 / math.sqrt(2)), text)
        self.assertIn('coefficientRestitution peratomtypepair 1 1.0', text)
        self.assertNotIn('kn peratomtypepair', text)
        spin = peers.liggghts_input('cdt', p, 0.0, 0.01, 1e-5, 9, tempfile.mktemp(), omega0=200.0)
        self.assertIn('read_data', spin)
        self.assertNotIn('create_atoms', spin)

    def test_type_A_rolls_as_far_as_cdt(self):
        # measured 0.18824 m (ours) and 0.18828 m (LIGGGHTS): 2e-4 apart; the bound is 5 x that, the
        # sampling (every 9 steps) and the codes' different integrators being the rest
        from yade_rolling import scenarios
        p = Params(eta_r=0.3, v0=1.0, **self.base)
        r = scenarios.rolling_on_wall('A', p, slope_deg=0.0, t_end=0.6)
        p.dt = r.params['dt_used']
        t, x, v, w = peers.run_liggghts('cdt', p, 0.0, 0.6, p.dt, 9, tempfile.mkdtemp())
        ours, theirs = r.series['x'][-1] - r.series['x'][0], x[-1] - x[0]
        self.assertAlmostEqual(ours / theirs, 1.0, delta=1e-3)
        self.assertAlmostEqual(ours, 0.188, delta=0.002)

    def test_type_C_holds_near_critical_as_epsd(self):
        # 0.05 deg below arctan mu_r at eta_r = 1: both come to rest after a few um (measured 3.9 ours,
        # 4.9 LIGGGHTS: the spring's own deflection), far from the hundreds at eta_r = 0.3
        from yade_rolling import scenarios
        mine = scenarios.hold_below_critical('hertz', 1.0, 0.05)
        p = Params(eta_r=1.0, ip2=dict(stiffnessRule='aigner3D'), **self.base)
        t, x, v, w = peers.run_liggghts('epsd', p, math.degrees(math.atan(0.2)) - 0.05, 0.8, 1e-5, 99, tempfile.mkdtemp(), rest=True)
        theirs = abs(x[-1] - x[0]) * 1e6
        self.assertTrue(mine['at_rest'])
        self.assertLess(abs(v[-1]), 1e-9)
        for slip in (mine['slip_um'], theirs):
            self.assertGreater(slip, 2.0)
            self.assertLess(slip, 10.0)


def peers_cost():
    """bench/peers_cost.py as a module (a script of the checkout, not of the package)."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'bench', 'peers_cost.py')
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
        factor = W.Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessRuleFactor('aigner3D')   # (run.sh peers passes the module's)
        lmp = pc.lammps_input(data, lo, hi, 'sds', 1e-5, 100, factor)
        self.assertEqual(lmp.count('wall/gran granular'), 3)
        reff = pc.R / 2   # sds takes k_r / R_r^2: our C's rule for an equal pair, with the module's factor
        self.assertIn('rolling sds %r ' % (factor * (pc.E * pc.R) * pc.MU_R ** 2 * reff ** 2 / reff ** 2), lmp)
        self.assertNotIn('rolling', pc.lammps_input(data, lo, hi, 'none', 1e-5, 100, factor))

    def test_tiny_exported_scene_runs(self):
        # the export and the inputs go through each installed code: two touching spheres in their box, a few steps
        pc = peers_cost()
        pts = [(0.0, 0.0, 0.005, 0.005), (0.00999, 0.0, 0.005, 0.005)]
        work = tempfile.mkdtemp()
        for code, exe, make, model in (('LIGGGHTS', peers.liggghts_exe(), pc.liggghts_input, 'epsd'),
                                       ('LAMMPS', peers.lammps_exe(), pc.lammps_input, 'sds')):
            self.assertIsNotNone(exe, '%s is not installed (scripts/setup_yade.sh installs it)' % code)
            data = os.path.join(work, code + '.data')
            lo, hi = pc.data_file(pts, data, code)
            inp = os.path.join(work, code + '.in')
            with open(inp, 'w') as f:
                f.write(make(data, lo, hi, model, 1e-6, 10, W.Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessRuleFactor('aigner3D')))
            per_step = pc.loop_time(exe, inp, 1, work)
            self.assertGreater(per_step, 0)
            self.assertLess(per_step, 0.1)


if __name__ == '__main__':
    unittest.main()
