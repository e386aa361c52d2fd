# Gather the finished triaxial jobs (scripts/triaxial.py under yade-batch) into one record, each curve
# thinned to about 150 samples; the derived angles recomputed from each job's full series
# (yade_rolling.gather.triaxial).
#   python3 scripts/gather_triaxial.py RUNS_DIR records/triaxial.json COMMIT [--replace]
# The record keeps every run it has; a job already in it is taken anew only with --replace (the
# record's run is kept, with a warning, when the two differ). (--merge, once needed to keep them, is accepted.)
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'py'))
from yade_rolling import gather  # noqa: E402

try:
    gather.triaxial(*sys.argv[1:4], replace='--replace' in sys.argv[4:])
except ValueError as e:
    sys.exit('gather_triaxial.py: %s' % e)
