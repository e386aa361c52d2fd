"""The sandpile at a small size and the report generator on a small run."""
import json
import os
import tempfile
import unittest

from yade_rolling import report, sandpile, scenarios
from yade_rolling.models import Params


class Sandpile(unittest.TestCase):
    def test_reduced_pile_C_rests_A_creeps_B_flattens(self):
        spec = sandpile.SandpileSpec(n_discs=300, t_flow=4.0)   # the report's reduced default
        r = {m: sandpile.run(m, spec, progress=False).measured for m in ('C', 'A', 'B')}
        h = {m: r[m]['final_height'] for m in r}
        # a pile exists at all (several disc diameters high)
        self.assertGreater(h['C'], 5 * spec.d_small, r)
        # Ai's ordering C > A > B of the final heights comes from A's pile creeping on: at this size and
        # time C and A are within the scatter between seeds (seed 1: C 0.0663 m, A 0.0669 m; seed 2:
        # C 0.0759 m, A 0.0755 m), so what is asserted is the mechanism. C's pile is at rest (its
        # kinetic energy is ~1e-29 J, the height does not move in the last quarter of the run) ...
        self.assertLess(r['C']['kinetic'], 1e-20, r['C'])
        self.assertLess(abs(r['C']['height_drift']), 1e-9, r['C'])
        # ... while A's still sinks (measured -1.2e-4 and -9.7e-5 m in the last quarter) and moves
        self.assertLess(r['A']['height_drift'], -2e-5, r['A'])
        self.assertGreater(r['A']['kinetic'], 1e-12, r['A'])
        # B has no resistance at rest: a much flatter heap (measured 0.57 and 0.53 of C's height)
        self.assertLess(h['B'], 0.75 * min(h['A'], h['C']), h)
        self.assertLess(r['B']['angle_deg'], 0.5 * min(r['A']['angle_deg'], r['C']['angle_deg']), r)


class Report(unittest.TestCase):
    def test_small_report_has_tables_figures_and_data(self):
        out = tempfile.mkdtemp()
        results = [scenarios.rolling_on_wall(m, Params(), slope_deg=0, t_after=0.1) for m in ('A', 'C')]
        results.append(scenarios.critical_angle('C', Params(), iterations=4))
        results.append(sandpile.run('C', sandpile.SandpileSpec(n_discs=40, t_flow=0.3), progress=False))
        text = report.write(results, out)
        for f in ('report.md', 'report.html', 'results.json', 'results.csv', 'case1_x.png', 'case1_stop.png',
                  'sandpile_height.png', 'sandpile_shapes.png', 'series_case1_C_3D.csv'):
            self.assertTrue(os.path.getsize(os.path.join(out, f)) > 100, f)
        self.assertIn('| C | 3D |', text)
        self.assertIn('Case 0', text)
        data = json.load(open(os.path.join(out, 'results.json')))
        c1 = [d for d in data if d['case'] == 'case1' and d['model'] == 'C'][0]
        self.assertLess(abs(c1['measured']['t_stop'] / c1['analytic']['t_stop'] - 1), 0.005)
        html = open(os.path.join(out, 'report.html')).read()
        self.assertIn('data:image/png;base64', html)

    def test_benchmark_tables(self):
        # the shapes scripts/bench_step.py and scripts/bench_instructions.sh write
        timed = {'10000': dict(ms_per_step={'none': 10.0, 'C': 11.5}, ratio_to_none={'none': 1.0, 'C': 1.15},
                               ratio_quartiles={'none': (1.0, 1.0), 'C': (1.12, 1.18)}, loop_ms_per_step={'none': 9.0, 'C': 10.5},
                               loop_ratio_to_none={'none': 1.0, 'C': 1.17}, contacts=39000, dt=1.5e-5, threads=1, rounds=3)}
        self.assertIn('| C | 11.500 | 1.150 | 1.120-1.180 | 10.500 | 1.170 | — |', report.bench_markdown(timed, ', 1 thread'))
        self.assertIn('1 thread(s), 3 rounds**', report.bench_markdown(timed))   # a file without steps: rounds only
        timed['10000'].update(steps=100, repeats=2)
        self.assertIn('1 thread(s), 3 rounds of 2 x 100 steps**', report.bench_markdown(timed))
        # each engine's share: the rest of the step summed
        timed['10000'].update(steps=5, repeats=1, engine_ms_per_step={v: {'ForceResetter': 0.01, 'InteractionLoop': 9.0, 'NewtonIntegrator': 1.2}
                                                                     for v in ('none', 'C')})
        table = report.bench_markdown(timed)
        self.assertIn('1 thread(s), 3 rounds of 5 steps**', table)
        self.assertIn('| C | 11.500 | 1.150 | 1.120-1.180 | 10.500 | 1.170 | 1.210 |', table)
        self.assertIn('O.step()', table)
        # a later timed section refers to the first one's method instead of repeating it
        table = report.bench_markdown(timed, ', 2 threads', explained=True)
        self.assertIn('first "Cost per step" section above', table)
        self.assertNotIn('O.step()', table)
        self.assertIn('| C | 11.500 | 1.150 | 1.120-1.180 | 10.500 | 1.170 | 1.210 |', table)
        kernels = {'context': {'num_cpus': 2, 'mhz_per_cpu': 2450, 'date': 'today'},
                   'benchmarks': [{'name': 'C/with_dashpot', 'run_type': 'iteration', 'items_per_second': 8.0e7},
                                  {'name': 'C/with_dashpot_mean', 'run_type': 'aggregate', 'items_per_second': 1.0e7}]}
        table = report.kernels_markdown(kernels)
        self.assertIn('| C/with_dashpot | type C with the dashpot | 12.50 |', table)   # 1e9 / 8e7 ns
        self.assertNotIn('_mean', table)                                               # repetitions' aggregates left out
        counted = {'3000': dict(instructions_per_step={'none': 1.7e7, 'C-bare': 1.9e7}, ratio_to_none={'none': 1.0, 'C-bare': 1.1176},
                                instructions_per_contact_over_none={'none': 0.0, 'C-bare': 146.0}, contacts=13700, dt=1.5e-5, steps=20, threads=1)}
        self.assertIn('| C-bare | 1.9e+07 | 1.1176 | 146 |', report.instructions_markdown(counted))
        counted['3000'].update(cache_model='test cache', l1_misses_per_step={'none': 1e6, 'C-bare': 1.1e6}, ll_misses_per_step={'none': 5e5, 'C-bare': 5.2e5},
                               ll_misses_per_contact_over_none={'none': 0.0, 'C-bare': 1.46}, cycle_estimate_ratio_to_none={'none': 1.0, 'C-bare': 1.1})
        table = report.cache_markdown(counted)
        self.assertIn('test cache', table)
        self.assertIn('| C-bare | 1.1176 | 1.1e+06 | 5.2e+05 | 1.46 | 1.1000 |', table)


if __name__ == '__main__':
    unittest.main()

