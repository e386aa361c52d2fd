"""The model-comparison report: runs the standard suite, writes CSV/JSON, PNG figures and a report in
Markdown and HTML (figures inline) into one folder; the tables of each study are in the modules beside it."""
import csv
import json
import os
import time

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

from .. import sandpile  # noqa: E402
from .. import scenarios  # noqa: E402
from ..models import Params, ROLLING_MODELS, label  # noqa: E402
from .common import COLORS, _fmt, _save, figure_md, log  # noqa: E402
from .html import _html  # noqa: E402

HERTZ_SUITE = ROLLING_MODELS + ('moment',)


def run_suite(models=ROLLING_MODELS, dims=('2D', '3D'), sandpile_spec=None, case0_iterations=10, hertz_models=HERTZ_SUITE):
    """All results of the standard suite, as a list of scenarios.Result. Cases 1 and 2 are also run in 3D
    on Hertz-Mindlin contacts for `hertz_models`, with YADE's includeMoment ('moment') as the anchor."""
    results = []
    for dim in dims:
        for model in models:
            for slope in (0, 10):
                r = scenarios.rolling_on_wall(model, Params(dim=dim), slope_deg=slope, t_after=0.3)
                log('case%d %s %s: t_stop %s (analytic %.4f s), %.1f s wall' % (
                    1 if slope == 0 else 2, model, dim, _fmt(r.measured.get('t_stop')), r.analytic['t_stop'], r.wall_time))
                results.append(r)
            r = scenarios.critical_angle(model, Params(dim=dim), iterations=case0_iterations)
            log('case0 %s %s: tan(beta) %s (analytic %.3f), %.1f s wall' % (model, dim, _fmt(r.measured['tan_beta']), r.analytic['tan_beta'], r.wall_time))
            results.append(r)
    for model in hertz_models:
        for slope in (0, 10):
            r = scenarios.rolling_on_wall(model, Params(dim='3D', family='hertz'), slope_deg=slope, t_after=0.3)
            log('case%d %s 3D Hertz-Mindlin: t_stop %s (analytic %.4f s), %.1f s wall' % (
                1 if slope == 0 else 2, model, _fmt(r.measured.get('t_stop')), r.analytic['t_stop'], r.wall_time))
            results.append(r)
    if sandpile_spec is not None:
        for model in models:
            r = sandpile.run(model, sandpile_spec)
            log('sandpile %s: height %.4f m, angle %s deg, %.0f s wall' % (model, r.measured['final_height'], _fmt(r.measured['angle_deg']), r.wall_time))
            results.append(r)
    return results


def _err(r, key):
    e = r.error(key)
    return '—' if e is None else '%+.3f %%' % (100 * e)


def _family(r):
    return r.params.get('family', 'linear')


def _contact(r):
    return 'Hertz-Mindlin' if _family(r) == 'hertz' else 'linear'


def _model_name(r):
    return "YADE includeMoment" if r.model == 'moment' else r.model


def tables(results):
    """Markdown tables, one per case, as one text (see sections() for them apart)."""
    return '\n'.join(sections(results).values())


