# The measured stability line of single type C contacts against the 'rolling' time-step estimate
# (yade_rolling.stability), and the issue-15 case of a sphere spun on a floor above it.
#   yade -n -x bench/stability_line.py [--out=records/stability_line.json] [--iterations=12] [--quick]
# --quick: the wall and the equal pair at eta_r 0 and 1, mu_r 10 and 0.3, 6 bisections (the test command's reduced version).
import json, os, sys, time
from yade_rolling import provenance, stability

args = dict(a[2:].split('=', 1) for a in sys.argv[1:] if a.startswith('--') and '=' in a)
quick = '--quick' in sys.argv[1:]
out = args.get('out', 'records/stability_line.json')
iterations = int(args.get('iterations', 6 if quick else 12))
t0 = time.time()
commit = provenance.commit()   # (the code measured, named when the run starts)
rows = stability.measure(geometries=('wall', 'pair 1:1') if quick else stability.GEOMETRIES,
                         etas=(0.0, 1.0) if quick else stability.ETAS, mu_rs=(10.0, 0.3) if quick else stability.MU_RS,
                         iterations=iterations)
spun = [stability.spun_sphere_on_floor(dt) for dt in ((1e-5, 2e-6) if not quick else (1e-5,))]
record = provenance.stamp('yade -n -x bench/stability_line.py ' + ' '.join(sys.argv[1:]), commit, wall_time_s=round(time.time() - t0, 1),
              growth_criterion=stability.GROWTH, steps_per_trial=stability.STEPS, bisections=iterations,
              rows=rows, spun_sphere_on_floor=spun)
os.makedirs(os.path.dirname(os.path.abspath(out)) or '.', exist_ok=True)
with open(out, 'w') as f:
    json.dump(record, f, indent=1)
print('stability line written to', out, 'in %.0f s' % (time.time() - t0))
os._exit(0)
