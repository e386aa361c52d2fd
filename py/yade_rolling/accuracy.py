"""What accuracy costs: Delta t sweeps of Cases 1 and 2 per class, and type C's eta_r and stiffness rule.

Each run records the error against the analytic stop time and distance, the residual motion after
the stop, and the wall-clock time per simulated second (one core, YADE's engine loop plus one
Python sample every 10 steps, the same for every model).
"""
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

from . import scenarios  # noqa: E402
from .models import Params  # noqa: E402

FRACTIONS = (0.03, 0.1, 0.3, 1.0, 3.0, 5.0)   # of the scene's stable step (stable_dt()['stable'])
COLORS = dict(A='tab:red', B='tab:green', C='tab:blue', D='tab:purple')


def _stable_step(model, p, slope):
    """The scene's stable step, from a run of zero length (dt chosen by the scenario)."""
    r = scenarios.rolling_on_wall(model, Params(**dict(p.as_dict(), safety=1.0)), slope_deg=slope, t_end=1e-9)
    return r.params['dt_used']


def dt_sweep(cases=(('case1', '3D'), ('case1', '2D'), ('case2', '3D')), models=('A', 'B', 'C', 'D'), fractions=FRACTIONS):
    rows = []
    for case, dim in cases:
        slope = 0 if case == 'case1' else 10
        for model in models:
            base = Params(dim=dim)
            dt_stable = _stable_step(model, base, slope)
            for frac in fractions:
                p = Params(**dict(base.as_dict(), dt=frac * dt_stable))
                r = scenarios.rolling_on_wall(model, p, slope_deg=slope, t_after=0.1)
                sim_t = r.series['t'][-1] if r.series['t'] else float('nan')
                rows.append(dict(case=case, dim=dim, model=model, frac=frac, dt=p.dt, finite=r.measured['finite'],
                                 err_t=r.error('t_stop'), err_s=r.error('distance'), residual=r.measured.get('chatter_omega'),
                                 decay_rate_err=(r.measured['decay_rate'] / r.analytic['decay_rate'] - 1)
                                 if model == 'B' and r.measured.get('decay_rate') and r.analytic.get('decay_rate') else None,
                                 cpu_per_sim_s=r.wall_time / sim_t if sim_t > 0 else None))
    return rows


def epsd_sweep(dim='3D', etas=(0.0, 0.3, 1.0), rules=('aigner3D', 'ai2D', 'shear')):
    rows = []
    for rule in rules:
        for eta in etas:
            r = scenarios.rolling_on_wall('C', Params(dim=dim, eta_r=eta, stiffness_rule=rule, safety=0.3), slope_deg=0, t_after=0.2)
            rows.append(dict(rule=rule, eta=eta, err_t=r.error('t_stop'), err_s=r.error('distance'),
                             residual=r.measured.get('chatter_omega'), rocking=r.measured.get('rocking_x'), dt=r.params['dt_used']))
    return rows


def _pct(v):
    return '—' if v is None else '%+.3f %%' % (100 * v)


def cheapest(rows, level):
    """Per (case, dim, model): the cheapest run whose stop-time and distance errors are both below level."""
    out = {}
    for r in rows:
        if not r['finite'] or r['err_t'] is None or r['err_s'] is None:
            continue
        if abs(r['err_t']) < level and abs(r['err_s']) < level:
            k = (r['case'], r['dim'], r['model'])
            if k not in out or r['cpu_per_sim_s'] < out[k]['cpu_per_sim_s']:
                out[k] = r
    return out


def markdown(rows, erows, figure_name=None):
    """The section: the settings that matter first, the whole sweep folded (<details>), C's eta_r and
    stiffness-rule table, and the figure (its file name, from figure()) placed in it."""
    from .report import collapsed, figure_md
    md = ['## What accuracy costs (Δt sweep)\n',
          'Δt as a fraction of the scene\'s stable step (`stable_dt()`, here limited by YADE\'s P-wave estimate, 5.1e-5 s; '
          'the normal contact limit is 2.1e-4 s). Errors against the analytic stop time and distance; residual = largest spin '
          'after the stop; cost = wall time per simulated second on one core.\n']
    for level in (0.01, 0.001):
        ch = cheapest(rows, level)
        md.append('\n**Cheapest setting reaching %g %%** (stop time and distance): ' % (100 * level) + '; '.join(
            '%s %s %s: Δt = %g × stable (%.3g s), %.2f s per simulated s' % (k[0], k[1], k[2], v['frac'], v['dt'], v['cpu_per_sim_s'])
            for k, v in sorted(ch.items())) + ('' if ch else 'none') + '. B never stops: no entry.\n')
    table = ['| case | dim | model | Δt/stable | Δt [s] | stop time error | distance error | residual spin [rad/s] | cost [s per simulated s] |',
             '|---|---|---|---|---|---|---|---|---|']
    for r in rows:
        table.append('| %s | %s | %s | %g | %.3g | %s | %s | %s | %s |' % (
            r['case'], r['dim'], r['model'], r['frac'], r['dt'],
            _pct(r['err_t']) if r['finite'] else 'NaN (unstable)', _pct(r['err_s']) if r['finite'] else '—',
            '—' if r['residual'] is None else '%.2g' % r['residual'],
            '—' if r['cpu_per_sim_s'] is None else '%.2f' % r['cpu_per_sim_s']))
    if figure_name:
        md.append(figure_md(figure_name))
    md.append(collapsed('The whole Δt sweep (%d runs)' % len(rows), '\n'.join(table)))
    md += ['\n### Type C: rolling damping ratio and stiffness rule (Case 1, 3D, Δt = 0.3 × stable)\n',
           '| stiffness rule | η_r | stop time error | distance error | residual spin [rad/s] | rocking [m] |', '|---|---|---|---|---|---|']
    for r in erows:
        md.append('| %s | %g | %s | %s | %s | %s |' % (r['rule'], r['eta'], _pct(r['err_t']), _pct(r['err_s']),
                                                    '—' if r['residual'] is None else '%.2g' % r['residual'],
                                                    '—' if r['rocking'] is None else '%.2g' % r['rocking']))
    return '\n'.join(md) + '\n'


def figure(rows, out):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, key, title in ((axes[0], 'err_t', 'stop time'), (axes[1], 'err_s', 'distance')):
        for case, dim, marker in (('case1', '3D', 'o-'), ('case1', '2D', 's--'), ('case2', '3D', '^:')):
            for model in ('A', 'C', 'D'):
                pts = [(r['cpu_per_sim_s'], abs(r[key])) for r in rows if r['model'] == model and r['case'] == case and r['dim'] == dim
                       and r['finite'] and r[key] is not None and r['cpu_per_sim_s']]
                if pts:
                    pts.sort()
                    ax.loglog([p[0] for p in pts], [max(p[1], 1e-7) for p in pts], marker, color=COLORS[model],
                              label='%s %s %s' % (model, case, dim), ms=4)
        ax.axhline(0.01, color='gray', ls=':')
        ax.axhline(0.001, color='gray', ls=':')
        ax.set_xlabel('cost [wall s per simulated s]')
        ax.set_ylabel('|relative error| of the %s' % title)
        ax.grid(alpha=0.3, which='both')
    axes[0].legend(fontsize=6)
    fig.tight_layout()
    name = 'accuracy_cost.png'
    fig.savefig(os.path.join(out, name), dpi=90)
    plt.close(fig)
    return name
