# Time per step of one large scene, serially and under yade.mpy (a benchmark, not a test): a lattice of
# n^3 spheres (r = 5 mm, slightly overlapping, random spins) resting on a box, type C on the linear
# contact, FusedInteractionLoop. --speed=V [m/s] (default 0) gives the spheres random velocities, with
# --dt and --verlet (fractions of r) for a flowing scene whose collider runs every few steps
# (a pour), as mpy's own check does. Every rank runs the script:
#   OMP_NUM_THREADS=1 yade -n -j1 -x bench/mpy_bench.py --n=37 --mode=serial          (1 thread; -j2: 2 threads)
#   mpiexec --oversubscribe -n 3 yade -n -x bench/mpy_bench.py --n=37 --mode=mpy      (master + 2 workers)
# Prints one JSON line 'BENCH {...}': spheres, contacts, steps, median step time [s] over rounds, and
# YADE's own timing of each rank's engines over the timed rounds, seconds per step (O.timingEnabled).
import json
import os
import sys
import time

import yade
import yade.wrapper as W
from yade import timing

from yade_rolling.models import Params, functors, fuse_loops, material
from yade_rolling.scenarios import lattice_on_box

O = yade.Omega()
opt = dict(a[2:].split('=', 1) for a in sys.argv[1:] if a.startswith('--') and '=' in a)
n, mode = int(opt.get('n', 37)), opt.get('mode', 'serial')
steps, rounds, warm = int(opt.get('steps', 20)), int(opt.get('rounds', 3)), int(opt.get('warm', 10))
speed, dt, verlet = float(opt.get('speed', 0.0)), float(opt.get('dt', 2e-6)), float(opt.get('verlet', 0.2))
R = 0.005
if mode == 'mpy':
    from yade import mpy as mp
    workers = mp.numThreads - 1
else:
    workers = 0


def build():
    O.reset()
    p = Params(young=1e7, mu_s=0.5, mu_r=0.2, eta_r=0.3)
    mat = O.materials.append(material(p))
    floor = lattice_on_box(n, mat, radius=R, spin=5.0, speed=speed, workers=workers)
    ip2, law2 = functors('C', p)
    ip2.timeStepCheck = 'off'
    O.engines = [W.ForceResetter(),
                 W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Box_Aabb()], label='collider', verletDist=verlet * R),
                 W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Box_Sphere_ScGeom()], [ip2], [law2]),
                 W.NewtonIntegrator(damping=0.2, gravity=(0, 0, -9.81), label='newton')]
    fuse_loops()
    O.dt = dt
    return floor


def collider():
    return next(e for e in O.engines if isinstance(e, W.InsertionSortCollider))


t0 = time.time()
build()
built = time.time() - t0
times = []
if mode == 'mpy':
    mp.VERBOSE_OUTPUT = False
    mp.NO_OUTPUT = True
    mp.YADE_TIMING = opt.get('timing', '1') == '1'
    t1 = time.time()
    mp.mpirun(warm, mp.numThreads, False)   # the split, the first collision, the exchanges set up
    split = time.time() - t1
    timing.reset()                           # the engines' times from here on: the timed rounds only
    runs0 = collider().numAction
    for _ in range(rounds):
        mp.comm.barrier()
        t1 = time.time()
        mp.mpirun(steps, mp.numThreads, False)
        mp.comm.barrier()
        times.append((time.time() - t1) / steps)
    contacts = mp.comm.allreduce(sum(1 for I in O.interactions if I.isReal) if mp.rank > 0 else 0)
    engines = {e.__class__.__name__: e.execTime * 1e-9 / (rounds * steps) for e in O.engines} if mp.YADE_TIMING else {}
    allEngines = mp.comm.gather(engines, root=0)
    runs = mp.comm.allreduce(collider().numAction - runs0, op=mp.MPI.MAX)   # the collider's runs in the timed rounds (each rank's own)
    if mp.rank == 0:
        times.sort()
        print('BENCH ' + json.dumps(dict(mode='mpy', ranks=mp.numThreads, spheres=n ** 3, speed=speed, dt=dt, verlet=verlet,
                                         collider_runs_timed=runs, contacts_incl_mirrors=contacts, steps=steps,
                                         rounds=rounds, step_s=times[len(times) // 2], all_step_s=times, build_s=built, split_s=split,
                                         engines_s_per_step=allEngines)), flush=True)
    mp.comm.barrier()
    mp.MPI.Finalize()
else:
    O.timingEnabled = True
    O.run(warm, True)
    timing.reset()
    runs0 = collider().numAction
    for _ in range(rounds):
        t1 = time.time()
        O.run(steps, True)
        times.append((time.time() - t1) / steps)
    times.sort()
    engines = {e.__class__.__name__: e.execTime * 1e-9 / (rounds * steps) for e in O.engines}
    print('BENCH ' + json.dumps(dict(mode='serial', threads=int(os.environ.get('OMP_NUM_THREADS', '0') or 0), spheres=n ** 3,
                                     speed=speed, dt=dt, verlet=verlet, collider_runs_timed=collider().numAction - runs0,
                                     contacts=O.interactions.countReal(), steps=steps, rounds=rounds, step_s=times[len(times) // 2],
                                     all_step_s=times, build_s=built, engines_s_per_step=engines)), flush=True)
os._exit(0)
