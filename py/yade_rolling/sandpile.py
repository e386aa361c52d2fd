"""The 2D sandpile of Ai et al. (2011): bidisperse discs discharged from a hopper through a channel
onto a floor. Pile height against time and the angle of repose, per rolling-resistance class.

Geometry (x horizontal, z up, discs confined to the plane y = 0): hopper walls at 52 deg to the
horizontal ending in a 0.07 m outlet, a vertical channel 0.07 m wide below it, a flat floor at z = 0.
The reference's full case has about 3000 discs (hopper outlet ~0.5 m above the floor); the reduced
default scales the heights with sqrt(N/3000) so that a few hundred discs form a pile in a few
seconds of flow.

Choices (documented, parameters where users may disagree):
- Contacts are linear (Law2_ScGeom_FrictPhys_CundallStrack forces, k_n = E r) plus the optional
  normal dashpot of RollingMat.normalDamping set for a restitution of 0.5 (our choice; the reference
  gives none). NewtonIntegrator.damping is 0: YADE's local damping would also damp the rotations
  and blur the difference between the rolling models.
- k_s/k_n = 2(1-nu)/(2-nu) (Mindlin's ratio for nu = 0.49).
- Surface of the pile: the top of the resting discs (|v| < 0.05 m/s) per column one mean diameter
  wide; the angle of repose is the mean of straight-line fits to both flanks between 20 % and 80 %
  of the pile height. CGAL's alpha shapes would trace the same surface more finely; they are not
  needed at this resolution and CGAL is left out of the YADE build to keep it under 20 minutes.
"""
import math
import random
import time
from dataclasses import dataclass

import numpy as np
import yade
import yade.wrapper as W
from yade import utils

from .models import Params, functors, material, stable_dt
from .scenarios import Result

O = yade.Omega()

# digitised from Ai et al. (2011) (reference table): t [s] -> pile height [m]
AI_HEIGHTS = {
    'C': [(9.6, 0.272), (19.5, 0.272), (31.0, 0.272), (48.4, 0.272)],
    'A': [(9.6, 0.242), (19.5, 0.226), (31.0, 0.222), (48.4, 0.219)],
    'B': [(9.6, 0.187), (19.5, 0.187), (31.0, 0.187), (48.4, 0.187)],
}
EXPERIMENT_HEIGHT = 0.28   # Zuriguel et al. 2007 [m]
LETHE_EPSD_HEIGHT = 0.24   # Lethe's EPSD re-run, seed dependent [m]


@dataclass
class SandpileSpec:
    n_discs: int = 300
    d_small: float = 0.0069      # [m]
    d_large: float = 0.0089      # [m]
    frac_small: float = 0.7
    density: float = 1056.0
    young: float = 4e6           # [Pa]
    nu: float = 0.49
    mu_s: float = 0.8
    mu_r: float = 0.3
    eta_r: float = 0.3
    mu_rv: float = None          # type B [s/m]; None: numerically mu_r
    hopper_angle_deg: float = 52.0
    outlet: float = 0.07         # hopper outlet and channel width [m]
    channel_length: float = 0.05 # [m]
    restitution: float = 0.5     # normal coefficient of restitution (normal dashpot) [-]
    damping: float = 0.0         # NewtonIntegrator damping [-]
    t_flow: float = 4.0          # simulated time [s]
    sample_every: float = 0.1    # pile-height sampling period [s]
    safety: float = 0.3          # fraction of the stable time step
    seed: int = 1

    @property
    def scale(self):
        return math.sqrt(self.n_discs / 3000.0)


def build(model, s):
    O.reset()
    rnd = random.Random(s.seed)
    p = Params(radius=s.d_small / 2, density=s.density, young=s.young, poisson=2 * (1 - s.nu) / (2 - s.nu),
               mu_s=s.mu_s, mu_r=s.mu_r, eta_r=s.eta_r, mu_rv=s.mu_rv, damping=s.damping, dim='2D')
    beta = -math.log(s.restitution) / math.sqrt(math.pi ** 2 + math.log(s.restitution) ** 2) if s.restitution < 1 else 0.0
    mat = O.materials.append(material(p, normalDamping=beta))
    half = s.outlet / 2
    channel_bottom = max(0.6 * s.scale, 0.12)     # exit of the channel above the floor [m]
    hopper_bottom = channel_bottom + s.channel_length
    a = math.radians(s.hopper_angle_deg)
    # hopper tall enough to hold the discs: area of a V of height H is H^2/tan(a) + outlet*H
    area = s.n_discs * math.pi * ((s.frac_small * s.d_small ** 2 + (1 - s.frac_small) * s.d_large ** 2) / 4) / 0.55
    H = (-s.outlet + math.sqrt(s.outlet ** 2 + 4 * area / math.tan(a))) / (2 / math.tan(a)) * 1.2 + 0.05
    y = 0.01  # half-depth of the facets out of the plane

    def wall_segment(x0, z0, x1, z1):
        v = [yade.Vector3(x0, -y, z0), yade.Vector3(x1, -y, z1), yade.Vector3(x1, y, z1), yade.Vector3(x0, y, z0)]
        return [utils.facet((v[0], v[1], v[2]), material=mat), utils.facet((v[0], v[2], v[3]), material=mat)]

    walls = []
    dx = H / math.tan(a)
    walls += wall_segment(-half, hopper_bottom, -half - dx, hopper_bottom + H)
    walls += wall_segment(half, hopper_bottom, half + dx, hopper_bottom + H)
    walls += wall_segment(-half, channel_bottom, -half, hopper_bottom)
    walls += wall_segment(half, channel_bottom, half, hopper_bottom)
    O.bodies.append(walls)
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))

    # discs on a loose grid inside the hopper's V, random sizes (70 % small)
    pitch = s.d_large * 1.15
    ids, z = [], hopper_bottom + pitch
    while len(ids) < s.n_discs:
        xmax = half + (z - hopper_bottom) / math.tan(a) - pitch / 2
        n = max(1, int(2 * xmax / pitch))
        for i in range(n):
            if len(ids) >= s.n_discs:
                break
            x = -xmax + (i + 0.5) * (2 * xmax / n) + rnd.uniform(-0.1, 0.1) * (pitch - s.d_large)
            d = s.d_small if rnd.random() < s.frac_small else s.d_large
            b = utils.sphere((x, 0, z), d / 2, material=mat)
            m = s.density * math.pi * (d / 2) ** 2 * d     # disc of thickness d
            I = 0.5 * m * (d / 2) ** 2
            b.state.mass, b.state.inertia, b.state.blockedDOFs = m, yade.Vector3(I, I, I), 'yXZ'
            ids.append(O.bodies.append(b))
        z += pitch
    ip2, law2 = functors(model, p)
    law2.sphericalBodies = True
    O.engines = [
        W.ForceResetter(),
        W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Facet_Aabb(), W.Bo1_Wall_Aabb()], verletDist=0.2 * s.d_small),
        W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Facet_Sphere_ScGeom(), W.Ig2_Wall_Sphere_ScGeom()], [ip2], [law2]),
        W.NewtonIntegrator(damping=s.damping, gravity=(0, 0, -9.81)),
    ]
    return ids, channel_bottom


