"""The gathering of a table's finished jobs into the record the report reads, one function per table
(scripts/gather.py is their command line; scripts/run.sh and cluster.gather call them). Every
gather keeps the runs the record has (jobs.write_gathered). No YADE import."""
import glob
import os

from yade_rolling import files, jobs, provenance
from yade_rolling.strength import summary

TRIAXIAL_COMMAND = ('bash scripts/run.sh triaxial (yade-batch scripts/triaxial.table, scripts/triaxial_seeds.table for further seeds and '
                    'scripts/triaxial_hertz.table for the Hertz family, with scripts/triaxial.py), with the points of scripts/calibrate.py '
                    '--observable=phi_cs (gathered from its --runs)')
REPOSE_COMMAND = ('bash scripts/run.sh repose (yade-batch scripts/repose.table scripts/repose.py), with the points of scripts/calibrate.py '
                  '--observable=repose (gathered from its --runs)')
SWEEP_COMMAND = 'bash scripts/run.sh sweep (yade-batch scripts/sandpile_mu_r.table scripts/sandpile.py)'


def triaxial(src, dst, commit, replace=False):
    """The triaxial jobs under src into dst: each series thinned to about 150 samples, the derived
    angles recomputed from the full series by this code's strength.summary."""
    runs = []
    for job, d in jobs.finished(src, 'triaxial'):
        rows = d.pop('rows')
        d.update(summary(rows), rows=jobs.thinned(rows, 150), job=job)
        d['family'] = jobs.family(d)
        runs.append(d)
    return jobs.write_gathered(dst, TRIAXIAL_COMMAND, commit, runs, replace=replace,
                               order=lambda r: (jobs.family(r), r['model'], r['spec']['mu_r'], r['spec'].get('seed', 1)))


def repose(src, dst, commit, replace=False):
    """The repose jobs under src into dst: each energy series thinned, the heap's profile kept whole
    (the angle can be refitted from the record)."""
    runs = [dict(d, rows=jobs.thinned(d['rows'], 60), job=job) for job, d in jobs.finished(src, 'repose')]
    return jobs.write_gathered(dst, REPOSE_COMMAND, commit, runs, replace=replace,
                               order=lambda r: (r['family'], r['model'], r['spec']['mu_r'], r['spec']['seed']))


def sweep(src, dst, commit, replace=False):
    """The reduced sandpiles of the mu_r sweep (scripts/sandpile.py's result files in src) into dst,
    each job (model, mu_r, discs, flow time) one row; the record keeps every row it has, a changed one
    replaced only with replace (jobs.merged). Returns the number of rows."""
    rows = []
    for path in sorted(glob.glob(os.path.join(src, 'sandpile_*_mu*_n*.json'))):
        d = files.read_json(path, 'job result')
        if d is None:
            continue
        rows.append(dict(model=d['model'], mu_r=d['params']['mu_r'], discs=d['params']['n_discs'], t_flow=d['params']['t_flow'],
                         height=d['measured']['final_height'], angle_deg=d['measured']['angle_deg'],
                         angle_alpha_deg=d['measured'].get('angle_alpha_deg'), packing_fraction_core=d['measured'].get('packing_fraction_core'),
                         height_drift=d['measured']['height_drift'], kinetic=d['measured']['kinetic'], wall_time=d['wall_time']))
    kept = []
    if os.path.exists(dst):
        have = files.read_json(dst, 'record')
        if have is None or not isinstance(have.get('rows'), list):
            raise ValueError('%s exists but is not a sweep record: not overwritten (move it away first)' % dst)
        rows, _, _, kept = jobs.merged(have['rows'], rows, replace, key=lambda r: (r['model'], r['mu_r'], r['discs'], r['t_flow']))
    rows.sort(key=lambda r: (r['model'], r['mu_r'], r['discs'], r['t_flow']))
    files.write_json(dst, provenance.stamp(SWEEP_COMMAND, commit, rows=rows),
                     indent=1)
    for job in kept:
        files.warn('%s: job %s differs from the recorded row; the record keeps its row (--replace takes the new one)' % (dst, job))
    print('%d jobs in %s' % (len(rows), dst))
    return len(rows)


def sandpile_full(src, dst_dir):
    """The full-size sandpiles under src, one record per job in dst_dir (jobs.copy_records)."""
    return jobs.copy_records(src, dst_dir, 'sandpile-full')
