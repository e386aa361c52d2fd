# Whole-step cost of each law on one scene: a dense 3D packing settling under gravity, the same
# positions, Delta t and thread count for every law, time per step (median of repeats).
#   yade -n -j1 -x scripts/bench_step.py [--n=10000] [--steps=200] [--repeats=3] [--out=results/bench_step.json]
#   yade -n -j1 -x scripts/bench_step.py --scaling   (1k, 3k, 10k, 30k: no-rolling law and type C)
import json
import math
import os
import random
import sys
import time

import yade
import yade.wrapper as W
from yade import utils

from yade_rolling.models import Params, functors, material

O = yade.Omega()
opt = dict(a[2:].split('=', 1) if '=' in a else (a[2:], '1') for a in sys.argv[1:] if a.startswith('--'))
N = int(opt.get('n', 10000))
STEPS = int(opt.get('steps', 200))
REPEATS = int(opt.get('repeats', 3))
OUT = opt.get('out', 'results/bench_step.json')
R = 0.005


def positions(n, seed=1):
    """Loose cubic-ish lattice with jitter and +-10 % radii in a box; settled later."""
    rnd = random.Random(seed)
    side = int(math.ceil(n ** (1 / 3.0)))
    pitch = 2.02 * R * 1.1
    pts = []
    for k in range(side * 3):
        for j in range(side):
            for i in range(side):
                if len(pts) < n:
                    pts.append(((i + 0.5) * pitch + rnd.uniform(-0.05, 0.05) * R, (j + 0.5) * pitch + rnd.uniform(-0.05, 0.05) * R,
                                (k + 0.5) * pitch, R * rnd.uniform(0.9, 1.1)))
    return pts, side * pitch


def build(variant, pts, width):
    O.reset()
    p = Params(mu_r=0.2, eta_r=0.3 if variant != 'C-nodashpot' else 0.0, twisting=(variant == 'C-twist'), mu_tw=0.1)
    model = variant.split('-')[0]
    if model == 'cohfrict':
        mat = O.materials.append(W.CohFrictMat(young=p.young, poisson=p.poisson, frictionAngle=math.atan(p.mu_s), density=p.density,
                                               isCohesive=False, momentRotationLaw=True, etaRoll=p.mu_r))
        ig = [W.Ig2_Sphere_Sphere_ScGeom6D(), W.Ig2_Box_Sphere_ScGeom6D()]
        ip2 = W.Ip2_CohFrictMat_CohFrictMat_CohFrictPhys()
        law2 = W.Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True, always_use_moment_law=True)
    else:
        mat = O.materials.append(material(p))
        ig = [W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Box_Sphere_ScGeom()]
        ip2, law2 = functors(model, p)
    for x, y, z, r in pts:
        O.bodies.append(utils.sphere((x, y, z), r, material=mat))
    h = 3 * width
    for c, e in (((width / 2, width / 2, -R), (width, width, R)), ((-R, width / 2, h / 2), (R, width, h)), ((width + R, width / 2, h / 2), (R, width, h)),
                 ((width / 2, -R, h / 2), (width, R, h)), ((width / 2, width + R, h / 2), (width, R, h))):
        O.bodies.append(utils.box(c, e, fixed=True, material=mat))
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Box_Aabb()], verletDist=0.1 * R),
                 W.InteractionLoop(ig, [ip2], [law2]), W.NewtonIntegrator(damping=0.2, gravity=(0, 0, -9.81))]
    O.dt = 0.3 * utils.PWaveTimeStep()
    O.trackEnergy = (variant == 'C-energy')


def settle(pts, width, steps):
    build('none', pts, width)
    O.run(steps, True)
    return [(b.state.pos[0], b.state.pos[1], b.state.pos[2], b.shape.radius) for b in O.bodies if isinstance(b.shape, W.Sphere)]


def time_variant(variant, pts, width, dt):
    build(variant, pts, width)
    O.dt = dt
    O.run(20, True)      # contacts created, caches warm
    samples = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        O.run(STEPS, True)
        samples.append((time.perf_counter() - t0) / STEPS)
    samples.sort()
    return samples[len(samples) // 2], len([i for i in O.interactions if i.isReal])


def main():
    out = {}
    sizes = [1000, 3000, 10000, 30000] if 'scaling' in opt else [N]
    variants = ['none', 'C'] if 'scaling' in opt else ['none', 'A', 'A-limiter', 'B', 'C', 'C-nodashpot', 'C-twist', 'C-energy', 'D', 'cohfrict']
    for n in sizes:
        pts, width = positions(n)
        t0 = time.time()
        settled = settle(pts, width, int(opt.get('settle', 4000)))
        build('none', settled, width)
        dt = O.dt
        print('[bench] n=%d settled in %.0f s, dt=%.3g s' % (n, time.time() - t0, dt), flush=True)
        res = {}
        # interleave the variants twice so that machine drift hits all alike
        for rnd in range(2):
            for v in variants:
                t, contacts = time_variant(v, settled, width, dt)
                res.setdefault(v, []).append(t)
                print('[bench] n=%d %-12s %.3f ms/step, %d contacts' % (n, v, 1e3 * t, contacts), flush=True)
        best = {v: min(ts) for v, ts in res.items()}
        out[n] = dict(ms_per_step={v: 1e3 * t for v, t in best.items()}, ratio_to_none={v: t / best['none'] for v, t in best.items()},
                      contacts=contacts, dt=dt, threads=O.numThreads)
        print(json.dumps(out[n], indent=1), flush=True)
    os.makedirs(os.path.dirname(OUT) or '.', exist_ok=True)
    with open(OUT, 'w') as f:
        json.dump(out, f, indent=1)
    print('[bench] written', OUT)


main()
os._exit(0)
