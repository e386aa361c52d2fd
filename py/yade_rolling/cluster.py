"""A yade-batch table on a SLURM cluster: one `sbatch --array` job whose task k runs table line k
through YADE's own table mechanism (YADE_BATCH=table:line and utils.readParamsFromTable, exactly as
yade-batch runs it), the same job scripts unchanged. Tasks are requeueable: a task killed or
pre-empted and requeued (or the table simply submitted again) resumes from its job's newest usable
checkpoint, and a job whose record exists only reports it; the job scripts' own directory lock keeps
two submissions from running one job twice at once.

    python3 scripts/cluster.py submit TABLE SCRIPT --runs=DIR [--partition= --account= --time= --cpus= --lines=]
    python3 scripts/cluster.py status DIR
    python3 scripts/cluster.py gather DIR [--record=PATH]

Everything a submission needs is written to DIR (a shared filesystem on a real cluster) before
sbatch sees it, and never changed after: DIR/submissions/N/ holds the task script, a copy of the
table as submitted and the list of its lines, so that a task started late or requeued runs the line
its job was given, whatever was submitted or edited since. DIR/submission.json lists the jobs (table,
script, lines, job ids, options, commit, date), changed under a lock and replaced whole; one log per
line in DIR/logs. No YADE import: this runs on a login node with the system python."""
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile

from yade_rolling import files, provenance

HERE = os.path.dirname(os.path.abspath(__file__))
SUBMISSION = 'submission.json'
# the states in which a task may still write its record; any other ends it (sacct's and squeue's names)
ALIVE = frozenset(('PENDING', 'CONFIGURING', 'RUNNING', 'COMPLETING', 'REQUEUED', 'REQUEUE_FED', 'REQUEUE_HOLD', 'RESIZING',
                   'SUSPENDED', 'STOPPED', 'SIGNALING', 'STAGE_OUT', 'RESV_DEL_HOLD', 'SPECIAL_EXIT'))

# The task: table line of this array index, thread count from the cores SLURM gave the task, the job
# script run by YADE as yade-batch runs it (YADE_BATCH=table:line), output appended to the line's log
# (a requeued task adds to it). `exec`: SLURM's signals reach YADE itself.
TASK_SCRIPT = '''#!/bin/bash
# (written once for one submission, never changed: its job's tasks, requeued or not, run these lines)
set -u
line=$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" {lines})
[ -n "$line" ] || {{ echo "[cluster] task $SLURM_ARRAY_TASK_ID: no such line in {lines}" >&2; exit 1; }}
threads=${{SLURM_CPUS_PER_TASK:-1}}
log={logs}/line$line.log
echo "[cluster] task $SLURM_ARRAY_TASK_ID of job ${{SLURM_ARRAY_JOB_ID:-$SLURM_JOB_ID}}, table line $line, restart ${{SLURM_RESTART_COUNT:-0}}, $threads thread(s), on $(hostname) at $(date -u +%FT%TZ)" >> "$log"
export YADE_BATCH={table}:$line DISPLAY= OMP_NUM_THREADS=$threads
export YADE_ROLLING_RUNS={runs} YADE_ROLLING_COMMIT={commit} YADE_ROLLING_COMMAND={command}
cd {work}
exec {yade} -n -j$threads -x {script} >> "$log" 2>&1
'''


def table_lines(table, yade):
    """{line number: description} of a yade-batch table, read by YADE's own TableParamReader (the
    reader yade-batch and readParamsFromTable use), in a YADE process of its own."""
    code = ('import json,sys\nfrom yade.utils import TableParamReader\n'
            'd=TableParamReader(sys.argv[1]).paramDict()\n'
            'print("LINES"+json.dumps({k: v.get("description", "") for k, v in d.items()}))\nimport os\nos._exit(0)\n')
    # (the helper in a directory of this process's own, nothing beside the user's table)
    private = tempfile.mkdtemp(prefix='yr-table-lines-')
    try:
        helper = os.path.join(private, 'table_lines.py')
        with open(helper, 'x') as f:
            f.write(code)
        out = subprocess.run([yade, '-n', '-x', helper, os.path.abspath(table)], capture_output=True, text=True)
    finally:
        shutil.rmtree(private, ignore_errors=True)
    for ln in out.stdout.splitlines():
        if ln.startswith('LINES'):
            return {int(k): v for k, v in json.loads(ln[5:]).items()}
    raise RuntimeError('could not read the table %s with YADE (%s):\n%s' % (table, yade, out.stdout[-2000:] + out.stderr[-2000:]))


