# Gather the mu_r sweep's job results (scripts/sandpile.py under yade-batch) into one record.
#   python3 scripts/gather_sweep.py RESULTS_DIR records/sandpile_mu_r.json COMMIT
# COMMIT: the commit of the code that ran the jobs (scripts/run.sh sweep passes its HEAD)
import datetime
import glob
import json
import os
import sys

src, dst, commit = sys.argv[1:4]
rows = []
for path in sorted(glob.glob(os.path.join(src, 'sandpile_*_mu*_n*.json'))):
    with open(path) as f:
        d = json.load(f)
    rows.append(dict(model=d['model'], mu_r=d['params']['mu_r'], discs=d['params']['n_discs'], t_flow=d['params']['t_flow'],
                     height=d['measured']['final_height'], angle_deg=d['measured']['angle_deg'],
                     angle_alpha_deg=d['measured'].get('angle_alpha_deg'), packing_fraction_core=d['measured'].get('packing_fraction_core'),
                     height_drift=d['measured']['height_drift'], kinetic=d['measured']['kinetic'], wall_time=d['wall_time']))
rows.sort(key=lambda r: (r['model'], r['mu_r']))
record = dict(command='bash scripts/run.sh sweep (yade-batch scripts/sandpile_mu_r.table scripts/sandpile.py)', commit=commit,
              date=datetime.datetime.utcnow().isoformat(timespec='seconds') + 'Z', rows=rows)
os.makedirs(os.path.dirname(os.path.abspath(dst)), exist_ok=True)
with open(dst, 'w') as f:
    json.dump(record, f, indent=1)
print('%d jobs gathered into %s' % (len(rows), dst))
