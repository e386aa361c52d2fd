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
- Surface of the pile, measured: the upper envelope of the alpha shape (CGAL, squared radius (1.5
  mean diameters)^2) of the resting discs (|v| < 0.05 m/s), `angle_alpha_deg`; the packing fraction
  of the pile's core from the discs' power cells (pile_geometry.py). The column maximum (the top of
  the resting discs per column one diameter wide, `angle_deg`) stays as a cross-check. Both angles
  are the mean of straight-line fits to both flanks between 20 % and 80 % of the pile height.
- Hopper and channel walls are strips of short facets (`wall_segment`, 0.03 m by default): the
  bounding box of one facet spanning a whole hopper wall covers every disc on that side of the
  hopper, and the contact loop then tests all of them against it at every step. Discs crossing a
  joint between two coplanar facets touch both (as they touch both triangles of a facet pair at its
  diagonal); `wall_segment=0` gives the single facet pair per wall of earlier versions.

Long runs: `run_checkpointed` saves the scene (O.save) every few simulated seconds beside a JSON
sidecar holding the recorded series and the checkpoint's SHA-256; started again, it resumes from
the newest checkpoint whose file is complete and loads, else the one before (scripts/sandpile_full.py).
"""
import math
import random
import time
from dataclasses import dataclass

import numpy as np
import yade
import yade.wrapper as W
from yade import utils

from . import checkpoint
from .provenance import utc_now
from .models import Params, functors, fuse_loops, material, run_steps, stable_dt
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
    wall_segment: float = 0.03   # length of the facet strips of hopper and channel walls [m]; 0: one facet pair per wall
    restitution: float = 0.5     # normal coefficient of restitution (normal dashpot) [-]
    damping: float = 0.0         # NewtonIntegrator damping [-]
    t_flow: float = 4.0          # simulated time [s]
    sample_every: float = 0.1    # pile-height sampling period [s]
    safety: float = 0.3          # fraction of the stable time step
    seed: int = 1
    fused: bool = True           # contacts in FusedInteractionLoop (the same trajectory, cheaper); False: YADE's InteractionLoop
    arrays: bool = True          # with its contact arrays (FusedInteractionLoop.contactArrays): the same trajectory, faster (docs/performance.md)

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
        # a strip of facet pairs no longer than s.wall_segment each: tight bounding boxes
        L = math.hypot(x1 - x0, z1 - z0)
        n = max(1, int(math.ceil(L / s.wall_segment))) if s.wall_segment > 0 else 1
        out = []
        for k in range(n):
            xa, za = x0 + (x1 - x0) * k / n, z0 + (z1 - z0) * k / n
            xb, zb = x0 + (x1 - x0) * (k + 1) / n, z0 + (z1 - z0) * (k + 1) / n
            v = [yade.Vector3(xa, -y, za), yade.Vector3(xb, -y, zb), yade.Vector3(xb, y, zb), yade.Vector3(xa, y, za)]
            out += [utils.facet((v[0], v[1], v[2]), material=mat), utils.facet((v[0], v[2], v[3]), material=mat)]
        return out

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
    if p.family == 'linear':
        law2.sphericalBodies = True   # (the Hertz family takes the moments from the contact point)
    O.engines = [
        W.ForceResetter(),
        W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Facet_Aabb(), W.Bo1_Wall_Aabb()], verletDist=0.2 * s.d_small),
        W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Facet_Sphere_ScGeom(), W.Ig2_Wall_Sphere_ScGeom()], [ip2], [law2]),
        W.NewtonIntegrator(damping=s.damping, gravity=(0, 0, -9.81)),
    ]
    if s.fused:
        fuse_loops(arrays=s.arrays)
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


def _start(model, s):
    """Build the scene and choose its time step; returns (ids, channel_bottom, dt)."""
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
    return ids, channel_bottom, dt


def kinetic_energy(ids):
    """Translational plus rotational kinetic energy of the discs [J]."""
    e = 0.0
    for i in ids:
        st = O.bodies[i].state
        e += 0.5 * st.mass * st.vel.squaredNorm() + 0.5 * st.angVel.dot(yade.Vector3(st.inertia[0] * st.angVel[0], st.inertia[1] * st.angVel[1], st.inertia[2] * st.angVel[2]))
    return e


def measured_geometry(ids, channel_bottom, d):
    """Angle of repose from the alpha shape of the resting discs (CGAL) and the packing fraction of
    the pile's core from their power cells; (None, None, None) when there is no pile yet."""
    from . import pile_geometry
    rows = []
    for i in ids:
        b = O.bodies[i]
        st = b.state
        if st.pos[2] < channel_bottom - d and st.vel.norm() < 0.05:
            rows.append((st.pos[0], st.pos[2], b.shape.radius))
    if len(rows) < 20:
        return None, None, None
    x, z, r = (np.array(c) for c in zip(*rows))
    angle, surface = pile_geometry.angle_of_repose(x, z, r)
    region = pile_geometry.core_region(surface, d=2 * float(np.mean(r)))
    phi = pile_geometry.packing_fraction(x, z, r, region)[0] if region else None
    return angle, phi, [list(surface[0]), list(surface[1])]