def parse_lines(spec, available):
    """A subset of table lines as yade-batch's --lines takes it ('3,5-7'); all lines if spec is empty."""
    if not spec:
        return sorted(available)
    chosen = []
    for part in spec.split(','):
        if '-' in part:
            a, b = (int(x) for x in part.split('-'))
            chosen += list(range(a, b + 1))
        else:
            chosen.append(int(part))
    missing = [l for l in chosen if l not in available]
    if missing:
        raise ValueError('--lines: %s not in the table (its lines: %s)' % (missing, sorted(available)))
    return chosen


def read_submission(runs):
    """DIR/submission.json, None if there is none; ValueError naming it if it is unreadable (never
    overwritten then: it holds the job ids)."""
    path = os.path.join(runs, SUBMISSION)
    if not os.path.exists(path):
        return None
    sub = files.read_json(path, 'submission')
    if sub is None or not isinstance(sub.get('jobs'), list):
        raise ValueError('%s is unreadable or not a submission: nothing submitted (repair it from the logs, or use another --runs)' % path)
    return sub


def submit(table, script, runs, yade, partition=None, account=None, time_limit=None, cpus=1, lines=None, extra=(), sbatch='sbatch',
           jobs_dir=None):
    """Write the submission into `runs` and submit it as one requeueable array job; returns the
    submission dict (job id in submission['jobs'][-1]). jobs_dir: where the job scripts keep their
    job directories (default runs/jobs; a calibration points it at its own, so that a job started by
    yade-batch resumes there)."""
    table, script, runs = os.path.abspath(table), os.path.abspath(script), os.path.abspath(runs)
    if not (isinstance(cpus, int) and cpus >= 1):
        raise ValueError('--cpus must be an integer >= 1, got %r' % (cpus,))
    if time_limit is not None and not re.match(r'^(\d+-)?\d+(:\d+){0,2}$', time_limit):
        raise ValueError("--time must be SLURM's [days-]hours:minutes:seconds (or minutes), got %r" % time_limit)
    available = table_lines(table, yade)
    chosen = parse_lines(lines, available)
    for d in ('logs', 'work', 'submissions'):
        os.makedirs(os.path.join(runs, d), exist_ok=True)
    jobs_dir = os.path.abspath(jobs_dir or os.path.join(runs, 'jobs'))
    q = shlex.quote
    # one submission at a time in this directory (from any node): read, submit, record, under the lock
    with files.Locked(os.path.join(runs, 'submission.lock'), wait=600):
        previous = read_submission(runs)
        if previous and (previous['table'], previous['script']) != (table, script):
            raise ValueError('%s holds a submission of %s with %s; use another --runs directory' % (runs, previous['table'], previous['script']))
        if previous and previous.get('jobs_dir', os.path.join(runs, 'jobs')) != jobs_dir:
            raise ValueError('%s keeps its jobs in %s, not %s; use another --runs directory' % (runs, previous.get('jobs_dir'), jobs_dir))
        commit = provenance.commit()
        # this submission's own directory: its table as submitted, its lines, its task script
        n = len(os.listdir(os.path.join(runs, 'submissions')))
        while True:
            here = os.path.join(runs, 'submissions', str(n))
            try:
                os.mkdir(here)
                break
            except FileExistsError:
                n += 1
        snapshot = os.path.join(here, os.path.basename(table))
        files.write_bytes(snapshot, open(table, 'rb').read())
        files.write_text(os.path.join(here, 'lines'), ''.join('%d\n' % l for l in chosen))
        command = 'scripts/cluster.py submit %s %s (SLURM array, YADE_BATCH=table:line)' % (table, script)
        task = os.path.join(here, 'task.sh')
        files.write_text(task, TASK_SCRIPT.format(lines=q(os.path.join(here, 'lines')), logs=q(os.path.join(runs, 'logs')), table=q(snapshot),
                                                  runs=q(jobs_dir), commit=q(commit), command=q(command), work=q(os.path.join(runs, 'work')),
                                                  yade=q(yade), script=q(script)))
        os.chmod(task, 0o755)
        cmd = [sbatch, '--parsable', '--requeue', '--array=0-%d' % (len(chosen) - 1), '--cpus-per-task=%d' % cpus, '--ntasks=1',
               '--job-name=yr-%s' % os.path.splitext(os.path.basename(table))[0], '--output=%s' % os.path.join(runs, 'logs', 'slurm-%A_%a.out')]
        if partition:
            cmd.append('--partition=%s' % partition)
        if account:
            cmd.append('--account=%s' % account)
        if time_limit:
            cmd.append('--time=%s' % time_limit)
        cmd += list(extra) + [task]
        out = subprocess.run(cmd, capture_output=True, text=True)
        job = out.stdout.strip().split(';')[0]
        if out.returncode != 0 or not job.isdigit():
            shutil.rmtree(here, ignore_errors=True)   # no job refers to it
            raise RuntimeError('sbatch refused the submission: %s' % (out.stderr.strip() or out.stdout.strip()))
        sub = previous or dict(table=table, script=script, runs=runs, yade=yade, jobs=[])
        sub.update(lines=chosen, descriptions=dict(sub.get('descriptions', {}), **{str(l): available[l] for l in chosen}), cpus=cpus,
                   partition=partition, account=account, time=time_limit, commit=commit, command=command, jobs_dir=jobs_dir)
        sub['jobs'].append(dict(id=job, date=provenance.utc_now(), lines=chosen,
                                submission=os.path.relpath(here, runs), commit=commit))
        files.write_json(os.path.join(runs, SUBMISSION), sub, indent=1)
    return sub