def sections(results):
    """{case: Markdown of its section's tables} for case1, case2, case0, sandpile (those present)."""
    parts = {}
    out = []
    by = lambda case: [r for r in results if r.case == case]  # noqa: E731
    for case, title in (('case1', 'Case 1: rolling on a flat wall (v0 = 1 m/s, mu_r = 0.2)'),
                        ('case2', 'Case 2: rolling up a 10° slope and staying (tan 10° = 0.176 < mu_r = 0.2)')):
        rows = by(case)
        if not rows:
            continue
        out.append('## ' + title + '\n')
        out.append('| model | contact | dim | stop time [s] | analytic | error | distance [m] | analytic | error | after the stop | wall time [s] |')
        out.append('|---|---|---|---|---|---|---|---|---|---|---|')
        for r in rows:
            m = r.measured
            if m.get('t_stop') is None:
                after = 'never stops' + (' (decay rate %.3g 1/s, analytic %.3g)' % (m['decay_rate'], r.analytic['decay_rate'])
                                         if m.get('decay_rate') and r.analytic.get('decay_rate') else '')
            else:
                after = ('holds' if m.get('holds') else 'moves') + ', drift %s m/s, residual spin %s rad/s, rocking %s m' % (
                    _fmt(m.get('creep_speed'), 2), _fmt(m.get('chatter_omega'), 2), _fmt(m.get('rocking_x'), 2))
            out.append('| %s | %s | %s | %s | %.4f | %s | %s | %.4f | %s | %s | %.2f |' % (
                _model_name(r), _contact(r), r.params['dim'], _fmt(m.get('t_stop')), r.analytic['t_stop'], _err(r, 't_stop'),
                _fmt(m.get('distance')), r.analytic['distance'], _err(r, 'distance'), after, r.wall_time))
        if any(_family(r) == 'hertz' for r in rows):
            out.append('\nHertz-Mindlin rows: `Law2_ScGeom_MindlinPhys_Mindlin`\'s normal and tangential forces (ν = 0.3 as '
                       'Poisson\'s ratio, no viscous damping) with each class\'s rolling torque; type C\'s k_r follows the '
                       'tangent k_n. YADE\'s own `includeMoment` is the anchor: an elastic-plastic rolling spring without '
                       'dashpot, cap `eta` (r1+r2)/2 f_n with eta = μ_r, and a constant `krot` set to C\'s k_r at rest '
                       '(`models.moment_krot`), so its residual spin after the stop is the undamped spring\'s rocking.')
        out.append('')
        parts[case], out = '\n'.join(out), []
    rows = by('case0')
    if rows:
        out.append('## Case 0: critical angle (tilt sweep by bisection), analytic tan β = μ_r\n')
        out.append('| model | dim | measured tan β | analytic | error | β [deg] | resolution [deg] | wall time [s] |')
        out.append('|---|---|---|---|---|---|---|---|')
        for r in rows:
            m = r.measured
            out.append('| %s | %s | %s | %.4f | %s | %s | %.3f | %.2f |' % (
                r.model, r.params['dim'], _fmt(m['tan_beta']), r.analytic['tan_beta'], _err(r, 'tan_beta'),
                _fmt(m['beta_deg']), m['resolution_deg'], r.wall_time))
        out.append('')
        parts['case0'], out = '\n'.join(out), []
    rows = by('sandpile')
    if rows:
        n = rows[0].params['n_discs']
        out.append('## Reduced sandpile (%d discs, %.1f s of flow, μ_r = %.2f)\n' % (n, rows[0].params['t_flow'], rows[0].params['mu_r']))
        out.append('| model | final height [m] | Ai full-size height [m] | angle of repose, alpha shape [deg] | angle, column maximum [deg] | '
                   'packing fraction of the core | height change, last quarter [m] | kinetic energy [J] | wall time [s] |')
        out.append('|---|---|---|---|---|---|---|---|---|')
        for r in rows:
            m = r.measured
            out.append('| %s | %.4f | %s | %s | %s | %s | %s | %.3g | %.0f |' % (
                r.model, m['final_height'], _fmt(r.analytic.get('ai_height_full')), _fmt(m.get('angle_alpha_deg'), 3), _fmt(m['angle_deg'], 3),
                _fmt(m.get('packing_fraction_core'), 3), _fmt(m['height_drift'], 2), m['kinetic'], r.wall_time))
        hs = {r.model: r.measured['final_height'] for r in rows}
        if all(k in hs for k in 'ABC'):
            order = ' > '.join(sorted('ABC', key=lambda k: -hs[k]))
            out.append('\nOrdering of heights: %s (Ai: C > A > B).%s\n' % (
                order, '' if n >= 2000 else ' Reduced size: heights scale with the number of discs, and at this size the heights of C '
                'and A are within the scatter between seeds; what separates them is the last two columns, C\'s pile at rest while A\'s '
                'still sinks, which is how A ends below C in Ai\'s 50 s run (the full-size record below).'))
        parts['sandpile'] = '\n'.join(out)
    return parts


