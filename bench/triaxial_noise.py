# At-rest chatter in the triaxial record (issue 18): from the final state of each finished job at one
# mu_r (30 % strain, critical state), step-scale fluctuations of the stress ratio and of the spins, with
# the axial strain held (vanishing strain rate) and at the test's strain rate. Reads the jobs'
# checkpoints (bash scripts/run.sh triaxial), writes nothing into them.
#   bash scripts/run.sh yade -n -x bench/triaxial_noise.py [--mu_r=0.1] [--steps=1000] [--out=records/triaxial_noise.json]
import glob
import json
import os
import sys

import yade
from yade_rolling import checkpoint, provenance, triaxial

O = yade.Omega()
opt = dict(a[2:].split('=', 1) for a in sys.argv[1:] if a.startswith('--') and '=' in a)
mu_r, steps = float(opt.get('mu_r', 0.1)), int(opt.get('steps', 1000))
out = opt.get('out', 'records/triaxial_noise.json')
runs = os.environ.get('YADE_ROLLING_RUNS', '/var/cache/yade-rolling/runs/triaxial')
# yade -x gives no usable __file__: the checkout is the working directory (scripts/run.sh yade runs there)
commit = provenance.commit()   # (the code measured, named when the run starts)
rows = []
for model in triaxial.MODELS:
    mu = 0.0 if model == 'none' else mu_r
    jobs = sorted(glob.glob(os.path.join(runs, '%s-mu%g-n*-seed1' % (model, mu))))
    if not jobs or not os.path.exists(os.path.join(jobs[0], 'record.json')):
        print('[noise] %s at mu_r = %g: no finished job, skipped' % (model, mu), flush=True)
        continue
    row = dict(model=model, mu_r=mu, job=os.path.basename(jobs[0]))
    with open(os.path.join(jobs[0], 'record.json')) as f:
        rate = triaxial.TriaxialSpec(**json.load(f)['spec']).strain_rate
    for phase in ('held', 'sheared'):
        if checkpoint.resume(jobs[0], lambda m: None) is None:
            raise RuntimeError('no usable checkpoint in %s' % jobs[0])
        row[phase] = triaxial.fluctuations(steps=steps, extra_strain=0.0 if phase == 'held' else rate * steps * O.dt)
    print('[noise] %-8s mu_r = %g: stress noise held %.2e, sheared %.2e; spin jitter held %.3f, sheared %.3f' % (
        model, mu, row['held']['stress_noise'], row['sheared']['stress_noise'], row['held']['spin_jitter'], row['sheared']['spin_jitter']), flush=True)
    rows.append(row)
record = provenance.stamp('bash scripts/run.sh yade -n -x bench/triaxial_noise.py --mu_r=%g --steps=%d --out=%s' % (mu_r, steps, out),
                          commit, runs=rows)
with open(out, 'w') as f:
    json.dump(record, f, indent=1)
print('[noise] %d jobs -> %s' % (len(rows), out))
os._exit(0)
