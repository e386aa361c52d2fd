# Gather the finished repose jobs (scripts/repose.py under yade-batch) into one record, each job's
# energy series thinned, the heap's profile kept whole (yade_rolling.gather.repose).
#   python3 scripts/gather_repose.py RUNS_DIR records/repose.json COMMIT [--replace]
# The record keeps every run it has; a job already in it is taken anew only with --replace (the
# record's run is kept, with a warning, when the two differ). (--merge, once needed to keep them, is accepted.)
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'py'))
from yade_rolling import gather  # noqa: E402

try:
    gather.repose(*sys.argv[1:4], replace='--replace' in sys.argv[4:])
except ValueError as e:
    sys.exit('gather_repose.py: %s' % e)
