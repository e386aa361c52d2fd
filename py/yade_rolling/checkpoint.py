"""Checkpoints of long runs (the full-size sandpile, the triaxial record): the scene saved by O.save
beside a JSON sidecar holding the run's recorded series and the scene file's SHA-256. The sidecar is
written last, so a checkpoint exists only once both files are complete; resuming takes the newest
checkpoint whose file is complete and loads, else the one before. A job's directory is locked while
a process runs it, so that a second batch over the same table cannot run the same job beside it."""
import fcntl
import glob
import hashlib
import json
import os
import time

import yade

O = yade.Omega()


def sha256(path):
    h = hashlib.sha256()
    with open(path, 'rb') as f:
        for chunk in iter(lambda: f.read(1 << 20), b''):
            h.update(chunk)
    return h.hexdigest()


def checkpoints(workdir):
    """Sidecars of the checkpoints in workdir, newest first."""
    def it(p):
        try:
            return int(os.path.basename(p)[len('ckpt-'):-len('.json')])
        except ValueError:
            return -1
    return sorted(glob.glob(os.path.join(workdir, 'ckpt-*.json')), key=it, reverse=True)


def resume(workdir, log):
    """Load the newest usable checkpoint; returns its sidecar dict, or None (nothing usable)."""
    for side in checkpoints(workdir):
        try:
            with open(side) as f:
                meta = json.load(f)
            scene = os.path.join(workdir, meta['scene_file'])
            if sha256(scene) != meta['scene_sha256']:
                raise ValueError('checksum mismatch (partial or corrupted file)')
            O.load(scene)
            if O.iter != meta['iter']:
                raise ValueError('scene is at step %d, sidecar says %d' % (O.iter, meta['iter']))
            log('resumed from %s (t = %.9f s)' % (os.path.basename(scene), O.time))
            return meta
        except Exception as e:   # any unusable checkpoint: say so and try the one before
            log('checkpoint %s unusable: %s; trying the previous one' % (os.path.basename(side), e))
    return None


def save(workdir, meta, keep=2):
    """Checkpoint the current scene with `meta` (the run's series) as its sidecar, keeping the newest `keep`."""
    name = 'ckpt-%d' % O.iter
    tmp = os.path.join(workdir, name + '.tmp.yade.gz')
    O.save(tmp)
    os.replace(tmp, os.path.join(workdir, name + '.yade.gz'))
    meta = dict(meta, iter=O.iter, time=O.time, scene_file=name + '.yade.gz',
                scene_sha256=sha256(os.path.join(workdir, name + '.yade.gz')))
    tmp = os.path.join(workdir, name + '.json.tmp')
    with open(tmp, 'w') as f:
        json.dump(meta, f)
    os.replace(tmp, os.path.join(workdir, name + '.json'))   # the sidecar commits the checkpoint
    for old in checkpoints(workdir)[keep:]:
        for p in (old, old[:-len('.json')] + '.yade.gz'):
            if os.path.exists(p):
                os.remove(p)


_HELD = {}   # job directories this process holds: real path -> open lock file


def hold(workdir):
    """Lock workdir for this process (released when it ends, however it ends); RuntimeError when
    another running process holds it: two processes on one job would overwrite each other's
    checkpoints."""
    key = os.path.realpath(workdir)
    if key in _HELD:
        return
    fd = os.open(os.path.join(workdir, 'lock'), os.O_CREAT | os.O_RDWR, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(fd)
        raise RuntimeError('%s is in use by another running job (two batches over one table?): not started' % workdir)
    _HELD[key] = fd


def finished_or_resume(workdir, log):
    """(record, None) when workdir holds the run's finished record.json, else (None, sidecar of the
    checkpoint resumed from, or None when there is none: start anew). Holds workdir (hold())."""
    os.makedirs(workdir, exist_ok=True)
    hold(workdir)
    path = os.path.join(workdir, 'record.json')
    if os.path.exists(path):
        log('finished already: %s' % path)
        with open(path) as f:
            return json.load(f), None
    return None, resume(workdir, log)


def job_logger(kind, label, progress=True):
    """log(msg): a job's progress line, '[kind label HH:MM:SS] msg' (nothing when not progress)."""
    def log(msg):
        if progress:
            print('[%s %s %s] %s' % (kind, label, time.strftime('%H:%M:%S'), msg), flush=True)
    return log


def open_job(workdir, log):
    """finished_or_resume(workdir, log) for a checkpointed job, (None, None) for a run without a
    workdir (nothing saved: start anew)."""
    return finished_or_resume(workdir, log) if workdir else (None, None)


def write_record(workdir, record):
    """workdir/record.json, written whole or not at all."""
    path = os.path.join(workdir, 'record.json')
    with open(path + '.tmp', 'w') as f:
        json.dump(record, f)
    os.replace(path + '.tmp', path)
    return path

