"""Names of the job directories of the long runs, in one place: the job scripts (scripts/triaxial.py,
scripts/repose.py) name their directories with them, and the calibration (scripts/calibrate.py) finds
the runs already made by them; and the gathering of finished jobs into a record (scripts/gather_*.py).
No YADE import: plain Python reads it too."""
import datetime
import glob
import json
import os


def triaxial(model, mu_r, spheres, strain, seed, family='linear'):
    # (the linear family's names carry no family: those of the runs made before Hertz was offered)
    return '%s-%smu%g-n%d-e%g-seed%d' % (model, '' if family == 'linear' else family + '-', mu_r, spheres, strain, seed)


def repose(model, family, mu_r, spheres, seed):
    return '%s-%s-mu%g-n%d-seed%d' % (model, family, mu_r, spheres, seed)


def family(run):
    """The contact family of a gathered run: its own field, else its spec's; 'linear' for runs made
    before Hertz was offered (neither)."""
    return run.get('family') or run['spec'].get('family', 'linear')


def finished(runs_dir):
    """(job name, record) of every finished job under runs_dir (those with a record.json), by name."""
    for path in sorted(glob.glob(os.path.join(runs_dir, '*', 'record.json'))):
        with open(path) as f:
            yield os.path.basename(os.path.dirname(path)), json.load(f)


def thinned(rows, about):
    """Every k-th row of a series, k = len // about (so between about and twice about rows), its last row
    always kept (the record stays small)."""
    step = max(1, len(rows) // about)
    return rows[::step] + ([rows[-1]] if (len(rows) - 1) % step else [])


def write_gathered(path, command, commit, runs, merge=False, order=None):
    """The record of a table's finished jobs: the command and commit that made it, the date, the runs
    (each with its own provenance). merge: the runs of the record already at `path` whose jobs are not
    among `runs` are kept (jobs gathered on another machine, whose runs directory is not here); a job in
    both is taken from `runs`. order: the sort key of the runs."""
    if merge and os.path.exists(path):
        with open(path) as f:
            have = {r['job'] for r in runs}
            runs = runs + [r for r in json.load(f)['runs'] if r.get('job') not in have]
    if order:
        runs = sorted(runs, key=order)
    record = dict(command=command, commit=commit, date=datetime.datetime.utcnow().isoformat(timespec='seconds') + 'Z', runs=runs)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, 'w') as f:
        json.dump(record, f)
    print('%d finished jobs gathered into %s' % (len(runs), path))
