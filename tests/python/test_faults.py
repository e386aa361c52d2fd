"""Faults tried on purpose on the study tooling, without YADE: resubmissions, racing submissions, a
refused sbatch, an edited table, requeued tasks (a fake sbatch, squeue, sacct and yade on PATH, the
task scripts run as SLURM would run them); kills (SIGKILL) inside a write and inside a gather;
truncated, empty and foreign JSON; stale and foreign locks and pid files. Each test states what must
not be lost. The same tooling under a real SLURM and YADE: tests/slurm, tests/batch, tests/yade/test_faults."""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, '..', '..'))
sys.path.insert(0, os.path.join(ROOT, 'py'))
from yade_rolling import cluster, files, jobs  # noqa: E402
from yade_rolling import calibrate as cal  # noqa: E402

PY = sys.executable

# ---- the fake cluster: every command reads and writes files under $FAKE_SLURM --------------------
FAKE_SBATCH = r'''#!/bin/bash
set -u
d=$FAKE_SLURM
[ -f "$d/refuse" ] && { echo "sbatch: error: Batch job submission failed: Invalid account" >&2; exit 1; }
[ -f "$d/delay" ] && sleep "$(cat "$d/delay")"
# the job id: one more than the last, under a lock of its own (the real controller's counter)
exec 9>>"$d/counter.lock"; flock 9
n=$(( $(cat "$d/counter" 2>/dev/null || echo 99) + 1 )); echo $n > "$d/counter"
flock -u 9
for a in "$@"; do script=$a; done
cp "$script" "$d/batch.$n"       # SLURM keeps the batch script as submitted
printf '%s\n' "$@" > "$d/args.$n"
echo "$n"
'''
FAKE_SQUEUE = r'''#!/bin/bash
# squeue -h -r -j JOB -o '%K %T'  -> the lines of $FAKE_SLURM/queue.JOB;  squeue -h -j JOB -o %T -> state.JOB
d=$FAKE_SLURM; job=; fmt=
while [ $# -gt 0 ]; do case $1 in -j) job=$2; shift ;; -o) fmt=$2; shift ;; esac; shift; done
if [ "$fmt" = "%T" ]; then
  [ -f "$d/invalid.$job" ] && { echo "slurm_load_jobs error: Invalid job id specified" >&2; exit 1; }
  cat "$d/state.$job" 2>/dev/null; exit 0
fi
cat "$d/queue.$job" 2>/dev/null; exit 0
'''
FAKE_SACCT = r'''#!/bin/bash
d=$FAKE_SLURM; job=
while [ $# -gt 0 ]; do case $1 in -j) job=$2; shift ;; esac; shift; done
cat "$d/sacct.$job" 2>/dev/null; exit 0
'''
FAKE_SCONTROL = '#!/bin/bash\nexit 0\n'
# yade for cluster.table_lines (-x HELPER TABLE: the table's lines as YADE's reader numbers them) and
# for a task (-x SCRIPT: what it was asked to run, appended to the task's log)
FAKE_YADE = r'''#!/usr/bin/env python3
import json, os, sys
args = sys.argv[1:]
script = args[args.index('-x') + 1]
with open(os.path.join(os.environ['FAKE_SLURM'], 'yade-calls'), 'a') as f:
    f.write(json.dumps(dict(args=args, batch=os.environ.get('YADE_BATCH'))) + '\n')
if 'table_lines' in os.path.basename(script):
    table = args[args.index('-x') + 2]
    lines, header = {}, False
    for i, ln in enumerate(open(table), 1):
        s = ln.split('#')[0].strip()
        if not s:
            continue
        if not header:
            header = True
            continue
        lines[str(i)] = s
    print('LINES' + json.dumps(lines))
    sys.exit(0)
table, line = os.environ['YADE_BATCH'].rsplit(':', 1)
content = open(table).read().splitlines()[int(line) - 1]
print('RAN line %s: %s (table %s)' % (line, content, table))
'''


def fake_cluster(test):
    d = tempfile.mkdtemp(prefix='yr-fake-slurm-')
    test.addCleanup(shutil.rmtree, d, True)
    binp = os.path.join(d, 'bin')
    os.makedirs(binp)
    for name, text in (('sbatch', FAKE_SBATCH), ('squeue', FAKE_SQUEUE), ('sacct', FAKE_SACCT), ('scontrol', FAKE_SCONTROL), ('yade', FAKE_YADE)):
        p = os.path.join(binp, name)
        with open(p, 'w') as f:
            f.write(text)
        os.chmod(p, 0o755)
    old = dict(PATH=os.environ['PATH'], FAKE_SLURM=os.environ.get('FAKE_SLURM'))
    os.environ['PATH'] = binp + ':' + os.environ['PATH']
    os.environ['FAKE_SLURM'] = d

    def restore():
        os.environ['PATH'] = old['PATH']
        if old['FAKE_SLURM'] is None:
            os.environ.pop('FAKE_SLURM', None)
        else:
            os.environ['FAKE_SLURM'] = old['FAKE_SLURM']
    test.addCleanup(restore)
    return d