def _squeue(job):
    """{array index: state} of the job's tasks still known to squeue."""
    out = subprocess.run(['squeue', '-h', '-r', '-j', job, '-o', '%K %T'], capture_output=True, text=True)
    states = {}
    for ln in out.stdout.split('\n'):
        parts = ln.split()
        if len(parts) == 2 and parts[0].isdigit():
            states[int(parts[0])] = parts[1]
    return states


def _finished_state(job, index):
    """A task squeue no longer lists: its state from sacct (with accounting), else scontrol (while
    the controller keeps it, MinJobAge), else None."""
    out = subprocess.run(['sacct', '-n', '-P', '-X', '-j', '%s_%d' % (job, index), '-o', 'State'], capture_output=True, text=True)
    if out.returncode == 0 and out.stdout.strip():
        return out.stdout.split('\n')[0].split()[0]
    out = subprocess.run(['scontrol', '-o', 'show', 'job', '%s_%d' % (job, index)], capture_output=True, text=True)
    m = re.search(r'JobState=(\S+)', out.stdout)
    return m.group(1) if m else None


def last_progress(log):
    """The last progress line of a task's log, '' if none: the job scripts' own lines start with their
    tag in brackets ('[sandpile-full ...] t = 1.20 / 50 s ... ETA', '[triaxial ...] axial strain ...'),
    and an error's traceback ends with the exception."""
    if not os.path.exists(log):
        return ''
    keep = ''
    with open(log, errors='replace') as f:
        for ln in f:
            ln = ln.rstrip()
            if ln.startswith('[') or re.match(r'^[A-Za-z]*(Error|Exception)\b', ln):
                keep = ln
    return keep


def task_state(job, index, queued=None):
    """A task's state: squeue's while it is queued, else sacct's or scontrol's, else 'UNKNOWN'."""
    queued = _squeue(job) if queued is None else queued
    return queued.get(index) or _finished_state(job, index) or 'UNKNOWN'


def status(runs):
    """One row per task of every job submitted from `runs`: (job id, line, description, state, last
    progress line), the jobs in the order submitted."""
    sub = read_submission(runs)
    if sub is None:
        raise ValueError('no submission in %s' % runs)
    rows = []
    for job in sub['jobs']:
        queued = _squeue(job['id'])
        for k, line in enumerate(job['lines']):
            rows.append((job['id'], line, sub['descriptions'].get(str(line), ''), task_state(job['id'], k, queued),
                         last_progress(os.path.join(runs, 'logs', 'line%d.log' % line))))
    return rows


