"""Checkpoints of long runs (the full-size sandpile, the triaxial and repose records): the scene saved
by O.save beside a JSON sidecar holding the run's recorded series and the scene file's SHA-256. Every
file is written whole (yade_rolling.files: write, fsync, rename) and the sidecar last, so a checkpoint
exists only once both files are complete; resuming takes the newest checkpoint whose file is complete,
loads, and was made for the same job (model and spec), setting aside (never deleting) those that are
not. A job's directory is locked while a process runs it (a lock file that holds across a cluster's
nodes), so that a second batch or a second submission cannot run the same job beside it."""
import glob
import hashlib
import os
import socket
import time

import yade

from yade_rolling import files, jobs, provenance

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


def _refuse_other_job(workdir, what, have, want):
    diff = jobs.mismatch(have, want)
    if diff:
        raise RuntimeError('%s in %s was made for another job: it differs in %s. The job name does not tell the two apart; '
                           'use another runs directory (YADE_ROLLING_RUNS) or move that directory away.' % (what, workdir, '; '.join(diff)))


def _set_aside(side, reason, log):
    for p in (side, side[:-len('.json')] + '.yade.gz'):
        moved = files.set_aside(p, 'unusable')
        if moved:
            log('set aside %s -> %s (%s)' % (os.path.basename(p), os.path.relpath(moved, os.path.dirname(side)), reason))


def resume(workdir, log, want=None):
    """Load the newest usable checkpoint; returns its sidecar dict, or None (nothing usable). The
    unusable ones are set aside (files.set_aside), so that the run's own later saves are the newest;
    a checkpoint of another job (want: kind, model, spec) raises RuntimeError, touching nothing."""
    for side in checkpoints(workdir):
        meta = files.read_json(side, 'checkpoint sidecar')
        if meta is not None and want is not None:
            _refuse_other_job(workdir, 'the checkpoint %s' % os.path.basename(side), meta, want)
        try:
            if meta is None:
                raise ValueError('its sidecar is unreadable')
            scene = os.path.join(workdir, meta['scene_file'])
            if sha256(scene) != meta['scene_sha256']:
                raise ValueError('checksum mismatch (partial or corrupted file)')
            O.load(scene)
            if O.iter != meta['iter']:
                raise ValueError('scene is at step %d, sidecar says %d' % (O.iter, meta['iter']))
            log('resumed from %s (t = %.9f s)' % (os.path.basename(scene), O.time))
            return meta
        except Exception as e:   # any unusable checkpoint: say so, set it aside and try the one before
            log('checkpoint %s unusable: %s; trying the previous one' % (os.path.basename(side), e))
            _set_aside(side, str(e), log)
    return None


def save(workdir, meta, keep=2):
    """Checkpoint the current scene with `meta` (the run's series) as its sidecar, keeping the newest
    `keep` (the one just written always among them)."""
    name = 'ckpt-%d' % O.iter
    scene = os.path.join(workdir, name + '.yade.gz')
    tmp = '%s.tmp-%s-%d.yade.gz' % (os.path.join(workdir, name), socket.gethostname(), os.getpid())
    O.save(tmp)
    files.fault_point('save:scene-written')
    files.commit_file(tmp, scene)
    files.fault_point('save:scene-renamed')
    meta = dict(meta, iter=O.iter, time=O.time, scene_file=name + '.yade.gz', scene_sha256=sha256(scene))
    side = files.write_json(os.path.join(workdir, name + '.json'), meta)   # the sidecar commits the checkpoint
    files.fault_point('save:sidecar-written')
    # the older ones by step: resume() has set aside any newer than the step it resumed from
    older = [p for p in checkpoints(workdir) if os.path.abspath(p) != side]
    for old in older[max(0, keep - 1):]:
        for p in (old, old[:-len('.json')] + '.yade.gz'):
            if os.path.exists(p):
                os.remove(p)
    _clear_debris(workdir, side)


def _clear_debris(workdir, side):
    """What a kill inside save() leaves: a scene without its sidecar (older than the one just saved),
    and partial files of this host's processes that are gone."""
    host = socket.gethostname()
    it = int(os.path.basename(side)[len('ckpt-'):-len('.json')])
    for p in glob.glob(os.path.join(workdir, 'ckpt-*')):
        base = os.path.basename(p)
        if '.tmp-%s-' % host in base:
            try:
                pid = int(base.split('.tmp-%s-' % host, 1)[1].split('.')[0])
            except ValueError:
                continue
            if pid != os.getpid() and files.process_start_time(pid) is None:
                os.remove(p)
        elif base.endswith('.yade.gz') and not os.path.exists(p[:-len('.yade.gz')] + '.json'):
            try:
                if int(base[len('ckpt-'):-len('.yade.gz')]) < it:
                    os.remove(p)
            except ValueError:
                pass


def start_segment(meta):
    """Note in meta['provenance']['segments'] the code, host and date of the part of the run starting now."""
    prov = meta.setdefault('provenance', {})
    prov.setdefault('segments', []).append(dict(commit=provenance.installed_commit(), commit_env=prov.get('commit'), host=socket.gethostname(),
                                                from_iter=O.iter, from_time=O.time,
                                                date=provenance.utc_now()))


def hold(workdir):
    """Lock workdir for this process (files.acquire: a lock file naming its holder, taken over once
    its holder is gone, however it ended); RuntimeError when another running process holds it: two
    processes on one job would overwrite each other's checkpoints."""
    try:
        files.acquire(os.path.join(workdir, 'lock'))
    except RuntimeError as e:
        raise RuntimeError('%s is in use by another running job (two batches over one table?): not started (%s)' % (workdir, e))


def finished_or_resume(workdir, log, want=None):
    """(record, None) when workdir holds the run's finished record.json, else (None, sidecar of the
    checkpoint resumed from, or None when there is none: start anew). Holds workdir (hold()). want
    (kind, model, spec): a record or checkpoint of another job raises RuntimeError; an unreadable
    record is set aside (the job runs again)."""
    os.makedirs(workdir, exist_ok=True)
    hold(workdir)
    path = os.path.join(workdir, 'record.json')
    if os.path.exists(path):
        rec = files.read_json(path, 'record')
        if rec is None:
            moved = files.set_aside(path, 'unreadable')
            log('record %s unreadable: set aside as %s; the job runs again' % (path, moved))
        else:
            if want is not None:
                _refuse_other_job(workdir, 'the record', rec, want)
            log('finished already: %s' % path)
            return rec, None
    return None, resume(workdir, log, want)


def job_logger(kind, label, progress=True):
    """log(msg): a job's progress line, '[kind label HH:MM:SS] msg' (nothing when not progress)."""
    def log(msg):
        if progress:
            print('[%s %s %s] %s' % (kind, label, time.strftime('%H:%M:%S'), msg), flush=True)
    return log


def open_job(workdir, log, want=None):
    """finished_or_resume(workdir, log, want) for a checkpointed job, (None, None) for a run without a
    workdir (nothing saved: start anew)."""
    return finished_or_resume(workdir, log, want) if workdir else (None, None)


def write_record(workdir, record):
    """workdir/record.json, written whole or not at all (and durable once this returns)."""
    return files.write_json(os.path.join(workdir, 'record.json'), record)
