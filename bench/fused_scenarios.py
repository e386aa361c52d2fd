# The scenarios on FusedInteractionLoop (issue 17): the reduced sandpile and the reduced triaxial test,
# each run with InteractionLoop and with the fused loop, one after the other, several times; the
# results must be the same (the same bits: one thread, nothing adds forces before the loop) and the
# whole-run wall times are recorded.
#   yade -n -j1 -x bench/fused_scenarios.py [--repeats=2] [--discs=300] [--flow=1.0 (simulated s)] [--spheres=300] [--strain=0.03]
#       [--models=C,A] [--out=records/fused_scenarios.json]
#   --arrays=1: the sandpile only, FusedInteractionLoop without and with its contact arrays (contactArrays)
#       instead of InteractionLoop and FusedInteractionLoop (the record's "interaction_loop" and "fused" are then those two)
import json
import os
import sys
import time

from yade_rolling import provenance, sandpile, triaxial

opt = dict(a[2:].split('=', 1) for a in sys.argv[1:] if a.startswith('--') and '=' in a)
REPEATS = int(opt.get('repeats', 2))
MODELS = opt.get('models', 'C,A').split(',')
OUT = opt.get('out', 'records/fused_scenarios.json')
ARRAYS = opt.get('arrays', '0') == '1'
COMMIT = provenance.commit()   # (the code measured, named when the run starts)


def runs(name, fn):
    """fn(fused) -> (result to compare, wall seconds); alternated, REPEATS times each; the best wall time."""
    walls = {False: [], True: []}
    results = {}
    for _ in range(REPEATS):
        for fused in (False, True):
            res, wall = fn(fused)
            walls[fused].append(wall)
            results.setdefault(fused, res)
            print('[fused] %s fused=%s: %.1f s' % (name, fused, wall), flush=True)
    return dict(same=results[False] == results[True], wall_s_interaction_loop=min(walls[False]), wall_s_fused=min(walls[True]),
                speedup=min(walls[False]) / min(walls[True]), walls=dict(interaction_loop=walls[False], fused=walls[True]))


def pile(model):
    def fn(on):
        loop = dict(fused=True, arrays=on) if ARRAYS else dict(fused=on, arrays=False)
        spec = sandpile.SandpileSpec(n_discs=int(opt.get('discs', 300)), t_flow=float(opt.get('flow', 1.0)), **loop)
        t0 = time.time()
        r = sandpile.run(model, spec, progress=False)
        return (r.series['t'], r.series['height'], r.series['final']), time.time() - t0
    return fn


def cell(model):
    def fn(fused):
        spec = triaxial.TriaxialSpec(n_spheres=int(opt.get('spheres', 300)), axial_strain=float(opt.get('strain', 0.03)), mu_r=0.1, fused=fused)
        t0 = time.time()
        r = triaxial.run(model, spec, progress=False)
        return [(x['axial'], x['sigma1'], x['sigma3'], x['volumetric']) for x in r['rows']], time.time() - t0
    return fn


out = dict(_provenance=provenance.stamp('yade -n -j1 -x bench/fused_scenarios.py ' + ' '.join(sys.argv[1:]), COMMIT,
                                        load_average=os.getloadavg()[0]),
           compared='FusedInteractionLoop without and with contactArrays' if ARRAYS else 'InteractionLoop and FusedInteractionLoop',
           sandpile={}, triaxial={})
for m in MODELS:
    out['sandpile'][m] = runs('sandpile ' + m, pile(m))
    if not ARRAYS:   # (a periodic cell: no contact arrays yet)
        out['triaxial'][m] = runs('triaxial ' + m, cell(m))
os.makedirs(os.path.dirname(OUT) or '.', exist_ok=True)
with open(OUT, 'w') as f:
    json.dump(out, f, indent=1)
print(json.dumps(out, indent=1))
os._exit(0)