def write_table(path, rows):
    with open(path, 'w') as f:
        f.write('# a table\nmodel mu_r\n' + ''.join("'%s' %s\n" % r for r in rows))


def run_task(runs, job_entry, index, slurm):
    """Run one array task of a submitted job the way SLURM does: the batch script it kept at submit time."""
    batch = os.path.join(slurm, 'batch.%s' % job_entry['id'])
    env = dict(os.environ, SLURM_ARRAY_TASK_ID=str(index), SLURM_ARRAY_JOB_ID=job_entry['id'], SLURM_JOB_ID='%s%d' % (job_entry['id'], index))
    subprocess.run(['bash', batch], env=env, check=True, capture_output=True)


def ran(runs, line):
    with open(os.path.join(runs, 'logs', 'line%d.log' % line)) as f:
        return [ln for ln in f.read().splitlines() if ln.startswith('RAN')]


class Submissions(unittest.TestCase):
    """Each submission its own line map; none lost to a race; a refused one changes nothing."""

    def setUp(self):
        self.slurm = fake_cluster(self)
        self.dir = tempfile.mkdtemp(prefix='yr-runs-')
        self.addCleanup(shutil.rmtree, self.dir, True)
        self.table = os.path.join(self.dir, 't.table')
        write_table(self.table, [('C', 0.1), ('C', 0.2), ('A', 0.1), ('A', 0.2)])   # file lines 3-6
        self.runs = os.path.join(self.dir, 'runs')
        self.script = os.path.join(ROOT, 'scripts', 'triaxial.py')

    def submit(self, **kw):
        return cluster.submit(self.table, self.script, self.runs, 'yade', **kw)

    def test_resubmission_runs_each_jobs_own_lines(self):
        first = self.submit()['jobs'][-1]
        second = self.submit(lines='5')['jobs'][-1]
        self.assertEqual((first['lines'], second['lines']), ([3, 4, 5, 6], [5]))
        # job 1's tasks 0 and 2 start (or are requeued) after job 2 was submitted: lines 3 and 5
        run_task(self.runs, first, 0, self.slurm)
        run_task(self.runs, first, 2, self.slurm)
        self.assertEqual(ran(self.runs, 3), ["RAN line 3: 'C' 0.1 (table %s)" % os.path.join(self.runs, first['submission'], 't.table')])
        self.assertEqual(len(ran(self.runs, 5)), 1)
        # the table edited, then task 0 requeued: it runs line 3 as it was submitted
        write_table(self.table, [('D', 9.9), ('C', 0.2), ('A', 0.1), ('A', 0.2)])
        run_task(self.runs, first, 0, self.slurm)
        self.assertEqual(ran(self.runs, 3)[-1].split(' (')[0], "RAN line 3: 'C' 0.1")
        # job 2's only task: line 5 of the table as edited then (the same line), from its own copy
        run_task(self.runs, second, 0, self.slurm)
        self.assertTrue(ran(self.runs, 5)[-1].endswith(os.path.join(self.runs, second['submission'], 't.table') + ')'))
        # status lists every job's tasks
        with open(os.path.join(self.slurm, 'queue.%s' % first['id']), 'w') as f:
            f.write('1 RUNNING\n3 PENDING\n')
        rows = cluster.status(self.runs)
        self.assertEqual([(r[0], r[1]) for r in rows], [(first['id'], l) for l in (3, 4, 5, 6)] + [(second['id'], 5)])
        self.assertEqual([r[3] for r in rows[:4]], ['UNKNOWN', 'RUNNING', 'UNKNOWN', 'PENDING'])

    def test_refused_sbatch_changes_nothing(self):
        self.submit()
        path = os.path.join(self.runs, cluster.SUBMISSION)
        before = open(path, 'rb').read()
        listing = sorted(os.listdir(os.path.join(self.runs, 'submissions')))
        open(os.path.join(self.slurm, 'refuse'), 'w').close()
        with self.assertRaisesRegex(RuntimeError, 'Invalid account'):
            self.submit(lines='4')
        self.assertEqual(open(path, 'rb').read(), before)
        self.assertEqual(sorted(os.listdir(os.path.join(self.runs, 'submissions'))), listing)
        self.assertEqual(open(os.path.join(self.runs, 'submissions', '0', 'lines')).read(), '3\n4\n5\n6\n')

    def test_racing_submissions_lose_no_job(self):
        with open(os.path.join(self.slurm, 'delay'), 'w') as f:
            f.write('0.3')
        code = ('import sys; sys.path.insert(0, %r)\nfrom yade_rolling import cluster\n'
                'cluster.submit(%r, %r, %r, "yade", lines=sys.argv[1])\n') % (os.path.join(ROOT, 'py'), self.table, self.script, self.runs)
        procs = [subprocess.Popen([PY, '-c', code, str(line)], stderr=subprocess.PIPE) for line in (3, 4, 5, 6, 3, 4)]
        for p in procs:
            self.assertEqual(p.wait(), 0, p.stderr.read())
        sub = cluster.read_submission(self.runs)
        self.assertEqual(len(sub['jobs']), 6)
        self.assertEqual(len({j['id'] for j in sub['jobs']}), 6)
        self.assertEqual(sorted(j['lines'][0] for j in sub['jobs']), [3, 3, 4, 4, 5, 6])
        for j in sub['jobs']:   # each job's own map holds the line it was given
            self.assertEqual(open(os.path.join(self.runs, j['submission'], 'lines')).read(), '%d\n' % j['lines'][0])
            self.assertIn(os.path.join(self.runs, j['submission'], 'lines'), open(os.path.join(self.slurm, 'batch.' + j['id'])).read())

    def test_unreadable_submission_is_kept(self):
        self.submit()
        path = os.path.join(self.runs, cluster.SUBMISSION)
        with open(path, 'r+') as f:
            f.truncate(40)
        before = open(path, 'rb').read()
        with self.assertRaisesRegex(ValueError, 'submission.json is unreadable'):
            self.submit()
        self.assertEqual(open(path, 'rb').read(), before)

    def test_table_lines_writes_nothing_beside_the_table(self):
        # a planted symlink where the old helper was written: followed, it overwrote its target
        victim = os.path.join(self.dir, 'victim')
        with open(victim, 'w') as f:
            f.write('precious')
        os.symlink(victim, os.path.join(self.dir, '.table_lines_%d.py' % os.getpid()))
        before = sorted(os.listdir(self.dir))
        self.assertEqual(sorted(cluster.table_lines(self.table, 'yade')), [3, 4, 5, 6])
        self.assertEqual(sorted(os.listdir(self.dir)), before)
        self.assertEqual(open(victim).read(), 'precious')
        helper = json.loads(open(os.path.join(self.slurm, 'yade-calls')).read().splitlines()[-1])['args'][2]
        self.assertNotEqual(os.path.dirname(helper), self.dir)