def _result(model, s, ids, channel_bottom, dt, times, heights, wall):
    d = s.d_small
    angle, shape = angle_of_repose(ids, channel_bottom, d)
    angle_alpha, packing, surface = measured_geometry(ids, channel_bottom, d)
    res = Result(case='sandpile', model=model, params=dict(vars(s), dt_used=dt), wall_time=wall, steps=O.iter)
    res.series = dict(t=times, height=heights, surface=shape,
                      final=[(O.bodies[i].state.pos[0], O.bodies[i].state.pos[2], O.bodies[i].shape.radius) for i in ids])
    res.series['surface_alpha'] = surface
    res.measured = dict(final_height=heights[-1], angle_deg=angle, angle_alpha_deg=angle_alpha, packing_fraction_core=packing,
                        height_drift=(heights[-1] - heights[len(heights) * 3 // 4]) if len(heights) > 4 else None,
                        kinetic=kinetic_energy(ids))
    if model in AI_HEIGHTS:
        res.analytic = dict(ai_height_full=AI_HEIGHTS[model][-1][1])
    return res


def run(model, spec=None, progress=True):
    """Run the sandpile with `model`; returns a Result with height(t), final shape and angle."""
    s = spec or SandpileSpec()
    ids, channel_bottom, dt = _start(model, s)
    d = s.d_small
    t0 = time.time()
    times, heights = [], []
    n_chunks = max(1, int(round(s.t_flow / s.sample_every)))
    steps = max(1, int(round(s.sample_every / dt)))
    for k in range(n_chunks):
        run_steps(steps)
        times.append(O.time)
        heights.append(pile_height(ids, channel_bottom, d))
        if progress and (k + 1) % max(1, n_chunks // 10) == 0:
            print('[sandpile %s] t = %.2f s of %.2f, height %.4f m, wall %.0f s' % (model, O.time, s.t_flow, heights[-1], time.time() - t0), flush=True)
    return _result(model, s, ids, channel_bottom, dt, times, heights, time.time() - t0)


# ---------------------------------------------------------------------------------------------
# checkpointed long runs (the checkpoints themselves: checkpoint.py)

CLOG_KINETIC = 1e-8   # [J] below this for CLOG_TIME while discs are held above the channel's exit: an arch
CLOG_TIME = 2.0       # [s]


def held_above_exit(ids, channel_bottom):
    """Discs still in the hopper or the channel (above the channel's exit)."""
    return sum(1 for i in ids if O.bodies[i].state.pos[2] > channel_bottom)


def clog_time(t, kinetic, held, n, still_for=CLOG_TIME, ke=CLOG_KINETIC):
    """When the hopper arched: the start of the final stretch of samples whose kinetic energy stays
    below `ke` [J], if it lasts `still_for` [s] while more than 5 % of the `n` discs are still held
    above the channel's exit; None otherwise (flowing, or discharged and at rest)."""
    if held <= 0.05 * n or not t:
        return None
    k = len(t)
    while k > 0 and kinetic[k - 1] < ke:
        k -= 1
    if k == len(t) or t[-1] - t[k] < still_for:
        return None
    return t[k]


def run_checkpointed(model, spec, workdir, checkpoint_every=2.0, progress_every=0.5, label=None, provenance=None):
    """Run the sandpile to spec.t_flow with checkpoints in `workdir`, resuming from the newest
    usable one; writes workdir/record.json at the end and returns it as a dict. A run killed at
    any moment loses at most `checkpoint_every` simulated seconds [s]."""
    s = spec
    label = label or model

    def log(msg):
        print('[sandpile-full %s %s] %s' % (label, time.strftime('%H:%M:%S'), msg), flush=True)

    done, meta = checkpoint.finished_or_resume(workdir, log, dict(kind='sandpile-full', model=model, spec=vars(s)))
    if done is not None:
        return done
    if meta is None:
        ids, channel_bottom, dt = _start(model, s)
        meta = dict(kind='sandpile-full', model=model, spec=vars(s), ids=list(ids), channel_bottom=channel_bottom, dt=dt,
                    t=[], height=[], kinetic=[], wall_time=0.0, sessions=[],
                    started=utc_now(), provenance=dict(provenance or {}))
        log('new run: %d discs, dt = %.3g s, %.0f s of flow' % (len(ids), dt, s.t_flow))
    checkpoint.start_segment(meta)
    meta['sessions'].append(dict(start_time=O.time, date=utc_now(),
                                 provenance=provenance or {}))
    ids, channel_bottom, dt, d = meta['ids'], meta['channel_bottom'], meta['dt'], s.d_small
    steps = max(1, int(round(s.sample_every / dt)))
    wall0, t_wall = meta['wall_time'], time.time()
    sim0 = O.time
    next_ckpt = O.time + checkpoint_every
    next_progress = O.time + progress_every
    while O.time < s.t_flow - 0.5 * dt * steps:
        run_steps(steps)
        meta['t'].append(O.time)
        meta['height'].append(pile_height(ids, channel_bottom, d))
        meta['kinetic'].append(kinetic_energy(ids))
        meta['wall_time'] = wall0 + time.time() - t_wall
        held = held_above_exit(ids, channel_bottom)
        clogged = clog_time(meta['t'], meta['kinetic'], held, len(ids))
        if clogged is not None:
            # an arch over the outlet: nothing moves any more and nothing would for the rest of the run
            meta['clogged_at'] = clogged
            log('the hopper has arched: kinetic energy below %g J since t = %.2f s with %d discs held above the exit; '
                'the run ends here' % (CLOG_KINETIC, clogged, held))
            break
        if O.time >= next_progress:
            rate = (time.time() - t_wall) / max(O.time - sim0, 1e-12)
            eta = rate * (s.t_flow - O.time)
            log('t = %.2f / %.2f s, height %.4f m, KE %.3g J, wall %.0f s (%.0f s per simulated s), ETA %dh%02dm'
                % (O.time, s.t_flow, meta['height'][-1], meta['kinetic'][-1], meta['wall_time'], rate, eta // 3600, (eta % 3600) // 60))
            next_progress += progress_every
        if O.time >= next_ckpt:
            checkpoint.save(workdir, meta)
            next_ckpt += checkpoint_every
    res = _result(model, s, ids, channel_bottom, dt, meta['t'], meta['height'], meta['wall_time'])
    record = dict(kind='sandpile-full', model=model, spec=vars(s), dt=dt, steps=O.iter, wall_time=meta['wall_time'],
                  started=meta['started'], finished=utc_now(),
                  sessions=meta['sessions'], provenance=meta['provenance'],
                  t=meta['t'], height=meta['height'], kinetic=meta['kinetic'],
                  angle_deg=res.measured['angle_deg'], angle_alpha_deg=res.measured['angle_alpha_deg'],
                  packing_fraction_core=res.measured['packing_fraction_core'], surface_alpha=res.series['surface_alpha'],
                  surface=res.series['surface'], final=res.series['final'],
                  ai_heights=AI_HEIGHTS.get(model), clogged_at=meta.get('clogged_at'))
    record_path = checkpoint.write_record(workdir, record)
    log('finished: height %.4f m, angle %s deg, wall %.0f s -> %s' % (record['height'][-1], record['angle_deg'], record['wall_time'], record_path))
    return record
