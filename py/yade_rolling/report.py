"""The model-comparison report: runs the standard suite, writes CSV/JSON, PNG figures and a report in
Markdown and HTML (figures inline) into one folder."""
import base64
import csv
import json
import math
import os
import time

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

from . import sandpile, scenarios  # noqa: E402
from .jobs import family as run_family  # noqa: E402
from .models import ROLLING_MODELS, Params, label  # noqa: E402

COLORS = dict(A='tab:red', B='tab:green', C='tab:blue', D='tab:purple', cohfrict='tab:orange', moment='tab:orange', none='k')


def log(msg):
    print('[report %s] %s' % (time.strftime('%H:%M:%S'), msg), flush=True)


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


def _fmt(v, p=4):
    if v is None:
        return '—'
    if isinstance(v, bool):
        return 'yes' if v else 'no'
    if isinstance(v, float):
        return ('%.' + str(p) + 'g') % v
    return str(v)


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


def _save(fig, out, name):
    fig.tight_layout()
    path = os.path.join(out, name)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return name


# what the reference predicts of each class where it is not an analytic number (rolling-models.md):
# shown as "as predicted" in the scorecard, not as an error
PREDICTED = dict(
    slope={'A': 'creeps', 'B': 'rolls back', 'C': 'holds', 'D': 'creeps'},
    case0={'B': 'no resistance at rest: tan β ≈ 0'},
    case1={'B': 'never stops'},
)

FIGURE_CAPTIONS = {
    'case1_x.png': 'Case 1, position against time, 2D and 3D. What to see: A, C and D stop at the analytic star; B, '
                   'viscous, never stops and runs off it.',
    'case1_stop.png': 'Case 1, 3D, spin and rolling torque around the stop. What to see: C comes to rest; A and D chatter '
                      '(torque flipping sign every step at rest); B still rolls.',
    'case2_x.png': 'Case 2, rolling up a 10° slope, position against time. What to see: C stops and stays; A creeps back '
                   'down; B rolls back.',
    'case2_stop.png': 'Case 2, 3D, around the stop. What to see: C\'s torque settles at the value that holds the particle; '
                      'A\'s and D\'s flip and the particle creeps.',
    'sandpile_height.png': 'Reduced sandpile, height against time, beside Ai\'s full-size heights (hollow) and the experiment. '
                           'At this size the heights scale down; what to see is C\'s pile at rest while A\'s still sinks.',
    'sandpile_shapes.png': 'Reduced sandpile, the final piles. What to see: B\'s flat heap beside the steeper A and C.',
    'accuracy_cost.png': 'Accuracy against cost: the error of the stop time and distance against wall time per simulated '
                         'second, one line per class and case. What to see: the cheapest setting that reaches 1 % and 0.1 % '
                         '(dotted lines).',
    'sandpile_full_height.png': 'Full-size sandpile (record), height against time beside Ai\'s digitised heights and the '
                                'experiment. What to see: C level from 10 s near Ai\'s C; A lower and still sinking; B lowest.',
    'sandpile_full_piles.png': 'Full-size sandpile (record), each final pile. What to see: the angle of repose per class.',
    'sandpile_mu_r.png': 'Reduced sandpile against μ_r (yade-batch sweep): height and angle of repose. What to see: both grow '
                         'with μ_r for C and A.',
}


def figure_md(name):
    """A figure placed in its section, with the caption that says what to see in it."""
    caption = FIGURE_CAPTIONS.get(name, name)
    return '\n![%s](%s)\n\n*Figure `%s`: %s*\n' % (name, name, name, caption)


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
    """Instruction-count records (scripts/bench_instructions.sh; one, or a list of them), newest first."""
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


def collapsed(summary, body):
    """A long table folded in the HTML (<details>), its Markdown still rendered."""
    return '\n<details markdown="1"><summary>%s</summary>\n\n%s\n\n</details>\n' % (summary, body.strip())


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


HTML_STYLE = ('body{font-family:sans-serif;max-width:1200px;margin:1em auto;line-height:1.4}'
              'table{border-collapse:collapse;margin:0.5em 0;font-size:90%}td,th{border:1px solid #999;padding:2px 6px}'
              'th{background:#eee}img{max-width:100%}summary{cursor:pointer;font-weight:bold}')


def _html(md, out):
    """The report's Markdown as HTML by python3-markdown (tables, Markdown inside <details>), with every
    figure of `out` embedded (data: URI), so that the HTML is one file."""
    import re
    import markdown
    body = markdown.markdown(md, extensions=['tables', 'md_in_html'])

    def embed(m):
        path = os.path.join(out, m.group(1))
        if not os.path.exists(path):
            return m.group(0)
        with open(path, 'rb') as f:
            return 'src="data:image/png;base64,%s"' % base64.b64encode(f.read()).decode()
    body = re.sub(r'src="([^":/]+\.png)"', embed, body)
    return ('<!DOCTYPE html><html><head><meta charset="utf-8"><title>yade-rolling report</title><style>%s</style></head>'
            '<body>%s</body></html>' % (HTML_STYLE, body))


def _benchmark_tables(heading, method, bench, caption, columns, row):
    """One section of benchmark tables: a heading, how it was measured, then for each scene size a
    caption(n, d) line and a table with `columns`, one row(d, variant) list of cells per variant."""
    md = [heading + '\n', method + '\n']
    for n, d in sorted(((k, v) for k, v in bench.items() if not k.startswith("_")), key=lambda kv: int(kv[0])):
        md.append(caption(n, d) + '\n')
        md.append('| ' + ' | '.join(columns) + ' |')
        md.append('|' + '---|' * len(columns))
        for v in d['ratio_to_none']:
            md.append('| ' + ' | '.join([v] + row(d, v)) + ' |')
        md.append('')
    return '\n'.join(md) + '\n'


def _rounds(d):
    """', 60 rounds of 5 steps' (', 8 rounds of 2 x 100 steps' with repeats) as bench_step.py recorded it
    (older files: the rounds only)."""
    if 'steps' in d and d.get('repeats', 1) == 1: return ', %d rounds of %d steps' % (d['rounds'], d['steps'])
    if 'steps' in d: return ', %d rounds of %d x %d steps' % (d['rounds'], d['repeats'], d['steps'])
    return ', %d rounds' % d['rounds'] if 'rounds' in d else ''


def bench_markdown(bench, title='', explained=False):
    """Table of the whole-step benchmark (scripts/bench_step.py output), if it was run; explained: an
    earlier section of the report already says how it was measured."""
    def row(d, v):
        rest = '%.3f' % sum(ms for e, ms in d['engine_ms_per_step'][v].items() if e != 'InteractionLoop') if 'engine_ms_per_step' in d else '—'
        quartiles = '%.3f-%.3f' % tuple(d['ratio_quartiles'][v]) if 'ratio_quartiles' in d else '—'
        return ['%.3f' % d['ms_per_step'][v], '%.3f' % d['ratio_to_none'][v], quartiles, '%.3f' % d['loop_ms_per_step'][v],
                '%.3f' % d['loop_ratio_to_none'][v], rest]
    return _benchmark_tables(
        '## Cost per step%s (whole YADE steps, same scene, same Δt)' % title,
        'Measured as the first "Cost per step" section above says.' if explained else
        'Measured by `yade -n -j1 -x scripts/bench_step.py --n=10000` (`-j2 ... --out=results/bench_step_2threads.json` for 2 threads, '
        '`--scaling --out=results/bench_scaling.json` for the growth with size): a dense hexagonal packing in a rigid box settling under '
        'gravity; every law in a YADE scene of its own, built once from the same positions, and rounds that visit the scenes in turn '
        '(forwards, then backwards), timing a few steps of each (their number under each table), so that the laws compared are timed '
        'within a second of each other, not minutes apart; steps are run by `O.step()`, whose time is exact (`O.run(n, True)` waits in 40 ms sleeps). Ratios are medians over '
        'rounds of the ratio to that round\'s no-rolling time, with the quartiles of those round ratios (half the rounds fall between '
        'them). The laws differ only in the InteractionLoop; the rest of the step (NewtonIntegrator above all) is given to show that it '
        'is the same for every law, up to where each scene\'s memory lies. '
        'Ratio to Law2_ScGeom_FrictPhys_CundallStrack (no rolling); `cohfrict` is YADE\'s '
        'Law2_ScGeom6D_CohFrictPhys_CohesionMoment with rolling resistance on.',
        bench, lambda n, d: '**%s spheres, %d contacts, Δt = %.3g s, %d thread(s)%s**' % (n, d['contacts'], d['dt'], d['threads'], _rounds(d)),
        ['law', 'ms per step', 'ratio to no rolling', 'its quartiles over rounds', 'InteractionLoop ms per step', 'its ratio', 'other engines ms per step'],
        row)