def figures(results, out):
    files = []
    for case in ('case1', 'case2'):
        rows = [r for r in results if r.case == case and _family(r) == 'linear']   # (Hertz: in the tables)
        if not rows:
            continue
        fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
        for ax, dim in zip(axes, ('2D', '3D')):
            for r in rows:
                if r.params['dim'] != dim:
                    continue
                ax.plot(r.series['t'], r.series['x'], color=COLORS[r.model], label=label(r.model))
                ax.plot([r.analytic['t_stop']], [r.analytic['distance']], 'k*', ms=12)
            ax.set_title('%s, %s (star: analytic stop)' % (case, dim))
            ax.set_xlabel('t [s]')
            ax.grid(alpha=0.3)
        axes[0].set_ylabel('x [m]')
        axes[0].legend(fontsize=8)
        files.append(_save(fig, out, '%s_x.png' % case))
        # omega and M_r around the stop: chatter and rocking
        fig, axes = plt.subplots(2, 1, figsize=(11, 6), sharex=True)
        lim = 0.0
        for r in rows:
            if r.params['dim'] != '3D':
                continue
            ts = r.analytic['t_stop']
            t = r.series['t']
            sel = [i for i, ti in enumerate(t) if ts - 0.03 <= ti <= ts + 0.08]
            axes[0].plot([t[i] for i in sel], [r.series['omega'][i] for i in sel], color=COLORS[r.model], label=label(r.model), lw=0.8)
            if r.model != 'B' and sel:
                lim = max(lim, max(abs(r.series['omega'][i]) for i in sel if t[i] > ts))
            axes[1].plot([t[i] for i in sel], [r.series['M_r'][i] for i in sel], color=COLORS[r.model], lw=0.8)
        if lim > 0:
            axes[0].set_ylim(-1.5 * lim, 1.5 * lim)   # zoom on the residual motion (B rolls on, off the chart)
        axes[0].set_ylabel('ω_y [rad/s], after the stop')
        axes[1].set_ylabel('M_r,y [N m]')
        axes[1].set_xlabel('t [s]')
        axes[0].legend(fontsize=8)
        axes[0].set_title('%s, 3D: around the analytic stop (chatter of A and D, C at rest, B still rolling)' % case)
        for ax in axes:
            ax.grid(alpha=0.3)
        files.append(_save(fig, out, '%s_stop.png' % case))
    rows = [r for r in results if r.case == 'sandpile']
    if rows:
        fig, ax = plt.subplots(figsize=(7, 4))
        for r in rows:
            ax.plot(r.series['t'], r.series['height'], color=COLORS[r.model], label='%s (this run, %d discs)' % (r.model, r.params['n_discs']))
        for m, pts in sandpile.AI_HEIGHTS.items():
            ax.plot([p[0] for p in pts], [p[1] for p in pts], 'o--', color=COLORS[m], mfc='none', label='Ai 2011 %s (3000 discs)' % m)
        ax.axhline(sandpile.EXPERIMENT_HEIGHT, color='k', ls=':', label='experiment (Zuriguel 2007)')
        ax.axhline(sandpile.LETHE_EPSD_HEIGHT, color='gray', ls='-.', label='Lethe EPSD re-run')
        ax.set_xlabel('t [s]')
        ax.set_ylabel('pile height [m]')
        ax.set_xscale('symlog', linthresh=1.0)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        files.append(_save(fig, out, 'sandpile_height.png'))
        fig, axes = plt.subplots(len(rows), 1, figsize=(8, 2.2 * len(rows)), sharex=True)
        for ax, r in zip(list(axes) if len(rows) > 1 else [axes], rows):
            for x, z, rad in r.series['final']:
                ax.add_patch(plt.Circle((x, z), rad, color=COLORS[r.model], alpha=0.6, lw=0))
            ax.set_aspect('equal')
            ax.set_ylim(0, max(0.02, 1.3 * r.measured['final_height']))
            ax.set_xlim(-0.35, 0.35)
            ax.set_title('%s: final pile, angle %s deg' % (label(r.model), _fmt(r.measured['angle_deg'], 3)), fontsize=9)
        files.append(_save(fig, out, 'sandpile_shapes.png'))
    return files


