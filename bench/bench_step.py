# Whole-step cost of each law on one scene: a dense 3D packing settling under gravity, the same
# positions, Delta t and thread count for every law, time per step. Every law runs in a scene of its
# own, built once; rounds visit the scenes in turn (forwards, then backwards), timing a few steps of
# each, so that the laws compared are timed within a second of each other, not minutes apart: on a
# shared machine the speed drifts, and a ratio is taken between times of the same round.
#   yade -n -j1 -x bench/bench_step.py [--n=10000] [--rounds=60] [--steps=5 at 10k spheres] [--repeats=1] [--out=results/bench_step.json]
#   yade -n -j1 -x bench/bench_step.py --scaling   (1k, 3k, 10k, 30k: no-rolling law, type C, type C fused)
#   --variants=none,A,C  only these (none A A-limiter A-bare B C C-nodashpot C-bare C-nocheck C-twist C-energy D cohfrict;
#     hertz-none hertz-A hertz-B hertz-C hertz-D hertz-moment: the Hertz-Mindlin family and YADE's includeMoment;
#     hertz-* + '-viscous', e.g. hertz-C-viscous: with Mindlin's viscous damping on (betan = betas = 0.3);
#     *-bare: the law with its optional effects compiled out, against A and C-nodashpot with them off;
#     any variant + '-fused', e.g. C-fused, none-fused: the same functors in FusedInteractionLoop;
#     C-arrays: in FusedInteractionLoop with its contact arrays (contactArrays);
#     then + '-scattered' or '-compacted': the contacts' objects reallocated in a shuffled order (a long
#     run's heap), or shuffled then compacted again (yade_rolling.models.compact_contacts))
#   --scaling --variants=none,C,C-fused  the sizes with these variants
#   --in-run: each round's steps as one O.run (what a script's run does), not O.step() calls
#   --instructions: count instructions per step instead of timing (repeatable on a noisy machine); run
#     under callgrind, see bench/bench_instructions.sh (--cache there: simulated cache misses too)
import json
import math
import os
import sys
import time

import yade
import yade.wrapper as W
from yade import utils

from yade_rolling import provenance
from yade_rolling.models import Params, compact_contacts, functors, fuse_loops, material
from yade_rolling.rounds import median, quartiles

O = yade.Omega()
opt = dict(a[2:].split('=', 1) if '=' in a else (a[2:], '1') for a in sys.argv[1:] if a.startswith('--'))
N = int(opt.get('n', 10000))
# steps per variant and round (per repeat): by default about 60 ms of steps at every size (5 at 10,000
# spheres), long enough for the clock, short enough that the machine does not change in a round
STEPS = None
def steps_for(n):
    return int(opt['steps']) if 'steps' in opt else max(2, round(5 * 10000 / n))
# --in-run: the steps as one O.run(steps) instead of O.step() calls (each of which ends a run: a
# FusedInteractionLoop with contactArrays then writes its contacts' objects at every step)
IN_RUN = 'in-run' in opt
REPEATS = int(opt.get('repeats', 1))     # a variant's time in a round: the best of this many
OUT = opt.get('out', 'results/bench_step.json')
# the commit measured, named when the bench starts: a commit made while it runs is not what it measured
# (under yade -x, __file__ may be yade's own path: then the working directory, the checkout, is asked)
COMMIT = provenance.commit()
CACHE_MODEL = opt.get('cache-model', '')   # the cache callgrind simulated (bench_instructions.sh --cache)
R = 0.005


def positions(n, seed=1):
    """A dense hexagonal packing of about n spheres (every neighbour touching, ~6 contacts per
    sphere), in a square column; it then settles under gravity on the floor."""
    from yade import pack
    side = (n * (2 * R) ** 3 / 0.74 / 3.0) ** (1 / 3.0)        # column 3 sides high
    sp = pack.regularHexa(pack.inAlignedBox((0, 0, 0), (side, side, 3 * side)), R, -2e-4 * R)
    return [tuple(b.state.pos) + (R,) for b in sp][:n], side


