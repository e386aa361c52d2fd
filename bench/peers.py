# Cases 1 and 2 and the hold just below arctan mu_r, one sphere on a flat wall, in LIGGGHTS beside our
# classes and the analytic answers -> results/peers.json (the report tables it).
#   bash scripts/run.sh peers
#   yade -n -x bench/peers.py [--out=results/peers.json] [--quick]
import json
import math
import os
import sys
import time

import numpy as np
import yade

from yade_rolling import analytic, peers, provenance, scenarios
from yade_rolling.models import Params

O = yade.Omega()
opt = dict(a[2:].split('=', 1) if '=' in a else (a[2:], '1') for a in sys.argv[1:] if a.startswith('--'))
out = opt.get('out', 'results/peers.json')
work = os.path.join(os.path.dirname(os.path.abspath(out)), 'peers_runs')
quick = 'quick' in opt
COMMIT = provenance.commit()   # (the code measured, named when the run starts)
HOLD_FRACTION = 0.9   # the hold: at rest on a slope of 0.9 arctan(mu_r) for 0.5 s


def ours_hold(model, p, beta, t_hold=0.5, every=9):
    _, pid = scenarios.particle_on_wall(model, p, beta)
    O.dt = p.dt
    rows = []
    for _ in range(int(t_hold / (every * O.dt))):
        for _ in range(every):   # O.step(): O.run(n, True) waits in 40 ms sleeps, too slow for short chunks
            O.step()
        s = O.bodies[pid].state
        rows.append((O.time, s.pos[0], s.vel[0], s.angVel[1]))
    return np.array(rows).T


def hold_metrics(t, x, v, w):
    late = t > 0.5 * t[-1]
    return dict(drift=float(x[-1] - x[0]), creep_speed=float(np.polyfit(t[late], x[late], 1)[0]),
                residual_spin=float(np.max(np.abs(w[late]))), holds=bool(abs(x[-1] - x[0]) < 1e-6))


def case_metrics(t, x, v, w, p, slope_deg):
    m = scenarios._stop_and_residual(np.asarray(t), np.asarray(x), np.asarray(v), np.asarray(w), p)
    a = math.radians(slope_deg)
    ts, d = analytic.stop_time(p.v0, p.mu_r, analytic.G, a), analytic.stop_distance(p.v0, p.mu_s, p.mu_r, p.dim, analytic.G, a)
    m['t_stop_analytic'], m['distance_analytic'] = ts, d
    m['t_stop_error'] = (m['t_stop'] / ts - 1) if m.get('t_stop') else None
    m['distance_error'] = (m['distance'] / d - 1) if m.get('distance') else None
    return m


rows = []
models = ('cdt', 'epsd') if quick else tuple(peers.LIGGGHTS_MODELS)
for lig in models:
    ours, ip2, _ = peers.LIGGGHTS_MODELS[lig]
    eta = 0.0 if lig == 'epsd2' else 0.3
    p = Params(dim='3D', eta_r=eta, ip2=dict(ip2))
    # our time step for this class (0.1 x its stable step), given to both codes
    r1 = scenarios.rolling_on_wall(ours, p, slope_deg=0, t_after=0.3)
    p.dt = r1.params['dt_used']
    for case, slope in (('case1', 0.0), ('case2', 10.0)):
        t0 = time.time()
        r = r1 if case == 'case1' else scenarios.rolling_on_wall(ours, p, slope_deg=slope, t_after=0.3)
        mine = case_metrics(r.series['t'], r.series['x'], r.series['v'], r.series['omega'], p, slope)
        t_end = r.analytic['t_stop'] + 0.3
        tl, xl, vl, wl = peers.run_liggghts(lig, p, slope, t_end, p.dt, 9, work)
        theirs = case_metrics(tl, xl, vl, wl, p, slope)
        rows.append(dict(case=case, liggghts=lig, ours=ours, ip2=ip2, eta_r=eta, dt=p.dt, slope_deg=slope, yade_rolling=mine, liggghts_result=theirs))
        print('[peers] %s %s: t_stop ours %s, LIGGGHTS %s (analytic %.5f); %.0f s' % (case, lig, mine.get('t_stop'), theirs.get('t_stop'),
                                                                                   mine['t_stop_analytic'], time.time() - t0), flush=True)
    beta = HOLD_FRACTION * math.atan(p.mu_r)
    th = ours_hold(ours, p, beta)
    tl, xl, vl, wl = peers.run_liggghts(lig, p, math.degrees(beta), 0.5, p.dt, 9, work, rest=True)
    rows.append(dict(case='hold', liggghts=lig, ours=ours, ip2=ip2, eta_r=eta, dt=p.dt, slope_deg=math.degrees(beta),
                     yade_rolling=hold_metrics(*th), liggghts_result=hold_metrics(tl, xl, vl, wl)))
    print('[peers] hold %s at %.2f deg: drift ours %.3g m, LIGGGHTS %.3g m' % (lig, math.degrees(beta), rows[-1]['yade_rolling']['drift'],
                                                                              rows[-1]['liggghts_result']['drift']), flush=True)
# LAMMPS's rolling sds against our C (rule aigner3D, eta_r = 0.3): the same k_r and C_r, divided by R_eff^2
if peers.lammps_exe():
    p = Params(dim='3D', ip2=dict(stiffnessRule='aigner3D'))
    r1 = scenarios.rolling_on_wall('C', p, slope_deg=0, t_after=0.3)
    p.dt = r1.params['dt_used']
    kr, cr = peers.epsd_rolling(p)
    for case, slope in (('case1', 0.0), ('case2', 10.0)):
        r = r1 if case == 'case1' else scenarios.rolling_on_wall('C', p, slope_deg=slope, t_after=0.3)
        mine = case_metrics(r.series['t'], r.series['x'], r.series['v'], r.series['omega'], p, slope)
        tl, xl, vl, wl = peers.run_lammps(p, slope, r.analytic['t_stop'] + 0.3, p.dt, 9, work, kr=kr, cr=cr)
        rows.append(dict(case=case, liggghts='LAMMPS rolling sds', ours='C', ip2=dict(stiffnessRule='aigner3D'), eta_r=0.3, dt=p.dt,
                         slope_deg=slope, yade_rolling=mine, liggghts_result=case_metrics(tl, xl, vl, wl, p, slope)))
        print('[peers] %s LAMMPS sds: t_stop ours %s, LAMMPS %s' % (case, mine.get('t_stop'), rows[-1]['liggghts_result'].get('t_stop')), flush=True)
    beta = HOLD_FRACTION * math.atan(p.mu_r)
    th = ours_hold('C', p, beta)
    tl, xl, vl, wl = peers.run_lammps(p, math.degrees(beta), 0.5, p.dt, 9, work, rest=True, kr=kr, cr=cr)
    rows.append(dict(case='hold', liggghts='LAMMPS rolling sds', ours='C', ip2=dict(stiffnessRule='aigner3D'), eta_r=0.3, dt=p.dt,
                     slope_deg=math.degrees(beta), yade_rolling=hold_metrics(*th), liggghts_result=hold_metrics(tl, xl, vl, wl)))
else:
    print('[peers] lmp not installed: LAMMPS skipped (scripts/setup_yade.sh installs Debian\'s lammps)', flush=True)
os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
version = 'LIGGGHTS-PUBLIC 3.8.0 (Debian liggghts); LAMMPS 2022 (Debian lammps, GRANULAR)'
with open(out, 'w') as f:
    json.dump(provenance.stamp('bash scripts/run.sh peers', COMMIT, liggghts=version, rows=rows), f, indent=1)
print('[peers] written %s' % out)
os._exit(0)
