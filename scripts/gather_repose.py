# Gather the finished repose jobs (scripts/repose.py under yade-batch) into one record, each job's
# energy series thinned (the record stays small); the heap's profile is kept whole, so the angle can be
# refitted from the record.
#   python3 scripts/gather_repose.py RUNS_DIR records/repose.json COMMIT
import datetime
import glob
import json
import os
import sys

src, dst, commit = sys.argv[1:4]
runs = []
for path in sorted(glob.glob(os.path.join(src, '*', 'record.json'))):
    with open(path) as f:
        d = json.load(f)
    rows = d.pop('rows')
    step = max(1, len(rows) // 60)
    d['rows'] = rows[::step] + ([rows[-1]] if (len(rows) - 1) % step else [])
    d['job'] = os.path.basename(os.path.dirname(path))
    runs.append(d)
runs.sort(key=lambda r: (r['family'], r['model'], r['spec']['mu_r'], r['spec']['seed']))
record = dict(command='bash scripts/run.sh repose (yade-batch scripts/repose.table scripts/repose.py)', commit=commit,
              date=datetime.datetime.utcnow().isoformat(timespec='seconds') + 'Z', runs=runs)
os.makedirs(os.path.dirname(os.path.abspath(dst)), exist_ok=True)
with open(dst, 'w') as f:
    json.dump(record, f)
print('%d finished jobs gathered into %s' % (len(runs), dst))