def fused_markdown(steps, scenarios=None, saved_states=None):
    """The fused contact loop from its committed records: `steps` {threads: bench_step.py
    --scaling output with variants none, C and C-fused}, `scenarios` (scripts/fused_scenarios.py) and
    `saved_states` {threads: scripts/fused_ab.py output}."""
    md = ['## Fused contact loop (FusedInteractionLoop) — record\n',
          'Whole YADE steps of bench_step.py\'s settling packing at each size: YADE\'s linear law under `InteractionLoop` (no rolling), '
          'type C under `InteractionLoop`, and type C with the same functors under `FusedInteractionLoop` (the same trajectory, bit for '
          'bit with one thread, tested). Ratios are medians over rounds of the ratio within a round, as in the cost tables. The target '
          'is C fused at most 0.5 x the no-rolling step at 10,000 spheres.\n']
    for threads, rec in sorted(steps.items()):
        pv = rec.get('_provenance', {})
        md.append('**%s thread(s)** (`%s`, commit %s, %s, load average %.1f while measured)\n'
                  % (threads, pv.get('command', '?'), pv.get('commit', '?'), pv.get('date', '?'), pv.get('load_average', float('nan'))))
        md += ['| spheres | contacts (no rolling) | no rolling ms/step | C ms/step | C fused ms/step | C fused / C | C fused / no rolling | C fused: whole step per contact [ns] |',
               '|---|---|---|---|---|---|---|---|']
        for n, d in sorted(((k, v) for k, v in rec.items() if not k.startswith('_')), key=lambda kv: int(kv[0])):
            ms, r = d['ms_per_step'], d['ratio_to_none']
            if 'C-fused' not in ms:
                continue
            md.append('| %s | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.0f |' % (n, d['contacts'], ms['none'], ms['C'], ms['C-fused'],
                      r['C-fused'] / r['C'], r['C-fused'], 1e6 * ms['C-fused'] / d['contacts']))
        md.append('')
    if scenarios:
        pv = scenarios.get('_provenance', {})
        md.append('**The scenarios on it** (`%s`, commit %s, %s, load average %.1f): the sandpile and the triaxial test (sizes and '
                  'simulated spans in the command: the whole run of each, with its Python sampling and checks), each run under both loops in turn; "same" means the recorded results (heights and final positions; stress '
                  'path) are equal bit for bit.\n' % (pv.get('command', '?'), pv.get('commit', '?'), pv.get('date', '?'), pv.get('load_average', float('nan'))))
        md += ['| scenario | class | same results | InteractionLoop wall [s] | fused wall [s] | speed-up |', '|---|---|---|---|---|---|']
        for case in ('sandpile', 'triaxial'):
            for m, d in sorted(scenarios.get(case, {}).items()):
                md.append('| %s | %s | %s | %.1f | %.1f | %.2f x |' % (case, m, 'yes' if d['same'] else '**no**', d['wall_s_interaction_loop'],
                                                                  d['wall_s_fused'], d['speedup']))
        md.append('')
    if saved_states:
        md.append('**On the long runs\' saved states** (`scripts/fused_ab.py`): a checkpoint of the full-size run loaded, its Python '
                  'engines dropped, then stepped in alternating rounds with `InteractionLoop` and `FusedInteractionLoop` swapped in '
                  'place (the same functors); medians over rounds of the ratio within a round. Whole-run wall times (above) scatter '
                  'between consecutive runs on this machine by more than the gain; these ratios do not.\n')
        md += ['| state | threads | bodies | contacts | InteractionLoop ms/step | fused ms/step | fused / InteractionLoop (quartiles) | the loop alone |',
               '|---|---|---|---|---|---|---|---|']
        for threads, rec in sorted(saved_states.items()):
            for name, d in sorted((k, v) for k, v in rec.items() if not k.startswith('_')):
                md.append('| %s | %d | %d | %d | %.3f | %.3f | %.3f (%.3f–%.3f) | %.3f |' % (
                    name, threads, d['bodies'], d['contacts'], d['ms_per_step']['InteractionLoop'], d['ms_per_step']['FusedInteractionLoop'],
                    d['fused_over_interaction_loop'], d['quartiles'][0], d['quartiles'][1], d['loop_fused_over_interaction_loop']))
        md.append('')
        for threads, rec in sorted(saved_states.items()):
            pv = rec.get('_provenance', {})
            md.append('%d thread(s): `%s`, commit %s, %s, load average %.1f.' % (threads, pv.get('command', '?'), pv.get('commit', '?'),
                                                                               pv.get('date', '?'), pv.get('load_average', float('nan'))))
        md.append('')
    return '\n'.join(md) + '\n'


def _contact_arrays_record(name, rec, labels):
    pv = rec.get('_provenance', {})
    md = ['From %s (`%s`, commit %s, %s, load average %.1f):\n'
          % (name, pv.get('command', '?'), pv.get('commit', '?'), pv.get('date', '?'), pv.get('load_average', float('nan')))]
    for n, d in sorted(((k, v) for k, v in rec.items() if not k.startswith('_')), key=lambda kv: int(kv[0])):
        counts = d.get('fused_loop_counts', {}).get('C-arrays', {})
        md.append('**%s spheres, %s thread(s)**, %s interactions, %s of them stepped from rows\n'
                  % (n, d.get('threads', '?'), counts.get('interactions', '?'), counts.get('arrays', '?')))
        md += ['| variant | ms per step | ratio to no rolling | quartiles | loop alone, ratio |', '|---|---|---|---|---|']
        for v in ('none', 'C', 'C-fused', 'C-arrays'):
            if v in d['ms_per_step']:
                q = d['ratio_quartiles'][v]
                md.append('| %s | %.3f | %.3f | %.3f–%.3f | %.3f |' % (labels[v], d['ms_per_step'][v], d['ratio_to_none'][v], q[0], q[1],
                                                                    d['loop_ratio_to_none'][v]))
        md.append('')
    return md


