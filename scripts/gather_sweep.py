# Gather the mu_r sweep's job results (scripts/sandpile.py under yade-batch) into one record
# (yade_rolling.gather.sweep; the record keeps every row it has, a changed one taken only with --replace).
#   python3 scripts/gather_sweep.py RESULTS_DIR records/sandpile_mu_r.json COMMIT [--replace]
# COMMIT: the commit of the code that ran the jobs (scripts/run.sh sweep passes its HEAD)
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'py'))
from yade_rolling import gather  # noqa: E402

try:
    gather.sweep(*sys.argv[1:4], replace='--replace' in sys.argv[4:])
except ValueError as e:
    sys.exit('gather_sweep.py: %s' % e)
