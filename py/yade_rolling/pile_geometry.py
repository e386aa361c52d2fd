"""Free surface, angle of repose and packing fraction of a 2D pile of discs, measured with CGAL
(lib/pile_geometry/PileGeometry.hpp): the alpha shape of the disc centres and the discs' power cells; and
the angle of a 3D heap of spheres from its radial surface profile (numpy).

The C++ code is loaded with ctypes from `_pile_geometry.so` beside this file (installed by
scripts/run.sh setup), or from the path in $YADE_ROLLING_PILE_GEOMETRY; it needs no YADE.
"""
import ctypes
import math
import os

import numpy as np

_lib = None


def _load():
    global _lib
    if _lib is None:
        path = os.environ.get('YADE_ROLLING_PILE_GEOMETRY') or os.path.join(os.path.dirname(os.path.abspath(__file__)), '_pile_geometry.so')
        if not os.path.exists(path):
            raise RuntimeError('the pile geometry library %s is not built (CGAL, Debian libcgal-dev; scripts/run.sh setup builds it)' % path)
        lib = ctypes.CDLL(path)
        dp = ctypes.POINTER(ctypes.c_double)
        lib.rolling_alpha_shape_boundary.argtypes = [ctypes.c_long, dp, dp, ctypes.c_double, dp, ctypes.c_long]
        lib.rolling_alpha_shape_boundary.restype = ctypes.c_long
        lib.rolling_power_cell_areas.argtypes = [ctypes.c_long, dp, dp, dp, dp]
        lib.rolling_power_cell_areas.restype = ctypes.c_long
        _lib = lib
    return _lib


def _ptr(a):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


def alpha_shape_boundary(x, z, alpha):
    """Boundary edges of the regular alpha shape of the points, an (m, 4) array of x1, z1, x2, z2;
    alpha is the squared radius [m^2]."""
    lib = _load()
    x, z = np.ascontiguousarray(x, float), np.ascontiguousarray(z, float)
    if len(x) < 3:
        return np.zeros((0, 4))
    room = 4 * len(x) + 16
    while True:
        out = np.zeros((room, 4))
        n = lib.rolling_alpha_shape_boundary(len(x), _ptr(x), _ptr(z), float(alpha), _ptr(out), room)
        if n < 0:
            raise RuntimeError('alpha shape failed')
        if n <= room:
            return out[:n]
        room = n


def power_cell_areas(x, z, r):
    """Area of each disc's power cell [m^2]; NaN for a disc on the convex hull (unbounded cell)."""
    lib = _load()
    x, z, r = (np.ascontiguousarray(v, float) for v in (x, z, r))
    area = np.full(len(x), np.nan)
    if len(x) >= 3 and lib.rolling_power_cell_areas(len(x), _ptr(x), _ptr(z), _ptr(r), _ptr(area)) != 0:
        raise RuntimeError('power diagram failed')
    return area


def free_surface(x, z, r, alpha=None, spacing=None):
    """The pile's free surface as (xs, zs): the upper envelope of its alpha shape's boundary through
    the outer discs' centres, raised by the mean radius, sampled every `spacing` [m] (default: a
    quarter of the mean diameter). alpha defaults to (1.5 mean diameters)^2: the outline follows the
    discs and bridges no gap wider than that."""
    x, z, r = (np.asarray(v, float) for v in (x, z, r))
    d = 2 * float(np.mean(r))
    edges = alpha_shape_boundary(x, z, (1.5 * d) ** 2 if alpha is None else alpha)
    spacing = spacing or d / 4
    xs = np.arange(x.min(), x.max() + spacing / 2, spacing)
    zs = np.full(len(xs), np.nan)
    for x1, z1, x2, z2 in edges:
        lo, hi = min(x1, x2), max(x1, x2)
        sel = (xs >= lo) & (xs <= hi)
        if not sel.any():
            continue
        zz = z1 + (z2 - z1) * ((xs[sel] - x1) / (x2 - x1)) if x2 != x1 else np.full(sel.sum(), max(z1, z2))
        zs[sel] = np.fmax(zs[sel], zz)
    keep = np.isfinite(zs)
    return xs[keep], zs[keep] + d / 2


