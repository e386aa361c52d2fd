"""The sandpile at a small size and the report generator on a small run."""
import json
import math
import os
import tempfile
import unittest

from yade_rolling import report, sandpile, scenarios
from yade_rolling.models import Params

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


class Sandpile(unittest.TestCase):
    def test_reduced_pile_C_rests_A_creeps_B_flattens(self):
        spec = sandpile.SandpileSpec(n_discs=300, t_flow=4.0)   # the report's reduced default
        r = {m: sandpile.run(m, spec, progress=False).measured for m in ('C', 'A', 'B')}
        h = {m: r[m]['final_height'] for m in r}
        # a pile exists at all (several disc diameters high)
        self.assertGreater(h['C'], 5 * spec.d_small, r)
        # Ai's ordering C > A > B of the final heights comes from A's pile creeping on: at this size and
        # time C and A are within the scatter between seeds (seed 1: C 0.0663 m, A 0.0669 m; seed 2:
        # C 0.0759 m, A 0.0755 m), so what is asserted is the mechanism. C's pile is at rest (its
        # kinetic energy is ~1e-29 J, the height does not move in the last quarter of the run) ...
        self.assertLess(r['C']['kinetic'], 1e-20, r['C'])
        self.assertLess(abs(r['C']['height_drift']), 1e-9, r['C'])
        # ... while A's still sinks (measured -1.2e-4 and -9.7e-5 m in the last quarter) and moves
        self.assertLess(r['A']['height_drift'], -2e-5, r['A'])
        self.assertGreater(r['A']['kinetic'], 1e-12, r['A'])
        # B has no resistance at rest: a much flatter heap (measured 0.57 and 0.53 of C's height)
        self.assertLess(h['B'], 0.75 * min(h['A'], h['C']), h)
        self.assertLess(r['B']['angle_deg'], 0.5 * min(r['A']['angle_deg'], r['C']['angle_deg']), r)
        # the measured surface (alpha shape, CGAL) against the column-maximum cross-check: the same slope
        # to within the column binning (one diameter wide; measured 3.2 and 3.5 deg apart for C and A)
        for m in ('C', 'A'):
            self.assertLess(abs(r[m]['angle_alpha_deg'] - r[m]['angle_deg']), 5.0, r[m])
            # the core's packing fraction (power cells) of a random pile of bidisperse discs: measured 0.77-0.78,
            # between random loose and random close packing, well below the hexagonal 0.907
            self.assertGreater(r[m]['packing_fraction_core'], 0.72, r[m])
            self.assertLess(r[m]['packing_fraction_core'], 0.86, r[m])


