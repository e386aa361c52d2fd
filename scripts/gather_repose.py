# Gather the finished repose jobs (scripts/repose.py under yade-batch) into one record, each job's
# energy series thinned (the record stays small); the heap's profile is kept whole, so the angle can be
# refitted from the record.
#   python3 scripts/gather_repose.py RUNS_DIR records/repose.json COMMIT [--replace]
# The record keeps every run it has; a job already in it is taken anew only with --replace (the
# record's run is kept, with a warning, when the two differ). (--merge, once needed to keep them, is accepted.)
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'py'))
from yade_rolling import jobs  # noqa: E402

src, dst, commit = sys.argv[1:4]
replace = '--replace' in sys.argv[4:]
runs = [dict(d, rows=jobs.thinned(d['rows'], 60), job=job) for job, d in jobs.finished(src, 'repose')]
jobs.write_gathered(dst, 'bash scripts/run.sh repose (yade-batch scripts/repose.table scripts/repose.py), with the points of scripts/calibrate.py --observable=repose (gathered from its --runs)', commit, runs, replace=replace,
                    order=lambda r: (r['family'], r['model'], r['spec']['mu_r'], r['spec']['seed']))
