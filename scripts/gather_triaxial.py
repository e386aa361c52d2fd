# Gather the finished triaxial jobs (scripts/triaxial.py under yade-batch) into one record, without the
# per-step series of all but a thinned copy (the record stays small). The derived angles are
# recomputed from each job's full series by this commit's yade_rolling.strength.summary.
#   python3 scripts/gather_triaxial.py RUNS_DIR records/triaxial.json COMMIT [--replace]
# The record keeps every run it has; a job already in it is taken anew only with --replace (the
# record's run is kept, with a warning, when the two differ). (--merge, once needed to keep them, is accepted.)
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'py'))
from yade_rolling import jobs  # noqa: E402
from yade_rolling.strength import summary  # noqa: E402

src, dst, commit = sys.argv[1:4]
replace = '--replace' in sys.argv[4:]
runs = []
for job, d in jobs.finished(src, 'triaxial'):
    rows = d.pop('rows')
    d.update(summary(rows), rows=jobs.thinned(rows, 150), job=job)   # about 150 samples of each curve
    d['family'] = jobs.family(d)
    runs.append(d)
jobs.write_gathered(dst, 'bash scripts/run.sh triaxial (yade-batch scripts/triaxial.table, scripts/triaxial_seeds.table for further seeds and '
                    'scripts/triaxial_hertz.table for the Hertz family, with scripts/triaxial.py), with the points of scripts/calibrate.py --observable=phi_cs '
                    '(gathered from its --runs)', commit, runs, replace=replace,
                    order=lambda r: (jobs.family(r), r['model'], r['spec']['mu_r'], r['spec'].get('seed', 1)))