class Report(unittest.TestCase):
    def test_small_report_has_tables_figures_and_data(self):
        out = tempfile.mkdtemp()
        results = [scenarios.rolling_on_wall(m, Params(), slope_deg=0, t_after=0.1) for m in ('A', 'B', 'C')]
        results += [scenarios.rolling_on_wall(m, Params(), slope_deg=10, t_after=0.25) for m in ('A', 'B', 'C')]
        # the Hertz-Mindlin rows and YADE's includeMoment anchor (measured -0.144 % on the stop time: its
        # cap mu_r r f_n is C's, and the stop time v0/(mu_r g) does not depend on the normal law)
        results.append(scenarios.rolling_on_wall('moment', Params(family='hertz'), slope_deg=0, t_after=0.1))
        results.append(scenarios.critical_angle('C', Params(), iterations=4))
        results.append(sandpile.run('C', sandpile.SandpileSpec(n_discs=40, t_flow=0.3), progress=False))
        text = report.write(results, out)
        for f in ('report.md', 'report.html', 'results.json', 'results.csv', 'case1_x.png', 'case1_stop.png',
                  'sandpile_height.png', 'sandpile_shapes.png', 'series_case1_C_3D.csv'):
            self.assertTrue(os.path.getsize(os.path.join(out, f)) > 100, f)
        self.assertIn('| C | linear | 3D |', text)
        self.assertIn('| YADE includeMoment | Hertz-Mindlin | 3D |', text)
        self.assertTrue(os.path.getsize(os.path.join(out, 'series_case1_moment_3D_hertz.csv')) > 100)
        self.assertIn('Case 0', text)
        data = json.load(open(os.path.join(out, 'results.json')))
        for model in ('C', 'moment'):
            c1 = [d for d in data if d['case'] == 'case1' and d['model'] == model][0]
            self.assertLess(abs(c1['measured']['t_stop'] / c1['analytic']['t_stop'] - 1), 0.005, model)
        html = open(os.path.join(out, 'report.html')).read()
        self.assertIn('data:image/png;base64', html)
        # the scorecard opens the report and its cells are the sections' numbers
        self.assertLess(text.index('## Scorecard'), text.index('## Findings'))
        self.assertLess(text.index('## Findings'), text.index('## Case 1'))
        card = table_rows(text[text.index('## Scorecard'):text.index('## Findings')])
        case1 = table_rows(text[text.index('## Case 1'):text.index('## Case 2')])
        c_card = card['C: elastic-plastic spring-dashpot (EPSD)'][0]
        c_case1 = [row for row in case1['C'] if row[1] == 'linear'][0]
        self.assertEqual(c_card[1], '%s / %s' % (c_case1[5], c_case1[8]))   # stop time / distance errors
        case2 = table_rows(text[text.index('## Case 2'):text.index('## Case 0')])
        c_case2 = [row for row in case2['C'] if row[1] == 'linear'][0]
        self.assertEqual(c_card[2], '%s / %s' % (c_case2[5], c_case2[8]))
        self.assertTrue(c_card[3].startswith('holds'), c_card)
        # the reference's predictions are marked as such, not as errors: A creeps on the slope, B rolls back
        self.assertIn('creeps', card['A: directional constant torque'][0][3])
        self.assertIn('(as predicted)', card['A: directional constant torque'][0][3])
        self.assertIn('never stops (as predicted)', card['B: viscous'][0][1])
        self.assertIn('rolls back', card['B: viscous'][0][3])
        self.assertIn("YADE's includeMoment (Hertz-Mindlin, anchor)", card)
        # every figure sits in its section, under its heading and before the section's tables
        self.assertLess(text.index('## Case 1'), text.index('![case1_x.png]'))
        self.assertLess(text.index('![case1_stop.png]'), text.index('| model | contact | dim |'))
        self.assertLess(text.index('![case2_x.png]'), text.index('| model | contact | dim |', text.index('## Case 2')))
        self.assertLess(text.index('## Case 2'), text.index('![case2_x.png]'))
        # as a reader sees it: a real browser (Debian's chromium, installed by scripts/setup_yade.sh)
        seen = report.browser_check(os.path.join(out, 'report.html'))
        self.assertIsNotNone(seen, 'chromium is not installed: bash scripts/run.sh setup installs it')
        print('browser saw', {k: v for k, v in seen.items() if k != 'headings'})
        self.assertEqual(seen['raw_markdown'], [])
        self.assertGreaterEqual(seen['images'], 6)
        self.assertEqual(seen['loaded'], seen['images'])
        self.assertEqual(seen['first_table_heading'], 'Scorecard')
        self.assertEqual(seen['headings'][:2], ['Scorecard', 'Findings'])

    def test_scorecard_cost_from_the_newest_record(self):
        # a later count of the same quantity supersedes the older one, and
        # the cell says which record and commit it comes from
        old = {'3000': dict(instructions_per_step={'none': 100.0, 'A': 104.0, 'C': 117.4}, contacts=10),
               '_provenance': dict(command='old', commit='29b5010', date='2026-12-16 20:19 UTC'), '_record': 'records/instructions.json'}
        new = {'3000': dict(instructions_per_step={'none': 100.0, 'C': 115.4}, contacts=10),
               '_provenance': dict(command='new', commit='1aafe29', date='2026-12-18 05:41 UTC'), '_record': 'records/b.json'}
        for order in ([old, new], [new, old]):
            self.assertEqual(report.counted(order, 'C', 'none')['commit'], '1aafe29')
            self.assertAlmostEqual(report.counted(order, 'C', 'none')['ratio'], 1.154)
            self.assertEqual(report.counted(order, 'A', 'none')['record'], 'records/instructions.json')   # only the older counts A
        self.assertIsNone(report.counted([new], 'A', 'none'))
        rows = report.scorecard_rows([], None, [old, new])
        self.assertEqual(rows, [])   # (no case results: no rows; the cost cell is tested through counted)
        md = report.scorecard_markdown([dict(model='C', name='C', cost='x', cost_source=report.counted([old, new], 'C', 'none'))])
        self.assertIn('C from `records/b.json` (`new`, commit 1aafe29', md)

    def test_hertz_cost_finding(self):
        # ratios to Mindlin alone, and whether each class meets its target, stated from the counts
        per = {'none': 10.0, 'hertz-none': 20.0, 'hertz-A': 20.8, 'hertz-B': 21.2, 'hertz-C': 21.9, 'hertz-D': 20.0, 'hertz-moment': 24.0}
        bench = {'3000': dict(instructions_per_step=per, contacts=100), '_provenance': {}}
        md = report.findings_markdown([], None, bench)
        self.assertIn('A 1.040 ×, B 1.060 ×, C 1.095 ×, D 1.000 ×, YADE\'s includeMoment 1.200 ×', md)
        self.assertIn('are met by A, C, D only', md)
        per['hertz-B'] = 21.0
        self.assertIn('are met by every class', report.findings_markdown([], None, bench))
        self.assertNotIn('Hertz', report.findings_markdown([], None, None))
        per.update({'hertz-none-viscous': 25.0, 'hertz-C-viscous': 26.0})
        self.assertIn('against Mindlin with it: C 1.040 ×.', report.findings_markdown([], None, bench))

    def test_triaxial_record_facts(self):
        # the shape scripts/gather.py triaxial writes; the table and the trend lines state its numbers
        def run(model, mu, phi_cs, wall, cpu=None):
            rows = [dict(axial=0.01 * i, volumetric=0.001 * i, sin_phi=math.sin(math.radians(phi_cs)) * min(1, i / 5), sigma1=1e5, sigma3=1e5,
                         coordination=4.0, mobilised=None, time=0.0) for i in range(31)]
            spec = dict(radius=1e-3, fuzz=0.3, confining=1e5, strain_rate=1.0, axial_strain=0.3, mu_s=0.5, damping=0.2, mu_r=mu)
            return dict(model=model, spec=spec, n=2000, inertial_number=3.3e-4, wall_time=wall, cpu_time=cpu, rows=rows, phi_peak_deg=phi_cs + 1,
                        phi_cs_deg=phi_cs, psi_max_deg=-2.0, coordination_final=4.0, mobilised_final=None)
        seed2 = run('C', 0.1, 19.6, 640, 450)
        seed2['spec']['seed'] = 2
        record = dict(command='bash scripts/run.sh triaxial', commit='abc1234', date='2026-12-16',
                      runs=[run('C', 0, 16.0, 600), run('C', 0.1, 19.0, 650, 440), seed2, run('C', 0.5, 20.0, 660), run('none', 0, 15.9, 500, 400),
                            run('cohfrict', 0.1, 18.5, 700)])
        for mu, phi in ((0, 20.0), (0.5, 40.0)):   # the Hertz family: in the calibration only, not in the linear curves
            record['runs'].append(dict(run('C', mu, phi, 900), family='hertz'))
            record['runs'][-1]['spec']['family'] = 'hertz'
        shake = lambda jitter, noise: dict(steps=1000, window=51, spin_jitter=jitter, stress_noise=noise)   # noqa: E731
        noise = dict(command='bench/triaxial_noise.py', commit='abc1234', date='2026-12-16',
                     runs=[dict(model='A', mu_r=0.1, held=shake(1.7, 3e-5), sheared=shake(1.6, 1e-5)),
                           dict(model='C', mu_r=0.1, held=shake(0.02, 1e-5), sheared=shake(0.02, 1e-5))])
        table = os.path.join(tempfile.mkdtemp(), 'triaxial.table')
        with open(table, 'w') as t:   # the shape of scripts/triaxial.table
            t.write("# the matrix\nmodel mu_r\n'C' 0\n'C' 0.1\n'C' 0.5\n'A' 0   # not run yet\n'A' 0.02\n'none' 0\n'cohfrict' 0.1\n")
        md, figs = report.triaxial_markdown(record, tempfile.mkdtemp(), noise, report.batch_jobs(table))
        rows = table_rows(md)
        c = [r for r in rows['C'] if r[1] == '0.1' and len(r) == 11][0]
        self.assertEqual(numbers(c)[:4], [0.1, 20.0, 19.0, -2.0])   # mu_r, phi_peak, phi_cs, psi_max
        self.assertEqual(c[-3:], ['1.30', '440', '1.10'])            # wall 650 s against 500 s; CPU 440 s against 400 s
        c0 = [r for r in rows['C'] if r[1] == '0' and len(r) == 11][0]
        self.assertEqual(c0[-2:], ['—', '—'])                        # no CPU time recorded: no CPU ratio
        self.assertIn('C: φ_cs rises from μ_r = 0 to 0.5 (16.0 → 20.0 deg), levelling off; φ_peak rises (17.0 → 21.0 deg).', md)
        self.assertEqual(len([r for r in rows['C'] if len(r) == 11]), 3)   # seed 2 (and Hertz) not rows of the table ...
        calibrated = {r[1]: r[2] for r in rows['C'] if len(r) == 4}        # class | family | phi_cs | phi_peak
        self.assertTrue(calibrated['hertz'].startswith('μ_r = 0.250 ['), calibrated)   # 20 -> 40 deg over 0 -> 0.5 crosses 30 at 0.25
        self.assertEqual(calibrated['linear'], 'unreachable (at most 20.0°)')
        self.assertIn('Seed scatter, C at μ_r = 0.1, φ_cs: 19.00 / 19.60 deg over seeds 1, 2, spread 0.60 deg.', md)   # ... but its scatter
        self.assertIn('Cost, C at μ_r = 0.1, seed 2: CPU time 450 s, 1.12 × the no-rolling law\'s.', md)
        self.assertIn('Matrix: 5 of the 7 jobs of `scripts/triaxial.table` are in the record; still to run: A 0, A 0.02.', md)
        self.assertEqual([r[-2:] for r in rows['A']], [['3.00', '1.00']])   # stress noise against C's, held and sheared
        self.assertIn("A's spins flip at every step (jitter 1.70 held); C 0.020. Stress noise against C's with the strain held: A 3.0 ×.", md)
        self.assertIn('μ_r = 0.1: 19.0 vs 18.5 deg', md)
        self.assertEqual(figs, ['triaxial_curves.png', 'triaxial_phi.png'])
        self.assertIn('![triaxial_phi.png](triaxial_phi.png)', md)

    def test_calibration_searches(self):
        # the shape scripts/calibrate.py --out writes
        d = dict(status='calibrated', mu_r=0.3486, interval=[0.3239, 0.3732], target=30.0, target_sigma=0.5, highest=32.6, lowest=20.0,
                 points=[dict(mu_r=0.0, values=[20.0]), dict(mu_r=0.5, values=[32.6]), dict(mu_r=0.3597, values=[30.3])], model='C',
                 family='hertz', observable='phi_cs_deg', seeds=[1], runs_made=['C-hertz-mu0.3597-n2000-e0.3-seed1'], wall_time=1187.3,
                 commit='135b3a0', date='2026-12-18T10:06:45Z')
        flat = dict(d, status='unreachable-above', mu_r=None, interval=None, highest=21.6, model='B', family='linear', observable='angle_deg',
                    seeds=[1, 2], points=[dict(mu_r=0.05, values=[19.8, 22.5]), dict(mu_r=0.5, values=[21.6, 21.5])], runs_made=[], wall_time=0.2)
        rows = table_rows(report.searches_markdown([d, flat]))
        self.assertEqual(rows['C'][0][1:], ['hertz', 'φ_cs 30° ± 0.5° (seeds 1)', 'μ_r = 0.349 [0.324, 0.373]', '0: 20.0, 0.5: 32.6, 0.36: 30.3',
                                            '1', '1187 s', '135b3a0, 2026-12-18'])
        self.assertEqual(rows['B'][0][3:6], ['unreachable (at most 21.6°)', '0.05: 21.1, 0.5: 21.6', '0'])

    def test_peers_table(self):
        # the shape bench/peers.py writes: each row states both codes' errors
        m = lambda e: dict(t_stop_error=e, distance_error=2 * e, chatter_omega=0.01)   # noqa: E731
        data = dict(command='bash scripts/run.sh peers', date='2026-12-16', liggghts='LIGGGHTS 3.8.0',
                    rows=[dict(case='case1', liggghts='epsd', ours='C', yade_rolling=m(-0.00069), liggghts_result=m(-0.00067)),
                          dict(case='hold', liggghts='epsd', ours='C', slope_deg=10.18, yade_rolling=dict(drift=-6.68e-7, residual_spin=1e-3),
                               liggghts_result=dict(drift=-6.7e-7, residual_spin=2e-3))])
        md = report.peers_markdown(data)
        row = table_rows(md)['case1'][0]
        self.assertEqual(row[1:3], ['epsd', 'C'])
        self.assertEqual(row[3], '-0.069 % / -0.067 %')
        self.assertEqual(row[4], '-0.138 % / -0.134 %')
        self.assertEqual(table_rows(md)['epsd'][0][2], '-6.68e-07 / -6.7e-07')

    def test_peers_hertz_table(self):
        # the shape bench/peers_hertz.py writes
        mv = lambda d, t: dict(distance=d, t_rest=t, v_end=0.0, spin_end=0.0)   # noqa: E731
        rec = dict(command='yade -n -x bench/peers_hertz.py', commit='abc1234', date='2026-12-18T03:00:00Z', liggghts='LIGGGHTS 3.8.0',
                   rows=[dict(case='flat', liggghts='cdt', ours='A', yade_rolling=mv(0.18824, 0.5102), liggghts_result=mv(0.18828, 0.5107)),
                         dict(case='hold', liggghts='epsd', ours='C', eta_r=0.3, below_deg=0.01, yade_rolling=dict(slip_um=473.7, at_rest=True),
                              liggghts_result=dict(slip_um=767.1, at_rest=False))])
        md = report.peers_hertz_markdown(rec)
        rows = table_rows(md)
        self.assertEqual(rows['flat'][0][1:], ['cdt', 'A', '0.18824 / 0.18828', '0.5102 / 0.5107'])
        self.assertEqual(rows['η_r = 0.3, 0.01° below'][0][1], '473.7 / 767.1 (moving)')
        self.assertIn('commit abc1234, 2026-12-18', md)

    def test_hold_table_per_rule(self):
        run = lambda fam, rule, eta, below, slip, rest=True: dict(family=fam, rule=rule, eta_r=eta, below_deg=below, slip_um=slip, at_rest=rest)   # noqa: E731
        runs = [run('hertz', 'auto', 0.3, 0.05, 131.3), run('hertz', 'auto', 1.0, 0.05, 3.9), run('linear', 'auto', 0.3, 0.05, 3.5),
                run('linear', 'auto', 1.0, 0.05, 0.1), run('hertz', 'shear', 0.3, 0.05, 60.0), run('hertz', 'shear', 1.0, 0.05, 40.0, False),
                run('linear', 'shear', 0.3, 0.05, 1.0), run('linear', 'shear', 1.0, 0.05, 0.2)]
        md = report.hold_markdown(dict(command='yade -n -x bench/hold_threshold.py', commit='abc', date='2026-12-18', runs=runs))
        rows = table_rows(md)
        self.assertEqual(rows['Hertz–Mindlin, `auto`'][0][1:], ['131.3', '3.9'])
        self.assertEqual(rows['Hertz–Mindlin, `shear`'][0][1:], ['60.0', '40.0 (moving)'])
        # from which eta_r every hold 0.05 deg below rests with a slip under 50 um: none for shear on Hertz (one moving)
        self.assertIn('Hertz–Mindlin with `auto` from η_r = 1; linear with `auto` from η_r = 0.3; Hertz–Mindlin with `shear` from η_r = none measured', md)

    def test_repose_table_and_calibration(self):
        # C rises linearly from 20 to 40 deg over mu_r = 0 ... 0.5 (two seeds 1 deg apart), A levels off
        # at 24 deg: C's 30 deg is at mu_r = 0.25 exactly, A cannot reach it
        def run(model, mu, seed, angle, fam='linear'):
            return dict(model=model, family=fam, angle_deg=angle, wall_time=100.0, cpu_time=90.0,
                        spec=dict(mu_r=mu, seed=seed, n_spheres=2000, radius=0.0025, polydispersity=0.1, cylinder_radius=0.035,
                                  lift_speed=0.1, rest_energy=1e-4, rest_time=1.0))
        runs = [run('C', mu, s, 20 + 40 * mu + (0.5 if s == 1 else -0.5)) for mu in (0.0, 0.2, 0.5) for s in (1, 2)]
        runs += [run('A', mu, 1, a) for mu, a in ((0.0, 20.0), (0.2, 23.5), (0.5, 24.0))]
        runs += [run('C', 0.2, 1, None)]   # a run whose heap was not measured: left out, not counted
        # B's highest mean, 29.3 +- 0.7, meets 30 +- 0.5 within the uncertainty at the measured end only
        runs += [run('B', 0.0, s, 20.0) for s in (1, 2)] + [run('B', 0.5, 1, 28.6), run('B', 0.5, 2, 30.0)]
        f = report.repose_facts(dict(runs=runs))
        c = f['linear']['C']
        self.assertEqual(c['mu_r'], [0.0, 0.2, 0.5])
        self.assertEqual([round(v, 9) for v in c['mean']], [20.0, 28.0, 40.0])
        self.assertEqual(c['spread'], [1.0, 1.0, 1.0])
        self.assertEqual(c['calibration']['status'], 'interpolated')
        self.assertAlmostEqual(c['calibration']['mu_r'], 0.25, places=12)
        lo, hi = c['calibration']['interval']
        self.assertLess(lo, 0.25)
        self.assertGreater(hi, 0.25)
        self.assertEqual(f['linear']['A']['calibration']['status'], 'unreachable-above')
        with tempfile.TemporaryDirectory() as out:
            md, figs = report.repose_markdown(dict(command='bash scripts/run.sh repose', commit='abc', date='2026-12-18', runs=runs), out)
            self.assertEqual(figs, ['repose_linear.png'])
            self.assertTrue(os.path.exists(os.path.join(out, 'repose_linear.png')))
        self.assertIn('| linear | C | 0.250 [', md)
        self.assertIn(', at the measured end, within the uncertainty | 2 |', [l for l in md.splitlines() if l.startswith('| linear | B |')][0])
        self.assertIn('| linear | A | unreachable (at most 24.0°) | 3 |', md)
        self.assertIn('| C | 20.0° (±0.5, 2) | 28.0° (±0.5, 2) | 40.0° (±0.5, 2) | 90 |', md)

    def test_peers_cost_table(self):
        cost = dict(command='bash scripts/run.sh peers', date='2026-12-16', spheres=3000, dt=1.5e-5, steps=500, rounds=5,
                    codes={'LIGGGHTS': {'1': dict(ms_per_step={'none': 2.0, 'epsd': 2.5}, ratio_to_none={'none': 1.0, 'epsd': 1.25})}})
        ours = {'3000': dict(ms_per_step={'none': 10.0, 'C': 11.0}, ratio_to_none={'none': 1.0, 'C': 1.1}, contacts=10000)}
        rows = table_rows(report.peers_cost_markdown(cost, ours))
        self.assertEqual(numbers(rows['LIGGGHTS'][1]), [1, 2.5, 1.25, 250])          # ranks, ms, ratio, ns per contact
        self.assertEqual(numbers(rows['YADE + yade-rolling'][1]), [1, 11.0, 1.1, 1100])

    def test_clogged_hopper(self):
        # an arch over the outlet: still for 2 s with most discs held -> clogged at the start of the stillness;
        # a discharged pile at rest (few discs held) or a flow that only paused is not
        t = [0.1 * i for i in range(60)]
        ke = [1e-2] * 15 + [1e-12] * 45
        self.assertAlmostEqual(sandpile.clog_time(t, ke, held=500, n=3000), 1.5, places=9)
        self.assertIsNone(sandpile.clog_time(t, ke, held=10, n=3000))
        self.assertIsNone(sandpile.clog_time(t[:30], ke[:30], held=500, n=3000))   # still for 1.4 s only
        self.assertIsNone(sandpile.clog_time(t, [1e-2] * 60, held=500, n=3000))
        # the report keeps a clogged record out of the means and says so
        rec = dict(model='C', spec=dict(seed=2, n_discs=3000), clogged_at=1.3, t=[0.1, 1.0, 2.0], height=[0.02, 0.044, 0.044],
                   kinetic=[1, 0, 0], final=[], wall_time=1.0)
        facts = report.sandpile_full_facts({'C-seed2': rec})
        self.assertEqual(facts['models'], {})
        self.assertEqual(facts['clogged'], [('C-seed2', 'C', 2, 1.3, 0.044)])

    def test_long_tables_fold_in_the_html(self):
        # the Δt sweep folds into <details> with its cheapest settings shown outside; the HTML is made by
        # python3-markdown, which renders the Markdown inside the <details>
        from yade_rolling import accuracy
        rows = [dict(case='case1', dim='3D', model='C', frac=f, dt=1e-5 * f, err_t=0.02 * f, err_s=0.01 * f, finite=True,
                     residual=None, cpu_per_sim_s=1.0 / f) for f in (0.1, 0.3, 1.0)]
        md = accuracy.markdown(rows, [])
        self.assertIn('<details markdown="1">', md)
        self.assertLess(md.index('Cheapest setting reaching 1 %'), md.index('<details'))
        out = tempfile.mkdtemp()
        html = report._html(md, out)
        self.assertIn('<details>', html)
        self.assertIn('<td>', html[html.index('<details>'):])   # the table inside is HTML, not raw Markdown
        self.assertNotIn('|---', html)

    def test_benchmark_tables(self):
        # the shapes bench/bench_step.py and bench/bench_instructions.sh write; what is checked is the
        # numbers the tables state (parsed back), not their wording
        timed = {'10000': dict(ms_per_step={'none': 10.0, 'C': 11.5}, ratio_to_none={'none': 1.0, 'C': 1.15},
                               ratio_quartiles={'none': (1.0, 1.0), 'C': (1.12, 1.18)}, loop_ms_per_step={'none': 9.0, 'C': 10.5},
                               loop_ratio_to_none={'none': 1.0, 'C': 1.17}, contacts=39000, dt=1.5e-5, threads=1, rounds=3,
                               steps=5, repeats=1,
                               engine_ms_per_step={v: {'ForceResetter': 0.01, 'InteractionLoop': 9.0, 'NewtonIntegrator': 1.2} for v in ('none', 'C')})}
        first = report.bench_markdown(timed, ', 1 thread')
        c = numbers(table_rows(first)['C'][0])
        self.assertEqual(c[:2], [11.5, 1.15])                 # ms per step, ratio
        self.assertEqual(c[2:4], [1.12, 1.18])                # the quartiles of the round ratios
        self.assertEqual(c[4:6], [10.5, 1.17])                # InteractionLoop alone
        self.assertAlmostEqual(c[6], 0.01 + 1.2, places=12)   # the other engines, summed
        self.assertEqual(numbers(table_rows(first)['none'][0])[:2], [10.0, 1.0])
        # the caption states the scene: spheres, contacts, threads, rounds and steps per round
        caption = [l for l in first.splitlines() if l.startswith('**')][0]
        self.assertEqual(numbers(caption.replace('1.5e-05', '')), [10000, 39000, 1, 3, 5])
        # the method is told once: a later section with the same data states the same numbers without it
        later = report.bench_markdown(timed, ', 2 threads', explained=True)
        self.assertEqual(numbers(table_rows(later)['C'][0]), c)
        self.assertIn('bench_step.py --n=10000', first)
        self.assertNotIn('bench_step.py --n=10000', later)
        kernels = {'context': {'num_cpus': 2, 'mhz_per_cpu': 2450, 'date': 'today'},
                   'benchmarks': [{'name': 'C/with_dashpot', 'run_type': 'iteration', 'items_per_second': 8.0e7},
                                  {'name': 'C/with_dashpot_mean', 'run_type': 'aggregate', 'items_per_second': 1.0e7}]}
        rows = table_rows(report.kernels_markdown(kernels))
        self.assertAlmostEqual(numbers(rows['C/with_dashpot'][0])[-1], 1e9 / 8e7)   # ns per contact update
        self.assertNotIn('C/with_dashpot_mean', rows)                                 # repetitions' aggregates left out
        counted = {'3000': dict(instructions_per_step={'none': 1.7e7, 'C-bare': 1.9e7}, ratio_to_none={'none': 1.0, 'C-bare': 1.1176},
                                instructions_per_contact_over_none={'none': 0.0, 'C-bare': 146.0}, contacts=13700, dt=1.5e-5, steps=20, threads=1)}
        self.assertEqual(numbers(table_rows(report.instructions_markdown(counted))['C-bare'][0]), [1.9e7, 1.1176, 146])
        counted['3000'].update(cache_model='test cache', l1_misses_per_step={'none': 1e6, 'C-bare': 1.1e6}, ll_misses_per_step={'none': 5e5, 'C-bare': 5.2e5},
                               ll_misses_per_contact_over_none={'none': 0.0, 'C-bare': 1.46}, cycle_estimate_ratio_to_none={'none': 1.0, 'C-bare': 1.1})
        self.assertEqual(numbers(table_rows(report.cache_markdown(counted))['C-bare'][0]), [1.1176, 1.1e6, 5.2e5, 1.46, 1.1])

    def test_full_sandpile_record_facts(self):
        # a record of the shape scripts/sandpile_full.py writes, with heights chosen so that every fact is known
        def rec(model, seed, h):
            t = [0.1 * k for k in range(1, 501)]
            # final positions: a hexagonal heap with 60 deg flanks (each row one disc shorter at both ends)
            final = [(-0.15 + 0.004 * j + 0.008 * i, 0.004 + 0.004 * 3 ** 0.5 * j, 0.004) for j in range(20) for i in range(40 - j)]
            return dict(model=model, spec=dict(seed=seed, n_discs=3000), t=t, height=[h(x) for x in t], kinetic=[0.0] * 500, wall_time=3600.0,
                        angle_deg=25.0, final=final)
        records = {'C-seed1': rec('C', 1, lambda t: 0.27), 'C-seed2': rec('C', 2, lambda t: 0.25),
                   'A-seed1': rec('A', 1, lambda t: 0.25 - 0.001 * t), 'B-seed1': rec('B', 1, lambda t: 0.19)}
        f = report.sandpile_full_facts(records)
        self.assertAlmostEqual(f['models']['C']['heights'][0], 0.26)          # mean over the two seeds
        self.assertAlmostEqual(f['models']['C']['scatter'], 0.02)
        self.assertAlmostEqual(f['models']['A']['heights'][1], 0.25 - 0.0195)   # interpolated at 19.5 s
        self.assertTrue(f['ordering_C_A_B'])
        self.assertAlmostEqual(f['A_settling'], -0.001 * (48.4 - 9.6))
        self.assertAlmostEqual(f['models']['C']['angle'][0], 60.0, delta=0.5)             # measured from the final positions
        self.assertAlmostEqual(f['models']['C']['packing'][0], 3.14159265 / (2 * 3 ** 0.5), delta=1e-6)
        out = tempfile.mkdtemp()
        md, figs = report.sandpile_full_markdown(records, out)
        row = numbers(table_rows(md)['C'][0])
        # seeds 1, 2; then at each of Ai's times ours / Ai's / difference in %; the angles, packing, wall times in hours
        self.assertEqual(row[:2], [1, 2])
        self.assertAlmostEqual(row[2], 0.26)
        self.assertAlmostEqual(row[3], 0.272)
        self.assertAlmostEqual(row[4], 100 * (0.26 - 0.272) / 0.272, places=1)
        self.assertEqual(len(figs), 2)
        for fig in figs:
            self.assertGreater(os.path.getsize(os.path.join(out, fig)), 1000)

    def test_fused_saved_states_table(self):
        # bench/fused_ab.py's record tabled: one row per state and thread count, the medians as recorded
        def state(il, fused, ratio):
            return dict(bodies=3125, contacts=4560, ms_per_step={'InteractionLoop': il, 'FusedInteractionLoop': fused},
                        fused_over_interaction_loop=ratio, quartiles=[ratio - 0.02, ratio + 0.03], loop_fused_over_interaction_loop=ratio - 0.05)
        prov = dict(command='yade -n -j1 -x bench/fused_ab.py', commit='abc1234', date='2026-12-17 01:30 UTC', load_average=1.0)
        saved = {1: dict(_provenance=prov, **{'sandpile-C': state(1.3, 1.2, 0.92)}), 2: dict(_provenance=prov, **{'sandpile-C': state(1.0, 0.8, 0.8)})}
        md = report.fused_markdown({}, None, saved)
        rows = table_rows(md)['sandpile-C']
        self.assertEqual([numbers(r) for r in rows], [[1, 3125, 4560, 1.3, 1.2, 0.92, 0.9, 0.95, 0.87],
                                                      [2, 3125, 4560, 1.0, 0.8, 0.8, 0.78, 0.83, 0.75]])
        self.assertIn('commit abc1234', md)

    def test_contact_arrays_table(self):
        # the committed record tabled as recorded: the committed one itself
        rec = json.load(open(os.path.join(ROOT, 'records', 'bench_step_arrays.json')))
        md = report.contact_arrays_markdown([('records/bench_step_arrays.json', rec)])
        d = rec['10000']
        row = table_rows(md)['type C, FusedInteractionLoop with contactArrays'][0]
        self.assertEqual(numbers(row), [round(d['ms_per_step']['C-arrays'], 3), round(d['ratio_to_none']['C-arrays'], 3),
                                        round(d['ratio_quartiles']['C-arrays'][0], 3), round(d['ratio_quartiles']['C-arrays'][1], 3),
                                        round(d['loop_ratio_to_none']['C-arrays'], 3)])
        self.assertIn('commit %s' % rec['_provenance']['commit'], md)
        self.assertIn('1 thread(s)**, %d interactions, %d of them stepped from rows' % (d['fused_loop_counts']['C-arrays']['interactions'],
                                                                                   d['fused_loop_counts']['C-arrays']['arrays']), md)

    def test_contact_arrays_sandpile_tables(self):
        # every committed sandpile record of the arrays tabled, each as recorded
        piles = [json.load(open(os.path.join(ROOT, 'records', f))) for f in ('sandpile_arrays.json', 'sandpile_arrays_split_rows.json')]
        md = report.contact_arrays_markdown([], scenarios=piles)
        rows = table_rows(md)['C']
        self.assertEqual(len(rows), 2)
        for pile, row in zip(piles, rows):
            d = pile['sandpile']['C']
            self.assertEqual(numbers(row), [round(d['wall_s_interaction_loop'], 1), round(d['wall_s_fused'], 1), round(d['speedup'], 2)])
            self.assertIn('commit %s' % pile['_provenance']['commit'], md)

    def test_sweep_record_facts(self):
        rows = [dict(model=m, mu_r=mu, discs=300, t_flow=4.0, height=0.05 + 0.1 * mu, angle_deg=10 + 40 * mu, height_drift=0.0,
                     kinetic=1e-9, wall_time=60.0) for m in ('A', 'C') for mu in (0.0, 0.1, 0.3)]
        out = tempfile.mkdtemp()
        md, figs = report.sweep_markdown(dict(command='cmd', commit='abc', date='today', rows=rows), out)
        table = table_rows(md)
        self.assertEqual(len(table['C']), 3)
        self.assertEqual(numbers(table["C"][2])[:3], [0.3, 0.08, 22])   # mu_r, height, column angle
        self.assertGreater(os.path.getsize(os.path.join(out, figs[0])), 1000)


def table_rows(md):
    """{first cell: [cells of each row]} of the Markdown table rows in md."""
    rows = {}
    for line in md.splitlines():
        if line.startswith('|') and not line.startswith('|---'):
            cells = [c.strip() for c in line.strip().strip('|').split('|')]
            rows.setdefault(cells[0], []).append(cells)
    return rows


def numbers(cells):
    """Every number in a row's cells after the first (or in a string), in order."""
    import re
    text = ' '.join(cells[1:]) if isinstance(cells, list) else cells
    return [float(x) if any(c in x for c in '.e') else int(x) for x in re.findall(r'(?<![0-9.])[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?', text)]


if __name__ == '__main__':
    unittest.main()

