"""yade-rolling: rolling-resistance contact laws of Ai et al. (2011), types A-D, for YADE.

The C++ classes (RollingMat, *Phys, Ip2_RollingMat_RollingMat_*, Law2_ScGeom_*) are loaded by YADE
at start-up from libyade_rolling.so and live in yade.wrapper like any built-in class. This package
adds the analytic answers (`analytic`), the model registry and stable time step (`models`), the
benchmark scenarios (`scenarios`, `sandpile`) and the report (`report`).
"""
__version__ = '0.1.0'
