# Bad input met on one rank of a yade.mpy run: the pour of mpy_pour.py, split over two workers; after
# 20 steps worker 1 alone gives one of its contacts an infinite normal stiffness, so that only it meets
# the non-finite force at the next step. The job must end at once, on every rank, with yade-rolling's
# message naming the contact, instead of the other ranks waiting for worker 1 until mpy's timeout.
# Run by tests/mpi/test_mpy.sh, which checks the exit code, the time and the message:
#   mpiexec -n 3 yade -n -x tests/mpi/mpy_error.py
import os

import yade
import yade.wrapper as W
from yade import mpy as mp

from yade_rolling.models import Params, functors, material
from yade_rolling.scenarios import lattice_on_box

O = yade.Omega()
R = 0.005
p = Params(young=1e7, mu_s=0.5, mu_r=0.2, eta_r=0.3)
mat = O.materials.append(material(p))
lattice_on_box(6, mat, radius=R, spin=20.0, speed=0.05, workers=mp.numThreads - 1)
ip2, law2 = functors('C', p)
O.engines = [W.ForceResetter(),
             W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Box_Aabb()], label='collider', verletDist=0.1 * R),
             W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Box_Sphere_ScGeom()], [ip2], [law2]),
             W.NewtonIntegrator(damping=0, gravity=(0, 0, -9.81), label='newton')]
O.dt = 2e-6
mp.VERBOSE_OUTPUT = False
mp.NO_OUTPUT = True
mp.mpirun(20, mp.numThreads, False)
if mp.rank == 1:
    for I in O.interactions:
        if I.isReal and O.bodies[I.id1].subdomain == 1 and O.bodies[I.id2].subdomain == 1:
            I.phys.kn = float('inf')
            print('BAD_CONTACT %d %d' % (I.id1, I.id2), flush=True)
            break
mp.mpirun(20, mp.numThreads, False)
print('NOT_ENDED rank %d' % mp.rank, flush=True)   # (never reached: the job ends in the step above)
mp.comm.barrier()
mp.MPI.Finalize()
os._exit(0)
