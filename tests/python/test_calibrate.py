"""The mu_r search of yade_rolling.calibrate on synthetic curves with seed noise (no YADE): it stops,
brackets correctly, meets the target within the combined uncertainty, calls a curve that levels off
below the target unreachable, and reuses runs already made; and the records-only interpolation on
the committed triaxial record."""
import json
import math
import os
import random
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'py'))
from yade_rolling import calibrate as cal  # noqa: E402
from yade_rolling import jobs  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..')


def noisy(curve, sd, seed=0):
    """observe(mu, seeds): curve(mu) plus a seeded normal noise of sd per (mu, seed), and a call count."""
    calls = []

    def observe(mu, seeds):
        calls.append((mu, tuple(seeds)))
        return [curve(mu) + random.Random(hash((round(mu, 12), s, seed))).gauss(0, sd) for s in seeds]
    observe.calls = calls
    return observe


class Search(unittest.TestCase):
    def test_monotone_curve_met_within_the_uncertainty(self):
        # C's phi_cs in the record rises about linearly, 20 to 33 deg over mu_r 0..0.5, seed scatter ~0.5 deg
        curve = lambda mu: 20.2 + 26.0 * mu
        for k in range(10):
            obs = noisy(curve, 0.5, seed=k)
            r = cal.calibrate(obs, target=30.0, target_sigma=0.5, seeds=(1, 2, 3))
            self.assertEqual(r.status, 'calibrated', r.message)
            self.assertLessEqual(len(r.points), 8)
            best = r.points[-1]   # the search stops at the point that meets the target
            tol = math.sqrt(0.5 ** 2 + best.sem ** 2)
            self.assertLessEqual(abs(best.mean - 30.0), tol)
            self.assertLessEqual(r.interval[0], r.mu_r)
            self.assertLessEqual(r.mu_r, r.interval[1])
            # the interval holds the true mu_r (0.3769) or misses it by less than the tolerance's width
            lo, hi = r.interval
            true = (30.0 - 20.2) / 26.0
            self.assertLess(lo, hi)
            self.assertLess(max(lo - true, true - hi, 0), 2 * tol / 26.0, (k, r.interval))

    def test_curved_curve_needs_few_points(self):
        # strongly bent: regula falsi alone would stall on one side; Illinois' halving does not
        curve = lambda mu: 20 + 60 * mu ** 4
        r = cal.calibrate(noisy(curve, 0.0), target=21.0, target_sigma=0.2, seeds=(1,), mu_lo=0, mu_hi=0.5, scatter=0.0)
        self.assertEqual(r.status, 'calibrated', r.message)
        self.assertLessEqual(len(r.points), 8)
        self.assertAlmostEqual(r.mu_r, (1 / 60) ** 0.25, delta=0.03)

    def test_saturating_curve_is_unreachable(self):
        # A and D in the record level off near 22-23 deg: a target of 30 deg cannot be had from them
        curve = lambda mu: 20.2 + 2.5 * (1 - math.exp(-mu / 0.05))
        obs = noisy(curve, 0.5)
        r = cal.calibrate(obs, target=30.0, target_sigma=0.5, seeds=(1, 2))
        self.assertEqual(r.status, 'unreachable-above')
        self.assertIsNone(r.mu_r)
        self.assertAlmostEqual(r.highest, curve(0.5), delta=1.5)
        self.assertEqual(len(obs.calls), 2, 'the two ends decide it: no point spent inside')
        self.assertIn('at most', r.message)

    def test_target_below_the_range(self):
        r = cal.calibrate(noisy(lambda mu: 25 + 10 * mu, 0.1), target=20.0, target_sigma=0.5)
        self.assertEqual(r.status, 'unreachable-below')

    def test_records_only_as_the_search_decides_at_an_end(self):
        # the highest mean 29.7 +- 0.7 (sem) is within sqrt(0.5^2 + 0.7^2) = 0.86 of 30: met at the end,
        # as calibrate() would say there; 2 deg further below, unreachable
        pts = [cal.Point(0.0, [20.0, 20.2]), cal.Point(0.5, [29.0, 30.4])]
        r = cal.interpolate(pts, 30.0, 0.5)
        self.assertEqual(r.status, 'interpolated')
        self.assertIn('met within the uncertainty at the measured end mu_r = 0.5', r.message)
        self.assertTrue(r.at_end)
        # and the search itself, meeting the target at its end, says the same
        ends = {0.0: [20.0, 20.2], 0.5: [29.0, 30.4]}
        s = cal.calibrate(lambda mu, seeds: ends[mu], 30.0, 0.5)
        self.assertEqual((s.status, s.at_end), ('calibrated', True))
        self.assertFalse(cal.interpolate(pts + [cal.Point(0.3, [29.9, 30.1])], 30.0, 0.5).at_end)
        self.assertAlmostEqual(r.mu_r, 0.5, places=12)   # the secant would put it beyond the range: clipped
        self.assertLess(r.interval[0], 0.5)
        far = [cal.Point(0.0, [20.0, 20.2]), cal.Point(0.5, [27.0, 28.4])]
        self.assertEqual(cal.interpolate(far, 30.0, 0.5).status, 'unreachable-above')

    def test_stops_within_max_points(self):
        # a target tighter than anything the noise allows cannot be met: the search stops, bracketed
        curve = lambda mu: 20 + 20 * mu
        r = cal.calibrate(noisy(curve, 2.0), target=25.0, target_sigma=0.01, seeds=(1,), max_points=5)
        self.assertIn(r.status, ('not-converged', 'calibrated'))
        self.assertLessEqual(len(r.points), 5)
        if r.status == 'not-converged':
            self.assertLess(r.interval[0], r.interval[1])

    def test_falling_curve_refused(self):
        with self.assertRaises(ValueError) as ctx:
            cal.calibrate(noisy(lambda mu: 30 - 20 * mu, 0.0), target=25.0, target_sigma=0.5)
        self.assertIn('falls', str(ctx.exception))

    def test_bad_input_named(self):
        obs = noisy(lambda mu: mu, 0.0)
        for kw, word in ((dict(target_sigma=0), 'target_sigma'), (dict(target=float('nan')), 'target'), (dict(mu_lo=0.5, mu_hi=0.1), 'mu_lo'),
                         (dict(max_points=1), 'max_points')):
            args = dict(target=0.2, target_sigma=0.1)
            args.update(kw)
            with self.assertRaises(ValueError) as ctx:
                cal.calibrate(obs, **args)
            self.assertIn(word, str(ctx.exception))

    def test_runs_already_made_are_reused(self):
        curve = lambda mu: 20 + 26 * mu
        obs = noisy(curve, 0.3)
        made = {(0.0, 1): 20.1, (0.0, 2): 20.3, (0.5, 1): 33.0}
        store = lambda mu, seeds: {s: made[(mu, s)] for s in seeds if (mu, s) in made}
        r = cal.calibrate(cal.cached(obs, store), target=30.0, target_sigma=0.5, seeds=(1, 2))
        self.assertEqual(r.status, 'calibrated')
        asked = [(mu, seeds) for mu, seeds in obs.calls if mu in (0.0, 0.5)]
        self.assertEqual(asked, [(0.5, (2,))], 'only the seed the store lacks is run')
        self.assertEqual(r.points[0].values, [20.1, 20.3])


