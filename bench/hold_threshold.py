# Type C holding a sphere just below its critical slope (the second review's near-critical hold): a
# sphere (r = 5 mm, rho = 1056, E = 4e7, nu = 0.3, mu_s = 0.8, mu_r = 0.2) starts at rest in its
# equilibrium overlap on a wall, gravity tilted by alpha = arctan(mu_r) - d (d = 0.05 and 0.01 deg), and
# runs 0.8 s at dt = 1e-5 s; per family, k_r rule and eta_r, how far it slipped while the load came on and whether
# it came to rest. -> records/hold_threshold.json
#   yade -n -x bench/hold_threshold.py [--out=records/hold_threshold.json]   (from the checkout's root)
import json
import os
import sys

import yade
from yade_rolling import provenance, scenarios

O = yade.Omega()
opt = dict(a[2:].split('=', 1) for a in sys.argv[1:] if a.startswith('--') and '=' in a)
# (under yade -x, __file__ names yade itself: paths from the working directory, the checkout's root)
dst = opt.get('out', os.path.join('records', 'hold_threshold.json'))


if __name__ == '__main__':
    # the k_r rules of a 3D scene: 'auto' (aigner3D, 2.25 k_n mu_r^2 R^2), 'ai2D' (3 k_n mu_r^2 R^2), 'shear' (k_s R^2)
    runs = []
    commit = provenance.commit()   # (the code measured, named when the run starts)
    for rule in ('auto', 'ai2D', 'shear'):
        for f in ('hertz', 'linear'):
            for e in (0.3, 0.5, 0.7, 1.0, 1.5):
                for d in (0.05, 0.01):
                    r = scenarios.hold_below_critical(f, e, d, rule=rule)
                    runs.append(r)
                    print('[hold] %-6s %-5s eta_r %.1f, %.2f deg below: slipped %8.2f um, %s (v = %.1e m/s)'
                          % (r['family'], rule, r['eta_r'], r['below_deg'], r['slip_um'], 'at rest' if r['at_rest'] else 'MOVING', r['v_end']),
                          flush=True)
    with open(dst, 'w') as f:
        json.dump(provenance.stamp('yade -n -x bench/hold_threshold.py', commit, runs=runs), f, indent=1)
    os._exit(0)
