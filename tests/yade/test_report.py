"""The sandpile at a small size and the report generator on a small run."""
import json
import os
import tempfile
import unittest

from yade_rolling import report, sandpile, scenarios
from yade_rolling.models import Params


class Sandpile(unittest.TestCase):
    def test_reduced_pile_ordering_C_above_A_above_B(self):
        spec = sandpile.SandpileSpec(n_discs=300, t_flow=4.0)   # the report's reduced default
        h = {m: sandpile.run(m, spec, progress=False).measured['final_height'] for m in ('C', 'A', 'B')}
        # a pile exists at all (several disc diameters high), then Ai's ordering
        self.assertGreater(h['C'], 5 * spec.d_small, h)
        self.assertGreater(h['C'], h['A'], h)
        self.assertGreater(h['A'], h['B'], h)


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


if __name__ == '__main__':
    unittest.main()

