# Gather a table's finished jobs into the record the report reads (yade_rolling.gather; scripts/run.sh
# and `cluster.py gather` run the same functions). The record keeps every run it has; a job already in
# it is taken anew only with --replace (the record's run is kept, with a warning, when the two differ).
#   python3 scripts/gather.py triaxial RUNS_DIR records/triaxial.json COMMIT [--replace]
#   python3 scripts/gather.py repose RUNS_DIR records/repose.json COMMIT [--replace]
#   python3 scripts/gather.py sweep RESULTS_DIR records/sandpile_mu_r.json COMMIT [--replace]
#   python3 scripts/gather.py sandpile_full RUNS_DIR records/sandpile_full     (one record per job)
# COMMIT: the commit of the code that ran the jobs (scripts/run.sh passes its HEAD). (--merge, once
# needed to keep the record's runs, is accepted.)
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'py'))
from yade_rolling import gather  # noqa: E402

ap = argparse.ArgumentParser(description='Gather a table\'s finished jobs into its record.')
ap.add_argument('table', choices=['triaxial', 'repose', 'sweep', 'sandpile_full'])
ap.add_argument('runs', help='the directory of the jobs (or of the sweep\'s result files)')
ap.add_argument('record', help='the record (for sandpile_full: the directory of the records)')
ap.add_argument('commit', nargs='?', help='the commit of the code that ran the jobs (not for sandpile_full)')
ap.add_argument('--replace', action='store_true', help='take a job already in the record anew')
ap.add_argument('--merge', action='store_true', help=argparse.SUPPRESS)
a = ap.parse_args()
try:
    if a.table == 'sandpile_full':
        for p in gather.sandpile_full(a.runs, a.record):
            print('wrote %s' % p)
    elif not a.commit:
        ap.error('give COMMIT, the commit of the code that ran the jobs')
    else:
        getattr(gather, a.table)(a.runs, a.record, a.commit, replace=a.replace)
except ValueError as e:
    sys.exit('gather.py %s: %s' % (a.table, e))