class Waiting(unittest.TestCase):
    """The calibration's wait for SLURM ends on every end state, and on a task SLURM forgot."""

    def setUp(self):
        self.slurm = fake_cluster(self)
        self.dir = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, self.dir, True)
        self.recs = [os.path.join(self.dir, 'j%d' % k, 'record.json') for k in range(2)]
        for r in self.recs:
            os.makedirs(os.path.dirname(r))

    def states(self, **by_task):
        with open(os.path.join(self.slurm, 'queue.7'), 'w') as f:
            f.write(''.join('%d %s\n' % (int(k[1:]), v) for k, v in by_task.items()))

    def test_ends_on_every_end_state(self):
        for state in ('PREEMPTED', 'BOOT_FAIL', 'DEADLINE', 'NODE_FAIL', 'OUT_OF_MEMORY', 'TIMEOUT', 'FAILED', 'CANCELLED', 'COMPLETED'):
            self.states(t0='RUNNING')
            with open(os.path.join(self.slurm, 'sacct.7_1'), 'w') as f:
                f.write(state + '\n')
            with self.assertRaisesRegex(RuntimeError, r'7_1 \(%s' % state):
                cluster.wait_for_records(dict(id='7'), self.recs, 'logs', sleep=lambda s: None)

    def test_ends_on_a_task_unknown_too_long(self):
        self.states(t0='RUNNING')
        t = [0]
        with self.assertRaisesRegex(RuntimeError, r'7_1 \(UNKNOWN'):
            cluster.wait_for_records(dict(id='7'), self.recs, 'logs', unknown_for=0.2, sleep=lambda s: time.sleep(0.05) or t.append(1))
        self.assertGreater(len(t), 2)   # it waited a while before giving up

    def test_returns_once_every_record_is_there(self):
        self.states(t0='RUNNING', t1='PENDING')
        seen = []

        def sleep(_):
            k = len(seen)
            seen.append(k)
            if k < 2:
                files.write_json(self.recs[k], dict(done=k))
        cluster.wait_for_records(dict(id='7'), self.recs, 'logs', sleep=sleep)
        self.assertEqual(len(seen), 2)

    def test_a_truncated_record_is_not_done(self):
        self.states(t0='RUNNING')
        with open(os.path.join(self.slurm, 'sacct.7_1'), 'w') as f:
            f.write('COMPLETED\n')
        files.write_json(self.recs[0], dict(done=0))
        with open(self.recs[1], 'w') as f:
            f.write('{"angle_deg": 2')
        with self.assertRaisesRegex(RuntimeError, r'7_1 \(COMPLETED'):
            cluster.wait_for_records(dict(id='7'), self.recs, 'logs', sleep=lambda s: None)

    def test_calibration_tables_of_two_searches_differ(self):
        a = cal.table_stem('repose', 'C', 'linear', 2000, None, (1, 2), (0.1,))
        b = cal.table_stem('repose', 'C', 'hertz', 2000, None, (1, 2), (0.1,))
        c = cal.table_stem('phi_cs', 'C', 'linear', 2000, 0.3, (1, 2), (0.1,))
        d = cal.table_stem('phi_cs', 'C', 'linear', 2000, 0.2, (1, 2), (0.1,))
        e = cal.table_stem('phi_cs', 'C', 'linear', 1000, 0.2, (1, 2), (0.1,))
        f = cal.table_stem('phi_cs', 'C', 'linear', 1000, 0.2, (3,), (0.1,))
        self.assertEqual(len({a, b, c, d, e, f}), 6)


