# Gather the finished repose jobs (scripts/repose.py under yade-batch) into one record, each job's
# energy series thinned (the record stays small); the heap's profile is kept whole, so the angle can be
# refitted from the record.
#   python3 scripts/gather_repose.py RUNS_DIR records/repose.json COMMIT [--merge]
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'py'))
from yade_rolling import jobs  # noqa: E402

src, dst, commit = sys.argv[1:4]
merge = '--merge' in sys.argv[4:]   # keep the record's runs of jobs not under RUNS_DIR (gathered elsewhere)
runs = [dict(d, rows=jobs.thinned(d['rows'], 60), job=job) for job, d in jobs.finished(src)]
jobs.write_gathered(dst, 'bash scripts/run.sh repose (yade-batch scripts/repose.table scripts/repose.py), with the points of scripts/calibrate.py --observable=repose (gathered from its --runs)', commit, runs, merge,
                    order=lambda r: (r['family'], r['model'], r['spec']['mu_r'], r['spec']['seed']))
