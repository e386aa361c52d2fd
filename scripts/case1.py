# Case 1: one particle launched along a flat wall, every rolling-resistance class.
#   yade -n -x scripts/case1.py [A|B|C|D ...] [--2d]
import os, sys
from yade_rolling import scenarios
from yade_rolling.models import Params
args = sys.argv[1:]
dim = '2D' if '--2d' in args else '3D'
for model in [a for a in args if not a.startswith('--')] or ['A', 'B', 'C', 'D']:
    r = scenarios.rolling_on_wall(model, Params(dim=dim), slope_deg=0)
    print(model, dim, 'stop time', r.measured['t_stop'], 'analytic', r.analytic['t_stop'],
          '| distance', r.measured['distance'], 'analytic', r.analytic['distance'])
    print(r.to_json())
os._exit(0)
