# Gather the mu_r sweep's job results (scripts/sandpile.py under yade-batch) into one record.
#   python3 scripts/gather_sweep.py RESULTS_DIR records/sandpile_mu_r.json COMMIT
# COMMIT: the commit of the code that ran the jobs (scripts/run.sh sweep passes its HEAD)
# The record keeps every row it has whose job (model, mu_r, discs, flow time) is not among these.
import datetime
import glob
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'py'))
from yade_rolling import files  # noqa: E402

src, dst, commit = sys.argv[1:4]
rows = []
for path in sorted(glob.glob(os.path.join(src, 'sandpile_*_mu*_n*.json'))):
    d = files.read_json(path, 'job result')
    if d is None:
        continue
    rows.append(dict(model=d['model'], mu_r=d['params']['mu_r'], discs=d['params']['n_discs'], t_flow=d['params']['t_flow'],
                     height=d['measured']['final_height'], angle_deg=d['measured']['angle_deg'],
                     angle_alpha_deg=d['measured'].get('angle_alpha_deg'), packing_fraction_core=d['measured'].get('packing_fraction_core'),
                     height_drift=d['measured']['height_drift'], kinetic=d['measured']['kinetic'], wall_time=d['wall_time']))


def job(r):
    return (r['model'], r['mu_r'], r['discs'], r['t_flow'])


if os.path.exists(dst):
    have = files.read_json(dst, 'record')
    if have is None or not isinstance(have.get('rows'), list):
        sys.exit('gather_sweep.py: %s exists but is not a sweep record: not overwritten (move it away first)' % dst)
    new = {job(r) for r in rows}
    rows += [r for r in have['rows'] if job(r) not in new]
rows.sort(key=lambda r: (r['model'], r['mu_r'], r['discs'], r['t_flow']))
record = dict(command='bash scripts/run.sh sweep (yade-batch scripts/sandpile_mu_r.table scripts/sandpile.py)', commit=commit,
              date=datetime.datetime.utcnow().isoformat(timespec='seconds') + 'Z', rows=rows)
files.write_json(dst, record, indent=1)
print('%d jobs gathered into %s' % (len(rows), dst))
