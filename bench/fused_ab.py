# What FusedInteractionLoop gains on a real long run's state: a saved scene (a checkpoint of the
# full-size sandpile or triaxial test, say) loaded, its Python engines dropped (nothing is sampled or
# saved), then stepped in rounds that swap InteractionLoop and FusedInteractionLoop (the same functors)
# in place, in turn, a few hundred steps each. Whole-run wall times on this machine scatter by 20-30 %
# between consecutive runs (records/fused_scenarios.json), more than the gain; a ratio taken within a
# round of the same scene is what holds. The scene goes on evolving across rounds (both loops compute
# the same trajectory), so it is the state of the run, not a replay.
#   yade -n -j1 -x bench/fused_ab.py --scenes=NAME=PATH[,NAME=PATH...] [--rounds=16] [--steps=300] [--out=results/fused_ab.json]
import json
import os
import sys
import time

import yade
import yade.wrapper as W

from yade_rolling import provenance
from yade_rolling.models import fuse_loops
from yade_rolling.rounds import median, quartiles

O = yade.Omega()
opt = dict(a[2:].split('=', 1) for a in sys.argv[1:] if a.startswith('--') and '=' in a)
ROUNDS, STEPS = int(opt.get('rounds', 16)), int(opt.get('steps', 300))
OUT = opt.get('out', 'results/fused_ab.json')
COMMIT = provenance.commit()


def measure(path):
    O.load(path)
    dropped = [type(e).__name__ for e in O.engines if isinstance(e, W.PyRunner)]
    O.engines = [e for e in O.engines if not isinstance(e, W.PyRunner)]
    at = next(i for i, e in enumerate(O.engines) if isinstance(e, W.InteractionLoop))
    loops = {'InteractionLoop': O.engines[at]}
    if type(loops['InteractionLoop']) is not W.InteractionLoop:
        raise RuntimeError('%s: the saved scene is not on InteractionLoop' % path)
    loops['FusedInteractionLoop'] = fuse_loops()[0]   # the same functor objects, now in O.engines[at]
    O.timingEnabled = True
    walls = {k: [] for k in loops}
    loop_ms = {k: [] for k in loops}
    for rnd in range(ROUNDS + 1):
        for name in (list(loops) if rnd % 2 == 0 else list(loops)[::-1]):
            engines = list(O.engines)
            engines[at] = loops[name]
            O.engines = engines
            t_loop = loops[name].execTime
            t0 = time.perf_counter()
            for _ in range(STEPS):
                O.step()
            if rnd > 0:   # round 0 warms both loops' caches
                walls[name].append((time.perf_counter() - t0) / STEPS * 1e3)
                loop_ms[name].append((loops[name].execTime - t_loop) * 1e-6 / STEPS)
        if rnd > 0:
            print('[fused_ab] %s round %d/%d: ms per step %s' % (os.path.basename(path), rnd, ROUNDS,
                  ', '.join('%s %.3f' % (k, v[-1]) for k, v in walls.items())), flush=True)
    ratio = [f / i for f, i in zip(walls['FusedInteractionLoop'], walls['InteractionLoop'])]
    loop_ratio = [f / i for f, i in zip(loop_ms['FusedInteractionLoop'], loop_ms['InteractionLoop'])]
    f = loops['FusedInteractionLoop']
    return dict(scene=path, bodies=len(O.bodies), contacts=O.interactions.countReal(), interactions=len(O.interactions.all(onlyReal=False)),
                fused_loop_counts=dict(own_geometry=f.fusedContacts, through_functors=f.functorContacts, turned=f.turnedContacts),
                iter_at_end=O.iter, dropped_engines=dropped,
                ms_per_step={k: median(v) for k, v in walls.items()}, loop_ms_per_step={k: median(v) for k, v in loop_ms.items()},
                fused_over_interaction_loop=median(ratio), quartiles=quartiles(ratio),
                loop_fused_over_interaction_loop=median(loop_ratio), loop_quartiles=quartiles(loop_ratio))


out = dict(_provenance=provenance.stamp('yade -n -j%d -x bench/fused_ab.py %s' % (O.numThreads, ' '.join(sys.argv[1:])), COMMIT,
                                        load_average=os.getloadavg()[0],
                            rounds=ROUNDS, steps=STEPS, threads=O.numThreads))
for item in opt['scenes'].split(','):
    name, path = item.split('=', 1)
    out[name] = measure(path)
    print('[fused_ab] %s: fused / InteractionLoop %.3f (quartiles %.3f-%.3f), loop alone %.3f'
          % (name, out[name]['fused_over_interaction_loop'], *out[name]['quartiles'], out[name]['loop_fused_over_interaction_loop']), flush=True)
os.makedirs(os.path.dirname(OUT) or '.', exist_ok=True)
with open(OUT, 'w') as f:
    json.dump(out, f, indent=1)
print('[fused_ab] written', OUT)
os._exit(0)