class Lock(unittest.TestCase):
    """A lock that holds across nodes, taken over only from a holder that is gone."""

    def setUp(self):
        self.slurm = fake_cluster(self)
        self.dir = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, self.dir, True)
        self.path = os.path.join(self.dir, 'lock')

    def plant(self, **info):
        with open(self.path, 'w') as f:
            json.dump(dict(dict(host='elsewhere', pid=1, start=1, slurm_job=None, date='x'), **info), f)

    def test_a_live_process_holds_it(self):
        p = subprocess.Popen([PY, '-c', 'import sys, time; sys.path.insert(0, %r)\nfrom yade_rolling import files\n'
                              'files.acquire(%r); print("held", flush=True); time.sleep(60)' % (os.path.join(ROOT, 'py'), self.path)],
                             stdout=subprocess.PIPE, text=True)
        self.addCleanup(p.kill)
        self.assertEqual(p.stdout.readline().strip(), 'held')
        with self.assertRaisesRegex(RuntimeError, 'process %d on this host' % p.pid):
            files.acquire(self.path)
        p.kill()   # SIGKILL: no clean-up, the lock file stays
        p.wait()
        self.assertTrue(os.path.exists(self.path))
        files.acquire(self.path)   # its holder is gone: taken over
        self.assertEqual(json.load(open(self.path))['pid'], os.getpid())
        files.release(self.path)
        self.assertFalse(os.path.exists(self.path))

    def test_a_reused_pid_is_not_the_holder(self):
        self.plant(host=files.holder()['host'], pid=os.getppid(), start=12345)   # a live pid, another start time
        files.acquire(self.path)
        files.release(self.path)

    def test_another_node_by_the_scheduler(self):
        self.plant(slurm_job='555')
        with open(os.path.join(self.slurm, 'state.555'), 'w') as f:
            f.write('RUNNING\n')
        with self.assertRaisesRegex(RuntimeError, 'SLURM job 555 on elsewhere'):
            files.acquire(self.path)
        with open(os.path.join(self.slurm, 'state.555'), 'w') as f:
            f.write('PREEMPTED\n')
        files.acquire(self.path)
        files.release(self.path)
        self.plant(slurm_job='556')
        open(os.path.join(self.slurm, 'invalid.556'), 'w').close()   # long gone: squeue does not know it
        files.acquire(self.path)
        files.release(self.path)

    def test_another_node_without_a_scheduler_is_refused(self):
        self.plant()
        with self.assertRaisesRegex(RuntimeError, 'not a SLURM job: this host cannot tell'):
            files.acquire(self.path)
        self.assertEqual(json.load(open(self.path))['host'], 'elsewhere')   # untouched

    def test_a_requeued_task_takes_its_own_lock(self):
        self.plant(slurm_job='777', pid=99999999)
        os.environ['SLURM_JOB_ID'] = '777'
        self.addCleanup(os.environ.pop, 'SLURM_JOB_ID', None)
        files.acquire(self.path)
        files.release(self.path)


def kill_inside(code, fault, env=None):
    """Run python `code` with YADE_ROLLING_FAULT=fault; it must die of SIGKILL there."""
    p = subprocess.run([PY, '-c', code], env=dict(os.environ, YADE_ROLLING_FAULT=fault, **(env or {})), capture_output=True, text=True)
    assert p.returncode == -signal.SIGKILL, (p.returncode, p.stderr)