def _surface(ids, channel_bottom, d):
    xs, zs = [], []
    for i in ids:
        b = O.bodies[i]
        if b is None:
            continue
        st = b.state
        if st.pos[2] < channel_bottom - d and st.vel.norm() < 0.05:
            xs.append(st.pos[0])
            zs.append(st.pos[2] + b.shape.radius)
    return np.array(xs), np.array(zs)


def pile_height(ids, channel_bottom, d):
    xs, zs = _surface(ids, channel_bottom, d)
    sel = np.abs(xs) < 2 * d
    return float(zs[sel].max()) if sel.any() else 0.0


def angle_of_repose(ids, channel_bottom, d):
    """Mean angle [deg] of straight-line fits to both flanks of the pile's free surface."""
    xs, zs = _surface(ids, channel_bottom, d)
    if len(xs) < 20:
        return None, []
    edges = np.arange(xs.min() - d, xs.max() + 2 * d, d)
    cols = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = (xs >= lo) & (xs < hi)
        if sel.any():
            cols.append((0.5 * (lo + hi), zs[sel].max()))
    cols = np.array(cols)
    h = cols[:, 1].max()
    angles = []
    x_peak = cols[np.argmax(cols[:, 1]), 0]
    for side in (-1, 1):
        sel = ((cols[:, 0] - x_peak) * side > 0) & (cols[:, 1] > 0.2 * h) & (cols[:, 1] < 0.8 * h)
        if sel.sum() >= 3:
            slope = np.polyfit(cols[sel, 0], cols[sel, 1], 1)[0]
            angles.append(math.degrees(math.atan(abs(slope))))
    return (float(np.mean(angles)) if angles else None), cols.tolist()


def run(model, spec=None, progress=True):
    """Run the sandpile with `model`; returns a Result with height(t), final shape and angle."""
    s = spec or SandpileSpec()
    ids, channel_bottom = build(model, s)
    O.dt = 1e-9
    O.step()
    d = s.d_small
    # stable step from a dense contact: two small discs in contact (the flow has no contacts yet)
    m = s.density * math.pi * (d / 2) ** 2 * d
    kn = s.young * d / 2
    dt = s.safety * 2 / math.sqrt(kn / (m / 2))
    stab = stable_dt(O)
    dt = min(dt, s.safety * stab['stable'])
    O.dt = dt
    t0 = time.time()
    times, heights = [], []
    n_chunks = int(round(s.t_flow / s.sample_every))
    steps = max(1, int(round(s.sample_every / dt)))
    for k in range(n_chunks):
        O.run(steps, True)
        times.append(O.time)
        heights.append(pile_height(ids, channel_bottom, d))
        if progress and (k + 1) % max(1, n_chunks // 10) == 0:
            print('[sandpile %s] t = %.2f s of %.2f, height %.4f m, wall %.0f s' % (model, O.time, s.t_flow, heights[-1], time.time() - t0), flush=True)
    angle, shape = angle_of_repose(ids, channel_bottom, d)
    res = Result(case='sandpile', model=model, params=dict(vars(s), dt_used=dt), wall_time=time.time() - t0, steps=O.iter)
    res.series = dict(t=times, height=heights, surface=shape,
                      final=[(O.bodies[i].state.pos[0], O.bodies[i].state.pos[2], O.bodies[i].shape.radius) for i in ids])
    res.measured = dict(final_height=heights[-1], angle_deg=angle,
                        height_drift=(heights[-1] - heights[len(heights) * 3 // 4]) if len(heights) > 4 else None,
                        kinetic=sum(0.5 * O.bodies[i].state.mass * O.bodies[i].state.vel.squaredNorm() for i in ids))
    if model in AI_HEIGHTS:
        res.analytic = dict(ai_height_full=AI_HEIGHTS[model][-1][1])
    return res
