# The paper's full-size sandpile for one class and seed, checkpointed: one yade-batch job.
#   bash scripts/run.sh sandpile-full          (all jobs of scripts/sandpile_full.table over both cores)
#   yade -n -x scripts/sandpile_full.py --model=C --seed=1 [--discs=3000] [--time=50] [--checkpoint=2] [--sample=0.1]
# Checkpoints and the finished record go to $YADE_ROLLING_RUNS/<job>/ (outside the checkout, so a
# later session on the same machine resumes the job); started again, a job resumes from its newest
# usable checkpoint, and a finished job only reports its record.
import os
import sys

from yade import utils
from yade_rolling import jobs, sandpile

opt = dict(a[2:].split('=', 1) for a in sys.argv[1:] if a.startswith('--') and '=' in a)
utils.readParamsFromTable(model=opt.get('model', 'C'), seed=int(opt.get('seed', 1)), discs=int(opt.get('discs', 3000)),
                          flowTime=float(opt.get('time', 50.0)), checkpointEvery=float(opt.get('checkpoint', 2.0)),
                          sampleEvery=float(opt.get('sample', 0.1)), noTableOk=True)
from yade.params import table  # noqa: E402

runs = os.environ.get('YADE_ROLLING_RUNS', '/var/cache/yade-rolling/runs/sandpile-full')
job = jobs.sandpile_full(table.model, table.seed, table.discs, table.flowTime, table.sampleEvery)
# (the checkpoint period is not in the name: it does not change the run, only how much a kill costs)
spec = sandpile.SandpileSpec(n_discs=table.discs, t_flow=table.flowTime, seed=table.seed, sample_every=table.sampleEvery)
provenance = dict(command=os.environ.get('YADE_ROLLING_COMMAND', 'bash scripts/run.sh sandpile-full (yade-batch scripts/sandpile_full.table scripts/sandpile_full.py)'),
                  commit=os.environ.get('YADE_ROLLING_COMMIT', 'unknown'))
sandpile.run_checkpointed(table.model, spec, os.path.join(runs, job), checkpoint_every=table.checkpointEvery,
                          label=job, provenance=provenance)
os._exit(0)
