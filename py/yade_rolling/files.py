"""Files of the studies that must survive a kill at any point and a shared cluster filesystem: whole
writes (write, fsync, rename, fsync the directory), reads that call an unreadable file what it is,
setting aside instead of deleting, and an exclusive lock that holds across the nodes of a cluster.
No YADE import: the login node's plain Python and the gathers use it too."""
import datetime
import json
import os
import socket
import subprocess
import sys
import time


_PASSED = {}


def fault_point(name):
    """Fault injection for the fault tests: with YADE_ROLLING_FAULT=name:n in the environment, this
    process kills itself (SIGKILL, as the OOM killer or a pre-empting scheduler would) the n-th time
    it passes the point `name`. Otherwise nothing (one dictionary look-up)."""
    spec = os.environ.get('YADE_ROLLING_FAULT')
    if not spec:
        return
    point, _, n = spec.rpartition(':')
    if point != name:
        return
    _PASSED[name] = _PASSED.get(name, 0) + 1
    if _PASSED[name] >= int(n or 1):
        import signal
        os.kill(os.getpid(), signal.SIGKILL)


def utc_now():
    """The date and time now, UTC, to the second: '2026-12-25T15:30:00Z' (records, run segments,
    submissions and locks; yade_rolling.provenance re-exports it)."""
    return datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%dT%H:%M:%SZ')


def warn(msg):
    print('[yade-rolling] warning: %s' % msg, file=sys.stderr, flush=True)