def wait_for_records(job, records, logs, unknown_for=300.0, poll=5.0, sleep=None):
    """Until every task of the array job (a submission's entry: task k writes records[k]) has its
    record; RuntimeError naming the tasks once one has ended without it (any state but ALIVE: FAILED,
    TIMEOUT, PREEMPTED, BOOT_FAIL, DEADLINE, NODE_FAIL, OUT_OF_MEMORY, CANCELLED, and COMPLETED too),
    or has been unknown to SLURM for `unknown_for` seconds."""
    import time
    sleep = sleep or time.sleep
    unknown = {}
    while True:
        queued, waiting, ended = _squeue(job['id']), 0, []
        for k, rec in enumerate(records):
            state = task_state(job['id'], k, queued)
            # (the record read after the state: a task that wrote it and then ended is done)
            if files.read_json(rec, 'record') is not None:
                continue
            base = state.split()[0].rstrip('+')
            if base in ALIVE:
                unknown.pop(k, None)
                waiting += 1
            elif base == 'UNKNOWN' and time.time() - unknown.setdefault(k, time.time()) < unknown_for:
                waiting += 1
            else:
                ended.append('%s_%d (%s, no %s)' % (job['id'], k, state, rec))
        if ended:
            raise RuntimeError('SLURM task(s) ended without their record: %s (logs in %s)' % ('; '.join(ended), logs))
        if not waiting:
            return
        sleep(poll)


# the record each job script's table is gathered into, by the script's name, under a records directory
RECORDS = {'triaxial.py': 'triaxial.json', 'sandpile_full.py': 'sandpile_full', 'sandpile.py': 'sandpile_mu_r.json'}


def gather(runs, record=None, records_dir=None):
    """The gather step yade-batch's runs end with (scripts/run.sh), for the submission's job script
    (yade_rolling.gather: triaxial.py -> triaxial.json, sandpile_full.py -> one record per job in
    sandpile_full/, sandpile.py -> sandpile_mu_r.json), into `record` or that name under
    `records_dir` (scripts/cluster.py gives the checkout's records/). Returns what it wrote."""
    from yade_rolling import gather as g
    sub = read_submission(runs)
    if sub is None:
        raise ValueError('no submission in %s' % runs)
    name = os.path.basename(sub['script'])
    if name not in RECORDS:
        raise ValueError('no gather step is known for %s (%s)' % (name, ', '.join(RECORDS)))
    if record is None and records_dir is None:
        raise ValueError('give --record (the record to gather into)')
    dst = record or os.path.join(records_dir, RECORDS[name])
    jobs_dir = sub.get('jobs_dir') or os.path.join(runs, 'jobs')
    if name == 'triaxial.py':
        g.triaxial(jobs_dir, dst, sub['commit'])
        return [dst]
    if name == 'sandpile_full.py':
        return g.sandpile_full(jobs_dir, dst)
    g.sweep(os.path.join(runs, 'work', 'results', 'sandpile'), dst, sub['commit'])
    return [dst]


def main(argv, records_dir=None):
    import argparse
    ap = argparse.ArgumentParser(prog='cluster.py', description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sp = ap.add_subparsers(dest='cmd', required=True)
    s = sp.add_parser('submit', help='submit a table as a SLURM array job')
    s.add_argument('table')
    s.add_argument('script')
    s.add_argument('--runs', required=True, help='directory of this submission: checkpoints, records, logs (shared filesystem)')
    s.add_argument('--partition')
    s.add_argument('--account')
    s.add_argument('--time', help="per-task time limit, SLURM's [days-]hh:mm:ss")
    s.add_argument('--cpus', type=int, default=1, help='cores per task; the OpenMP thread count follows them (default 1)')
    s.add_argument('--lines', help="a subset of the table's lines, as yade-batch's --lines ('3,5-7')")
    s.add_argument('--yade', default=os.environ.get('YADE_EXE', 'yade'))
    s.add_argument('--sbatch-arg', action='append', default=[], help='further sbatch option (repeatable)')
    t = sp.add_parser('status', help="each task's state and last progress line")
    t.add_argument('runs')
    g = sp.add_parser('gather', help='write the record the report reads')
    g.add_argument('runs')
    g.add_argument('--record')
    a = ap.parse_args(argv)
    try:
        if a.cmd == 'submit':
            sub = submit(a.table, a.script, a.runs, a.yade, a.partition, a.account, a.time, a.cpus, a.lines, a.sbatch_arg)
            print('submitted job %s: %d task(s), table lines %s; status: python3 scripts/cluster.py status %s'
                  % (sub['jobs'][-1]['id'], len(sub['lines']), ','.join(map(str, sub['lines'])), sub['runs']))
        elif a.cmd == 'status':
            for job, line, desc, state, progress in status(a.runs):
                print('job %-8s line %-4d %-28s %-11s %s' % (job, line, desc[:28], state, progress))
        else:
            for p in gather(a.runs, a.record, records_dir):
                print('wrote %s' % p)
    except (ValueError, RuntimeError, OSError) as e:
        print('cluster.py %s: %s' % (a.cmd, e), file=sys.stderr)
        return 2
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