def contact_arrays_markdown(records, scenarios=()):
    """FusedInteractionLoop.contactArrays from its committed records: `records` [(name, record)] of
    scripts/bench_step.py with the variants none, C, C-fused and C-arrays (whole step and loop, against
    the no-rolling law), each tabled, and `scenarios`, records of scripts/fused_scenarios.py --arrays=1
    (the sandpile without and with the arrays), each tabled."""
    labels = {'none': 'linear law (no rolling), InteractionLoop', 'C': 'type C, InteractionLoop', 'C-fused': 'type C, FusedInteractionLoop',
              'C-arrays': 'type C, FusedInteractionLoop with contactArrays'}
    md = ['## Contact arrays (FusedInteractionLoop.contactArrays) — record\n',
          'Type C contacts between two spheres stepped from rows of the loop\'s own (the same trajectory bit for bit, tested). '
          'Ratios are medians over rounds of the ratio within a round, quartiles in brackets. Issue 39\'s target is C at most '
          '0.5 x the no-rolling step at 10,000 spheres with one thread.\n']
    for name, rec in records:
        md += _contact_arrays_record(name, rec, labels)
    for pile in scenarios:
        pv = pile.get('_provenance', {})
        md.append('**The sandpile on it** (`%s`, commit %s, %s, load average %.1f): the whole reduced run under FusedInteractionLoop '
                  'without and with the arrays, in turn; "same" means heights and final positions equal bit for bit.\n'
                  % (pv.get('command', '?'), pv.get('commit', '?'), pv.get('date', '?'), pv.get('load_average', float('nan'))))
        md += ['| class | same results | without arrays wall [s] | with arrays wall [s] | speed-up |', '|---|---|---|---|---|']
        for m, d in sorted(pile.get('sandpile', {}).items()):
            md.append('| %s | %s | %.1f | %.1f | %.2f x |' % (m, 'yes' if d['same'] else '**no**', d['wall_s_interaction_loop'], d['wall_s_fused'], d['speedup']))
        md.append('')
    return '\n'.join(md) + '\n'


# what each Google Benchmark of bench/kernel_bench.cpp times (the kernel alone, no YADE)
KERNEL_BENCHMARKS = {
    'A/plain': 'type A, directional constant torque',
    'A/limiter': 'type A with the one-step limiter (limitToStep)',
    'B/objective': 'type B with the default speed R_r|omega_t|',
    'B/radiusWeighted': 'type B with the radius-weighted speed',
    'C/spring_only': 'type C, spring and cap (eta_r = 0)',
    'C/with_dashpot': 'type C with the dashpot',
    'C/with_dashpot_twisting': 'type C with the dashpot and twisting',
    'D': 'type D, its two torques by two scalar calls',
    'Dpair': 'type D as the law computes them (both in one call, SSE2 lanes)',
}


def kernels_markdown(data):
    """Table of the kernel benchmark (build/kernel_bench --benchmark_out=... --benchmark_out_format=json)."""
    md = ['## Kernels: ns per contact update (Google Benchmark, no YADE)\n',
          'Measured by `build/kernel_bench --benchmark_min_time=0.3 --benchmark_out=results/kernel_bench.json '
          '--benchmark_out_format=json` (`bash scripts/run.sh bench` runs it): each kernel over 4096 contacts\' worth of '
          'spins and normals, the time per contact update.\n']
    ctx = data.get('context', {})
    if ctx:
        md.append('**%s CPU(s) at %s MHz, %s**\n' % (ctx.get('num_cpus', '?'), ctx.get('mhz_per_cpu', '?'), ctx.get('date', '')))
    md += ['| kernel | what | ns per contact update |', '|---|---|---|']
    for b in data['benchmarks']:
        name = b['name'].split('/min_time')[0]
        if b.get('run_type', 'iteration') != 'iteration' or 'items_per_second' not in b:
            continue
        md.append('| %s | %s | %.2f |' % (name, KERNEL_BENCHMARKS.get(name, ''), 1e9 / b['items_per_second']))
    return '\n'.join(md) + '\n\n'


def instructions_markdown(bench, source=None):
    """Table of the instruction counts (scripts/bench_instructions.sh output; `source`: the committed
    record it was read from, whose command, commit and date are stated)."""
    pv = bench.get('_provenance')
    made = (' Read from `%s` (`%s`, commit %s, %s); `hertz-*` are the Hertz-Mindlin family, whose ratios are to the linear '
            'law: divide by `hertz-none`\'s for the cost over Mindlin alone.' % (source, pv['command'], pv['commit'], pv['date'])) if source and pv else ''
    return _benchmark_tables(
        '## Instructions per step (callgrind; repeatable on a busy machine)' + (' — record' if source else ''),
        made + ' Measured by `bash scripts/bench_instructions.sh --n=3000`: the packing of the timed benchmark, 20 steps after 20 of '
        'warm-up, all engines counted by valgrind\'s callgrind. Instructions are not seconds (memory traffic is not in them), '
        'but they do not move with the load of the machine, so they resolve differences of a per cent: `A-bare` and `C-bare` '
        'are the laws with their optional effects compiled out, to be compared with `A` and `C-nodashpot`, which have them '
        'switched off.',
        bench, lambda n, d: '**%s spheres, %d contacts, %d steps counted**' % (n, d['contacts'], d['steps']),
        ['law', 'instructions per step', 'ratio to no rolling', 'extra instructions per contact'],
        lambda d, v: ['%.4g' % d['instructions_per_step'][v], '%.4f' % d['ratio_to_none'][v], '%.0f' % d['instructions_per_contact_over_none'][v]])


def cache_markdown(bench):
    """Table of the simulated cache misses (scripts/bench_instructions.sh --cache output), if it was run."""
    return _benchmark_tables(
        '## Memory traffic per step (callgrind\'s cache model; repeatable on a busy machine)',
        'Measured by `bash scripts/bench_instructions.sh --cache --n=10000 --steps=10`: as the instruction counts, with valgrind simulating '
        'the caches. The cycle estimate is callgrind\'s usual one, instructions + 10 x L1 misses + 100 x last-level misses: a model '
        '(hardware prefetch hides part of the misses), but one that does not move with the load of the machine, unlike the timings.',
        bench, lambda n, d: '**%s spheres, %d contacts, %d steps counted; %s**' % (n, d['contacts'], d['steps'], d.get('cache_model', '')),
        ['law', 'instructions: ratio to no rolling', 'L1 misses per step', 'last-level misses per step', 'extra last-level misses per contact',
         'cycle estimate: ratio to no rolling'],
        lambda d, v: ['%.4f' % d['ratio_to_none'][v], '%.4g' % d['l1_misses_per_step'][v], '%.4g' % d['ll_misses_per_step'][v],
                      '%.2f' % d['ll_misses_per_contact_over_none'][v], '%.4f' % d['cycle_estimate_ratio_to_none'][v]])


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
    from . import pile_geometry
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


# ---------------------------------------------------------------------------------------------
# the HTML as a reader sees it: loaded in a headless browser (Debian's chromium)

_BROWSER_CHECK = """<script>
window.addEventListener('load', function () {
  var imgs = document.images, loaded = 0;
  for (var i = 0; i < imgs.length; i++) if (imgs[i].complete && imgs[i].naturalWidth > 0) loaded++;
  var first = document.querySelector('table'), heading = null, n = first;
  while (n && !heading) { n = n.previousElementSibling; if (n && /^H[1-6]$/.test(n.tagName)) heading = n.textContent; }
  var text = document.body.innerText;
  var tables = document.querySelectorAll('table'), beforeFirstLong = 0, els = document.body.querySelectorAll('img, table');
  document.body.setAttribute('data-check', JSON.stringify({
    images: imgs.length, loaded: loaded, tables: tables.length, first_table_heading: heading,
    raw_markdown: ['**', '|---', '![', '](', '<details'].filter(function (m) { return text.indexOf(m) >= 0; }),
    details: document.querySelectorAll('details').length, headings: Array.prototype.map.call(document.querySelectorAll('h2'), function (h) { return h.textContent; })}));
});
</script>"""


