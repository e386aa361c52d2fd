"""The joint calibration (yade_rolling.joint) on synthetic materials whose answer is known: a hidden
(mu_s, mu_r) pair recovered within its credible region and the run budget, the seed scatter found, a
pair of targets no point of the box meets called unreachable with the target it misses, and bad
command-line input refused. No YADE."""
import hashlib
import math
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', '..', 'py'))
from yade_rolling import joint  # noqa: E402

PARAMS = joint.parse_params('mu_s:0.3:0.9,mu_r:0:0.5')


def seed_noise(seed, name, point):
    """A deterministic stand-in for a seed's scatter: N(0, 1)-like, fixed by seed, observable and point."""
    key = repr((seed, name, round(point['mu_s'], 9), round(point['mu_r'], 9))).encode()
    h = int(hashlib.sha256(key).hexdigest()[:8], 16) / 16 ** 8
    return (h - 0.5) * math.sqrt(12)   # uniform on [-sqrt 3, sqrt 3]: unit variance


class Material:
    """A class C-like response: the heap and the critical-state angle both rise with mu_s and mu_r and
    level off (the shapes of records/repose.json and records/triaxial.json), the heap led by mu_r and
    the critical state by mu_s; each run scattered by its seed."""

    def __init__(self, scatter=(0.6, 0.4), repose_cap=None):
        self.scatter, self.repose_cap, self.calls = scatter, repose_cap, 0

    def mean(self, p):
        repose = 14 + 18 * (1 - math.exp(-6 * p['mu_r'])) + 4 * (p['mu_s'] - 0.3)
        phi_cs = 15 + 5 * (1 - math.exp(-4 * p['mu_r'])) + 16 * (1 - math.exp(-3 * (p['mu_s'] - 0.3)))
        if self.repose_cap is not None:
            repose = min(repose, self.repose_cap)
        return dict(repose=repose, phi_cs=phi_cs)

    def __call__(self, pairs):
        self.calls += len(pairs)
        out = []
        for p, s in pairs:
            m = self.mean(p)
            out.append({k: v + sd * seed_noise(s, k, p) for (k, v), sd in zip(m.items(), self.scatter)})
        return out


class Joint(unittest.TestCase):
    def test_a_hidden_pair_is_recovered_within_25_runs(self):
        truth = dict(mu_s=0.62, mu_r=0.21)
        material = Material()
        m = material.mean(truth)
        targets = [joint.Target('repose', m['repose'], 0.5), joint.Target('phi_cs', m['phi_cs'], 0.5)]
        res = joint.calibrate_jointly(material, targets, PARAMS, max_runs=25)
        self.assertEqual(res.status, 'calibrated', res.message)
        self.assertLessEqual(len(res.runs), 25)
        self.assertEqual(material.calls, len(res.runs))
        for k, v in truth.items():
            lo, hi = res.region95[k]
            self.assertTrue(lo <= v <= hi, (k, v, res.region95))
        # the region is informative: well inside the box on both axes
        self.assertLess(res.region95['mu_s'][1] - res.region95['mu_s'][0], 0.5 * (0.9 - 0.3))
        self.assertLess(res.region95['mu_r'][1] - res.region95['mu_r'][0], 0.5 * 0.5)
        # the predicted response at the answer meets both targets within their combined uncertainty
        for t in targets:
            mean, sd = res.predicted[t.name]
            self.assertLess(abs(mean - t.value), 2 * math.sqrt(t.sigma ** 2 + sd ** 2))
        # the seed scatter found from the repeated points: of the order of the one put in (3 repeats)
        self.assertLess(res.scatter['repose'], 3 * 0.6)
        # what the class reaches over the box, from runs spread over it (a calibration's runs gather
        # near its answer): the material's own range within 2 deg
        spread = [joint.Run(p, 1, material([(p, 1)])[0]) for p in joint.sobol_points(PARAMS, 16, seed=3)]
        extent, pairs = joint.reach(PARAMS, spread, ['repose', 'phi_cs'], res.scatter)
        corners = [material.mean(dict(mu_s=a, mu_r=b)) for a in (0.3, 0.9) for b in (0.0, 0.5)]
        for k in ('repose', 'phi_cs'):
            self.assertAlmostEqual(extent[k][0], min(c[k] for c in corners), delta=2.0)
            self.assertAlmostEqual(extent[k][1], max(c[k] for c in corners), delta=2.0)
        self.assertEqual(len(pairs), 41 * 41)

    def test_the_search_is_deterministic(self):
        # started again (after a kill, say) it asks for the same runs, which a runner then finds made
        truth = dict(mu_s=0.5, mu_r=0.3)
        m = Material().mean(truth)
        targets = [joint.Target('repose', m['repose'], 0.5), joint.Target('phi_cs', m['phi_cs'], 0.5)]
        a = joint.calibrate_jointly(Material(), targets, PARAMS, max_runs=15)
        b = joint.calibrate_jointly(Material(), targets, PARAMS, max_runs=15)
        self.assertEqual([(r.point, r.seed) for r in a.runs], [(r.point, r.seed) for r in b.runs])

    def test_targets_no_pair_meets_are_unreachable(self):
        # a class whose heap levels off below the target (as B cannot hold a slope): named, with the nearest pair
        material = Material(repose_cap=22.0)
        targets = [joint.Target('repose', 32.0, 0.5), joint.Target('phi_cs', 30.0, 0.5)]
        res = joint.calibrate_jointly(material, targets, PARAMS, max_runs=25)
        self.assertEqual(res.status, 'unreachable', res.message)
        self.assertEqual(res.missed, 'repose')
        self.assertIsNone(res.region95)
        self.assertLess(res.predicted['repose'][0], 23.0)

    def test_bad_input_is_refused(self):
        for text in ('repose:32', 'repose:32:0', 'repose:x:0.5', 'repose:32:0.5,repose:30:0.5'):
            with self.assertRaisesRegex(ValueError, '--targets'):
                joint.parse_targets(text)
        for text in ('mu_s:0.9:0.3', 'mu_s:0.3', 'mu_s:0:inf', 'mu_r:0:0.5,mu_r:0:1'):
            with self.assertRaisesRegex(ValueError, '--params'):
                joint.parse_params(text)


if __name__ == '__main__':
    unittest.main()
