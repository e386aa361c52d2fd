# Contact history across a subdomain boundary under yade.mpy: a row of type C spheres resting on a box
# floor under gravity tilted below arctan(mu_r), loaded springs in every contact, in two worker
# subdomains; midway the two spheres either side of the boundary are moved each to the other worker
# (yade.mpy's reallocateBodiesToSubdomains with a filter naming them), so that they and their contacts
# migrate with their serialized state. The row must keep holding, and every contact's spring torque
# must equal the serial run's. The moved spheres stand apart from their neighbours: a contact between a
# moved body and one that stays is not carried to the new owner by yade.mpy (docs/setup.md). Run by
# tests/mpi/test_mpy.sh:
#   mpiexec -n 3 yade -n -x tests/mpi/mpy_migrate.py [--family=linear|hertz] [--out=f.json]
import json
import math
import os
import sys

import yade
import yade.wrapper as W
from yade import utils
from yade import mpy as mp

from yade_rolling.models import Params, functors, hertz_wall_overlap, material

O = yade.Omega()
opt = dict(a[2:].split('=', 1) for a in sys.argv[1:] if a.startswith('--') and '=' in a)
family, out, model = opt.get('family', 'linear'), opt.get('out'), opt.get('model', 'C')
R, N, MU_R = 0.005, 8, 0.2
SLOPE = math.atan(MU_R) - math.radians(2.0)      # 2 deg below the critical slope: C holds
SETTLE, BEFORE, AFTER = 3000, 200, 300           # steps: settling (springs loaded), then on, migrate, and on
MOVED = (N // 2 - 1, N // 2)                      # the spheres either side of the boundary (by their place in the row)


def build(split):
    """The row on its floor; split: one worker each half. (The split comes before the first step: yade.mpy
    splitting a scene that already has contacts makes them anew, history lost, YADE's own laws' too.)"""
    O.reset()
    p = Params(young=1e7, mu_s=0.8, mu_r=MU_R, eta_r=0.5, family=family)
    mat = O.materials.append(material(p))
    floor = O.bodies.append(utils.box((0, 0, -R), (0.2, 0.05, R), fixed=True, material=mat))
    ids = []
    m = p.density * 4.0 / 3.0 * math.pi * R ** 3
    weight = m * 9.81 * math.cos(SLOPE)
    overlap = hertz_wall_overlap(p, weight) if family == 'hertz' else weight / (p.young * R)
    for i in range(N):   # touching (1 nm overlap), at the floor's equilibrium overlap; the two that move stand apart
        gap = 0.2 * R * ((i >= MOVED[0]) + (i > MOVED[0]) + (i > MOVED[1]))
        ids.append(O.bodies.append(utils.sphere((i * (2 * R - 1e-9) + gap, 0, R - overlap), R, material=mat)))
    ip2, law2 = functors(model, p)
    if model == 'C':
        ip2.timeStepCheck = 'off'
    g = 9.81
    O.engines = [W.ForceResetter(),
                 W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Box_Aabb()], label='collider', verletDist=0.1 * R),
                 W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Box_Sphere_ScGeom()], [ip2], [law2]),
                 W.NewtonIntegrator(damping=0, gravity=(-g * math.sin(SLOPE), 0, -g * math.cos(SLOPE)), label='newton')]
    O.dt = 2e-6
    if split:
        for k, i in enumerate(ids):
            O.bodies[i].subdomain = 1 if k < N // 2 else 2
    return floor, ids


def springs():
    """{(id1, id2): spring torque} of the real type C contacts here."""
    return {(I.id1, I.id2): yade.Vector3(getattr(I.phys, 'springTorque', I.phys.shearForce)) for I in O.interactions if I.isReal}


# serial, on every rank
floor, ids = build(False)
O.run(SETTLE, True)
x0 = {i: yade.Vector3(O.bodies[i].state.pos) for i in ids}
O.run(BEFORE + AFTER, True)
serial = springs()
serial_x = {i: yade.Vector3(O.bodies[i].state.pos) for i in ids}

floor, ids = build(True)
moved = [ids[k] for k in MOVED]
mp.VERBOSE_OUTPUT = False
mp.NO_OUTPUT = True
mp.MERGE_W_INTERACTIONS = True
mp.ERASE_REMOTE_MASTER = True
mp.mpirun(SETTLE + BEFORE, mp.numThreads, False)


def give(i, j, giveAway):
    """The spheres of the boundary, each to the other worker (the filter of reallocateBodiesToSubdomains)."""
    return [b for b in moved if O.bodies[b] and O.bodies[b].subdomain == i and i > 0 and j > 0]


if opt.get('migrate', '1') != '0':
    mp.reallocateBodiesToSubdomains(give)
owners_after = {i: O.bodies[i].subdomain for i in moved if O.bodies[i] and O.bodies[i].subdomain == mp.rank}
mp.mpirun(AFTER, mp.numThreads, False)
everyone_after = mp.comm.allgather(owners_after)
mp.mergeScene()
code = 0
if mp.rank == 0:
    owner = {}
    for d in everyone_after:
        owner.update(d)
    par = springs()
    # the largest difference of a contact's spring torque from the serial run's, relative to the largest torque
    scale = max(v.norm() for v in serial.values())
    diff = max((par[k] - v).norm() for k, v in serial.items()) / scale if set(par) == set(serial) else float('inf')
    drift = max((O.bodies[i].state.pos - x0[i]).norm() for i in ids)
    xdiff = max((O.bodies[i].state.pos - serial_x[i]).norm() for i in ids)
    speed = max(O.bodies[i].state.vel.norm() for i in ids)
    migrated = all(owner.get(i) == (2 if k < N // 2 else 1) for k, i in zip(MOVED, moved))
    ok = (migrated or opt.get('migrate') == '0') and diff <= 1e-9 and xdiff <= 1e-12 and drift < 1e-5 and speed < 1e-3 and len(serial) > N
    res = dict(family=family, model=model, spheres=N, contacts=len(serial), moved=moved, owners_after=owner, spring_torque_rel=diff,
               position_diff_m=xdiff, drift_from_start_m=drift, speed_max=speed, migrated=migrated, ok=ok)
    print('MPY_RESULT ' + json.dumps(res), flush=True)
    if out:
        with open(out, 'w') as f:
            json.dump(res, f)
    code = 0 if ok else 1
mp.comm.barrier()
mp.MPI.Finalize()
os._exit(code)