def browser_check(html_path, browser='chromium', timeout=120):
    """Load the report in a headless browser and return what it saw (dict): images and how many loaded,
    the heading above the first table, any Markdown left raw in the text, the <details> and the h2
    headings. None when the browser is not installed."""
    import re
    import shutil
    import subprocess
    import tempfile
    exe = shutil.which(browser)
    if exe is None:
        return None
    with open(html_path) as f:
        html = f.read()
    probe = os.path.join(tempfile.mkdtemp(), 'probe.html')
    with open(probe, 'w') as f:
        f.write(html.replace('</body>', _BROWSER_CHECK + '</body>'))
    r = subprocess.run([exe, '--headless', '--no-sandbox', '--disable-gpu', '--virtual-time-budget=10000', '--dump-dom',
                        'file://' + probe], capture_output=True, text=True, timeout=timeout)
    m = re.search(r'data-check="([^"]*)"', r.stdout)
    if not m:
        raise RuntimeError('the browser did not run the check: %s' % (r.stderr[-2000:] or r.stdout[-2000:]))
    import html as htmllib
    return json.loads(htmllib.unescape(m.group(1)))



# ---------------------------------------------------------------------------------------------
# the periodic triaxial tests: read from their committed record (records/triaxial.json), never re-run

TRIAXIAL_NAMES = {'cohfrict': "YADE CohesionMoment (anchor)", 'none': 'no rolling resistance (CundallStrack)'}


def batch_jobs(table_path):
    """(model, mu_r) of every line of a yade-batch table with those columns (scripts/triaxial.table),
    read by YADE's own table reader."""
    from yade.utils import TableParamReader
    return [(v['model'].strip('\'"'), float(v['mu_r'])) for _, v in sorted(TableParamReader(table_path).paramDict().items())]


def triaxial_facts(record, jobs=()):
    """Per class (seed 1): friction angles against mu_r, the trend checks the literature suggests, C against
    YADE's moment law, and the whole-run wall time against the no-rolling law; with `jobs` (batch_jobs
    of the table), those not in the record yet."""
    by, seeds = {}, {}
    for r in record.get('runs', []):
        if r['spec'].get('seed', 1) == 1:
            by.setdefault(r['model'], []).append(r)
        else:   # further seeds of a job: its seed scatter, kept out of the curves
            seeds.setdefault((r['model'], r['spec']['mu_r']), []).append(r)
    for runs in by.values():
        runs.sort(key=lambda r: r['spec']['mu_r'])
    facts = dict(models={}, scatter=[], seed_costs=[], jobs=len(jobs),
                 missing=['%s %g' % (m, mu) for m, mu in jobs if not any(abs(r['spec']['mu_r'] - mu) < 1e-12 for r in by.get(m, []))])
    base = by.get('none', [None])[0]
    for m, runs in sorted(by.items()):
        mus = [r['spec']['mu_r'] for r in runs]
        cs = [r.get('phi_cs_deg') for r in runs]
        d = dict(mu_r=mus, phi_peak=[r.get('phi_peak_deg') for r in runs], phi_cs=cs, psi_max=[r.get('psi_max_deg') for r in runs],
                 coordination=[r.get('coordination_final') for r in runs], mobilised=[r.get('mobilised_final') for r in runs],
                 wall=[r['wall_time'] for r in runs], cpu=[r.get('cpu_time') for r in runs])
        if base and base['wall_time'] > 0:
            d['wall_ratio'] = [w / base['wall_time'] for w in d['wall']]
        # CPU time (recorded from commit df3ec5a on): hardly affected by the other jobs beside a run,
        # unlike the wall time, so it is the ratio that compares runs made at different loads
        if base and base.get('cpu_time'):
            d['cpu_ratio'] = [None if c is None else c / base['cpu_time'] for c in d['cpu']]
        if len(runs) >= 3 and all(c is not None for c in cs):
            d['rises'] = cs[-1] > cs[0]
            d['peak_rises'] = d['phi_peak'][-1] > d['phi_peak'][0]
            steps = [b - a for a, b in zip(cs, cs[1:])]
            d['levels_off'] = len(steps) >= 2 and steps[-1] < max(steps)   # the last increase is not the largest
        facts['models'][m] = d
    for (m, mu), others in sorted(seeds.items()):
        if base and base.get('cpu_time'):
            facts['seed_costs'] += [dict(model=m, mu_r=mu, seed=r['spec']['seed'], cpu=r['cpu_time'], cpu_ratio=r['cpu_time'] / base['cpu_time'])
                                    for r in others if r.get('cpu_time')]
        first = [r for r in by.get(m, []) if abs(r['spec']['mu_r'] - mu) < 1e-12]
        if first:
            for key in ('phi_peak_deg', 'phi_cs_deg'):
                v = [first[0].get(key)] + [r.get(key) for r in others]
                if None not in v:
                    facts['scatter'].append(dict(model=m, mu_r=mu, angle=key, seeds=[1] + [r['spec']['seed'] for r in others],
                                                 values=v, spread=max(v) - min(v)))
    if 'C' in facts['models'] and 'cohfrict' in facts['models']:
        c, y = facts['models']['C'], facts['models']['cohfrict']
        common = [mu for mu in c['mu_r'] if mu in y['mu_r']]
        facts['C_vs_anchor'] = [(mu, c['phi_cs'][c['mu_r'].index(mu)], y['phi_cs'][y['mu_r'].index(mu)]) for mu in common]
    return facts


def _cpu_scatter(facts):
    """The spread of CPU-time ratios within each class over its mu_r (the same work per step, give or
    take the contacts), as a sentence."""
    spreads = []
    for m, d in facts['models'].items():
        ratios = [x for x in d.get('cpu_ratio', []) if x is not None]
        if len(ratios) >= 2:
            spreads.append((m, min(ratios), max(ratios)))
    if not spreads:
        return 'not yet measured (fewer than two runs of a class with CPU time)'
    return 'within a class, over μ_r, the ratio ranges over ' + ', '.join('%s %.2f–%.2f' % (TRIAXIAL_NAMES.get(m, m), lo, hi) for m, lo, hi in spreads) + \
        ' (the other job beside each run shares the memory bus and caches)'


