# A rolling law given a geometry it cannot use, run without check_engines (used by test_api).
import os
mat = O.materials.append(RollingMat(rollingFriction=0.2))
O.bodies.append([utils.sphere((0, 0, 0), 1, material=mat), utils.sphere((0, 0, 1.9), 1, material=mat)])
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_L6Geom()], [Ip2_RollingMat_RollingMat_EpsdPhys()], [Law2_ScGeom_EpsdPhys_Epsd()]),
             NewtonIntegrator()]
O.dt = 1e-6
O.run(2, True)
print('NOT REACHED')
os._exit(0)
