# The lifted-cylinder angle-of-repose test for one class, contact family and mu_r, checkpointed: one yade-batch job.
#   bash scripts/run.sh repose            (all jobs of scripts/repose.table over both cores, resumable) -> records/repose.json
#   yade -n -x scripts/repose.py --model=C --family=linear --mu_r=0.2 [--spheres=2000] [--seed=1]
# Checkpoints and the finished record go to $YADE_ROLLING_RUNS/<job>/ (outside the checkout, so a later
# session on the same machine resumes the job); a finished job only reports its record.
import os
import sys

from yade import utils
from yade_rolling import jobs, repose

opt = dict(a[2:].split('=', 1) for a in sys.argv[1:] if a.startswith('--') and '=' in a)
utils.readParamsFromTable(model=opt.get('model', 'C'), family=opt.get('family', 'linear'), mu_r=float(opt.get('mu_r', 0.2)),
                          spheres=int(opt.get('spheres', 2000)), seed=int(opt.get('seed', 1)), noTableOk=True)
from yade.params import table  # noqa: E402

runs = os.environ.get('YADE_ROLLING_RUNS', '/var/cache/yade-rolling/runs/repose')
job = jobs.repose(table.model, table.family, table.mu_r, table.spheres, table.seed)
spec = repose.ReposeSpec(n_spheres=table.spheres, mu_r=table.mu_r, family=table.family, seed=table.seed)
provenance = dict(command=os.environ.get('YADE_ROLLING_COMMAND', 'bash scripts/run.sh repose (yade-batch scripts/repose.table scripts/repose.py)'),
                  commit=os.environ.get('YADE_ROLLING_COMMIT', 'unknown'))
repose.run(table.model, spec, workdir=os.path.join(runs, job), label=job, provenance=provenance)
os._exit(0)
