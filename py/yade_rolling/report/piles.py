"""The report's sandpile tables and figures: the full-size piles' records and the reduced pile over mu_r."""
import json
import math
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

from .. import sandpile  # noqa: E402
from .common import COLORS, _fmt, _save, figure_md  # noqa: E402

# ---------------------------------------------------------------------------------------------
# the full-size sandpile: read from its committed record (records/sandpile_full/*.json), never re-run

def load_sandpile_records(folder):
    """Finished full-size sandpile records (scripts/sandpile_full.py), as {job name: record}."""
    import glob
    out = {}
    for path in sorted(glob.glob(os.path.join(folder, '*.json'))):
        with open(path) as f:
            out[os.path.basename(path)[:-len('.json')]] = json.load(f)
    return out


def _height_at(rec, t):
    """Pile height of a record at time t [s] (linear interpolation), None outside its span."""
    ts, hs = rec['t'], rec['height']
    if not ts or t < ts[0] or t > ts[-1]:
        return None
    for i in range(1, len(ts)):
        if ts[i] >= t:
            f = (t - ts[i - 1]) / (ts[i] - ts[i - 1]) if ts[i] > ts[i - 1] else 0.0
            return hs[i - 1] + f * (hs[i] - hs[i - 1])
    return hs[-1]


def _record_geometry(rec):
    """Alpha-shape angle of repose and core packing fraction of a record's final pile (the discs below
    the channel's exit), measured from its final positions with CGAL."""
    from .. import pile_geometry
    try:
        exit_z = max(0.6 * math.sqrt(rec['spec'].get('n_discs', 3000) / 3000.0), 0.12)
        rows = [p for p in rec['final'] if p[1] < exit_z - 0.009]
        if len(rows) < 20:
            return None, None
        x, z, r = (list(c) for c in zip(*rows))
        angle, surface = pile_geometry.angle_of_repose(x, z, r)
        region = pile_geometry.core_region(surface, d=2 * sum(r) / len(r))
        return angle, (pile_geometry.packing_fraction(x, z, r, region)[0] if region else None)
    except RuntimeError:   # the CGAL library is not built
        return rec.get('angle_alpha_deg'), rec.get('packing_fraction_core')


def sandpile_full_facts(records):
    """What the full-size record says, as numbers: per class the heights at Ai's four times (seed
    means), the seed scatter, the ordering and A's trend."""
    by_model, clogged = {}, []
    for name, rec in sorted(records.items()):
        if rec.get('clogged_at') is not None:   # an arch stopped the flow: another experiment, not in the means
            clogged.append((name, rec['model'], rec['spec']['seed'], rec['clogged_at'], rec['height'][-1]))
            continue
        by_model.setdefault(rec['model'], []).append(rec)
    times = [t for t, _ in sandpile.AI_HEIGHTS['C']]
    facts = dict(times=times, models={}, clogged=clogged)
    for m, recs in sorted(by_model.items()):
        per_seed = [[_height_at(r, t) for t in times] for r in recs]
        means = []
        for k in range(len(times)):
            vals = [h[k] for h in per_seed if h[k] is not None]
            means.append(sum(vals) / len(vals) if vals else None)
        final = [r['height'][-1] for r in recs]
        geometry = [_record_geometry(r) for r in recs]
        facts['models'][m] = dict(seeds=[r['spec']['seed'] for r in recs], heights=means, final=final,
                                  scatter=(max(final) - min(final)) if len(final) > 1 else None,
                                  angle=[g[0] for g in geometry], angle_column=[r.get('angle_deg') for r in recs],
                                  packing=[g[1] for g in geometry], wall_time=[r['wall_time'] for r in recs],
                                  ai=[h for _, h in sandpile.AI_HEIGHTS[m]] if m in sandpile.AI_HEIGHTS else None)
    fm = facts['models']
    if all(m in fm for m in 'CAB'):
        c, a, b = (sum(fm[m]['final']) / len(fm[m]['final']) for m in 'CAB')
        facts['ordering_C_A_B'] = bool(c > a > b)
    if 'A' in fm and fm['A']['heights'][0] is not None and fm['A']['heights'][-1] is not None:
        facts['A_settling'] = fm['A']['heights'][-1] - fm['A']['heights'][0]   # < 0: still settling
    return facts


