# Case 0: critical angle by a tilt sweep, against tan(beta) = mu_r.
#   yade -n -x scripts/case0.py [A|B|C|D ...] [--2d] [--mu_r=0.2]
import os, sys
from yade_rolling import scenarios
from yade_rolling.cli import case_options
from yade_rolling.models import Params
a = case_options('Case 0: the critical tilt angle of one particle on a wall.', sys.argv[1:], mu_r=0.2)
for model in a.models:
    r = scenarios.critical_angle(model, Params(dim=a.dim, mu_r=a.mu_r))
    print(model, a.dim, 'tan(beta) measured', r.measured['tan_beta'], 'analytic', a.mu_r)
os._exit(0)