def _fsync_dir(d):
    try:
        fd = os.open(d or '.', os.O_RDONLY | os.O_DIRECTORY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass   # (some filesystems refuse fsync on a directory; the rename is still atomic)
    finally:
        os.close(fd)


def write_bytes(path, data):
    """path holds `data` whole or keeps what it held: a crash leaves the old file or the new, never a part."""
    path = os.path.abspath(path)
    d = os.path.dirname(path)
    os.makedirs(d, exist_ok=True)
    tmp = '%s.tmp-%s-%d' % (path, socket.gethostname(), os.getpid())
    with open(tmp, 'wb') as f:
        f.write(data[:len(data) // 2])
        fault_point('write:half')
        f.write(data[len(data) // 2:])
        f.flush()
        os.fsync(f.fileno())
    fault_point('write:before-rename')
    os.replace(tmp, path)
    _fsync_dir(d)
    return path


def write_text(path, text):
    return write_bytes(path, text.encode())


def write_json(path, obj, indent=None):
    return write_text(path, json.dumps(obj, indent=indent))


def commit_file(tmp, path):
    """A file written elsewhere (O.save's) made durable and put in place at once."""
    with open(tmp, 'rb+') as f:
        os.fsync(f.fileno())
    os.replace(tmp, path)
    _fsync_dir(os.path.dirname(os.path.abspath(path)))


def read_json(path, what='file'):
    """The JSON at path, or None (with a warning naming the file) when it is missing its end, empty,
    or not the JSON object expected; a missing file is None without a warning."""
    try:
        with open(path) as f:
            d = json.load(f)
    except FileNotFoundError:
        return None
    except (OSError, ValueError) as e:
        warn('%s %s is unreadable (%s): taken as absent' % (what, path, e))
        return None
    if not isinstance(d, dict):
        warn('%s %s holds a %s, not a JSON object: taken as absent' % (what, path, type(d).__name__))
        return None
    return d


def set_aside(path, reason):
    """Move path out of the way (into set-aside/ beside it, with the time and reason in its name),
    never deleting it: it may be the evidence of what went wrong. Returns the new path."""
    if not os.path.lexists(path):
        return None
    d = os.path.join(os.path.dirname(os.path.abspath(path)), 'set-aside')
    os.makedirs(d, exist_ok=True)
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime('%Y%m%dT%H%M%S.%f')
    dst = os.path.join(d, '%s.%s.%s' % (os.path.basename(path), stamp, reason.replace('/', '_').replace(' ', '-')[:40]))
    os.replace(path, dst)
    return dst


# ---- the lock ----------------------------------------------------------------------------------
# An exclusive create (O_CREAT|O_EXCL) is atomic on NFS (v3 and later), Lustre, BeeGFS, GPFS and
# CephFS, where flock is node-local or absent. The file says who holds it; whether the holder still
# runs is decided on its own host from the pid and the pid's start time (a reused pid is not the
# holder), and from another host by the scheduler (the holder's SLURM job still running), never guessed.

def process_start_time(pid):
    """The start time of process pid in clock ticks since boot (field 22 of /proc/pid/stat), None if gone."""
    try:
        with open('/proc/%d/stat' % pid) as f:
            return int(f.read().rsplit(')', 1)[1].split()[19])
    except (OSError, ValueError, IndexError):
        return None


def holder():
    """This process, as a lock file describes its holder."""
    job = os.environ.get('SLURM_JOB_ID')
    return dict(host=socket.gethostname(), pid=os.getpid(), start=process_start_time(os.getpid()), slurm_job=job,
                date=utc_now())


def _slurm_running(job):
    """True/False: whether SLURM says job is still running or about to; None when it cannot tell."""
    try:
        out = subprocess.run(['squeue', '-h', '-j', str(job), '-o', '%T'], capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return None
    if out.returncode != 0:
        # an unknown job id is an error of squeue's: the job is long gone
        return False if 'Invalid job id' in out.stderr else None
    states = set(out.stdout.split())
    return bool(states & {'RUNNING', 'COMPLETING', 'CONFIGURING', 'SUSPENDED', 'STOPPED', 'SIGNALING', 'RESIZING'})


def held_by_other(info):
    """None when the lock described by info is stale (its holder is not running), else why it is held."""
    me = holder()
    if info.get('slurm_job') and info['slurm_job'] == me['slurm_job'] and info.get('pid') != me['pid']:
        return None   # an earlier run of this very SLURM task (killed, then requeued)
    if info.get('host') == me['host']:
        if info.get('pid') == me['pid'] and info.get('start') == me['start']:
            return None   # this process
        start = process_start_time(int(info.get('pid', -1)))
        if start is None or (info.get('start') is not None and start != info['start']):
            return None
        return 'process %s on this host (%s)' % (info['pid'], info['host'])
    if info.get('slurm_job'):
        running = _slurm_running(info['slurm_job'])
        if running is False:
            return None
        return 'SLURM job %s on %s (%s)' % (info['slurm_job'], info.get('host'), 'running' if running else 'its state unknown to squeue here')
    return 'process %s on host %s, not a SLURM job: this host cannot tell whether it still runs' % (info.get('pid'), info.get('host'))


def acquire(path, wait=0.0):
    """Take the lock file at path for this process, or raise RuntimeError naming its holder (after
    waiting up to `wait` seconds). A stale lock (holder gone) is taken over. The lock stays until
    release(path) or a later taker finds its holder gone: a killed process needs no clean-up."""
    deadline = time.time() + wait
    me = holder()
    while True:
        try:
            fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            pass
        else:
            try:
                os.write(fd, json.dumps(me).encode())
                os.fsync(fd)
            finally:
                os.close(fd)
            return
        try:
            with open(path) as f:
                raw = f.read()
        except FileNotFoundError:
            continue   # released meanwhile
        try:
            info = json.loads(raw)
            why = held_by_other(info) if isinstance(info, dict) else None
        except ValueError:
            # a holder between its create and its write, or killed between them: a moment's grace
            try:
                age = time.time() - os.path.getmtime(path)
            except OSError:
                continue
            why = None if age > 30 else 'a process writing it just now'
        if why is None:
            # stale: moved aside under a name of our own, then checked to be the file judged stale
            # (another taker may have put a fresh lock there meanwhile: that one goes back)
            mine = '%s.stale-%s-%d' % (path, me['host'], me['pid'])
            try:
                os.replace(path, mine)
            except FileNotFoundError:
                continue
            try:
                with open(mine) as f:
                    moved = f.read()
            except OSError:
                moved = raw
            if moved != raw:
                try:
                    os.link(mine, path)
                except FileExistsError:
                    pass
            os.remove(mine)
            continue
        if time.time() >= deadline:
            raise RuntimeError('%s is held by %s' % (path, why))
        time.sleep(0.2)


def release(path):
    """Give up the lock at path if this process holds it."""
    try:
        with open(path) as f:
            info = json.load(f)
    except (OSError, ValueError):
        return
    me = holder()
    if info.get('host') == me['host'] and info.get('pid') == me['pid']:
        os.remove(path)


class Locked:
    """with Locked(path, wait): ... holds the lock file for the block."""
    def __init__(self, path, wait=0.0):
        self.path, self.wait = path, wait

    def __enter__(self):
        acquire(self.path, self.wait)
        return self

    def __exit__(self, *exc):
        release(self.path)
