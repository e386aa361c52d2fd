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
from .models import ROLLING_MODELS, Params, label  # noqa: E402

COLORS = dict(A='tab:red', B='tab:green', C='tab:blue', D='tab:purple')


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
    """Markdown tables, one per case."""
    out = []
    by = lambda case: [r for r in results if r.case == case]  # noqa: E731
    for case, title in (('case1', 'Case 1: rolling on a flat wall (v0 = 1 m/s, mu_r = 0.2)'),
                        ('case2', 'Case 2: rolling up a 10° slope and staying (tan 10° = 0.176 < mu_r = 0.2)')):
        rows = by(case)
        if not rows:
            continue
        out.append('### ' + title + '\n')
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
    rows = by('case0')
    if rows:
        out.append('### Case 0: critical angle (tilt sweep by bisection), analytic tan β = μ_r\n')
        out.append('| model | dim | measured tan β | analytic | error | β [deg] | resolution [deg] | wall time [s] |')
        out.append('|---|---|---|---|---|---|---|---|')
        for r in rows:
            m = r.measured
            out.append('| %s | %s | %s | %.4f | %s | %s | %.3f | %.2f |' % (
                r.model, r.params['dim'], _fmt(m['tan_beta']), r.analytic['tan_beta'], _err(r, 'tan_beta'),
                _fmt(m['beta_deg']), m['resolution_deg'], r.wall_time))
        out.append('')
    rows = by('sandpile')
    if rows:
        n = rows[0].params['n_discs']
        out.append('### Sandpile (%d discs, %.1f s of flow, μ_r = %.2f)\n' % (n, rows[0].params['t_flow'], rows[0].params['mu_r']))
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
    return '\n'.join(out)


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


def write(results, out, extra_md='', extra_figs=()):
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
    figs = figures(results, out) + list(extra_figs)
    md = ['# yade-rolling: rolling-resistance models compared\n',
          'Generated %s by `scripts/run.sh report`. Models: ' % time.strftime('%Y-%m-%d %H:%M') +
          '; '.join(label(m) for m in ROLLING_MODELS) + '. Parameters: r = 5 mm, ρ = 1056 kg/m³, μ_s = 0.8, μ_r = 0.2, η_r = 0.3, f = 0, '
          'v0 = 1 m/s, numerical damping 0, E = 10 MPa (k_n = E r), Δt = 0.1 × the stable step. Type B uses μ_rv = μ_r numerically [s/m].\n',
          tables(results), extra_md, '## Figures\n']
    md += ['![%s](%s)\n' % (f, f) for f in figs]
    text = '\n'.join(md)
    with open(os.path.join(out, 'report.md'), 'w') as f:
        f.write(text)
    with open(os.path.join(out, 'report.html'), 'w') as f:
        f.write(_html(text, out, figs))
    return text


def _html(md, out, figs):
    """Minimal Markdown-to-HTML for our own report: headings, tables, paragraphs, inline images."""
    lines, html, in_table = md.splitlines(), [], False
    for line in lines:
        if line.startswith('|'):
            cells = [c.strip() for c in line.strip('|').split('|')]
            if set(''.join(cells)) <= set('-'):
                continue
            if not in_table:
                html.append('<table border="1" cellspacing="0" cellpadding="3">')
                in_table = True
                html.append('<tr>' + ''.join('<th>%s</th>' % c for c in cells) + '</tr>')
            else:
                html.append('<tr>' + ''.join('<td>%s</td>' % c for c in cells) + '</tr>')
            continue
        if in_table:
            html.append('</table>')
            in_table = False
        if line.startswith('!['):
            name = line[line.index('(') + 1:line.index(')')]
            with open(os.path.join(out, name), 'rb') as f:
                data = base64.b64encode(f.read()).decode()
            html.append('<p><img src="data:image/png;base64,%s" alt="%s"></p>' % (data, name))
        elif line.startswith('#'):
            n = len(line) - len(line.lstrip('#'))
            html.append('<h%d>%s</h%d>' % (n, line[n:].strip(), n))
        elif line.strip():
            html.append('<p>%s</p>' % line)
    if in_table:
        html.append('</table>')
    return '<!DOCTYPE html><html><head><meta charset="utf-8"><title>yade-rolling report</title></head><body>%s</body></html>' % '\n'.join(html)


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


def instructions_markdown(bench):
    """Table of the instruction counts (scripts/bench_instructions.sh output), if it was run."""
    return _benchmark_tables(
        '## Instructions per step (callgrind; repeatable on a busy machine)',
        'Measured by `bash scripts/bench_instructions.sh --n=3000`: the packing of the timed benchmark, 20 steps after 20 of '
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
    by_model = {}
    for rec in records.values():
        by_model.setdefault(rec['model'], []).append(rec)
    times = [t for t, _ in sandpile.AI_HEIGHTS['C']]
    facts = dict(times=times, models={})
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
    lines.append('\nFigures: `sandpile_full_height.png` (height against time, beside Ai\'s and the experiment), '
                 '`sandpile_full_piles.png` (each final pile).\n')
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
    md.append('\nFigure `sandpile_mu_r.png`: height and angle of repose against μ_r, one line per class.\n')
    return '\n'.join(md) + '\n', [_save(fig, out, 'sandpile_mu_r.png')]