def triaxial_markdown(record, out, noise=None, jobs=()):
    """Section on the triaxial record, its table and its two figures; with `noise` (the record of
    scripts/triaxial_noise.py), the step-scale fluctuations of each class; with `jobs` (batch_jobs of
    scripts/triaxial.table), how much of the table the record holds."""
    if not record or not record.get('runs'):
        return ('\n## Periodic triaxial tests\n\nNo finished job in `records/triaxial.json` yet: `bash scripts/run.sh triaxial` runs '
                '(and resumes) them.\n'), []
    full = record
    # the curves, tables and figures of the linear family; the calibration below has both families
    record = dict(record, runs=[r for r in record['runs'] if run_family(r) == 'linear'])
    if not record['runs']:
        return '\n## Periodic triaxial tests (record)\n' + '\n'.join(calibration_markdown(full)) + '\n', []
    f = triaxial_facts(record, jobs)
    spec = record['runs'][0]['spec']
    md = ['\n## Periodic triaxial tests (record)\n',
          'Read from `records/triaxial.json` (`%s`, commit %s, %s; %d finished jobs): %d spheres (radii %g mm ± %d %%) in a periodic '
          'cell, isotropic compression to %g kPa, then drained compression along z at %g/s (inertial number %.1e) to %g %% axial strain, '
          'μ_s = %g, local damping %g. Friction angles from sin φ = (σ1 − σ3)/(σ1 + σ3): peak, and critical state as the mean over the '
          'last fifth of the strain; ψ_max the largest dilatancy angle (negative: the packing only contracts).\n'
          % (record['command'], record['commit'], record['date'], len(record['runs']), record['runs'][0]['n'], 1e3 * spec['radius'],
             100 * spec['fuzz'], spec['confining'] / 1e3, spec['strain_rate'], record['runs'][0]['inertial_number'], 100 * spec['axial_strain'],
             spec['mu_s'], spec['damping']),
          'Cost: the whole run\'s wall time, and its CPU time where recorded (jobs started from commit df3ec5a on), each against '
          'the no-rolling law\'s run. The jobs ran beside other long jobs at varying load, so the wall-time ratio is not a cost '
          'ratio; the CPU time is the one to compare, within its own scatter: %s. The per-step cost measured without that '
          'scatter is the instruction count (Performance).\n' % _cpu_scatter(f),
          '| class | μ_r | φ_peak [deg] | φ_cs [deg] | ψ_max [deg] | coordination | at full rolling mobilisation | wall time [s] | wall / no rolling | CPU time [s] | CPU / no rolling |',
          '|---|---|---|---|---|---|---|---|---|---|---|']
    for m, d in f['models'].items():
        for i, mu in enumerate(d['mu_r']):
            cpu_ratio = d.get('cpu_ratio', [None] * len(d['mu_r']))[i]
            md.append('| %s | %g | %s | %s | %s | %s | %s | %.0f | %s | %s | %s |' % (
                TRIAXIAL_NAMES.get(m, m), mu, _fmt(d['phi_peak'][i], 3), _fmt(d['phi_cs'][i], 3), _fmt(d['psi_max'][i], 3),
                _fmt(d['coordination'][i], 3), _fmt(d['mobilised'][i], 2), d['wall'][i],
                '%.2f' % d['wall_ratio'][i] if 'wall_ratio' in d else '—', '—' if d['cpu'][i] is None else '%.0f' % d['cpu'][i], '—' if cpu_ratio is None else '%.2f' % cpu_ratio))
    md.append('')
    if f['jobs']:
        md.append('- Matrix: %d of the %d jobs of `scripts/triaxial.table` are in the record%s.' % (
            f['jobs'] - len(f['missing']), f['jobs'], '; still to run: ' + ', '.join(f['missing']) if f['missing'] else ''))
    for m, d in f['models'].items():
        if 'rises' in d:
            md.append('- %s: φ_cs %s from μ_r = %g to %g (%.1f → %.1f deg)%s; φ_peak %s (%.1f → %.1f deg).' % (
                TRIAXIAL_NAMES.get(m, m), 'rises' if d['rises'] else 'does not rise', d['mu_r'][0], d['mu_r'][-1], d['phi_cs'][0], d['phi_cs'][-1],
                '' if not d['rises'] else ', levelling off' if d.get('levels_off') else ', not levelling off', 'rises' if d['peak_rises'] else 'does not rise',
                d['phi_peak'][0], d['phi_peak'][-1]))
    for sc in f['scatter']:
        md.append('- Seed scatter, %s at μ_r = %g, %s: %s deg over seeds %s, spread %.2f deg.' % (
            TRIAXIAL_NAMES.get(sc['model'], sc['model']), sc['mu_r'], 'φ_peak' if sc['angle'] == 'phi_peak_deg' else 'φ_cs',
            ' / '.join('%.2f' % v for v in sc['values']), ', '.join(str(x) for x in sc['seeds']), sc['spread']))
    for sc in f['seed_costs']:
        md.append('- Cost, %s at μ_r = %g, seed %d: CPU time %.0f s, %.2f × the no-rolling law\'s.' % (
            TRIAXIAL_NAMES.get(sc['model'], sc['model']), sc['mu_r'], sc['seed'], sc['cpu'], sc['cpu_ratio']))
    if f.get('C_vs_anchor'):
        md.append('- C against YADE\'s moment law, φ_cs: ' + '; '.join('μ_r = %g: %.1f vs %.1f deg' % t for t in f['C_vs_anchor'] if None not in t) + '.')
    figs = []
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    target = 0.1
    for m, runs in sorted((m, [r for r in record['runs'] if r['model'] == m and r['spec'].get('seed', 1) == 1]) for m in f['models']):
        sel = [r for r in runs if abs(r['spec']['mu_r'] - target) < 1e-12] or ([r for r in runs] if m == 'none' else [])
        for r in sel[:1]:
            rows = [x for x in r['rows'] if x['sin_phi'] is not None]
            axes[0].plot([x['axial'] for x in rows], [x['sin_phi'] for x in rows], color=COLORS.get(m, 'k'), label=TRIAXIAL_NAMES.get(m, m))
            axes[1].plot([x['axial'] for x in rows], [x['volumetric'] for x in rows], color=COLORS.get(m, 'k'))
    axes[0].set_ylabel('sin φ = (σ1−σ3)/(σ1+σ3)')
    axes[1].set_ylabel('volumetric strain (compression +)')
    for ax in axes:
        ax.set_xlabel('axial strain')
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    axes[0].set_title('μ_r = %g' % target)
    name = _save(fig, out, 'triaxial_curves.png')
    FIGURE_CAPTIONS[name] = ('Triaxial tests at μ_r = %g: stress ratio and volumetric strain against axial strain, one line per class '
                             '(and the no-rolling law), sampled every 0.2 %% of strain. What to see: how much strength rolling resistance adds. A\'s and '
                             'D\'s chatter is a step-scale effect: the chatter table measures it.' % target)
    figs.append(name)
    fig, ax = plt.subplots(figsize=(6, 4))
    # the curves are of seed 1; the band is the seed scatter measured where a point has further seeds
    # (half the largest spread of phi_cs, about every point), so a reader sees what a difference of a
    # degree is worth
    spreads = [sc['spread'] for sc in f['scatter'] if sc['angle'] == 'phi_cs_deg']
    half = 0.5 * max(spreads) if spreads else None
    for m, d in f['models'].items():
        ax.plot(d['mu_r'], d['phi_cs'], 'o-', color=COLORS.get(m, 'k'), label=TRIAXIAL_NAMES.get(m, m))
        if half and None not in d['phi_cs']:
            ax.fill_between(d['mu_r'], [v - half for v in d['phi_cs']], [v + half for v in d['phi_cs']], color=COLORS.get(m, 'k'), alpha=0.15)
    ax.axhline(CALIBRATION_TARGETS[0][1], color='gray', ls='--', lw=0.8)
    ax.set_xlabel('μ_r')
    ax.set_ylabel('critical-state friction angle [deg]')
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    name = _save(fig, out, 'triaxial_phi.png')
    FIGURE_CAPTIONS[name] = ('Critical-state friction angle against μ_r per class (seed 1)%s; the dashed line is the example target of %g°. '
                             'What to see: the rise with μ_r and whether it levels off; C beside YADE\'s moment law; which classes reach the target.'
                             % ((', with the seed scatter as a band: ± %.2f°, half the largest spread of the points with further seeds' % half) if half else '',
                                CALIBRATION_TARGETS[0][1]))
    figs.append(name)
    md[2:2] = [figure_md(n) for n in figs]   # under the heading and the source paragraph, before the table
    md += calibration_markdown(full)
    if noise and noise.get('runs'):
        md += noise_markdown(noise)
    return '\n'.join(md) + '\n', figs


# a calibration met only within the uncertainty at the highest (or lowest) measured mu_r: no crossing measured
AT_END = ', at the measured end, within the uncertainty'
CALIBRATION_TARGETS = (('phi_cs_deg', 30.0, 0.5), ('phi_peak_deg', 30.0, 0.5))


