# A pour on a box floor, run serially and then under yade.mpy (master + workers, one subdomain per
# worker, split along x), with one yade-rolling class: kinetic energy, the floor's force and the
# contacts' stored rolling torques after the same steps must agree to 1e-10 relative (YADE's own
# checkMPI.py's tolerance), stable_dt() on the split scene must give every rank the whole scene's
# answer, and merged_energy() the whole scene's contact energies, each contact once. Run by
# tests/mpi/test_mpy.sh:
#   mpiexec -n 3 yade -n -x tests/mpi/mpy_pour.py --model=C --family=linear --loop=plain [--n=8] [--steps=100] [--out=f.json]
import json
import os
import sys

import yade
import yade.wrapper as W
from yade import utils
from yade import mpy as mp

from yade_rolling.models import Params, functors, fuse_loops, material, merged_energy, stable_dt
from yade_rolling.scenarios import lattice_on_box

O = yade.Omega()
opt = dict(a[2:].split('=', 1) for a in sys.argv[1:] if a.startswith('--') and '=' in a)
model, family, loop = opt.get('model', 'C'), opt.get('family', 'linear'), opt.get('loop', 'plain')
n, steps, out = int(opt.get('n', 8)), int(opt.get('steps', 100)), opt.get('out')
workers = mp.numThreads - 1
R = 0.005


def build(split):
    """The lattice of yade_rolling.scenarios.lattice_on_box (r = 5 mm), random velocities and spins;
    split: in one subdomain per worker, else none."""
    O.reset()
    p = Params(young=1e7, mu_s=0.5, mu_r=0.2, eta_r=0.3, family=family, twisting=(family == 'linear'), mu_tw=0.1)
    mat = O.materials.append(material(p))
    floor = lattice_on_box(n, mat, radius=R, spin=20.0, speed=0.05, workers=workers if split else 0)
    ip2, law2 = functors(model, p)
    if model == 'C':
        ip2.timeStepCheck = 'off'
    O.engines = [W.ForceResetter(),
                 W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Box_Aabb()], label='collider', verletDist=0.1 * R),
                 W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Box_Sphere_ScGeom()], [ip2], [law2]),
                 W.NewtonIntegrator(damping=0, gravity=(0, 0, -9.81), label='newton')]
    if loop == 'fused':
        fuse_loops()
    O.dt = 2e-6
    O.trackEnergy = True   # the contacts' optional state (energy bookkeeping) made, and carried across ranks
    return floor


def observed(floor):
    torque = 0.0
    for I in O.interactions:
        if I.isReal and hasattr(I.phys, 'rollingTorque'):
            torque += I.phys.rollingTorque.norm()
    return dict(kinetic=utils.kineticEnergy(), floor_force=O.forces.f(floor)[2], torque_sum=torque,
                contacts=sum(1 for I in O.interactions if I.isReal))


# serial, on every rank (the workers' copy is discarded: the master's scene is the one split)
floor = build(False)
O.run(steps, True)
serial = observed(floor)
serial_dt = stable_dt()
serial_energy = merged_energy()

floor = build(True)
mp.VERBOSE_OUTPUT = False
mp.NO_OUTPUT = True
mp.ACCUMULATE_FORCES = True        # the floor's force summed on the master
mp.MERGE_W_INTERACTIONS = True     # the contacts (and their rolling state) merged back, for the torque sum
mp.ERASE_REMOTE_MASTER = True
mp.mpirun(steps, mp.numThreads, False)
# on the split scene: the whole scene's stable steps on every rank (a reduction over the ranks)
split_dt = stable_dt()
# and the contacts' energy, each counted once over the ranks
split_energy = merged_energy()
mp.mergeScene()
code = 0
dt_keys = ('rolling_coupled', 'normal', 'stable')
def dt_rel(k):
    # (inf for a class without a rolling spring, on both: equal)
    return 0.0 if split_dt[k] == serial_dt[k] else abs(split_dt[k] - serial_dt[k]) / serial_dt[k]


dt_same = all(dt_rel(k) <= 1e-12 for k in dt_keys)
dt_all = mp.comm.allgather(dt_same)
if mp.rank == 0:
    par = observed(floor)
    rel = {k: abs(par[k] - serial[k]) / max(abs(serial[k]), 1e-300) for k in ('kinetic', 'floor_force', 'torque_sum')}
    rel.update({'stable_dt_' + k: dt_rel(k) for k in dt_keys})
    # (each term against the largest: a term is small where the class's chatter leaves round-off
    # differences, D's twisting say, and a contact counted twice would be a tenth of the whole)
    scale = max(abs(v) for v in serial_energy.values())
    rel.update({'energy_' + k: abs(split_energy[k] - v) / scale for k, v in serial_energy.items() if v != 0})
    ok = (all(v <= 1e-10 for v in rel.values()) and all(dt_all) and par['contacts'] == serial['contacts'] and serial['floor_force'] != 0
          and serial['torque_sum'] > 0)
    res = dict(model=model, family=family, loop=loop, ranks=mp.numThreads, spheres=n ** 3, steps=steps, serial=serial, mpy=par,
               relative=rel, ok=ok)
    print('MPY_RESULT ' + json.dumps(res), flush=True)
    if out:
        with open(out, 'w') as f:
            json.dump(res, f)
    code = 0 if ok else 1
# every rank ends together, MPI finalised (os._exit skips the atexit hook that would)
mp.comm.barrier()
mp.MPI.Finalize()
os._exit(code)