def build(variant, pts, width):
    O.resetThisScene()
    # '<variant>-scattered' / '-compacted': the heap layout of the contacts' objects, set by build_scenes
    for layout in ('-scattered', '-compacted'):
        if variant.endswith(layout):
            variant = variant[:-len(layout)]
    # '<variant>-fused': the same functors in yade-rolling's FusedInteractionLoop instead of InteractionLoop;
    # '<variant>-arrays': in it with its contact arrays (FusedInteractionLoop.contactArrays)
    arrays = variant.endswith('-arrays')
    if arrays:
        variant = variant[:-len('-arrays')]
    fused = arrays or variant.endswith('-fused')
    if fused and not arrays:
        variant = variant[:-len('-fused')]
    p = Params(mu_r=0.2, eta_r=0.0 if variant in ('C-nodashpot', 'C-bare') else 0.3, twisting=(variant == 'C-twist'), mu_tw=0.1,
               limiter=(variant == 'A-limiter'))
    model = variant.split('-')[0]
    viscous = variant.startswith('hertz-') and variant.endswith('-viscous')   # Mindlin's viscous damping on
    if viscous:
        variant = variant[:-len('-viscous')]
    if model == 'hertz':   # the Hertz-Mindlin family: hertz-none (YADE's law alone), hertz-A ... hertz-D, hertz-moment (its includeMoment)
        p.family, model = 'hertz', variant.split('-', 1)[1]
    if model == 'moment':
        mat = O.materials.append(material(p))
        ig = [W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Box_Sphere_ScGeom()]
        # YADE's rolling moment on Hertz-Mindlin: k_r = krot, plastic limit eta R f_n; the cost does not
        # depend on krot's value (any stable one)
        ip2 = W.Ip2_FrictMat_FrictMat_MindlinPhys(krot=1e-4, eta=p.mu_r)
        law2 = W.Law2_ScGeom_MindlinPhys_Mindlin(includeMoment=True)
    elif model == 'cohfrict':
        mat = O.materials.append(W.CohFrictMat(young=p.young, poisson=p.poisson, frictionAngle=math.atan(p.mu_s), density=p.density,
                                               isCohesive=False, momentRotationLaw=True, etaRoll=p.mu_r))
        ig = [W.Ig2_Sphere_Sphere_ScGeom6D(), W.Ig2_Box_Sphere_ScGeom6D()]
        ip2 = W.Ip2_CohFrictMat_CohFrictMat_CohFrictPhys()
        law2 = W.Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True, always_use_moment_law=True)
    else:
        mat = O.materials.append(material(p))
        ig = [W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Box_Sphere_ScGeom()]
        ip2, law2 = functors(model, p)
        if variant.endswith('-bare'):   # optional effects compiled out: what the off switches cost
            name = {'A': 'Law2_ScGeom_ConstantTorquePhys_ConstantTorqueBare', 'C': 'Law2_ScGeom_EpsdPhys_EpsdBare'}[model]
            if not hasattr(W, name):
                raise SystemExit('bench_step.py: the variant %s needs %s, in the benchmark plugin bench/RollingBareLaws.cpp, which '
                                 '`bash scripts/run.sh bench` (or test) builds and installs (CMake option YADE_ROLLING_BENCH_LAWS=ON)' % (variant, name))
            law2 = getattr(W, name)()
        if variant == 'C-nocheck':      # the time-step check off: what it costs (new contacts, a pass when dt changes)
            ip2.timeStepCheck = 'off'
    if viscous:   # Mindlin's Ip2 (ours hold it as .hertz)
        mindlin = getattr(ip2, 'hertz', ip2)
        mindlin.betan = mindlin.betas = 0.3
    for x, y, z, r in pts:
        O.bodies.append(utils.sphere((x, y, z), r, material=mat))
    # rigid box flush with the lattice (same overlap as between spheres) so that the uniformly
    # pre-compressed lattice stays in contact instead of springing apart; gravity then settles it
    lo = [min(c[k] for c in pts) - R + 2e-4 * R for k in range(3)]
    hi = [max(c[k] for c in pts) + R - 2e-4 * R for k in range(3)]
    t = 5 * R
    for k in range(3):
        for side, face in ((-1, lo[k]), (1, hi[k])):
            c = [0.5 * (lo[j] + hi[j]) for j in range(3)]
            e = [0.5 * (hi[j] - lo[j]) + 2 * t for j in range(3)]
            c[k], e[k] = face + side * t, t
            O.bodies.append(utils.box(c, e, fixed=True, material=mat))
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Box_Aabb()], verletDist=0.1 * R),
                 W.InteractionLoop(ig, [ip2], [law2]), W.NewtonIntegrator(damping=0.2, gravity=(0, 0, -9.81))]
    if fused:
        fuse_loops(arrays=arrays)
    O.dt = 0.3 * utils.PWaveTimeStep()
    O.trackEnergy = (variant == 'C-energy')