# what the reference predicts of each class where it is not an analytic number (rolling-models.md):
# shown as "as predicted" in the scorecard, not as an error
PREDICTED = dict(
    slope={'A': 'creeps', 'B': 'rolls back', 'C': 'holds', 'D': 'creeps'},
    case0={'B': 'no resistance at rest: tan β ≈ 0'},
    case1={'B': 'never stops'},
)


def _pick(results, case, model, family='linear', dim='3D'):
    for r in results:
        if r.case == case and r.model == model and _family(r) == family and r.params.get('dim', '2D') == dim:
            return r
    return None


def _slope_state(r):
    """'holds', 'creeps' or 'rolls back' of a Case 2 result, and its measured drift [m/s]. It creeps when
    the drift over the window after the stop moves it farther than its rocking does (A's steady creep
    against an undamped spring's rocking in place); it rolls back when it never stops or drifts faster
    than 1 cm/s."""
    m = r.measured
    drift = m.get('creep_speed')
    if m.get('t_stop') is None or drift is None or abs(drift) > 1e-2:
        return 'rolls back', drift
    t = r.series.get('t') or [0.0]
    window = max(t[-1] - (m['t_stop'] + 0.05), 0.0)
    if abs(drift) * window > max(m.get('rocking_x') or 0.0, 1e-9):
        return 'creeps', drift
    return 'holds', drift


def _as_predicted(measured, predicted):
    return ' (as predicted)' if predicted and measured.startswith(predicted.split(':')[0].split(' ')[0]) else ''


def _instruction_records(instructions):
    """Instruction-count records (bench/bench_instructions.sh; one, or a list of them), newest first."""
    recs = instructions if isinstance(instructions, list) else ([instructions] if instructions else [])
    return sorted(recs, key=lambda r: r.get('_provenance', {}).get('date', ''), reverse=True)


def counted(instructions, key, base):
    """The cost of variant `key` against `base` from the newest record that counts both (the ratio of
    instructions per step, the instructions per contact more, and which record and commit), else None."""
    for rec in _instruction_records(instructions):
        for size, d in rec.items():
            per = d.get('instructions_per_step', {}) if not size.startswith('_') else {}
            if key in per and base in per:
                pv = rec.get('_provenance', {})
                return dict(ratio=per[key] / per[base], extra=(per[key] - per[base]) / d['contacts'] if d.get('contacts') else None,
                            record=rec.get('_record'), commit=pv.get('commit'), date=pv.get('date'), command=pv.get('command'))
    return None


