"""The report's tables of other codes (LIGGGHTS, LAMMPS) beside ours, and of the hold threshold."""

from .common import _fmt

# ---------------------------------------------------------------------------------------------
# other codes (bench/peers.py -> results/peers*.json, tabled when present)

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
