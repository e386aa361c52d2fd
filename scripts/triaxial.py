# Drained triaxial compression of a periodic packing for one class and mu_r, checkpointed: one yade-batch job.
#   bash scripts/run.sh triaxial          (all jobs of scripts/triaxial.table over both cores, resumable)
#   yade -n -x scripts/triaxial.py --model=C --mu_r=0.1 [--family=linear|hertz] [--spheres=2000] [--strain=0.3] [--seed=1]
# Checkpoints and the finished record go to $YADE_ROLLING_RUNS/<job>/ (outside the checkout, so a later
# session on the same machine resumes the job); a finished job only reports its record.
import os
import sys

from yade import utils
from yade_rolling import jobs, triaxial

opt = dict(a[2:].split('=', 1) for a in sys.argv[1:] if a.startswith('--') and '=' in a)
utils.readParamsFromTable(model=opt.get('model', 'C'), mu_r=float(opt.get('mu_r', 0.1)), spheres=int(opt.get('spheres', 2000)),
                          strain=float(opt.get('strain', 0.3)), seed=int(opt.get('seed', 1)), family=opt.get('family', 'linear'),
                          noTableOk=True)
from yade.params import table  # noqa: E402

runs = os.environ.get('YADE_ROLLING_RUNS', '/var/cache/yade-rolling/runs/triaxial')
job = jobs.triaxial(table.model, table.mu_r, table.spheres, table.strain, table.seed, table.family)
spec = triaxial.TriaxialSpec(n_spheres=table.spheres, mu_r=table.mu_r, axial_strain=table.strain, seed=table.seed, family=table.family)
provenance = dict(command=os.environ.get('YADE_ROLLING_COMMAND', 'bash scripts/run.sh triaxial (yade-batch scripts/triaxial.table scripts/triaxial.py)'),
                  commit=os.environ.get('YADE_ROLLING_COMMIT', 'unknown'))
triaxial.run(table.model, spec, workdir=os.path.join(runs, job), label=job, provenance=provenance)
os._exit(0)