class FromTheRecord(unittest.TestCase):
    """The committed triaxial record (2000 spheres, phi_cs against mu_r; the linear family), running nothing."""

    def points(self, model, family='linear'):
        with open(os.path.join(ROOT, 'records', 'triaxial.json')) as f:
            runs = [r for r in json.load(f)['runs'] if jobs.family(r) == family]
        store = cal.records_store(runs, model)
        mus = cal.measured_mus(runs, model)
        return [cal.Point(mu, list(store(mu, (1, 2, 3)).values())) for mu in mus]

    def test_every_class_is_the_same_law_at_zero(self):
        # what lets a search reuse another class's run at mu_r = 0: in the record, the runs of the
        # classes and of 'none' at mu_r = 0 (same family, spheres, strain and seed) agree bit for bit
        with open(os.path.join(ROOT, 'records', 'triaxial.json')) as f:
            runs = json.load(f)['runs']
        groups = {}
        for r in runs:
            if r['spec']['mu_r'] == 0 and r['model'] in cal.SAME_AT_ZERO:
                key = (jobs.family(r), r['spec'].get('n_spheres'), r['spec'].get('axial_strain'), r['spec'].get('seed', 1))
                groups.setdefault(key, []).append((r['model'], r['phi_cs_deg'], r['phi_peak_deg']))
        linear = groups[('linear', 2000, 0.3, 1)]
        self.assertGreaterEqual(len(linear), 5, linear)   # A, B, C, D and none
        for key, rows in groups.items():
            self.assertEqual(len({(cs, peak) for _, cs, peak in rows}), 1, (key, rows))
        # so a class without its own run there gets the others' (B on Hertz, say), and YADE's
        # CohesionMoment anchor does not
        hertz = [r for r in runs if jobs.family(r) == 'hertz']
        self.assertEqual(cal.records_store(hertz, 'B')(0.0, (1,)), {1: groups[('hertz', 2000, 0.3, 1)][0][1]})
        self.assertEqual(cal.same_law('cohfrict', 0.0), ('cohfrict',))
        self.assertEqual(cal.same_law('C', 0.1), ('C',))

    def test_C_reaches_30_degrees(self):
        r = cal.interpolate(self.points('C'), 30.0, 0.5, scatter=0.5)
        self.assertEqual(r.status, 'interpolated')
        self.assertTrue(0.2 < r.mu_r < 0.5, r.mu_r)
        self.assertLess(r.interval[0], r.mu_r)
        self.assertGreater(r.interval[1], r.mu_r)

    def test_the_families_kept_apart(self):
        # the record holds Hertz runs of C at mu_r 0 and 0.5 too, with seed 1 as the linear ones: a
        # point mixing the two would take one of them for both
        lin, hertz = self.points('C'), self.points('C', 'hertz')
        self.assertTrue(all(len(p.values) == len(set(p.values)) for p in lin + hertz))
        self.assertGreaterEqual(len(hertz), 2)
        self.assertNotEqual([p.values for p in lin if p.mu_r == 0.5], [p.values for p in hertz if p.mu_r == 0.5])

    def test_A_B_D_cannot(self):
        for model in 'ABD':
            r = cal.interpolate(self.points(model), 30.0, 0.5, scatter=0.5)
            self.assertEqual(r.status, 'unreachable-above', model)
            self.assertLess(r.highest, 25.0, model)


if __name__ == '__main__':
    unittest.main()