def angle_of_repose(x, z, r, floor=0.0, band=(0.2, 0.8)):
    """Mean angle [deg] of straight-line fits to both flanks of the free surface between band[0] and
    band[1] of the pile's height above `floor` (the column-maximum method's band, sandpile.py).
    Returns (angle, (xs, zs) of the surface)."""
    xs, zs = free_surface(x, z, r)
    if len(xs) < 6:
        return None, (xs, zs)
    h = zs.max() - floor
    peak = xs[np.argmax(zs)]
    angles = []
    for side in (-1, 1):
        sel = ((xs - peak) * side > 0) & (zs - floor > band[0] * h) & (zs - floor < band[1] * h)
        if sel.sum() >= 3:
            angles.append(math.degrees(math.atan(abs(np.polyfit(xs[sel], zs[sel], 1)[0]))))
    return (float(np.mean(angles)) if angles else None), (xs, zs)


def packing_fraction(x, z, r, region):
    """Area fraction of the discs whose centres lie in region (xmin, xmax, zmin, zmax), from their
    power cells: sum(pi r^2) / sum(cell area) over those with a bounded cell. Returns (fraction, count)."""
    x, z, r = (np.asarray(v, float) for v in (x, z, r))
    area = power_cell_areas(x, z, r)
    xmin, xmax, zmin, zmax = region
    sel = (x >= xmin) & (x <= xmax) & (z >= zmin) & (z <= zmax) & np.isfinite(area)
    if not sel.any():
        return None, 0
    return float(np.sum(math.pi * r[sel] ** 2) / np.sum(area[sel])), int(sel.sum())


def core_region(surface, floor=0.0, d=0.008):
    """The pile's core, where its packing fraction is taken: the middle half of its width at mid-height,
    from two diameters above the floor to two diameters below the surface there."""
    xs, zs = surface
    h = zs.max() - floor
    above = xs[zs - floor > 0.5 * h]
    if len(above) < 2:
        return None
    mid, half = 0.5 * (above.min() + above.max()), 0.25 * (above.max() - above.min())
    top = np.interp([mid - half, mid + half], xs, zs).min()
    return (mid - half, mid + half, floor + 2 * d, top - 2 * d)


def heap_surface_3d(x, y, z, r, floor=0.0, axis=None, width=None):
    """The free surface of a 3D heap of spheres as its radial profile: the heap's axis (vertical,
    through `axis` = (x, y), default the spheres' centroid), the distance rho of each sphere from it, and
    in rings of `width` [m] (default one mean diameter) the highest sphere top z + r there. Returns
    (rho, ztop) of the rings that hold a sphere, rho at each ring's middle; heights above `floor`."""
    x, y, z, r = (np.asarray(v, float) for v in (x, y, z, r))
    cx, cy = (float(np.mean(x)), float(np.mean(y))) if axis is None else axis
    rho = np.hypot(x - cx, y - cy)
    width = width or 2 * float(np.mean(r))
    ring = np.floor(rho / width).astype(int)
    top = np.full(ring.max() + 1, -np.inf)
    np.maximum.at(top, ring, z + r - floor)
    held = np.isfinite(top)
    return (np.arange(len(top))[held] + 0.5) * width, top[held]


def heap_angle_3d(x, y, z, r, floor=0.0, band=(0.2, 0.8), axis=None):
    """Angle of repose [deg] of a 3D heap: the straight line fitted to its radial surface profile
    (heap_surface_3d, the cone through the highest sphere of each ring) between band[0] and band[1] of
    its height above `floor`, outside its flat top. Returns (angle, height, (rho, ztop)); angle None
    when fewer than three rings lie in the band."""
    rho, top = heap_surface_3d(x, y, z, r, floor, axis)
    h = float(top.max())
    sel = (top > band[0] * h) & (top < band[1] * h)
    if sel.sum() < 3:
        return None, h, (rho, top)
    slope = np.polyfit(rho[sel], top[sel], 1)[0]
    return float(math.degrees(math.atan(-slope))), h, (rho, top)
