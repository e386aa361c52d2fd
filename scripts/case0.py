# Case 0: critical angle by a tilt sweep, against tan(beta) = mu_r.
#   yade -n -x scripts/case0.py [A|B|C|D ...] [--2d] [--mu_r=0.2]
import os, sys
from yade_rolling import scenarios
from yade_rolling.models import Params
args = sys.argv[1:]
dim = '2D' if '--2d' in args else '3D'
mu_r = float(([a.split('=')[1] for a in args if a.startswith('--mu_r=')] or ['0.2'])[0])
for model in [a for a in args if not a.startswith('--')] or ['A', 'B', 'C', 'D']:
    r = scenarios.critical_angle(model, Params(dim=dim, mu_r=mu_r))
    print(model, dim, 'tan(beta) measured', r.measured['tan_beta'], 'analytic', mu_r)
os._exit(0)