def calibration_markdown(record):
    """What mu_r each class needs for the example targets, on each contact family, from the record's
    measured points alone (yade_rolling.calibrate.interpolate; scripts/calibrate.py runs further points
    where a user needs them)."""
    from . import calibrate as cal
    families = [fam for fam in ('linear', 'hertz') if any(run_family(r) == fam for r in record['runs'])]
    rows = [(m, fam, [r for r in record['runs'] if run_family(r) == fam]) for fam in families
            for m in ('A', 'B', 'C', 'D', 'cohfrict') if any(r['model'] == m and run_family(r) == fam for r in record['runs'])]
    md = ['\n### Calibrating μ_r to a friction angle\n',
          'μ_r each class needs for an example laboratory value, from the points above alone (`bash scripts/run.sh calibrate '
          '--model=X --family=F --target=30 --sigma=0.5 --dry`; without `--dry` it runs the points it lacks, docs/models.md): the crossing of the '
          'measured curve, with the target\'s 0.5° and a 0.5° seed scatter carried through its slope; "unreachable" where the class stays '
          'below the target over μ_r = 0…0.5, with the most it gives. The angle-of-repose target: "Angle of repose" below.\n',
          '| class | family | ' + ' | '.join('%s = %g° ± %g°' % (k.replace('_deg', '').replace('phi_', 'φ_'), t, sd) for k, t, sd in CALIBRATION_TARGETS) + ' |',
          '|---|---|' + '---|' * len(CALIBRATION_TARGETS)]
    for m, fam, runs in rows:
        cells = []
        for key, target, sd in CALIBRATION_TARGETS:
            store = cal.records_store(runs, m, key)
            mus = cal.measured_mus(runs, m)
            pts = [cal.Point(mu, list(store(mu, tuple(range(1, 10))).values())) for mu in mus]
            pts = [p for p in pts if p.values]
            if len(pts) < 2:
                cells.append('%d point measured' % len(pts))
                continue
            res = cal.interpolate(pts, target, sd, scatter=0.5)
            if res.status == 'interpolated':
                cells.append('μ_r = %.3f [%.3f, %.3f]' % (res.mu_r, res.interval[0], res.interval[1]) + (AT_END if res.at_end else ''))
            elif res.status == 'unreachable-above':
                cells.append('unreachable (at most %.1f°)' % res.highest)
            else:
                cells.append(res.status)
        md.append('| %s | %s | %s |' % (TRIAXIAL_NAMES.get(m, m), fam, ' | '.join(cells)))
    return md


def searches_markdown(searches):
    """The real searches of scripts/calibrate.py (their --out files, records/calibrations/): per class,
    family and target, the answer with its interval, the points (reused ones among them), the runs made
    and the wall time."""
    names = {'angle_deg': 'angle of repose', 'phi_cs_deg': 'φ_cs', 'phi_peak_deg': 'φ_peak'}
    md = ['\n### Calibration searches run\n',
          'Searches of `scripts/calibrate.py` that ran their missing points (`records/calibrations/`, each its `--out` file): '
          'the ends reused from the records where measured, then regula falsi until a point\'s seed mean is within the combined '
          'uncertainty. μ_r is the crossing of the measured curve, its interval the tolerance through the local slope.\n',
          '| class | family | target | result | points (μ_r: mean) | runs made | wall time | commit, date |',
          '|---|---|---|---|---|---|---|---|']
    for d in sorted(searches, key=lambda d: (d['observable'], d['model'], d['family'])):
        res = ('μ_r = %.3f [%.3f, %.3f]' % (d['mu_r'], d['interval'][0], d['interval'][1])) if d.get('interval') else d['status']
        if d['status'].startswith('unreachable'):
            res = 'unreachable (at most %.1f°)' % d['highest']
        pts = ', '.join('%.3g: %.1f' % (p['mu_r'], sum(p['values']) / len(p['values'])) for p in d['points'] if p['values'])
        md.append('| %s | %s | %s %g° ± %g° (seeds %s) | %s | %s | %d | %.0f s | %s, %s |' % (
            d['model'], d['family'], names.get(d['observable'], d['observable']), d['target'], d['target_sigma'],
            ','.join(str(s) for s in d['seeds']), res, pts, len(d['runs_made']), d['wall_time'], d['commit'], d['date'][:10]))
    return '\n'.join(md) + '\n'


def noise_facts(noise):
    """Per class: spin jitter and stress noise, held and sheared, and their ratios to type C's."""
    by = {r['model']: r for r in noise['runs']}
    facts = {}
    for m, r in by.items():
        d = {'%s_%s' % (k, ph): r[ph][k] for ph in ('held', 'sheared') for k in ('spin_jitter', 'stress_noise')}
        if 'C' in by:
            for ph in ('held', 'sheared'):
                d['noise_vs_C_%s' % ph] = r[ph]['stress_noise'] / by['C'][ph]['stress_noise']
        facts[m] = d
    return facts


def noise_markdown(noise):
    """Table and finding of scripts/triaxial_noise.py's record: at-rest chatter in spins and stress."""
    f = noise_facts(noise)
    r0 = noise['runs'][0]
    md = ['', '**At-rest chatter** (`%s`, commit %s, %s): from each job\'s final state (30 %% strain), %d steps with the axial strain '
          'held (a vanishing strain rate) and %d at the test\'s rate. Spin jitter: the mean step-to-step change of the spheres\' angular '
          'velocities over their mean magnitude (about 2 when spins flip sign at every step). Stress noise: the rms of sin φ about its moving '
          'mean over %d steps.' % (noise['command'], noise['commit'], noise['date'], r0['held']['steps'], r0['sheared']['steps'], r0['held']['window']), '',
          '| class | μ_r | spin jitter, held | spin jitter, sheared | stress noise, held | stress noise, sheared | noise / C\'s, held | noise / C\'s, sheared |',
          '|---|---|---|---|---|---|---|---|']
    for r in noise['runs']:
        d = f[r['model']]
        md.append('| %s | %g | %.3f | %.3f | %.2e | %.2e | %s | %s |' % (
            TRIAXIAL_NAMES.get(r['model'], r['model']), r['mu_r'], d['spin_jitter_held'], d['spin_jitter_sheared'], d['stress_noise_held'],
            d['stress_noise_sheared'], *('—' if d.get(k) is None else '%.2f' % d[k] for k in ('noise_vs_C_held', 'noise_vs_C_sheared'))))
    if 'C' in f:
        chatter = [m for m in ('A', 'D') if m in f]
        md += ['', '- Chatter, as measured: %s; C %.3f. Stress noise against C\'s with the strain held: %s.' % (
            '; '.join('%s\'s spins flip at every step (jitter %.2f held)' % (m, f[m]['spin_jitter_held']) for m in chatter) or 'A and D not measured',
            f['C']['spin_jitter_held'], ', '.join('%s %.1f ×' % (TRIAXIAL_NAMES.get(m, m), f[m]['noise_vs_C_held']) for m in f if m != 'C'))]
    return md


# ---------------------------------------------------------------------------------------------
# other codes (scripts/peers.py -> results/peers*.json, tabled when present)