def settle(pts, width, steps):
    build('none', pts, width)
    O.run(steps, True)
    return [(b.state.pos[0], b.state.pos[1], b.state.pos[2], b.shape.radius) for b in O.bodies if isinstance(b.shape, W.Sphere)]


def callgrind_counts(steps):
    """Callgrind's counts for `steps` steps (all engines) as {event: count}: Ir (instructions), and
    with --cache-sim=yes the simulated cache misses too; counters zeroed, the steps run, counters
    dumped and read back. Needs valgrind's callgrind with --collect-atstart=no
    --toggle-collect=*moveToNextTimeStep* (bench/bench_instructions.sh)."""
    import glob
    import subprocess
    pid = str(os.getpid())
    subprocess.run(['callgrind_control', '-z', pid], check=True, capture_output=True)
    O.run(steps, True)
    before = set(glob.glob(os.path.join(opt['cgdir'], 'callgrind.out.*')))
    subprocess.run(['callgrind_control', '-d', pid], check=True, capture_output=True)
    for _ in range(100):
        new = set(glob.glob(os.path.join(opt['cgdir'], 'callgrind.out.*'))) - before
        if new:
            break
        time.sleep(0.1)
    events = None
    with open(new.pop()) as f:
        for line in f:
            if line.startswith('events:'):
                events = line.split()[1:]
            elif line.startswith('summary:'):
                return dict(zip(events, (int(x) for x in line.split()[1:])))
    raise RuntimeError('no summary line in the callgrind dump')


def contact_counts(scene, variants):
    counts = {}
    for v in variants:
        O.switchToScene(scene[v])
        counts[v] = O.interactions.countReal()
    return counts


def build_scenes(variants, pts, width, dt):
    """Every variant in a YADE scene of its own, built from the same positions, contacts made and
    caches warm: {variant: scene number}. Each scene's memory is new, none reuses what another's freed
    (under callgrind's cache model a law built after seven others had 7 % more misses than built
    second). The first scene added is not used: on this machine its NewtonIntegrator was 35 % faster
    than in any later one, whatever the law (same InteractionLoop time), an effect of where its
    memory lies, not of the law."""
    O.switchToScene(O.addScene())
    build('none', pts, width)
    O.run(20, True)
    scene = {}
    for v in variants:
        scene[v] = O.addScene()
        O.switchToScene(scene[v])
        build(v, pts, width)
        O.dt = dt
        O.run(20, True)
        # the contacts' geometry and phys reallocated in a shuffled order (a long run's scattered heap),
        # then, for '-compacted', again in the container's order (compact_contacts)
        if v.endswith('-scattered') or v.endswith('-compacted'):
            compact_contacts(shuffle_seed=1)
        if v.endswith('-compacted'):
            compact_contacts()
    return scene


