# A heap run serially and under yade.mpy: a column of n^3 type C spheres (the lattice of
# scenarios.lattice_on_box, r = 5 mm, seeded random velocities and spins) released on a box floor
# slumps into a heap; after t seconds its height and angle of repose (pile_geometry.heap_angle_3d: the
# cone through the highest sphere of each ring about the heap's axis) are measured. Every rank runs
# the script:
#   OMP_NUM_THREADS=1 yade -n -j1 -x bench/mpy_heap.py --seed=1 [--n=12 --time=0.6]             (serial)
#   mpiexec --oversubscribe -n 3 yade -n -x bench/mpy_heap.py --seed=1 --mode=mpy [...]      (master + 2 workers)
# Prints one line 'HEAP {...}' (bench/mpy_heap.sh gathers them into records/mpy_heap.json).
import json
import math
import os
import sys
import time

import yade
import yade.wrapper as W

from yade_rolling import pile_geometry
from yade_rolling.models import Params, functors, material
from yade_rolling.scenarios import lattice_on_box

O = yade.Omega()
opt = dict(a[2:].split('=', 1) for a in sys.argv[1:] if a.startswith('--') and '=' in a)
n, seed, mode, t_end = int(opt.get('n', 12)), int(opt.get('seed', 1)), opt.get('mode', 'serial'), float(opt.get('time', 0.6))
R = 0.005
if mode == 'mpy':
    from yade import mpy as mp
    workers = mp.numThreads - 1
else:
    workers = 0

p = Params(young=1e6, mu_s=0.5, mu_r=0.3, eta_r=0.5)
mat = O.materials.append(material(p, normalDamping=0.5))   # inelastic impacts: the column settles instead of bouncing
floor = lattice_on_box(n, mat, radius=R, spin=1.0, speed=0.2, workers=workers, seed=seed)
O.bodies[floor].shape.extents = (4 * n * R, 4 * n * R, R)   # room for the heap's foot
ip2, law2 = functors('C', p)
ip2.timeStepCheck = 'off'   # (a fixed step, the same on every rank: 0.1 of the stable step, below)
O.engines = [W.ForceResetter(),
             W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Box_Aabb()], label='collider', verletDist=0.2 * R),
             W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Box_Sphere_ScGeom()], [ip2], [law2]),
             W.NewtonIntegrator(damping=float(opt.get('damping', 0.3)), gravity=(0, 0, -9.81), label='newton')]
m = p.density * 4.0 / 3.0 * math.pi * R ** 3
O.dt = 0.1 * 2 * math.sqrt(m / 2 / (p.young * R))   # 0.1 x 2/w_n of a pair (k_n = E r / 2 between spheres)
steps = int(round(t_end / O.dt))
t0 = time.time()
if mode == 'mpy':
    mp.VERBOSE_OUTPUT = False
    mp.NO_OUTPUT = True
    mp.ERASE_REMOTE_MASTER = True
    mp.mpirun(steps, mp.numThreads, True)   # merged at the end: the master holds the whole heap
else:
    O.run(steps, True)
wall = time.time() - t0
if mode != 'mpy' or mp.rank == 0:
    spheres = [b for b in O.bodies if b and isinstance(b.shape, W.Sphere)]
    xs, ys, zs = ([b.state.pos[k] for b in spheres] for k in range(3))
    rs = [b.shape.radius for b in spheres]
    angle, height, _ = pile_geometry.heap_angle_3d(xs, ys, zs, rs, floor=0.0, band=(0.2, 0.6))
    kinetic = sum(0.5 * b.state.mass * b.state.vel.squaredNorm() for b in spheres)
    # the deepest sphere-sphere overlap at the end, from the positions alone (a contact a rank did not
    # compute shows as an overlap deeper than the load explains) [in radii], and how many pairs overlap
    import numpy as np
    P = np.array([tuple(b.state.pos) for b in spheres])
    deepest, overlapping = 0.0, 0
    for i in range(0, len(P), 256):
        d = np.sqrt(((P[i:i + 256, None, :] - P[None, :, :]) ** 2).sum(-1))
        o = 2 * R - d
        o[np.arange(min(256, len(P) - i)), np.arange(i, min(i + 256, len(P)))] = -1.0   # a sphere with itself
        deepest = max(deepest, float(o.max()) / R)
        overlapping += int((o > 1e-4 * R).sum())
    overlapping //= 2
    print('HEAP ' + json.dumps(dict(mode=mode, ranks=mp.numThreads if mode == 'mpy' else 1, seed=seed, spheres=len(spheres), steps=steps, dt=O.dt,
                                    t=t_end, height_m=height, angle_deg=angle, kinetic_J=kinetic, deepest_overlap_R=deepest,
                                    overlapping_pairs=overlapping, wall_s=wall)), flush=True)
if mode == 'mpy':
    mp.comm.barrier()
    mp.MPI.Finalize()
os._exit(0)
