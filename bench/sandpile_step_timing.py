# Time per step of the full-size sandpile, by engine (O.timingEnabled), with the hopper walls as one
# facet pair each (wall_segment=0, before the speed-up) and as strips of short facets (the default).
#   yade -n -j1 -x bench/sandpile_step_timing.py [--model=C] [--until=0.3] [--steps=2000]
# Runs the flow to `until` simulated seconds, then times `steps` steps.
import sys
import time

import yade
from yade import timing
from yade_rolling import sandpile

O = yade.Omega()
opt = dict(a[2:].split('=', 1) for a in sys.argv[1:] if a.startswith('--') and '=' in a)
model, until, steps = opt.get('model', 'C'), float(opt.get('until', 0.3)), int(opt.get('steps', 2000))
for seg in (0.0, sandpile.SandpileSpec().wall_segment):
    spec = sandpile.SandpileSpec(n_discs=3000, t_flow=50.0, wall_segment=seg)
    ids, bottom, dt = sandpile._start(model, spec)
    while O.time < until:
        O.step()
    O.timingEnabled = True
    timing.reset()
    t0 = time.time()
    for _ in range(steps):
        O.step()
    wall = time.time() - t0
    real = O.interactions.countReal()
    potential = len(O.interactions) - real   # pairs whose bounding boxes overlap, visited every step
    per = {e.__class__.__name__: e.execTime / 1e6 / steps for e in O.engines}
    print('SANDPILE_TIMING wall_segment=%g model=%s t=%.3f s: %.3f ms per step (%s), %d real and %d potential interactions, dt=%.3g s'
          % (seg, model, O.time, 1e3 * wall / steps, ', '.join('%s %.3f' % kv for kv in per.items()), real, potential, dt), flush=True)
    O.timingEnabled = False
import os
os._exit(0)