def peers_markdown(data):
    """The cross-code tables: Cases 1 and 2 and the hold, LIGGGHTS's rolling models beside ours."""
    if not data or not data.get('rows'):
        return ''
    md = ['\n## The same benchmarks in LIGGGHTS and LAMMPS\n',
          'From `results/peers.json` (`%s`, %s, %s): one sphere on a flat wall, the same linear contact in both codes (k_n = E r, '
          'k_t = 0.3 k_n, no normal or tangential dashpot, μ_s = 0.8, μ_r = 0.2) and the same time step (0.1 × our stable step); '
          'LIGGGHTS\'s `cdt` is our A, `epsd` our C (rule aigner3D, η_r = 0.3), `epsd2` our C with the shear rule and no dashpot, '
          '`epsd3` our C with the factor rule (factor 3); LAMMPS\'s `rolling sds` our C with the same k_r and C_r (divided by R², its '
          'rolling displacement is R θ). The hold: at rest on a slope of 0.9 arctan μ_r for 0.5 s.\n'
          % (data['command'], data.get('liggghts', 'LIGGGHTS'), data['date']),
          '| case | other code\'s model | ours | stop time error: ours / theirs | distance error: ours / theirs | residual spin [rad/s]: ours / theirs |',
          '|---|---|---|---|---|---|']
    pct = lambda v: '—' if v is None else '%+.3f %%' % (100 * v)   # noqa: E731
    for r in data['rows']:
        a, b = r['yade_rolling'], r['liggghts_result']
        if r['case'] == 'hold':
            continue
        md.append('| %s | %s | %s | %s / %s | %s / %s | %s / %s |' % (
            r['case'], r['liggghts'], r['ours'], pct(a.get('t_stop_error')), pct(b.get('t_stop_error')), pct(a.get('distance_error')),
            pct(b.get('distance_error')), _fmt(a.get('chatter_omega'), 2), _fmt(b.get('chatter_omega'), 2)))
    holds = [r for r in data['rows'] if r['case'] == 'hold']
    if holds:
        md += ['', '| hold at %.2f° (0.9 arctan μ_r): other code\'s model | ours | drift in 0.5 s [m]: ours / theirs | residual spin [rad/s]: ours / theirs |' % holds[0]['slope_deg'],
               '|---|---|---|---|']
        for r in holds:
            a, b = r['yade_rolling'], r['liggghts_result']
            md.append('| %s | %s | %s / %s | %s / %s |' % (r['liggghts'], r['ours'], _fmt(a['drift'], 3), _fmt(b['drift'], 3),
                                                      _fmt(a['residual_spin'], 2), _fmt(b['residual_spin'], 2)))
    return '\n'.join(md) + '\n'


def peers_cost_markdown(cost, ours=None):
    """The whole-step cost across codes: each code's rolling models as ratios to its own no-rolling step,
    and the absolute time per step and per contact, ours (bench_step.py) beside theirs."""
    if not cost or not cost.get('codes'):
        return ''
    ours_d = None
    if ours:
        sizes = [k for k in ours if not k.startswith('_')]
        ours_d = ours[sizes[0]] if sizes else None
    contacts = ours_d['contacts'] if ours_d else None
    md = ['\n## Whole-step cost in LIGGGHTS, LAMMPS and here\n',
          'From `results/peers_cost.json` (`%s`, %s): bench_step.py\'s settled packing of %d spheres exported to both codes (same '
          'positions, box, k_n, k_t, μ_s, μ_r, Δt = %.3g s), %d steps timed per run after 20 of warm-up, %d interleaved rounds '
          '(medians). Ours from `results/peers_yade_step.json` (bench_step.py on the same packing, 1 thread). Per contact: the step '
          'divided by our count of contacts (%s), the same packing for every code.\n'
          % (cost['command'], cost['date'], cost['spheres'], cost['dt'], cost['steps'], cost['rounds'], contacts if contacts else '—'),
          '| code | ranks | rolling model | ms per step | ratio to the same code without rolling | ns per contact and step |',
          '|---|---|---|---|---|---|']
    if ours_d:
        for v in ours_d['ms_per_step']:
            md.append('| YADE + yade-rolling | 1 | %s | %.3f | %.3f | %.0f |' % (v, ours_d['ms_per_step'][v], ours_d['ratio_to_none'][v],
                                                                           1e6 * ours_d['ms_per_step'][v] / contacts))
    for code, by_ranks in cost['codes'].items():
        for ranks, d in sorted(by_ranks.items()):
            for m, ms in d['ms_per_step'].items():
                md.append('| %s | %s | %s | %.3f | %.3f | %s |' % (code, ranks, m, ms, d['ratio_to_none'][m],
                                                                 '%.0f' % (1e6 * ms / contacts) if contacts else '—'))
    return '\n'.join(md) + '\n'


def peers_hertz_markdown(record):
    """Section on records/peers_hertz.json: the Hertz-Mindlin family beside LIGGGHTS's `model hertz`
    (cdt: our A, epsd: our C), the cases and the near-critical holds."""
    rows = record['rows']
    md = ['\n## The Hertz–Mindlin family in LIGGGHTS (record)\n',
          'Read from `records/peers_hertz.json` (`%s`, commit %s, %s): one sphere on a flat wall (r = 5 mm, E = 40 MPa, ν = 0.3, '
          'μ_s = 0.8, μ_r = 0.2, no dashpots), our Hertz–Mindlin laws beside %s, the same time step. LIGGGHTS takes the wall as flat '
          '(R* = r) where YADE\'s Mindlin takes R* = r/2: its E is ours / √2, which makes both forces the same.\n'
          % (record['command'], record['commit'], record['date'][:10], record['liggghts']),
          '| case | LIGGGHTS model | ours | distance [m]: ours / theirs | at rest from [s]: ours / theirs |', '|---|---|---|---|---|']
    for r in rows:
        if r['case'] == 'hold':
            continue
        a, b = r['yade_rolling'], r['liggghts_result']
        md.append('| %s | %s | %s | %.5f / %.5f | %s / %s |' % (r['case'], r['liggghts'], r['ours'], a['distance'], b['distance'],
                                                               _fmt(a['t_rest'], 4), _fmt(b['t_rest'], 4)))
    holds = [r for r in rows if r['case'] == 'hold']
    if holds:
        md += ['', '| C at rest below arctan μ_r (0.8 s, Δt = 1e-5 s) | slip [µm]: ours / LIGGGHTS epsd |', '|---|---|']
        mark = lambda x: '%.1f%s' % (x['slip_um'], '' if x['at_rest'] else ' (moving)')   # noqa: E731
        for r in holds:
            md.append('| η_r = %g, %g° below | %s / %s |' % (r['eta_r'], r['below_deg'], mark(r['yade_rolling']), mark(r['liggghts_result'])))
        md.append('\nBoth codes show the same near-critical behaviour on Hertz: at η_r = 0.3 the sphere slips hundreds of µm before '
                  'the spring holds it, at η_r = 1 a few µm (the spring\'s own deflection).')
    return '\n'.join(md) + '\n'


def hold_markdown(record):
    """Section on records/hold_threshold.json: type C just below its critical slope, on both families
    and for each k_r rule, how far the sphere slips before its spring holds it, against eta_r."""
    runs = record['runs']
    etas = sorted({r['eta_r'] for r in runs})
    belows = sorted({r['below_deg'] for r in runs}, reverse=True)
    rules = list(dict.fromkeys(r.get('rule', 'auto') for r in runs))
    md = ['\n## Type C just below its critical slope (record)\n',
          'Read from `records/hold_threshold.json` (`%s`, commit %s, %s): a sphere (r = 5 mm, E = 40 MPa, μ_r = 0.2) starting at rest on '
          'a wall tilted by arctan μ_r minus 0.05° or 0.01°, 0.8 s at Δt = 1e-5 s, for the k_r rules %s (`auto` is `aigner3D`, '
          '2.25 k_n μ_r² R²; `ai2D` 3 k_n μ_r² R²; `shear` k_s R²). Slip before the spring holds it [µm]; every run ends at rest unless '
          'marked.\n' % (record['command'], record['commit'], record['date'][:10], ', '.join('`%s`' % r for r in rules)),
          '| family, k_r rule | ' + ' | '.join('η_r = %g, %g° below' % (e, b) for e in etas for b in belows) + ' |',
          '|---|' + '---|' * (len(etas) * len(belows))]
    findings = []
    for rule in rules:
        for fam in ('hertz', 'linear'):
            mine = [x for x in runs if x['family'] == fam and x.get('rule', 'auto') == rule]
            cells = []
            for e in etas:
                for b in belows:
                    r = [x for x in mine if x['eta_r'] == e and x['below_deg'] == b]
                    cells.append(('%.1f' % r[0]['slip_um'] + ('' if r[0]['at_rest'] else ' (moving)')) if r else '')
            name = 'Hertz–Mindlin' if fam == 'hertz' else 'linear'
            md.append('| %s, `%s` | %s |' % (name, rule, ' | '.join(cells)))
            # the smallest eta_r from which the holds 0.05 deg below end at rest with a slip under 1 % of the radius (50 um)
            ok = [e for e in etas if [x for x in mine if x['eta_r'] == e and x['below_deg'] >= 0.05]
                  and all(x['slip_um'] < 50 and x['at_rest'] for x in mine if x['eta_r'] == e and x['below_deg'] >= 0.05)]
            findings.append('%s with `%s` from η_r = %s' % (name, rule, ('%g' % min(ok)) if ok else 'none measured'))
    md.append('\nFinding: C comes to rest just below arctan μ_r on both families; its slip 0.05° below stays under 1 %% of the radius '
              '(50 µm) on %s. On Hertz–Mindlin the spring is about 60 × softer at this small overlap and overshoots its cap as the '
              'load comes on.\n' % '; '.join(findings))
    return '\n'.join(md) + '\n'


