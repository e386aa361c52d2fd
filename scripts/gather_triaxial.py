# Gather the finished triaxial jobs (scripts/triaxial.py under yade-batch) into one record, without the
# per-step series of all but a thinned copy (the record stays small). The derived angles are
# recomputed from each job's full series by this commit's yade_rolling.strength.summary.
#   python3 scripts/gather_triaxial.py RUNS_DIR records/triaxial.json COMMIT [--merge]
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'py'))
from yade_rolling import jobs  # noqa: E402
from yade_rolling.strength import summary  # noqa: E402

src, dst, commit = sys.argv[1:4]
merge = '--merge' in sys.argv[4:]   # keep the record's runs of jobs not under RUNS_DIR (gathered elsewhere)
runs = []
for job, d in jobs.finished(src):
    rows = d.pop('rows')
    d.update(summary(rows), rows=jobs.thinned(rows, 150), job=job)   # about 150 samples of each curve
    d['family'] = jobs.family(d)
    runs.append(d)
jobs.write_gathered(dst, 'bash scripts/run.sh triaxial (yade-batch scripts/triaxial.table, scripts/triaxial_seeds.table for further seeds and '
                    'scripts/triaxial_hertz.table for the Hertz family, with scripts/triaxial.py), with the points of scripts/calibrate.py --observable=phi_cs '
                    '(gathered from its --runs)', commit, runs, merge,
                    order=lambda r: (jobs.family(r), r['model'], r['spec']['mu_r'], r['spec'].get('seed', 1)))
