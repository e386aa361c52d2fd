"""The package works from where it is installed (YADE's py/ directory, as CMake installs it), without
the checkout: a copy outside the checkout, imported and used by a plain Python that cannot see the
checkout, finds its commit from its install stamp and gathers into the record it is given."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, '..', '..'))

CODE = r'''
import json, os, sys
import yade_rolling
from yade_rolling import cluster, files, gather, jobs, provenance, specs, calibrate, strength
here = os.path.dirname(yade_rolling.__file__)
assert not here.startswith(sys.argv[1]), here             # not the checkout's copy
print(json.dumps(dict(commit=provenance.commit(), package=here)))
runs, dst = sys.argv[2], sys.argv[3]
files.write_json(os.path.join(runs, 'C-linear-mu0.2-n2000-seed1', 'record.json'),
                 dict(kind='repose', model='C', family='linear', spec=dict(mu_r=0.2, seed=1), rows=[dict(t=0.0)], angle_deg=26.0))
gather.repose(runs, dst, provenance.commit())
files.write_json(os.path.join(runs, cluster.SUBMISSION), dict(table='t', script='/x/triaxial.py', commit='c', jobs=[]))
try:
    cluster.gather(runs)
except ValueError as e:
    print(json.dumps(dict(refused=str(e))))
'''


class Installed(unittest.TestCase):
    def test_works_outside_the_checkout(self):
        d = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, d, True)
        site = os.path.join(d, 'lib', 'yade', 'py')
        shutil.copytree(os.path.join(ROOT, 'py', 'yade_rolling'), os.path.join(site, 'yade_rolling'), ignore=shutil.ignore_patterns('__pycache__'))
        with open(os.path.join(site, 'yade_rolling', 'installed.json'), 'w') as f:
            json.dump(dict(commit='abc1234', date='2026-12-22T00:00:00Z'), f)
        dst = os.path.join(d, 'repose.json')
        p = subprocess.run([sys.executable, '-c', CODE, ROOT, os.path.join(d, 'runs'), dst], cwd=d, capture_output=True, text=True,
                           env=dict(os.environ, PYTHONPATH=site))
        self.assertEqual(p.returncode, 0, p.stderr)
        out = [json.loads(ln) for ln in p.stdout.splitlines() if ln.startswith('{')]
        self.assertEqual(out[0]['commit'], 'abc1234')   # the install stamp (no git repository around the copy)
        self.assertEqual(json.load(open(dst))['commit'], 'abc1234')
        self.assertEqual(len(json.load(open(dst))['runs']), 1)
        self.assertIn('give --record', out[1]['refused'])   # nothing written into a checkout it cannot see


if __name__ == '__main__':
    unittest.main()