def scorecard_rows(results, full_facts=None, instructions=None):
    """One dict per class (A-D, linear contact, 3D) and the built-in anchor (YADE's includeMoment on
    Hertz-Mindlin), each cell from the same results the sections table (the report's summary); the
    cost from the newest of the instruction-count records that counts it (counted())."""
    rows = []
    for model, family in [(m, 'linear') for m in ROLLING_MODELS] + [('moment', 'hertz')]:
        c1, c2, c0 = _pick(results, 'case1', model, family), _pick(results, 'case2', model, family), _pick(results, 'case0', model, family)
        if c1 is None and c2 is None and c0 is None:
            continue
        row = dict(model=model, family=family, name=(label(model, family) if family == 'linear' else "YADE's includeMoment (Hertz-Mindlin, anchor)"))
        if c1 is not None:
            if c1.measured.get('t_stop') is None:
                rate, expected = c1.measured.get('decay_rate'), c1.analytic.get('decay_rate')
                row['case1'] = 'never stops (as predicted)' + (', decay rate %+.2f %%' % (100 * (rate - expected) / expected) if rate and expected else '')
                row['residual'] = 'rolls on (as predicted)'
            else:
                row['case1'] = '%s / %s' % (_err(c1, 't_stop'), _err(c1, 'distance'))
                row['residual'] = '%s rad/s' % _fmt(c1.measured.get('chatter_omega'), 2)
        if c2 is not None:
            row['case2'] = ('%s / %s' % (_err(c2, 't_stop'), _err(c2, 'distance'))) if c2.measured.get('t_stop') is not None else 'never stops'
            state, drift = _slope_state(c2)
            row['slope'] = state + ('' if drift is None else ', drift %s m/s' % _fmt(drift, 2)) + _as_predicted(state, PREDICTED['slope'].get(model))
        if c0 is not None:
            tb = c0.measured.get('tan_beta')
            if model in PREDICTED['case0']:
                row['case0'] = 'tan β = %s (as predicted: %s)' % (_fmt(tb, 3), PREDICTED['case0'][model].split(':')[0])
            else:
                row['case0'] = 'tan β = %s (%s)' % (_fmt(tb, 4), _err(c0, 'tan_beta'))
        if full_facts and family == 'linear' and model in full_facts['models']:
            d = full_facts['models'][model]
            h, ai = d['heights'][-1], (d['ai'][-1] if d['ai'] else None)
            if h is not None:
                row['sandpile'] = '%.3f m' % h + (' vs %.3f (%+.1f %%)' % (ai, 100 * (h - ai) / ai) if ai else '') + ' at %g s' % full_facts['times'][-1]
        key, base = (model, 'none') if family == 'linear' else ('hertz-' + model, 'hertz-none')
        c = counted(instructions, key, base)
        if c is not None:
            row['cost'] = '%.3f × (%+.0f instr. per contact; %s, commit %s)' % (c['ratio'], c['extra'], c['record'] or 'record', c['commit'])
            row['cost_source'] = c
        rows.append(row)
    return rows


SCORECARD_COLUMNS = [('name', 'class'), ('case1', 'Case 1 stop time / distance error'), ('case2', 'Case 2 stop time / distance error'),
                     ('slope', 'after the stop on the 10° slope (below arctan μ_r)'),
                     ('residual', 'residual spin after the stop (Case 1)'), ('case0', 'Case 0: μ_r recovered'),
                     ('sandpile', 'full-size sandpile height vs Ai'), ('cost', 'cost per step vs the same contact law alone (instructions)')]


def scorecard_markdown(rows, instructions=None):
    md = ['## Scorecard\n',
          'One row per class on the linear contact (3D sphere on a flat wall, the parameters below), and YADE\'s own rolling '
          'resistance (`Law2_ScGeom_MindlinPhys_Mindlin.includeMoment`, on Hertz-Mindlin) as the built-in anchor. Behaviour the '
          'reference predicts (B never stops, A creeps) is marked "as predicted". Every cell comes from the sections below.\n',
          '| ' + ' | '.join(h for _, h in SCORECARD_COLUMNS) + ' |', '|' + '---|' * len(SCORECARD_COLUMNS)]
    for r in rows:
        md.append('| ' + ' | '.join(r.get(k, '—') for k, _ in SCORECARD_COLUMNS) + ' |')
    used = {}
    for r in rows:
        c = r.get('cost_source')
        if c:
            used.setdefault((c['record'], c['commit'], c['date'], c['command']), []).append(r['model'])
    if used:
        md.append('\nCost: instructions per whole step of a settling packing against the same contact law without rolling resistance '
                  '(CundallStrack, or Mindlin for the anchor), each from the newest record that counts it: %s.' % '; '.join(
                      '%s from `%s` (`%s`, commit %s, %s)' % (', '.join(models), rec, cmd, commit, date) for (rec, commit, date, cmd), models in used.items()))
    return '\n'.join(md) + '\n'


