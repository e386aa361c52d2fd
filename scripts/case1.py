# Case 1: one particle launched along a flat wall, every rolling-resistance class.
#   yade -n -x scripts/case1.py [A|B|C|D ...] [--2d]
import os, sys
from yade_rolling import scenarios
from yade_rolling.cli import case_options
from yade_rolling.models import Params
a = case_options('Case 1: one particle launched along a flat wall.', sys.argv[1:])
for model in a.models:
    r = scenarios.rolling_on_wall(model, Params(dim=a.dim), slope_deg=0)
    print(model, a.dim, 'stop time', r.measured['t_stop'], 'analytic', r.analytic['t_stop'],
          '| distance', r.measured['distance'], 'analytic', r.analytic['distance'])
    print(r.to_json())
os._exit(0)
