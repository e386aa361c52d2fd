"""Names of the job directories of the long runs, in one place: the job scripts (scripts/triaxial.py,
scripts/repose.py) name their directories with them, and the calibration (scripts/calibrate.py) finds
the runs already made by them; and the gathering of finished jobs into a record (scripts/gather.py).
No YADE import: plain Python reads it too."""
import glob
import json
import os

from yade_rolling import files, provenance
from yade_rolling.specs import HOW_NOT_WHAT


def number(x):
    """A parameter in a job's name: '%g' where that gives the value back exactly (the names of every
    run made so far), else the shortest text that does (repr), so that two values never share a name."""
    s = '%g' % x
    return s if float(s) == x else repr(float(x))


def triaxial(model, mu_r, spheres, strain, seed, family='linear'):
    # (the linear family's names carry no family: those of the runs made before Hertz was offered)
    return '%s-%smu%s-n%d-e%s-seed%d' % (model, '' if family == 'linear' else family + '-', number(mu_r), spheres, number(strain), seed)


def repose(model, family, mu_r, spheres, seed):
    return '%s-%s-mu%s-n%d-seed%d' % (model, family, number(mu_r), spheres, seed)


def sandpile_full(model, seed, discs, flow_time, sample_every, default_sample=0.1):
    # (the sample period is in the name only when not the default: the names of the runs made so far)
    return '%s-seed%d-n%d-t%s%s' % (model, seed, discs, number(flow_time), '' if sample_every == default_sample else '-s' + number(sample_every))


def family(run):
    """The contact family of a gathered run: its own field, else its spec's; 'linear' for runs made
    before Hertz was offered (neither)."""
    return run.get('family') or run['spec'].get('family', 'linear')


# the spec fields only one test has: what tells the records of runs made before records named
# their test apart
_KIND_FIELDS = dict(triaxial='axial_strain', repose='cylinder_radius')


def kind(run):
    """The test a job's record is of: its own field, else told from its spec ('triaxial', 'repose', or None)."""
    if run.get('kind'):
        return run['kind']
    spec = run.get('spec') or {}
    for k, field in _KIND_FIELDS.items():
        if field in spec:
            return k
    return None


def finished(runs_dir, of_kind=None):
    """(job name, record) of every finished job under runs_dir (those with a readable record.json), by
    name; of_kind: only the records of that test (and those that cannot tell). An unreadable record or one of another test is
    left where it is, with a warning naming it."""
    for path in sorted(glob.glob(os.path.join(runs_dir, '*', 'record.json'))):
        d = files.read_json(path, 'record')
        if d is None:
            files.warn('%s not gathered: the job is not done (run the table again to rerun it)' % path)
            continue
        if of_kind is not None and kind(d) not in (of_kind, None):
            files.warn('%s is a record of a %s job, not of %s: not gathered' % (path, kind(d) or 'unknown', of_kind))
            continue
        yield os.path.basename(os.path.dirname(path)), d


def mismatch(have, want):
    """The fields in which a stored job (its model and spec, from a checkpoint or a record) differs
    from the job asked for; [] when it is the same job. A spec field the stored one lacks is a field
    added since it was made, at its default then; the fields of specs.HOW_NOT_WHAT are not compared."""
    want = json.loads(json.dumps(want))   # as stored: tuples as lists
    out = []
    for k in ('kind', 'model'):
        if k in want and have.get(k, want[k]) != want[k]:
            out.append('%s (%r stored, %r asked for)' % (k, have.get(k), want[k]))
    hs, ws = have.get('spec') or {}, want.get('spec') or {}
    for k in sorted((set(hs) & set(ws)) - HOW_NOT_WHAT):
        if hs[k] != ws[k]:
            out.append('spec.%s (%r stored, %r asked for)' % (k, hs[k], ws[k]))
    for k in sorted(set(hs) - set(ws) - HOW_NOT_WHAT):
        out.append('spec.%s (%r stored, not in the spec asked for)' % (k, hs[k]))
    return out


def thinned(rows, about):
    """Every k-th row of a series, k = len // about (so between about and twice about rows), its last row
    always kept (the record stays small)."""
    step = max(1, len(rows) // about)
    return rows[::step] + ([rows[-1]] if (len(rows) - 1) % step else [])


# what may differ between two gatherings of one finished job without its result differing
_GATHER_VOLATILE = ('provenance',)


def merged(have, new, replace=False, key=lambda r: r.get('job')):
    """The runs of a record after a gather: every run it had, each finished job of `new` added; a job
    (by `key`) in both keeps the record's run unless replace, with a warning when the two differ.
    Returns (runs, added, replaced, kept), the last three as keys."""
    by_job = {key(r): r for r in new}
    out, replaced, kept = [], [], []
    for r in have:
        n = by_job.pop(key(r), None)
        if n is None:
            out.append(r)
            continue
        same = {k: v for k, v in r.items() if k not in _GATHER_VOLATILE} == {k: v for k, v in n.items() if k not in _GATHER_VOLATILE}
        if same or replace:
            out.append(n)
            if not same:
                replaced.append(key(r))
        else:
            out.append(r)
            kept.append(key(r))
    added = [r for r in new if key(r) in by_job]
    return out + added, [key(r) for r in added], replaced, kept


def write_gathered(path, command, commit, runs, order=None, replace=False):
    """The record of a table's finished jobs: the command and commit that made it, the date, the runs
    (each with its own provenance). Every run of the record already at `path` is kept (jobs gathered
    elsewhere, whose runs directory is not here); a job in both is taken from `runs` only with
    replace (merged()). order: the sort key of the runs."""
    have = None
    if os.path.exists(path):
        have = files.read_json(path, 'record')
        if have is None or not isinstance(have.get('runs'), list):
            raise ValueError('%s exists but is not a gathered record: not overwritten (move it away first)' % path)
    added, replaced, kept = [r['job'] for r in runs], [], []
    if have is not None:
        runs, added, replaced, kept = merged(have['runs'], runs, replace)
    if order:
        runs = sorted(runs, key=order)
    record = provenance.stamp(command, commit, runs=runs)
    if have is not None and not added and not replaced:
        print('%s: nothing new (%d runs; %d finished jobs the same as recorded)' % (path, len(runs), len(runs) - len(kept)))
    else:
        files.write_json(path, record)
        print('%d runs in %s: %d added, %d replaced' % (len(runs), path, len(added), len(replaced)))
    for job in kept:
        files.warn('%s: job %s differs from the recorded run; the record keeps its run (--replace takes the new one)' % (path, job))
    return dict(added=added, replaced=replaced, kept=kept)


def copy_records(runs_dir, dst_dir, of_kind=None):
    """The finished jobs' records under runs_dir as dst_dir/<job>.json (the full-size sandpile keeps one
    file per job); a file already there that differs is kept, with a warning. Returns the paths written."""
    out = []
    for job, d in finished(runs_dir, of_kind):
        name = os.path.join(dst_dir, job + '.json')
        if os.path.exists(name) and files.read_json(name, 'record') != d:
            files.warn('%s differs from the finished job in %s: the record kept as it is' % (name, runs_dir))
            continue
        out.append(files.write_json(name, d))
    return out
