# The 2D sandpile for one or more classes; yade-batch friendly (reads a parameter table if given).
#   yade -n -x scripts/sandpile.py [A|B|C|D ...] [--discs=300] [--time=4] [--mu_r=0.3] [--out=results/sandpile]
#   yade-batch scripts/sandpile_mu_r.table scripts/sandpile.py    (mu_r sweep; see README)
import os, sys
from yade import utils
from yade_rolling import files, jobs, sandpile
args = sys.argv[1:]
opt = dict(a[2:].split('=', 1) for a in args if a.startswith('--') and '=' in a)
# yade-batch: parameters come from the table line (model, mu_r, discs, flowTime)
utils.readParamsFromTable(model='C', mu_r=float(opt.get('mu_r', 0.3)), discs=int(opt.get('discs', 300)),
                          flowTime=float(opt.get('time', 4.0)), noTableOk=True)
from yade.params import table
models = [a for a in args if not a.startswith('--')] or [table.model]
out = opt.get('out', 'results/sandpile')
os.makedirs(out, exist_ok=True)
for model in models:
    r = sandpile.run(model, sandpile.SandpileSpec(n_discs=table.discs, t_flow=table.flowTime, mu_r=table.mu_r))
    # (the flow time in the name only when not the default: the names of the runs made so far)
    name = os.path.join(out, 'sandpile_%s_mu%s_n%d%s.json' % (model, jobs.number(table.mu_r), table.discs,
                                                             '' if table.flowTime == 4.0 else '_t' + jobs.number(table.flowTime)))
    files.write_text(name, r.to_json(with_series=True))
    print(model, 'mu_r', table.mu_r, 'height', r.measured['final_height'], 'angle', r.measured['angle_deg'], '->', name)
os._exit(0)