def timed_steps(loop):
    """Seconds per step of the current scene over STEPS steps (best of REPEATS), and its InteractionLoop's
    share. Stepped from Python (a microsecond per step): O.run(n, True) checks for the end of the run
    every 40 ms, which would round each time to 40 ms (4 % of 100 steps of 10 ms)."""
    samples, loops = [], []
    for _ in range(REPEATS):
        t_loop = loop.execTime
        t0 = time.perf_counter()
        if IN_RUN:
            O.run(STEPS)
            while O.running:   # (0.1 ms naps: O.wait() would round to its 40 ms, and a busy poll takes a core from a 2-thread run)
                time.sleep(1e-4)
        else:
            for _ in range(STEPS):
                O.step()
        samples.append((time.perf_counter() - t0) / STEPS)
        loops.append((loop.execTime - t_loop) * 1e-9 / STEPS)   # execTime is in ns
    return min(samples), min(loops)


def main():
    out = {}
    sizes = [1000, 3000, 10000, 30000] if 'scaling' in opt else [N]
    variants = ['none', 'C', 'C-fused'] if 'scaling' in opt else ['none', 'A', 'A-limiter', 'A-bare', 'B', 'C', 'C-nodashpot', 'C-bare', 'C-twist', 'C-energy', 'D', 'none-fused', 'A-fused', 'C-fused',
                                                        'cohfrict']
    if 'variants' in opt:
        variants = opt['variants'].split(',')
    global STEPS
    for n in sizes:
        STEPS = steps_for(n)
        pts, width = positions(n)
        t0 = time.time()
        cache = opt.get('positions', '').replace('{n}', str(n))
        if cache and os.path.exists(cache):      # settled once natively, reused under callgrind
            with open(cache) as f:
                settled = [tuple(p) for p in json.load(f)]
        else:
            settled = settle(pts, width, int(opt.get('settle', 300)))
            if cache:
                with open(cache, 'w') as f:
                    json.dump(settled, f)
        build('none', settled, width)
        dt = O.dt
        print('[bench] n=%d settled in %.0f s, dt=%.3g s' % (n, time.time() - t0, dt), flush=True)
        res, res_loop = {}, {}   # res_loop: InteractionLoop times, or with --instructions callgrind's counts
        instr = 'instructions' in opt
        rounds = 1 if instr else int(opt.get('rounds', 60))
        scene = build_scenes(variants, settled, width, dt)
        if instr:
            for v in variants:
                O.switchToScene(scene[v])
                O.run(2, True)   # this scene's data back in the (simulated) caches
                counts = callgrind_counts(STEPS)
                res[v], res_loop[v] = [counts['Ir'] / STEPS], [counts]
                print('[bench] n=%d %-12s %.4g instructions/step, %d contacts' % (n, v, res[v][0], O.interactions.countReal()), flush=True)
        else:
            loop = {}
            for v in variants:
                O.switchToScene(scene[v])
                loop[v] = [e for e in O.engines if isinstance(e, W.InteractionLoop)][0]
            O.timingEnabled = True
            for rnd in range(rounds):
                for v in (variants if rnd % 2 == 0 else variants[::-1]):
                    O.switchToScene(scene[v])
                    t, tl = timed_steps(loop[v])
                    res.setdefault(v, []).append(t)
                    res_loop.setdefault(v, []).append(tl)
                print('[bench] n=%d round %d/%d, ms per step: %s' % (n, rnd + 1, rounds, ', '.join('%s %.3f' % (v, 1e3 * res[v][-1]) for v in variants)),
                      flush=True)
            O.timingEnabled = False
            # each engine's share (execTime counts only the timed steps): the laws differ in the
            # InteractionLoop only; a difference elsewhere is the scene's, not the law's
            engine_ms = {}
            for v in variants:
                O.switchToScene(scene[v])
                engine_ms[v] = {type(e).__name__: 1e-6 * e.execTime / (rounds * STEPS * REPEATS) for e in O.engines}
        # what FusedInteractionLoop did at the last step: geometries it computed, through functors, from its arrays
        loop_counts = {}
        for v in variants:
            O.switchToScene(scene[v])
            e = [e for e in O.engines if isinstance(e, W.InteractionLoop)][0]
            if isinstance(e, W.FusedInteractionLoop):
                loop_counts[v] = dict(interactions=len(O.interactions.all(onlyReal=False)), fused=e.fusedContacts, functor=e.functorContacts, arrays=e.arrayContacts)
        O.switchToScene(scene['none'])
        contacts = O.interactions.countReal()
        print('[bench] n=%d contacts: %s' % (n, ', '.join('%s %d' % (v, c) for v, c in contact_counts(scene, variants).items())), flush=True)
        O.reset()            # the scenes of this size freed before the next

        ratio = {v: median([a / b for a, b in zip(res[v], res['none'])]) for v in variants}
        if instr:
            out[n] = dict(instructions_per_step={v: res[v][0] for v in variants}, ratio_to_none=ratio,
                          instructions_per_contact_over_none={v: (res[v][0] - res['none'][0]) / contacts for v in variants},
                          contacts=contacts, dt=dt, steps=STEPS, threads=O.numThreads)
            if 'D1mr' in res_loop['none'][0]:   # --cache-sim=yes: memory traffic, which instructions leave out
                def per_step(v, keys):
                    return sum(res_loop[v][0][k] for k in keys) / STEPS
                l1 = {v: per_step(v, ('I1mr', 'D1mr', 'D1mw')) for v in variants}
                ll = {v: per_step(v, ('ILmr', 'DLmr', 'DLmw')) for v in variants}
                # callgrind's usual cycle estimate: an L1 miss costs 10 instructions' time, a last-level miss 100
                cycles = {v: res[v][0] + 10 * l1[v] + 100 * ll[v] for v in variants}
                out[n].update(cache_model=CACHE_MODEL, l1_misses_per_step=l1, ll_misses_per_step=ll,
                              ll_misses_per_contact_over_none={v: (ll[v] - ll['none']) / contacts for v in variants},
                              cycle_estimate_per_step=cycles, cycle_estimate_ratio_to_none={v: cycles[v] / cycles['none'] for v in variants})
        else:
            loop_ratio = {v: median([a / b for a, b in zip(res_loop[v], res_loop['none'])]) for v in variants}

            iqr = {v: quartiles([a / b for a, b in zip(res[v], res['none'])]) for v in variants}
            # the quartiles of the round ratios, not their range: with many short rounds the range only
            # says how bad the worst moment of the machine was
            out[n] = dict(ms_per_step={v: 1e3 * median(ts) for v, ts in res.items()}, ratio_to_none=ratio, ratio_quartiles=iqr,
                          loop_ms_per_step={v: 1e3 * median(ts) for v, ts in res_loop.items()}, loop_ratio_to_none=loop_ratio,
                          engine_ms_per_step=engine_ms, fused_loop_counts=loop_counts,
                          contacts=contacts, dt=dt, threads=O.numThreads, rounds=rounds, steps=STEPS, repeats=REPEATS,
                          kr_stiffness_rule_factor=W.Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessRuleFactor('aigner3D'))
        print(json.dumps(out[n], indent=1), flush=True)
    # provenance, so that the file can be committed as a measured record (records/README.md); the load
    # average says how busy the machine was (the ratios are taken within rounds, the times are not)
    out['_provenance'] = provenance.stamp('yade -n -j%d -x bench/bench_step.py %s' % (O.numThreads, ' '.join(sys.argv[1:])), COMMIT,
                                          load_average=os.getloadavg()[0])
    os.makedirs(os.path.dirname(OUT) or '.', exist_ok=True)
    with open(OUT, 'w') as f:
        json.dump(out, f, indent=1)
    print('[bench] written', OUT)


main()
os._exit(0)
