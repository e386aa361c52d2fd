"""The report's triaxial tables: the periodic triaxial matrix, the calibrations and their searches, the seeds' noise."""

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

from ..jobs import family as run_family  # noqa: E402
from .common import COLORS, FIGURE_CAPTIONS, _fmt, _save, figure_md  # noqa: E402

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
    bench/triaxial_noise.py), the step-scale fluctuations of each class; with `jobs` (batch_jobs of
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
    from .. import calibrate as cal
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
    """Table and finding of bench/triaxial_noise.py's record: at-rest chatter in spins and stress."""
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
