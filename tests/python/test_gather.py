"""The gathering of finished yade-batch jobs into a record (scripts/gather.py triaxial and
repose), on synthetic job directories: unfinished jobs left out, each series thinned
with its last row kept, the triaxial angles recomputed from the full series, the family of runs made
before Hertz was offered taken as linear, the runs in order, the command and commit named."""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(HERE, '..', '..', 'scripts')
sys.path.insert(0, os.path.join(HERE, '..', '..', 'py'))
from yade_rolling import jobs  # noqa: E402


def write_job(runs, name, record=None):
    os.makedirs(os.path.join(runs, name))
    if record is not None:   # an unfinished job has checkpoints only
        with open(os.path.join(runs, name, 'record.json'), 'w') as f:
            json.dump(record, f)


def gather(table, runs, out=None, *flags):
    out = out or os.path.join(tempfile.mkdtemp(), 'sub', 'record.json')
    subprocess.run([sys.executable, os.path.join(SCRIPTS, 'gather.py'), table, runs, out, 'abc1234'] + list(flags), check=True, capture_output=True)
    with open(out) as f:
        return json.load(f)


class Gather(unittest.TestCase):
    def test_thinned_keeps_the_last_row(self):
        self.assertEqual(jobs.thinned(list(range(10)), 150), list(range(10)))
        t = jobs.thinned(list(range(1001)), 150)
        self.assertEqual((t[0], t[-1]), (0, 1000))
        self.assertTrue(150 <= len(t) <= 2 * 150 + 1, len(t))   # a whole step: between about and twice about
        self.assertEqual(jobs.thinned(list(range(12)), 6)[-1], 11)   # 12 rows by 2: 10 is not the end, 11 added

    def test_triaxial(self):
        runs = tempfile.mkdtemp()

        def rec(model, mu, phi, family=None):
            rows = [dict(axial=0.001 * i, volumetric=0.0, sin_phi=math.sin(math.radians(phi)), coordination=4.0, mobilised=None) for i in range(301)]
            spec = dict(mu_r=mu, seed=1, **({} if family is None else dict(family=family)))
            return dict(model=model, spec=spec, rows=rows, phi_cs_deg=-1.0)   # a stale angle: recomputed
        write_job(runs, 'C-mu0.1-n2000-e0.3-seed1', rec('C', 0.1, 25.0))
        write_job(runs, 'C-hertz-mu0.1-n2000-e0.3-seed1', rec('C', 0.1, 27.0, 'hertz'))
        write_job(runs, 'A-mu0.1-n2000-e0.3-seed1', rec('A', 0.1, 22.0))
        write_job(runs, 'A-mu0.5-n2000-e0.3-seed1')   # unfinished
        d = gather('triaxial', runs)
        self.assertEqual(d['commit'], 'abc1234')
        self.assertIn('scripts/triaxial_hertz.table', d['command'])
        self.assertEqual([(r['family'], r['model'], r['job']) for r in d['runs']],
                         [('hertz', 'C', 'C-hertz-mu0.1-n2000-e0.3-seed1'), ('linear', 'A', 'A-mu0.1-n2000-e0.3-seed1'),
                          ('linear', 'C', 'C-mu0.1-n2000-e0.3-seed1')])
        for r, phi in zip(d['runs'], (27.0, 22.0, 25.0)):
            self.assertAlmostEqual(r['phi_cs_deg'], phi, places=9)
            self.assertEqual(len(r['rows']), 151)   # 301 rows by 2, the last among them
            self.assertEqual(r['rows'][-1]['axial'], 0.3)
        # a record gathered on another machine keeps its runs whose jobs are not here (one made before
        # Hertz was offered has no family: linear); a job in both keeps the record's run unless --replace
        out = os.path.join(tempfile.mkdtemp(), 'triaxial.json')
        elsewhere = dict(rec('B', 0.5, 20.0), job='B-mu0.5-n2000-e0.3-seed1', phi_cs_deg=20.0)
        stale = dict(rec('A', 0.1, 10.0), job='A-mu0.1-n2000-e0.3-seed1', phi_cs_deg=10.0)
        with open(out, 'w') as f:
            json.dump(dict(command='old', commit='0000000', date='2026-12-16', runs=[elsewhere, stale]), f)
        order = ['C-hertz-mu0.1-n2000-e0.3-seed1', 'A-mu0.1-n2000-e0.3-seed1', 'B-mu0.5-n2000-e0.3-seed1', 'C-mu0.1-n2000-e0.3-seed1']
        d = gather('triaxial', runs, out)
        self.assertEqual([r['job'] for r in d['runs']], order)
        self.assertEqual(d['runs'][1]['phi_cs_deg'], 10.0)                    # the record's A kept (it differs: not replaced unasked)
        self.assertEqual(d['runs'][2]['phi_cs_deg'], 20.0)                    # B kept as it was
        d = gather('triaxial', runs, out, '--replace')
        self.assertEqual([r['job'] for r in d['runs']], order)
        self.assertAlmostEqual(d['runs'][1]['phi_cs_deg'], 22.0, places=9)   # A from the runs directory, asked for
        self.assertEqual(d['runs'][2]['phi_cs_deg'], 20.0)

    def test_repose(self):
        runs = tempfile.mkdtemp()
        profile = [[0.01 * i, 0.05 - 0.005 * i] for i in range(10)]
        for fam, seed in (('linear', 2), ('hertz', 1), ('linear', 1)):
            write_job(runs, 'C-%s-mu0.2-n2000-seed%d' % (fam, seed),
                      dict(model='C', family=fam, spec=dict(mu_r=0.2, seed=seed), rows=[dict(t=0.01 * i) for i in range(125)], profile=profile, angle_deg=26.0))
        d = gather('repose', runs)
        self.assertEqual([(r['family'], r['spec']['seed']) for r in d['runs']], [('hertz', 1), ('linear', 1), ('linear', 2)])
        for r in d['runs']:
            self.assertEqual([x['t'] for x in r['rows']][-1], 1.24)
            self.assertEqual(len(r['rows']), 63)   # 125 rows by 2 (63), the last among them
            self.assertEqual(r['profile'], profile)   # kept whole
            self.assertEqual(r['job'], 'C-%s-mu0.2-n2000-seed%d' % (r['family'], r['spec']['seed']))


if __name__ == '__main__':
    unittest.main()
