# Case 2: one particle rolling up a 10 degree slope, then staying (or not).
#   yade -n -x scripts/case2.py [A|B|C|D ...] [--2d] [--slope=DEG]
import os, sys
from yade_rolling import scenarios
from yade_rolling.cli import case_options
from yade_rolling.models import Params
a = case_options('Case 2: one particle rolling up a slope, then staying (or not).', sys.argv[1:], slope=10.0)
for model in a.models:
    r = scenarios.rolling_on_wall(model, Params(dim=a.dim), slope_deg=a.slope, t_after=0.5)
    print(model, a.dim, 'stop', r.measured['t_stop'], 'analytic', r.analytic['t_stop'], '| holds', r.measured['holds'],
          'creep speed', r.measured.get('creep_speed'), 'm/s')
os._exit(0)