class Kills(unittest.TestCase):
    """A kill inside a write or a gather leaves every file whole."""

    def setUp(self):
        self.dir = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, self.dir, True)

    def test_a_write_killed_anywhere_leaves_the_old_file_or_the_new(self):
        path = os.path.join(self.dir, 'record.json')
        files.write_json(path, dict(v=0, pad='x' * 100000))
        for n, fault in enumerate(('write:half:1', 'write:before-rename:1', 'write:half:1', 'write:before-rename:1'), 1):
            code = 'import sys; sys.path.insert(0, %r)\nfrom yade_rolling import files\nfiles.write_json(%r, dict(v=%d, pad="y" * 100000))' % (
                os.path.join(ROOT, 'py'), path, n)
            kill_inside(code, fault)
            self.assertEqual(json.load(open(path))['v'], 0)   # the old file, whole
        files.write_json(path, dict(v=9))
        self.assertEqual(json.load(open(path)), dict(v=9))

    def test_a_gather_killed_inside_its_write_loses_no_run(self):
        runs = os.path.join(self.dir, 'runs')
        rows = [dict(axial=0.001 * i, volumetric=0.0, sin_phi=0.5, coordination=4.0, mobilised=None) for i in range(301)]
        for mu in (0.1, 0.2):
            files.write_json(os.path.join(runs, 'C-mu%g-n2000-e0.3-seed1' % mu, 'record.json'),
                             dict(kind='triaxial', model='C', spec=dict(mu_r=mu, seed=1, axial_strain=0.3), rows=rows))
        out = os.path.join(self.dir, 'triaxial.json')
        elsewhere = dict(model='B', job='B-mu0.5-n2000-e0.3-seed1', spec=dict(mu_r=0.5, seed=1, axial_strain=0.3), rows=[], phi_cs_deg=20.0)
        files.write_json(out, dict(command='old', commit='0', date='d', runs=[elsewhere]))
        before = open(out, 'rb').read()
        script = os.path.join(ROOT, 'scripts', 'gather.py')
        for fault in ('write:half:1', 'write:before-rename:1'):
            p = subprocess.run([PY, script, 'triaxial', runs, out, 'abc'], env=dict(os.environ, YADE_ROLLING_FAULT=fault), capture_output=True)
            self.assertEqual(p.returncode, -signal.SIGKILL)
            self.assertEqual(open(out, 'rb').read(), before)
        subprocess.run([PY, script, 'triaxial', runs, out, 'abc'], check=True, capture_output=True)
        self.assertEqual(sorted(r['job'] for r in json.load(open(out))['runs']),
                         ['B-mu0.5-n2000-e0.3-seed1', 'C-mu0.1-n2000-e0.3-seed1', 'C-mu0.2-n2000-e0.3-seed1'])


