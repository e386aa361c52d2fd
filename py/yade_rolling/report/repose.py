"""The report's angle-of-repose tables and figure (the lifted-cylinder test)."""

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

from .common import COLORS, FIGURE_CAPTIONS, _save, figure_md  # noqa: E402
from .triaxial import AT_END  # noqa: E402

REPOSE_TARGET = (30.0, 0.5)   # an example laboratory angle of repose and its standard uncertainty [deg]


def repose_facts(record):
    """Per contact family and class: the angle of repose [deg] over mu_r, each point's seeds, mean and
    spread; and the calibration to REPOSE_TARGET from the measured points alone
    (yade_rolling.calibrate.interpolate), with each point's measured seed scatter."""
    from .. import calibrate as cal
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