REPOSE_TARGET = (30.0, 0.5)   # an example laboratory angle of repose and its standard uncertainty [deg]


def repose_facts(record):
    """Per contact family and class: the angle of repose [deg] over mu_r, each point's seeds, mean and
    spread; and the calibration to REPOSE_TARGET from the measured points alone
    (yade_rolling.calibrate.interpolate), with each point's measured seed scatter."""
    from . import calibrate as cal
    facts = {}
    for r in record['runs']:
        if r.get('angle_deg') is None:
            continue
        d = facts.setdefault(r['family'], {}).setdefault(r['model'], {})
        d.setdefault(r['spec']['mu_r'], []).append((r['spec']['seed'], r['angle_deg'], r.get('cpu_time') or r['wall_time']))
    out = {}
    for fam, models in facts.items():
        for m, by_mu in models.items():
            pts = [cal.Point(mu, [a for _, a, _ in sorted(v)]) for mu, v in sorted(by_mu.items())]
            entry = dict(mu_r=[p.mu_r for p in pts], mean=[p.mean for p in pts], values=[p.values for p in pts],
                         spread=[max(p.values) - min(p.values) for p in pts], cpu=[sum(c for _, _, c in v) / len(v) for _, v in sorted(by_mu.items())])
            if len(pts) >= 2:
                res = cal.interpolate(pts, REPOSE_TARGET[0], REPOSE_TARGET[1], scatter=0.5)
                entry['calibration'] = dict(status=res.status, mu_r=res.mu_r, interval=res.interval, highest=res.highest, lowest=res.lowest,
                                            at_end=res.at_end)
            out.setdefault(fam, {})[m] = entry
    return out


def repose_markdown(record, out):
    """The lifted-cylinder angle-of-repose record: a table and a figure per family, and the
    calibration of each class to an example target of 30 deg."""
    f = repose_facts(record)
    runs = record['runs']
    spec = runs[0]['spec'] if runs else {}
    md = ['\n## Angle of repose: the lifted-cylinder test\n',
          'Record `records/repose.json` (%s, commit %s, %s; %d runs). %d spheres (r = %g mm ± %d %%) poured into a cylinder of radius %g mm on a '
          'rough base of fixed spheres, the cylinder lifted at %g m/s, the heap left until its kinetic energy is %g of its potential energy '
          '(at most %g s); the angle is the line through the highest sphere of each ring about the heap\'s axis, fitted between 20 %% and 70 %% '
          'of its height (`pile_geometry.heap_angle_3d`, tested on synthetic cones). Each cell: the mean over seeds, and the seeds\' spread.\n'
          % (record.get('command', '?'), record.get('commit', '?'), record.get('date', '?'), len(runs), spec.get('n_spheres', 0), 1e3 * spec.get('radius', 0),
             round(100 * spec.get('polydispersity', 0)), 1e3 * spec.get('cylinder_radius', 0), spec.get('lift_speed', 0), spec.get('rest_energy', 0),
             spec.get('rest_time', 0))]
    figs = []
    for fam in sorted(f):
        models = f[fam]
        mus = sorted({mu for d in models.values() for mu in d['mu_r']})
        md += ['\n### %s contact\n' % fam, '| class | ' + ' | '.join('μ_r = %g' % mu for mu in mus) + ' | CPU per run [s] |', '|---|' + '---|' * (len(mus) + 1)]
        for m in sorted(models):
            d = models[m]
            cells = []
            for mu in mus:
                if mu in d['mu_r']:
                    i = d['mu_r'].index(mu)
                    cells.append('%.1f° (±%.1f, %d)' % (d['mean'][i], 0.5 * d['spread'][i], len(d['values'][i])))
                else:
                    cells.append('')
            md.append('| %s | %s | %.0f |' % (m, ' | '.join(cells), sum(d['cpu']) / len(d['cpu'])))
        fig, ax = plt.subplots(figsize=(6, 4))
        for m in sorted(models):
            d = models[m]
            lo = [min(v) for v in d['values']]
            hi = [max(v) for v in d['values']]
            ax.plot(d['mu_r'], d['mean'], 'o-', color=COLORS.get(m, 'k'), label=m)
            ax.fill_between(d['mu_r'], lo, hi, color=COLORS.get(m, 'k'), alpha=0.2)
        ax.axhline(REPOSE_TARGET[0], color='gray', ls='--', lw=0.8)
        ax.set_xlabel('μ_r')
        ax.set_ylabel('angle of repose [deg]')
        ax.set_title('%s contact' % fam)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        name = _save(fig, out, 'repose_%s.png' % fam)
        FIGURE_CAPTIONS[name] = ('Angle of repose of the lifted-cylinder test against μ_r per class, %s contact: the seeds\' mean, and the band between '
                                 'the lowest and the highest seed. The dashed line is the example target of %g°. What to see: which classes reach it.' % (fam, REPOSE_TARGET[0]))
        figs.append(name)
        md.append(figure_md(name))
    md += ['\n### Calibrating μ_r to an angle of repose of %g° ± %g°\n' % REPOSE_TARGET,
           'From the measured points alone (`bash scripts/run.sh calibrate --observable=repose --model=X --family=F --target=30 --sigma=0.5 --dry`; '
           'without `--dry` it runs the points it lacks): the crossing of the curve through the seeds\' means, the target\'s uncertainty and the '
           'seeds\' standard error carried through its slope; "unreachable" where the class stays below the target over the measured μ_r, with the '
           'most it gave.\n', '| family | class | μ_r for 30° | points |', '|---|---|---|---|']
    for fam in sorted(f):
        for m in sorted(f[fam]):
            c = f[fam][m].get('calibration')
            if not c:
                cell = 'one point measured'
            elif c['status'] == 'interpolated':
                cell = '%.3f [%.3f, %.3f]' % (c['mu_r'], c['interval'][0], c['interval'][1]) + (AT_END if c.get('at_end') else '')
            elif c['status'] == 'unreachable-above':
                cell = 'unreachable (at most %.1f°)' % c['highest']
            elif c['status'] == 'unreachable-below':
                cell = 'below the range (at least %.1f°)' % c['lowest']
            else:
                cell = c['status']
            md.append('| %s | %s | %s | %d |' % (fam, m, cell, len(f[fam][m]['mu_r'])))
    return '\n'.join(md) + '\n', figs
