# Calibrate mu_r of one class to a target angle with its uncertainty: the angle of repose of the
# lifted-cylinder test (scripts/repose.py, --observable=repose) or a triaxial friction angle
# (scripts/triaxial.py, phi_cs or phi_peak). Brackets and narrows mu_r over batches of runs (yade-batch
# on this machine, or the SLURM runner with --runner=slurm), several seeds per point, reusing every run
# already made (the records, records/repose.json or records/triaxial.json, and the job directories
# under --runs). yade_rolling.calibrate; docs/models.md.
#   bash scripts/run.sh calibrate --model=C --observable=repose --target=30 --sigma=0.5 [--family=linear|hertz]
#        [--seeds=1,2] [--spheres=2000] [--mu-lo=0 --mu-hi=0.5 --max-points=8] [--runner=batch|slurm] [--runs=DIR]
#        [--records=FILE] [--out=FILE] [--dry]
#   bash scripts/run.sh calibrate --model=C --observable=phi_cs --target=30 --sigma=0.5 [--strain=0.3] [...]
# --dry: from the records alone, running nothing (the interpolation between measured points).
import argparse
from dataclasses import asdict
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, '..'))
sys.path.insert(0, os.path.join(ROOT, 'py'))
from yade_rolling import calibrate as cal  # noqa: E402
from yade_rolling import cluster, files, jobs, provenance, specs  # noqa: E402
from yade_rolling.strength import summary  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__)
ap.add_argument('--model', required=True, choices=['A', 'B', 'C', 'D', 'cohfrict'])
ap.add_argument('--observable', default='phi_cs', choices=['phi_cs', 'phi_peak', 'repose'])
ap.add_argument('--family', default='linear', choices=['linear', 'hertz'], help='contact family of the class (YADE\'s CohesionMoment anchor: linear only)')
ap.add_argument('--target', type=float, required=True, help='the laboratory value [deg]')
ap.add_argument('--sigma', type=float, required=True, help="the laboratory value's standard uncertainty [deg]")
ap.add_argument('--seeds', default='1,2')
ap.add_argument('--spheres', type=int, default=2000)
ap.add_argument('--strain', type=float, default=0.3)
ap.add_argument('--mu-lo', type=float, default=0.0)
ap.add_argument('--mu-hi', type=float, default=0.5)
ap.add_argument('--max-points', type=int, default=8)
ap.add_argument('--scatter', type=float, default=0.5, help='seed scatter [deg] assumed where a point has one seed')
ap.add_argument('--runner', default='batch', choices=['batch', 'slurm'])
ap.add_argument('--runs', default=os.path.join(os.environ.get('YADE_ROLLING_CACHE', '/var/cache/yade-rolling'), 'runs', 'calibrate'))
ap.add_argument('--records', help='records to reuse (default records/repose.json or records/triaxial.json)')
ap.add_argument('--yade', default=os.environ.get('YADE_EXE', 'yade'))
ap.add_argument('--out')
ap.add_argument('--dry', action='store_true')
a = ap.parse_args()
repose = a.observable == 'repose'
if a.model == 'cohfrict' and a.family != 'linear':
    ap.error("the CohesionMoment anchor (--model=cohfrict) has the linear contact only: --family=linear")
if repose and a.model == 'cohfrict':
    ap.error("the repose test runs this project's classes A, B, C, D only (YADE's CohesionMoment anchor is in the triaxial test)")
key = 'angle_deg' if repose else a.observable + '_deg'
script = os.path.join(HERE, 'repose.py' if repose else 'triaxial.py')
a.records = a.records or os.path.join(ROOT, 'records', 'repose.json' if repose else 'triaxial.json')
seeds = tuple(int(s) for s in a.seeds.split(','))
t0 = time.time()
# the code that makes the record: the checkout as the search starts (a commit made while it runs is
# not what it ran)
commit = provenance.commit()
# the runs' own records name it too (a caller running a snapshot of the code sets it already)
os.environ.setdefault('YADE_ROLLING_COMMIT', commit)
ran = []   # the jobs this call ran (reused ones are not listed)


def job_name(mu, seed, model=None):
    """The job directory the run's script names (yade_rolling.jobs)."""
    model = model or a.model
    return jobs.repose(model, a.family, mu, a.spheres, seed) if repose else jobs.triaxial(model, mu, a.spheres, a.strain, seed, a.family)


def table_line(mu, seed):
    return ("'%s' '%s' %r %d %d" % (a.model, a.family, mu, a.spheres, seed)) if repose else ("'%s' '%s' %r %d %r %d" % (a.model, a.family, mu, a.spheres, a.strain, seed))


def job_spec(mu, seed):
    """The spec the job script makes for one point (scripts/repose.py, scripts/triaxial.py), whole."""
    if repose:
        return asdict(specs.ReposeSpec(n_spheres=a.spheres, mu_r=mu, family=a.family, seed=seed))
    return asdict(specs.TriaxialSpec(n_spheres=a.spheres, mu_r=mu, axial_strain=a.strain, seed=seed, family=a.family))


def same_spec(r, model=None):
    """[] when the run r (a record's or a finished job's) is the job this search asks for at its mu_r
    and seed, else the fields that differ (jobs.mismatch: the whole spec)."""
    spec = r.get('spec') or {}
    if 'mu_r' not in spec:
        return ['spec.mu_r (none stored)']
    return jobs.mismatch(r, dict(model=model or r.get('model'), spec=job_spec(spec['mu_r'], spec.get('seed', 1))))