def sandpile_full_markdown(records, out):
    """Section of the report on the full-size sandpile record, and its figures."""
    if not records:
        return ('\n## Full-size sandpile\n\nNo finished record in `records/sandpile_full/` yet: '
                '`bash scripts/run.sh sandpile-full` runs (and resumes) it.\n'), []
    f = sandpile_full_facts(records)
    lines = ['\n## Full-size sandpile (record)\n',
             'Read from `records/sandpile_full/` (made by `bash scripts/run.sh sandpile-full`; commit and date in each record), '
             'not re-run. Height of the pile against Ai et al.\'s digitised heights at their four times (mean over seeds):\n',
             '| class | seeds | ' + ' | '.join('t = %g s: ours / Ai [m] (diff)' % t for t in f['times'])
             + ' | angle, alpha shape [deg] | angle, column maximum [deg] | packing fraction of the core | wall time [h] |',
             '|---' * (len(f['times']) + 6) + '|']
    for m, d in f['models'].items():
        cells = []
        for k, h in enumerate(d['heights']):
            ai = d['ai'][k] if d['ai'] else None
            if h is None:
                cells.append('—')
            elif ai:
                cells.append('%.4f / %.3f (%+.1f %%)' % (h, ai, 100 * (h - ai) / ai))
            else:
                cells.append('%.4f' % h)
        def mean(v, fmt):
            v = [a for a in v if a is not None]
            return (fmt % (sum(v) / len(v))) if v else '—'
        lines.append('| %s | %s | %s | %s | %s | %s | %s |' % (m, ', '.join(str(s) for s in d['seeds']), ' | '.join(cells),
                                                            mean(d['angle'], '%.1f'), mean(d['angle_column'], '%.1f'), mean(d['packing'], '%.3f'),
                                                            ', '.join('%.2f' % (w / 3600) for w in d['wall_time'])))
    lines.append('')
    for m, d in f['models'].items():
        if d['scatter'] is not None:
            lines.append('- Seed scatter of %s\'s final height: %.4f m over seeds %s.' % (m, d['scatter'], ', '.join(str(s) for s in d['seeds'])))
    for name, model, seed, t, h in f['clogged']:
        lines.append('- %s (seed %d): the hopper arched at t = %.1f s (the flow stopped with discs held above the outlet; '
                     'pile %.3f m); the run ended there and is not in the means.' % (model, seed, t, h))
    if 'ordering_C_A_B' in f:
        lines.append('- Ordering of the final heights C > A > B (Ai\'s): %s.' % ('measured' if f['ordering_C_A_B'] else 'not measured'))
    if 'A_settling' in f:
        lines.append('- Type A between %g s and %g s: height %+.4f m (%s).' % (f['times'][0], f['times'][-1], f['A_settling'],
                                                                          'still settling, as Ai found' if f['A_settling'] < 0 else 'not settling'))
    figs = []
    fig, ax = plt.subplots(figsize=(7, 4))
    for name, rec in sorted(records.items()):
        ax.plot(rec['t'], rec['height'], color=COLORS.get(rec['model'], 'k'), lw=1,
                label='%s seed %d (this code)' % (rec['model'], rec['spec']['seed']))
    for m, pts in sandpile.AI_HEIGHTS.items():
        ax.plot([p[0] for p in pts], [p[1] for p in pts], 'o--', color=COLORS[m], mfc='none', label='Ai 2011 %s' % m)
    ax.axhline(sandpile.EXPERIMENT_HEIGHT, color='k', ls=':', label='experiment (Zuriguel 2007)')
    ax.set_xlabel('t [s]')
    ax.set_ylabel('pile height [m]')
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    figs.append(_save(fig, out, 'sandpile_full_height.png'))
    fig, axes = plt.subplots(len(records), 1, figsize=(8, 2.2 * len(records)), sharex=True, squeeze=False)
    for ax, (name, rec) in zip(axes[:, 0], sorted(records.items())):
        for x, z, rad in rec['final']:
            ax.add_patch(plt.Circle((x, z), rad, color=COLORS.get(rec['model'], 'k'), alpha=0.6, lw=0))
        ax.set_aspect('equal')
        ax.set_ylim(0, max(0.02, 1.3 * rec['height'][-1]))
        ax.set_xlim(-0.6, 0.6)
        ax.set_title('%s: final pile at t = %.1f s' % (name, rec['t'][-1]), fontsize=9)
    figs.append(_save(fig, out, 'sandpile_full_piles.png'))
    lines[2:2] = [figure_md(f) for f in figs]   # under the heading and the source paragraph, before the table
    return '\n'.join(lines) + '\n', figs


def sweep_markdown(record, out):
    """Section on the mu_r sweep of the reduced pile (records/sandpile_mu_r.json), and its figure."""
    if not record or not record.get('rows'):
        return '', []
    rows = record['rows']
    md = ['\n## Reduced sandpile against μ_r (yade-batch sweep, record)\n',
          'Read from `records/sandpile_mu_r.json` (`%s`, commit %s, %s): %d discs, %g s of flow per job.\n'
          % (record['command'], record['commit'], record['date'], rows[0]['discs'], rows[0]['t_flow']),
          '| class | μ_r | height [m] | angle of repose, column maximum [deg] | angle, alpha shape [deg] | packing fraction of the core | '
          'height change, last quarter [m] | kinetic energy [J] | wall time [s] |',
          '|---|---|---|---|---|---|---|---|---|']
    for r in rows:
        md.append('| %s | %g | %.4f | %s | %s | %s | %s | %.3g | %.0f |' % (
            r['model'], r['mu_r'], r['height'], _fmt(r['angle_deg'], 3), _fmt(r.get('angle_alpha_deg'), 3),
            _fmt(r.get('packing_fraction_core'), 3), _fmt(r['height_drift'], 2), r['kinetic'], r['wall_time']))
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.5))
    for m in sorted(set(r['model'] for r in rows)):
        sel = [r for r in rows if r['model'] == m]
        axes[0].plot([r['mu_r'] for r in sel], [r['height'] for r in sel], 'o-', color=COLORS.get(m, 'k'), label=m)
        axes[1].plot([r['mu_r'] for r in sel], [r['angle_deg'] if r['angle_deg'] is not None else float('nan') for r in sel], 'o-',
                     color=COLORS.get(m, 'k'), label=m)
    axes[0].set_ylabel('pile height [m]')
    axes[1].set_ylabel('angle of repose [deg]')
    for ax in axes:
        ax.set_xlabel('μ_r')
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    name = _save(fig, out, 'sandpile_mu_r.png')
    md[2:2] = [figure_md(name)]   # under the heading and the source paragraph, before the table
    return '\n'.join(md) + '\n', [name]
