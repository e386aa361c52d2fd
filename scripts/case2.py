# Case 2: one particle rolling up a 10 degree slope, then staying (or not).
#   yade -n -x scripts/case2.py [A|B|C|D ...] [--2d] [--slope=DEG]
import os, sys
from yade_rolling import scenarios
from yade_rolling.models import Params
args = sys.argv[1:]
dim = '2D' if '--2d' in args else '3D'
slope = float(([a.split('=')[1] for a in args if a.startswith('--slope=')] or ['10'])[0])
for model in [a for a in args if not a.startswith('--')] or ['A', 'B', 'C', 'D']:
    r = scenarios.rolling_on_wall(model, Params(dim=dim), slope_deg=slope, t_after=0.5)
    print(model, dim, 'stop', r.measured['t_stop'], 'analytic', r.analytic['t_stop'], '| holds', r.measured['holds'],
          'creep speed', r.measured.get('creep_speed'), 'm/s')
os._exit(0)