# the cost targets of a rolling class over the same contact law alone (instructions per step)
COST_TARGETS = {'A': 1.05, 'B': 1.05, 'C': 1.10, 'D': 1.05}


def hertz_costs(instructions):
    """{class: ratio of its Hertz-Mindlin step to Law2_ScGeom_MindlinPhys_Mindlin's alone} from the
    newest instruction counts of each (counted()), with YADE's includeMoment as 'moment'."""
    keys = {k for rec in _instruction_records(instructions) for size, d in rec.items() if not size.startswith('_')
            for k in d.get('instructions_per_step', {}) if k.startswith('hertz-')}
    out = {}
    for k in keys:
        base = 'hertz-none-viscous' if k.endswith('-viscous') else 'hertz-none'   # with Mindlin's damping: against it with damping
        c = counted(instructions, k, base) if k != base else None
        if c is not None:
            out[k[len('hertz-'):]] = c['ratio']
    return out


def findings_markdown(rows, full_facts=None, instructions=None):
    """A short paragraph of what the numbers say, written from them."""
    by = {r['model']: r for r in rows if r['family'] == 'linear'}
    out = ['## Findings\n']
    state = lambda m: by[m].get('slope', '').split(',')[0]   # noqa: E731
    groups = dict((k, [m for m in by if state(m) == k]) for k in ('holds', 'creeps', 'rolls back'))
    said = []
    if groups['holds']:
        said.append('%s at rest (its elastic phase holds the particle)' % ', '.join(groups['holds']))
    if groups['creeps']:
        said.append('%s creep%s down (a constant torque that flips at rest, as the reference predicts)'
                    % (', '.join(groups['creeps']), '' if len(groups['creeps']) > 1 else 's'))
    if groups['rolls back']:
        said.append('%s roll%s back (viscous: no torque at rest)' % (', '.join(groups['rolls back']), '' if len(groups['rolls back']) > 1 else 's'))
    if said:
        out.append('- On a 10° slope below arctan μ_r: ' + '; '.join(said) + '.')
    stopped = [m for m, r in by.items() if r.get('case1', '').startswith(('+', '-'))]
    if stopped:
        out.append('- Case 1: %s stop at the analytic time and distance (errors in the table); B, viscous, never stops.' % ', '.join(stopped))
    if full_facts:
        fm = full_facts['models']
        if 'C' in fm and fm['C']['heights'][-1] is not None:
            h = fm['C']['heights'][-1]
            out.append('- Full-size sandpile: C\'s pile stands at %.3f m at %g s against Ai\'s 0.272 m and the experiment\'s 0.28 m.'
                       % (h, full_facts['times'][-1]))
        if 'ordering_C_A_B' in full_facts:
            out.append('- The ordering of the final heights C > A > B is %s.' % ('measured, as in Ai' if full_facts['ordering_C_A_B'] else 'not measured'))
        if 'A_settling' in full_facts:
            out.append('- A\'s pile %s between %g s and %g s (%+.4f m), as Ai found.' % (
                'still sinks' if full_facts['A_settling'] < 0 else 'does not sink', full_facts['times'][0], full_facts['times'][-1], full_facts['A_settling']))
    costs = [(r['name'], r['cost']) for r in rows if 'cost' in r]
    if costs:
        out.append('- Cost: ' + '; '.join('%s %s' % (n.split(':')[0], c.split(' ')[0]) for n, c in costs) + ' of the same law\'s step without rolling resistance.')
    hc = hertz_costs(instructions)
    classes = [m for m in ROLLING_MODELS if m in hc]
    if classes:
        met = [m for m in classes if hc[m] <= COST_TARGETS[m]]
        out.append('- Cost on Hertz-Mindlin, instructions per step against `Law2_ScGeom_MindlinPhys_Mindlin` alone: %s%s; the targets '
                   '(A, B, D ≤ 1.05 ×, C ≤ 1.10 ×) are %s.' % (
                       ', '.join('%s %.3f ×' % (m, hc[m]) for m in classes),
                       (', YADE\'s includeMoment %.3f ×' % hc['moment']) if 'moment' in hc else '',
                       'met by every class' if len(met) == len(classes) else 'met by %s only' % (', '.join(met) or 'none')))
        damped = [m for m in ROLLING_MODELS if m + '-viscous' in hc]
        if damped:
            out.append('  With Mindlin\'s viscous damping on (betan = betas = 0.3), against Mindlin with it: %s.'
                       % ', '.join('%s %.3f ×' % (m, hc[m + '-viscous']) for m in damped))
    return '\n'.join(out) + '\n'


