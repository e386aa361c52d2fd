# The Hertz-Mindlin family beside LIGGGHTS 3.8.0's `model hertz` with its rolling models `cdt` (our A)
# and `epsd` (our C, rule aigner3D): one sphere on a flat wall, flat (Case 1), spinning in place, up a
# 10 deg slope (Case 2), and at rest 0.05 and 0.01 deg below arctan mu_r (the second review's
# near-critical holds) -> records/peers_hertz.json (the report tables it).
#   bash scripts/run.sh peers      (with the linear family's cases)
#   yade -n -x bench/peers_hertz.py [--out=records/peers_hertz.json] [--quick]   (from the checkout's root)
import json
import math
import os
import sys
import tempfile
import time

import numpy as np
import yade

from yade_rolling import peers, provenance, scenarios
from yade_rolling.models import Params

O = yade.Omega()
opt = dict(a[2:].split('=', 1) if '=' in a else (a[2:], '1') for a in sys.argv[1:] if a.startswith('--'))
out = opt.get('out', os.path.join('records', 'peers_hertz.json'))
quick = 'quick' in opt
COMMIT = provenance.commit()   # (the code measured, named when the run starts)
work = tempfile.mkdtemp(prefix='peers_hertz_')


def motion(t, x, v, w, r):
    """Where the sphere came to rest and when: the distance travelled, the last time its speed or its
    rolling speed was above 1e-3 m/s, and both at the end."""
    t, x, v, w = map(np.asarray, (t, x, v, w))
    moving = np.nonzero((np.abs(v) > 1e-3) | (np.abs(w) * r > 1e-3))[0]
    return dict(distance=float(x[-1] - x[0]), t_rest=float(t[moving[-1]]) if len(moving) and moving[-1] < len(t) - 1 else None,
                v_end=float(v[-1]), spin_end=float(w[-1]))


def ours_series(model, p, slope_deg, omega0, t_end):
    r = scenarios.rolling_on_wall(model, p, slope_deg=slope_deg, t_end=t_end, omega0=omega0)
    return r.series['t'], r.series['x'], r.series['v'], r.series['omega'], r.params['dt_used']


# the review's sphere on the Hertz family (its stiffness sets the near-critical slip)
base = dict(radius=0.005, density=1056, young=4e7, poisson=0.3, mu_s=0.8, mu_r=0.2, family='hertz')
rows = []
for lig, ours in (('cdt', 'A'), ('epsd', 'C')):
    p = Params(eta_r=0.3, ip2=dict(peers.LIGGGHTS_MODELS[lig][1]), **base)
    for case, slope, v0, omega0, t_end in (('flat', 0.0, 1.0, 0.0, 1.0), ('spin', 0.0, 0.0, 200.0, 1.0), ('slope 10 deg', 10.0, 1.0, 0.0, 0.6)):
        if quick and case != 'flat':
            continue
        p.v0, p.dt = v0, None
        t0 = time.time()
        t, x, v, w, dt = ours_series(ours, p, slope, omega0, t_end)
        p.dt = dt
        tl, xl, vl, wl = peers.run_liggghts(lig, p, slope, t_end, dt, 9, work, omega0=omega0)
        rows.append(dict(case=case, liggghts=lig, ours=ours, slope_deg=slope, v0=v0, omega0=omega0, dt=dt,
                         yade_rolling=motion(t, x, v, w, p.radius), liggghts_result=motion(tl, xl, vl, wl, p.radius)))
        a, b = rows[-1]['yade_rolling'], rows[-1]['liggghts_result']
        print('[peers-hertz] %s %s: distance ours %.5f m, LIGGGHTS %.5f m; at rest from %s / %s s (%.0f s)'
              % (case, lig, a['distance'], b['distance'], a['t_rest'], b['t_rest'], time.time() - t0), flush=True)
# the near-critical holds: type C only (A chatters at any slope), at the review's dt = 1e-5 s, 0.8 s
for eta in ((0.3,) if quick else (0.3, 1.0)):
    for below in ((0.05,) if quick else (0.05, 0.01)):
        p = Params(eta_r=eta, ip2=dict(stiffnessRule='aigner3D'), **base)
        mine = scenarios.hold_below_critical('hertz', eta, below)
        slope = math.degrees(math.atan(p.mu_r)) - below
        tl, xl, vl, wl = peers.run_liggghts('epsd', p, slope, 0.8, 1e-5, 99, work, rest=True)
        theirs = dict(slip_um=float(abs(xl[-1] - xl[0]) * 1e6), v_end=float(abs(vl[-1])), at_rest=bool(abs(vl[-1]) < 1e-9))
        rows.append(dict(case='hold', liggghts='epsd', ours='C', eta_r=eta, below_deg=below, slope_deg=slope, dt=1e-5,
                         yade_rolling=dict(slip_um=mine['slip_um'], v_end=mine['v_end'], at_rest=mine['at_rest']), liggghts_result=theirs))
        print('[peers-hertz] hold eta_r %.1f, %.2f deg below: slip ours %.1f um (%s), LIGGGHTS %.1f um (%s)'
              % (eta, below, mine['slip_um'], 'at rest' if mine['at_rest'] else 'moving', theirs['slip_um'],
                 'at rest' if theirs['at_rest'] else 'moving'), flush=True)

os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
with open(out, 'w') as f:
    json.dump(provenance.stamp('yade -n -x bench/peers_hertz.py' + (' --quick' if quick else ''), COMMIT,
                   liggghts='LIGGGHTS-PUBLIC 3.8.0 (Debian liggghts), model hertz, E / sqrt(2) (peers.liggghts_hertz_young)',
                   params=base, rows=rows), f, indent=1)
print('[peers-hertz] written %s' % out)
os._exit(0)