def value(d):
    """The observable of a finished job's record.json."""
    return d[key] if repose else summary(d['rows'])[key]   # (triaxial: as scripts/gather.py triaxial derives it)


records = []
if os.path.exists(a.records):
    with open(a.records) as f:
        records = [r for r in json.load(f)['runs'] if not same_spec(r)]


def made(mu, wanted):
    """{seed: value} of the runs already made: the records, then finished jobs under --runs."""
    have = cal.records_store(records, a.model, key)(mu, wanted)
    for s in wanted:
        for m in cal.same_law(a.model, mu):   # (at mu_r = 0 another class's run is the same run)
            path = os.path.join(a.runs, 'jobs', job_name(mu, s, m), 'record.json')
            d = None if s in have else files.read_json(path, 'record')
            if d is not None:
                differs = same_spec(d, m)
                if differs:
                    # (its job script refuses to run over it too, naming the same fields)
                    raise SystemExit('calibrate.py: %s was made for another job than this search asks for: it differs in %s; '
                                     'use another --runs' % (path, '; '.join(differs)))
                have[s] = value(d)
    return have


def run_batch(todo):
    """The missing runs [(mu, seed)] as one table: yade-batch here, or an array job on SLURM (waited for)."""
    os.makedirs(a.runs, exist_ok=True)
    mus = sorted({mu for mu, _ in todo})
    table = os.path.join(a.runs, cal.table_stem(a.observable, a.model, a.family, a.spheres, None if repose else a.strain,
                                                [s for _, s in todo], mus) + '.table')
    files.write_text(table, '# calibration points (scripts/calibrate.py)\n%s\n%s' % (
        'model family mu_r spheres seed' if repose else 'model family mu_r spheres strain seed', ''.join(table_line(mu, s) + '\n' for mu, s in todo)))
    print('[calibrate] running %s at mu_r = %s, seeds %s (%s)' % (a.model, ', '.join('%.4g' % mu for mu in mus),
                                                                  ','.join(sorted({str(s) for _, s in todo})), a.runner), flush=True)
    jobs_dir = os.path.join(a.runs, 'jobs')
    env = dict(os.environ, YADE_ROLLING_RUNS=jobs_dir, OMP_NUM_THREADS='1',
               YADE_ROLLING_COMMAND='scripts/calibrate.py (%s)' % a.runner)
    if a.runner == 'batch':
        out = subprocess.run([a.yade + '-batch', '--jobs=2', '--job-threads=1', '--log=%s/@.log' % a.runs, table, script],
                             env=env, cwd=a.runs, capture_output=True, text=True)
        if out.returncode != 0:
            raise RuntimeError('yade-batch failed:\n' + out.stdout[-3000:] + out.stderr[-2000:])
    else:
        # the tasks keep their job directories where yade-batch does (a job half done by either resumes there)
        sub_dir = os.path.join(a.runs, 'slurm-' + os.path.splitext(os.path.basename(table))[0])
        sub = cluster.submit(table, script, sub_dir, a.yade, jobs_dir=jobs_dir)
        cluster.wait_for_records(sub['jobs'][-1], [os.path.join(jobs_dir, job_name(*j), 'record.json') for j in todo],
                                 os.path.join(sub_dir, 'logs'))
    ran.extend(job_name(*j) for j in todo)


def observe(mu, wanted):
    have = made(mu, wanted)
    missing = [(mu, s) for s in wanted if s not in have]
    if missing and not a.dry:
        run_batch(missing)
        have = made(mu, wanted)
    return [have[s] for s in wanted if s in have]


def prefetch(mus, wanted):
    """Several points' missing runs in one batch (the search's two ends)."""
    missing = [(mu, s) for mu in mus for s in wanted if s not in made(mu, (s,))]
    if missing and not a.dry:
        run_batch(missing)


observe.prefetch = prefetch


if a.dry:
    mus = cal.measured_mus(records, a.model)
    pts = [cal.Point(mu, observe(mu, seeds)) for mu in mus]
    if sum(1 for p in pts if p.values) < 2:
        sys.exit('calibrate.py: --dry needs two measured mu_r at least for %s on the %s family with these --spheres and --seeds in %s; '
                 '%d found (run without --dry to make them)' % (a.model, a.family, a.records, sum(1 for p in pts if p.values)))
    res = cal.interpolate([p for p in pts if p.values], a.target, a.sigma, scatter=a.scatter)
else:
    res = cal.calibrate(observe, a.target, a.sigma, seeds=seeds, mu_lo=a.mu_lo, mu_hi=a.mu_hi, max_points=a.max_points, scatter=a.scatter)
out = dict(res.as_dict(), model=a.model, family=a.family, observable=key, spheres=a.spheres, strain=None if repose else a.strain, seeds=list(seeds),
           runner='records only' if a.dry else a.runner, runs_made=ran, wall_time=time.time() - t0,
           **provenance.stamp('scripts/calibrate.py ' + ' '.join(sys.argv[1:]), commit))
print('[calibrate] %s %s = %.4g +- %.4g deg: %s%s; %d point(s), %d run(s) made, %.0f s'
      % (a.model, a.observable, a.target, a.sigma, res.status,
         (' mu_r = %.4f in [%.4f, %.4f]' % (res.mu_r, res.interval[0], res.interval[1])) if res.mu_r is not None and res.interval else '',
         len(res.points), len(ran), out['wall_time']), flush=True)
if res.message:
    print('[calibrate] ' + res.message)
if a.out:
    files.write_json(a.out, out, indent=1)
sys.exit(0)