def write(results, out, extra_md='', extra_figs=(), full_facts=None, instructions=None):
    """results.json/.csv, per-case series, figures, report.md and report.html into `out`.
    extra_md: further sections, each with its figures placed in it (figure_md); extra_figs: their
    files (embedded in the HTML like the others); full_facts (sandpile_full_facts) and instructions
    (records/instructions.json) feed the scorecard."""
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, 'results.json'), 'w') as f:
        json.dump([json.loads(r.to_json()) for r in results], f, indent=1, default=float)
    with open(os.path.join(out, 'results.csv'), 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(['case', 'model', 'contact', 'dim', 'quantity', 'measured', 'analytic', 'relative_error', 'wall_time_s'])
        for r in results:
            for k, v in r.measured.items():
                if isinstance(v, (int, float)) or v is None:
                    e = r.error(k)
                    w.writerow([r.case, r.model, _family(r), r.params.get('dim', '2D'), k, v, r.analytic.get(k), e, r.wall_time])
    for r in results:
        if r.case in ('case1', 'case2'):
            suffix = '_hertz' if _family(r) == 'hertz' else ''
            with open(os.path.join(out, 'series_%s_%s_%s%s.csv' % (r.case, r.model, r.params['dim'], suffix)), 'w', newline='') as f:
                w = csv.writer(f)
                keys = ['t', 'x', 'v', 'omega', 'M_r']
                w.writerow(keys)
                w.writerows(zip(*[r.series[k] for k in keys]))
    figs = figures(results, out)
    rows = scorecard_rows(results, full_facts, instructions)
    md = ['# yade-rolling: rolling-resistance models compared\n',
          'Generated %s by `scripts/run.sh report`. Models: ' % time.strftime('%Y-%m-%d %H:%M') +
          '; '.join(label(m) for m in ROLLING_MODELS) + '. Parameters: r = 5 mm, ρ = 1056 kg/m³, μ_s = 0.8, μ_r = 0.2, η_r = 0.3, f = 0, '
          'v0 = 1 m/s, numerical damping 0, E = 10 MPa (k_n = E r), Δt = 0.1 × the stable step. Type B uses μ_rv = μ_r numerically [s/m].\n',
          scorecard_markdown(rows, instructions), findings_markdown(rows, full_facts, instructions)]
    parts = sections(results)
    for case in ('case1', 'case2', 'case0', 'sandpile'):
        if case in parts:
            # the figures first, under the heading, then the tables: a reader meets the picture before the rows
            heading, rest = parts[case].split('\n', 1)
            prefix = case + '_' if case != 'sandpile' else 'sandpile_'
            md += [heading] + [figure_md(f) for f in figs if f.startswith(prefix)] + [rest]
    md.append(extra_md)
    text = '\n'.join(md)
    with open(os.path.join(out, 'report.md'), 'w') as f:
        f.write(text)
    with open(os.path.join(out, 'report.html'), 'w') as f:
        f.write(_html(text, out))
    return text