class Records(unittest.TestCase):
    """Gathers that never drop a run, read bad files as what they are, and names that never collide."""

    def setUp(self):
        self.dir = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, self.dir, True)
        self.runs = os.path.join(self.dir, 'runs')

    def gather(self, table, out, *flags):
        return subprocess.run([PY, os.path.join(ROOT, 'scripts', 'gather.py'), table, self.runs, out, 'abc'] + list(flags), capture_output=True, text=True)

    def repose_job(self, name, **kw):
        files.write_json(os.path.join(self.runs, name, 'record.json'),
                         dict(dict(kind='repose', model='C', family='linear', spec=dict(mu_r=0.2, seed=1, cylinder_radius=0.02),
                                   rows=[dict(t=0.0)], angle_deg=26.0), **kw))

    def test_bad_and_foreign_records_are_left_and_named(self):
        self.repose_job('C-linear-mu0.2-n2000-seed1')
        os.makedirs(os.path.join(self.runs, 'C-linear-mu0.3-n2000-seed1'))
        for name, text in (('C-linear-mu0.3-n2000-seed1', '{"angle_deg": 2'), ):
            with open(os.path.join(self.runs, name, 'record.json'), 'w') as f:
                f.write(text)
        for name, text in (('C-linear-mu0.4-n2000-seed1', ''), ('C-linear-mu0.5-n2000-seed1', '[1, 2]')):
            os.makedirs(os.path.join(self.runs, name))
            with open(os.path.join(self.runs, name, 'record.json'), 'w') as f:
                f.write(text)
        # a triaxial job in the same runs directory (one YADE_ROLLING_RUNS exported for both tables)
        files.write_json(os.path.join(self.runs, 'C-mu0.1-n2000-e0.3-seed1', 'record.json'),
                         dict(model='C', spec=dict(mu_r=0.1, seed=1, axial_strain=0.3), rows=[]))
        out = os.path.join(self.dir, 'repose.json')
        p = self.gather('repose', out)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual([r['job'] for r in json.load(open(out))['runs']], ['C-linear-mu0.2-n2000-seed1'])
        for name in ('mu0.3', 'mu0.4', 'mu0.5'):
            self.assertIn('C-linear-%s-n2000-seed1/record.json' % name, p.stderr)
        self.assertIn('record of a triaxial job, not of repose', p.stderr)
        self.assertTrue(os.path.exists(os.path.join(self.runs, 'C-linear-mu0.3-n2000-seed1', 'record.json')))   # nothing deleted

    def test_a_gather_never_drops_a_run(self):
        out = os.path.join(self.dir, 'repose.json')
        old = [dict(job='A-linear-mu0.1-n2000-seed%d' % s, model='A', family='linear', spec=dict(mu_r=0.1, seed=s), angle_deg=20.0 + s) for s in range(1, 47)]
        files.write_json(out, dict(command='c', commit='0', date='d', runs=old))
        self.repose_job('C-linear-mu0.2-n2000-seed1')
        self.assertEqual(self.gather('repose', out).returncode, 0)
        self.assertEqual(len(json.load(open(out))['runs']), 47)
        # a changed run: kept unless --replace
        self.repose_job('C-linear-mu0.2-n2000-seed1', angle_deg=27.0)
        p = self.gather('repose', out)
        self.assertIn('differs from the recorded run', p.stderr)
        runs = {r['job']: r for r in json.load(open(out))['runs']}
        self.assertEqual((len(runs), runs['C-linear-mu0.2-n2000-seed1']['angle_deg']), (47, 26.0))
        self.gather('repose', out, '--replace')
        runs = {r['job']: r for r in json.load(open(out))['runs']}
        self.assertEqual((len(runs), runs['C-linear-mu0.2-n2000-seed1']['angle_deg']), (47, 27.0))

    def test_an_unreadable_record_is_not_overwritten(self):
        out = os.path.join(self.dir, 'repose.json')
        with open(out, 'w') as f:
            f.write('{"runs": [')
        self.repose_job('C-linear-mu0.2-n2000-seed1')
        p = self.gather('repose', out)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn('not overwritten', p.stderr)
        self.assertEqual(open(out).read(), '{"runs": [')

    def test_sandpile_gathers(self):
        # cluster.py gather on the sandpile table (the sweep's gather with the commit)
        runs = os.path.join(self.dir, 'sub')
        os.makedirs(os.path.join(runs, 'work', 'results', 'sandpile'))
        files.write_json(os.path.join(runs, cluster.SUBMISSION), dict(table='t', script='/x/scripts/sandpile.py', commit='c0ffee', jobs=[]))
        files.write_json(os.path.join(runs, 'work', 'results', 'sandpile', 'sandpile_C_mu0.3_n300.json'),
                         dict(model='C', params=dict(mu_r=0.3, n_discs=300, t_flow=4.0), wall_time=1.0,
                              measured=dict(final_height=0.1, angle_deg=25.0, height_drift=0.0, kinetic=0.0)))
        dst = os.path.join(self.dir, 'sweep.json')
        self.assertEqual(cluster.gather(runs, dst), [dst])
        d = json.load(open(dst))
        self.assertEqual((d['commit'], len(d['rows']), d['rows'][0]['angle_deg']), ('c0ffee', 1, 25.0))
        # the same job measured again: the record keeps its row unless asked to replace it
        files.write_json(os.path.join(runs, 'work', 'results', 'sandpile', 'sandpile_C_mu0.3_n300.json'),
                         dict(model='C', params=dict(mu_r=0.3, n_discs=300, t_flow=4.0), wall_time=2.0,
                              measured=dict(final_height=0.1, angle_deg=26.0, height_drift=0.0, kinetic=0.0)))
        cluster.gather(runs, dst)
        self.assertEqual([r['angle_deg'] for r in json.load(open(dst))['rows']], [25.0])
        p = subprocess.run([PY, os.path.join(ROOT, 'scripts', 'gather.py'), 'sweep', os.path.join(runs, 'work', 'results', 'sandpile'), dst, 'c0ffee',
                            '--replace'], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual([r['angle_deg'] for r in json.load(open(dst))['rows']], [26.0])
        # the full-size piles: a committed record that differs is kept
        files.write_json(os.path.join(runs, cluster.SUBMISSION), dict(table='t', script='/x/scripts/sandpile_full.py', commit='c0ffee', jobs=[]))
        files.write_json(os.path.join(runs, 'jobs', 'C-seed1-n40-t1', 'record.json'), dict(model='C', spec=dict(seed=1), t=[1.0]))
        rec_dir = os.path.join(self.dir, 'sandpile_full')
        files.write_json(os.path.join(rec_dir, 'C-seed1-n40-t1.json'), dict(model='C', spec=dict(seed=1), t=[2.0]))
        self.assertEqual(cluster.gather(runs, rec_dir), [])
        self.assertEqual(json.load(open(os.path.join(rec_dir, 'C-seed1-n40-t1.json')))['t'], [2.0])

    def test_a_calibration_reuses_only_runs_of_its_whole_spec(self):
        # a record's run or a finished job whose spec differs in a field the job name does not
        # carry (here mu_s) is not the job the search asks for
        from dataclasses import asdict
        from yade_rolling import specs

        def run(mu, angle, **over):
            spec = dict(asdict(specs.ReposeSpec(mu_r=mu)), **over)
            return dict(kind='repose', model='C', family='linear', job=jobs.repose('C', 'linear', mu, 2000, 1), spec=spec, angle_deg=angle, rows=[])
        recs = os.path.join(self.dir, 'repose.json')
        cmd = [PY, os.path.join(ROOT, 'scripts', 'calibrate.py'), '--model=C', '--observable=repose', '--target=25', '--sigma=0.5', '--seeds=1',
               '--dry', '--records=' + recs, '--runs=' + self.runs, '--out=' + os.path.join(self.dir, 'out.json')]
        files.write_json(recs, dict(command='c', commit='0', date='d', runs=[run(0.1, 20.0), run(0.3, 30.0, mu_s=0.5)]))
        p = subprocess.run(cmd, capture_output=True, text=True)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn('1 found', p.stderr)   # the mu_s = 0.5 run is another material
        files.write_json(recs, dict(command='c', commit='0', date='d', runs=[run(0.1, 20.0), run(0.3, 30.0)]))
        p = subprocess.run(cmd, capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertAlmostEqual(json.load(open(os.path.join(self.dir, 'out.json')))['mu_r'], 0.2, places=6)
        # a finished job under --runs made for another spec: refused, naming the field (the records hold
        # seed 2 only, so that seed 1's points are looked for under --runs)
        seed2 = [dict(r, job=r['job'].replace('seed1', 'seed2'), spec=dict(r['spec'], seed=2)) for r in (run(0.1, 20.0), run(0.3, 30.0))]
        files.write_json(recs, dict(command='c', commit='0', date='d', runs=seed2))
        files.write_json(os.path.join(self.runs, 'jobs', jobs.repose('C', 'linear', 0.1, 2000, 1), 'record.json'), run(0.1, 21.0, density=1000.0))
        p = subprocess.run(cmd, capture_output=True, text=True)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn('was made for another job than this search asks for: it differs in spec.density (1000.0 stored, 2500.0 asked for)', p.stderr)

    def test_names_never_collide(self):
        self.assertNotEqual(jobs.triaxial('C', 0.1234561, 2000, 0.3, 1), jobs.triaxial('C', 0.1234564, 2000, 0.3, 1))
        self.assertNotEqual(jobs.repose('C', 'linear', 0.1234561, 2000, 1), jobs.repose('C', 'linear', 0.1234564, 2000, 1))
        # the names of the runs made so far are unchanged
        self.assertEqual(jobs.triaxial('C', 0.1, 2000, 0.3, 1), 'C-mu0.1-n2000-e0.3-seed1')
        self.assertEqual(jobs.repose('A', 'hertz', 0.0, 2000, 2), 'A-hertz-mu0-n2000-seed2')
        self.assertEqual(jobs.sandpile_full('C', 1, 3000, 50.0, 0.1), 'C-seed1-n3000-t50')
        self.assertNotEqual(jobs.sandpile_full('C', 1, 3000, 50.0, 0.05), jobs.sandpile_full('C', 1, 3000, 50.0, 0.1))
        for x in (0.39630000000000004, 1e-7, 123456789.0, 0.1 + 0.2):
            self.assertEqual(float(jobs.number(x)), x)


class Scripts(unittest.TestCase):
    """The shell scripts signal, delete and install only what is theirs."""

    def setUp(self):
        self.dir = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, self.dir, True)

    def sleeper(self, env=None):
        p = subprocess.Popen(['sleep', '300'], env=dict(os.environ, **(env or {})))
        self.addCleanup(lambda: (p.poll() is None and p.kill(), p.wait()))
        return p

    def test_stop_signals_only_its_own_processes(self):
        d = os.path.join(self.dir, 'slurm')
        os.makedirs(d)
        foreign = self.sleeper()
        with open('/proc/%d/stat' % foreign.pid) as f:
            start = f.read().rsplit(')', 1)[1].split()[19]
        # a stale pid file: the pid now belongs to another process (another start time, another name),
        # and an old-format line naming a live pid alone
        with open(os.path.join(d, 'pids'), 'w') as f:
            f.write('%d %d munged\n%d %s slurmd\n%d\n' % (foreign.pid, int(start) + 1, foreign.pid, start, foreign.pid))
        # a job process of this cluster (started by its slurmd: its SLURM_CONF and a job id), and the
        # stop called with a relative DIR
        job = self.sleeper(dict(SLURM_CONF=os.path.join(d, 'slurm.conf'), SLURM_JOB_ID='1'))
        p = subprocess.run(['bash', os.path.join(ROOT, 'tests', 'slurm', 'slurm_local.sh'), 'stop', 'slurm'], cwd=self.dir, capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        time.sleep(0.2)
        self.assertIsNone(foreign.poll())          # untouched
        self.assertIsNotNone(job.wait(timeout=5))  # this cluster's job process: ended
        self.assertEqual(p.stderr.count('not signalled'), 3)

    def test_cluster_check_empties_only_its_own_directory(self):
        w = os.path.join(self.dir, 'mine')
        os.makedirs(w)
        with open(os.path.join(w, 'thesis.tex'), 'w') as f:
            f.write('years')
        p = subprocess.run(['bash', os.path.join(ROOT, 'tests', 'slurm', 'cluster_check.sh'), w], env=dict(os.environ, YADE_EXE='/bin/false'),
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 2)
        self.assertIn('was not made by this check', p.stderr)
        self.assertEqual(open(os.path.join(w, 'thesis.tex')).read(), 'years')

    def test_setup_refuses_a_yade_without_its_libraries(self):
        src, build, prefix = (os.path.join(self.dir, x) for x in ('src', 'build', 'prefix'))
        os.makedirs(os.path.join(src, 'core'))
        os.makedirs(build)
        open(os.path.join(build, 'CMakeCache.txt'), 'w').close()
        os.makedirs(os.path.join(prefix, 'bin'))
        exe = os.path.join(prefix, 'bin', 'yade')
        with open(exe, 'w') as f:
            f.write('#!/bin/sh\n')
        os.chmod(exe, 0o755)
        p = subprocess.run(['bash', os.path.join(ROOT, 'scripts', 'setup_yade.sh')], cwd=self.dir, capture_output=True, text=True,
                           env=dict(os.environ, YADE_SOURCE_DIR=src, YADE_BUILD_DIR=build, YADE_PREFIX=prefix, YADE_ROLLING_SKIP_APT='1',
                                    YADE_ROLLING_CACHE=os.path.join(self.dir, 'cache')))
        self.assertNotEqual(p.returncode, 0)
        self.assertIn('no libpkg_dem.so under', p.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir, 'cache', 'external-yade-env.sh')))

    def table_holding(self, lock):
        # (one process holding the shared lock, as run.sh's bash does for a table; killed, it is released)
        p = subprocess.Popen([PY, '-c', 'import fcntl, os, time\nfd = os.open(%r, os.O_CREAT | os.O_WRONLY)\n'
                              'fcntl.flock(fd, fcntl.LOCK_SH)\nprint("held", flush=True)\ntime.sleep(300)' % lock], stdout=subprocess.PIPE, text=True)
        self.addCleanup(lambda: (p.poll() is None and p.kill(), p.wait()))
        self.assertEqual(p.stdout.readline().strip(), 'held')
        return p

    def test_install_is_refused_under_a_running_table(self):
        stage, live = os.path.join(self.dir, 'stage'), os.path.join(self.dir, 'live')
        for d in (stage, live):
            os.makedirs(os.path.join(d, 'py', 'yade_rolling'))
        for d, text in ((stage, 'new'), (live, 'old')):
            with open(os.path.join(d, 'libyade_rolling.so'), 'w') as f:
                f.write(text)
        install = ['bash', os.path.join(ROOT, 'scripts', 'install_module.sh'), stage, live, 'abc1234']
        lock = os.path.join(live, '.yade_rolling.tables.lock')
        # a table running: it holds the shared lock (scripts/run.sh hold_installed_module)
        table = self.table_holding(lock)
        p = subprocess.run(install, capture_output=True, text=True)
        self.assertEqual(p.returncode, 3, p.stderr)
        self.assertIn('a table is running on the installed module', p.stderr)
        self.assertEqual(open(os.path.join(live, 'libyade_rolling.so')).read(), 'old')
        table.kill()
        table.wait()
        p = subprocess.run(install, capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(open(os.path.join(live, 'libyade_rolling.so')).read(), 'new')
        self.assertEqual(json.load(open(os.path.join(live, 'py', 'yade_rolling', 'installed.json')))['commit'], 'abc1234')
        # the same build again under a running table: nothing to change, nothing refused
        table = self.table_holding(lock)
        self.assertEqual(subprocess.run(install, capture_output=True).returncode, 0)

    def test_what_a_build_no_longer_has_is_removed_from_the_installed_module(self):
        stage, live = os.path.join(self.dir, 'stage'), os.path.join(self.dir, 'live')
        for d in (stage, live):
            os.makedirs(os.path.join(d, 'py', 'yade_rolling'))
            with open(os.path.join(d, 'libyade_rolling.so'), 'w') as f:
                f.write('same')
        plugin = os.path.join(live, 'libyade_rolling_bench.so')
        with open(plugin, 'w') as f:
            f.write('built against an older module')
        for d in (stage, live):   # (a module the package still has, and one it no longer has)
            with open(os.path.join(d, 'py', 'yade_rolling', 'kept.py'), 'w') as f:
                f.write('same')
        moved = os.path.join(live, 'py', 'yade_rolling', 'moved.py')
        with open(moved, 'w') as f:
            f.write('a module moved into a package since')
        install = ['bash', os.path.join(ROOT, 'scripts', 'install_module.sh'), stage, live, 'abc1234']
        p = subprocess.run(install, capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertFalse(os.path.exists(plugin))
        self.assertFalse(os.path.exists(moved))
        self.assertTrue(os.path.exists(os.path.join(live, 'py', 'yade_rolling', 'kept.py')))
        self.assertIn('0 file(s) installed', p.stderr)
        self.assertIn('2 removed', p.stderr)
        # a build with it installs it
        with open(os.path.join(stage, 'libyade_rolling_bench.so'), 'w') as f:
            f.write('new')
        self.assertEqual(subprocess.run(install, capture_output=True).returncode, 0)
        self.assertEqual(open(plugin).read(), 'new')

    def test_no_kill_by_name_or_pattern(self):
        # the project's scripts and tests signal processes by pid only
        bad = []
        for top in ('scripts', 'bench', 'tests', '.ci'):
            for dirpath, _, names in os.walk(os.path.join(ROOT, top)):
                for n in names:
                    if n.endswith(('.sh', '.py')) or n == 'run':
                        text = open(os.path.join(dirpath, n), errors='replace').read()
                        for word in ('pkill', 'killall'):
                            if word + ' ' in text and n != os.path.basename(__file__):
                                bad.append('%s: %s' % (os.path.relpath(os.path.join(dirpath, n), ROOT), word))
        self.assertEqual(bad, [])


if __name__ == '__main__':
    unittest.main()
