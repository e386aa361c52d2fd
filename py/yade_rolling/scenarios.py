"""Benchmark scenarios of Ai et al. (2011), run headless in YADE.

Each scenario takes the model class ('A', 'B', 'C', 'D') and a `Params`, builds a scene with only
the engines the case needs, runs it and returns a `Result`: time series plus measured quantities,
with the analytic answers beside them.
"""
import json
import math
import time
from dataclasses import dataclass, field

import numpy as np
import yade
import yade.wrapper as W
from yade import utils

from . import analytic
from .models import Params, functors, hertz_wall_overlap, material, particle_mass_inertia, run_steps, stable_dt  # noqa: F401  (particle_mass_inertia: also read from here)

O = yade.Omega()


def advance(steps):
    """Run `steps` steps now. O.run(n, True) waits for the run in 40 ms polls (measured: 40 ms for 80
    steps that take 0.3 ms), which dominates a loop of short chunks; below 20,000 steps the steps are
    taken one by one (O.step()), above it as one run (models.run_steps). (An error met by a
    step is then O.step()'s ValueError, where O.run(..., True) gives YADE's RuntimeError.)"""
    if steps >= 20000:
        run_steps(steps)
    else:
        for _ in range(steps):
            O.step()


@dataclass
class Result:
    case: str
    model: str
    params: dict
    series: dict = field(default_factory=dict)     # name -> list of floats
    measured: dict = field(default_factory=dict)   # name -> value
    analytic: dict = field(default_factory=dict)   # name -> value
    wall_time: float = 0.0                          # [s]
    steps: int = 0

    def error(self, key):
        """Relative error of measured[key] against analytic[key] (None if either is missing)."""
        m, a = self.measured.get(key), self.analytic.get(key)
        if m is None or a is None or a == 0:
            return None
        return (m - a) / a

    def to_json(self, with_series=False):
        d = dict(case=self.case, model=self.model, params=self.params, measured=self.measured,
                 analytic=self.analytic, wall_time=self.wall_time, steps=self.steps)
        if with_series:
            d['series'] = self.series
        return json.dumps(d, default=float)


# ---------------------------------------------------------------------------------------------
# scene helpers

def add_particle(p, center, mat):
    """A sphere, or a disc (sphere confined to the x-z plane with disc mass and inertia)."""
    b = utils.sphere(center, p.radius, material=mat)
    m, I = particle_mass_inertia(p)
    b.state.mass = m
    b.state.inertia = yade.Vector3(I, I, I)
    if p.dim == '2D':
        b.state.blockedDOFs = 'yXZ'
    return O.bodies.append(b)


def _engines(model, p, gravity, bound_functors, geom_functors):
    ip2, law2 = functors(model, p)
    return [
        W.ForceResetter(),
        W.InsertionSortCollider(bound_functors),
        W.InteractionLoop(geom_functors, [ip2], [law2]),
        W.NewtonIntegrator(damping=p.damping, gravity=gravity),
    ]


def _choose_dt(p):
    """p.dt, or p.safety x the stable step of the current scene, measured after one tiny step that
    creates its contacts (the scene is then no longer pristine: rebuild it before the run)."""
    if p.dt is not None:
        if not (p.dt > 0 and math.isfinite(p.dt)):
            raise ValueError("Params.dt must be a finite time step > 0 [s], got %r" % (p.dt,))
        return p.dt
    if not (0 < p.safety <= 2):
        raise ValueError("Params.safety must be in (0, 2], got %r" % (p.safety,))
    O.dt = 1e-12
    O.step()
    return p.safety * stable_dt(O)['stable']


class _Recorder:
    """Samples the particle every `every` steps (called by a PyRunner)."""
    current = None

    def __init__(self, pid, wid):
        self.pid, self.wid = pid, wid
        self.rows = []

    def __call__(self):
        s = O.bodies[self.pid].state
        M = 0.0
        try:
            I = O.interactions[self.wid, self.pid]
            ph = I.phys
            if I.isReal and hasattr(ph, 'rollingTorque'):
                # the torque on the particle: rollingTorque acts on body 1, the pair's reaction on 2
                # (type D: its own torque2)
                if I.id1 == self.pid:
                    M = ph.rollingTorque[1]
                else:
                    M = ph.torque2[1] if hasattr(ph, 'torque2') else -ph.rollingTorque[1]
            elif I.isReal and hasattr(ph, 'momentBend'):
                # YADE's includeMoment: -moment on body 1, +moment on body 2
                moment = ph.momentBend + ph.momentTwist
                M = moment[1] if I.id2 == self.pid else -moment[1]
        except IndexError:
            pass
        self.rows.append((O.time, s.pos[0], s.vel[0], s.angVel[1], M, s.pos[2], O.energy.total() if O.trackEnergy else 0.0))


def record():
    _Recorder.current()


def particle_on_wall(model, p, slope=0.0, lift=0.0):
    """One particle resting on a wall at z = 0 in its equilibrium overlap (raised by `lift` [m]),
    gravity tilted by `slope` [rad] towards -x; only the engines this needs. Returns (wall id, particle id)."""
    g = analytic.G
    O.reset()
    mat = O.materials.append(material(p))
    wid = O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    m, _ = particle_mass_inertia(p)
    weight = m * g * math.cos(slope)
    if p.family == 'hertz':
        overlap = hertz_wall_overlap(p, weight)
    else:
        overlap = weight / (p.young * p.radius)   # k_n = harmonic mean of E r and E r
    pid = add_particle(p, (0, 0, p.radius - overlap + lift), mat)
    O.engines = _engines(model, p, (-g * math.sin(slope), 0, -g * math.cos(slope)),
                         [W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()], [W.Ig2_Wall_Sphere_ScGeom()])
    return wid, pid


# ---------------------------------------------------------------------------------------------
# Cases 1 and 2: a particle launched along a wall, flat or inclined by `slope_deg`

def rolling_on_wall(model, p=None, slope_deg=0.0, t_after=0.25, every=9, track_energy=False, t_end=None, omega0=0.0):
    """Case 1 (slope 0) or Case 2 (rolling up a slope): launch at v0, omega0 = 0.

    The slope is applied by tilting gravity, g = (-g sin a, 0, -g cos a), on a flat wall at z = 0.
    Samples every `every` steps (odd, so that a period-2 chatter is not aliased to a constant).
    Runs until `t_after` seconds past the analytic stop, or until `t_end` if given; `omega0` [rad/s]
    is an initial spin about y (0 in the benchmarks). Measures the stop (first zero crossing of
    v_x, interpolated), its distance, and the residual motion after it.
    """
    p = p or Params()
    a = math.radians(slope_deg)
    g = analytic.G
    case = 'case1' if slope_deg == 0 else 'case2'

    wid, pid = particle_on_wall(model, p, a)
    dt = _choose_dt(p)
    if p.dt is None:
        wid, pid = particle_on_wall(model, p, a)   # pristine again after the probing step
    O.bodies[pid].state.vel = (p.v0, 0, 0)
    O.bodies[pid].state.angVel = (0, omega0, 0)
    O.dt = dt
    O.trackEnergy = track_energy
    rec = _Recorder(pid, wid)
    _Recorder.current = rec
    O.engines = O.engines + [W.PyRunner(command='import yade_rolling.scenarios as _s; _s.record()', iterPeriod=every, initRun=True)]

    t_stop_a = analytic.stop_time(p.v0, p.mu_r, g, a)
    t_end = t_stop_a + t_after if t_end is None else t_end
    t0 = time.time()
    O.run(int(math.ceil(t_end / dt)), True)
    wall = time.time() - t0

    arr = np.array(rec.rows)
    t, x, v, w, M, z, etot = arr.T
    res = Result(case=case, model=model, params=dict(p.as_dict(), slope_deg=slope_deg, dt_used=dt), wall_time=wall, steps=O.iter)
    res.series = dict(t=t.tolist(), x=x.tolist(), v=v.tolist(), omega=w.tolist(), M_r=M.tolist())
    res.analytic = dict(t_stop=t_stop_a, distance=analytic.stop_distance(p.v0, p.mu_s, p.mu_r, p.dim, g, a),
                        holds=analytic.holds_on_slope(p.mu_r, a))
    res.measured.update(_stop_and_residual(t, x, v, w, p))
    if model == 'B':
        res.analytic['decay_rate'] = analytic.viscous_decay_rate(p.viscous, p.radius, p.dim, g) if slope_deg == 0 else None
        res.measured['decay_rate'] = _decay_rate(t, v, p, a)
    res.measured['finite'] = bool(np.all(np.isfinite(arr)))
    if track_energy:
        res.measured['energy'] = dict(O.energy.items())
        res.series['energy_total'] = etot.tolist()
        # largest rise of the total energy above its first value, relative to it
        res.measured['energy_rise'] = float((np.max(etot) - etot[0]) / abs(etot[0])) if etot[0] else None
        # and the largest fall below it (energy lost from the books)
        res.measured['energy_fall'] = float((etot[0] - np.min(etot)) / abs(etot[0])) if etot[0] else None
    return res


def _stop_and_residual(t, x, v, w, p):
    out = dict(t_stop=None, distance=None)
    idx = np.nonzero(v <= 0)[0]
    if len(idx) and idx[0] > 0:
        i = idx[0]
        frac = v[i - 1] / (v[i - 1] - v[i])  # linear interpolation of the zero crossing
        ts = t[i - 1] + frac * (t[i] - t[i - 1])
        out['t_stop'] = float(ts)
        out['distance'] = float(x[i - 1] + frac * (x[i] - x[i - 1]))
        after = t > ts + 0.05
        if after.sum() > 10:
            xa, wa, va = x[after], w[after], v[after]
            out['chatter_omega'] = float(np.max(np.abs(wa)))             # residual spin amplitude [rad/s]
            out['rocking_x'] = float(np.max(xa) - np.min(xa))            # residual excursion [m]
            out['creep_speed'] = float(np.polyfit(t[after], xa, 1)[0])   # mean drift (negative: back down) [m/s]
            out['rest_speed'] = float(np.max(np.abs(va)))
            out['final_x'] = float(xa[-1])
    # holds: stays within a few radii' worth of micro-motion of where it stopped
    if out['t_stop'] is not None and 'creep_speed' in out:
        out['holds'] = bool(abs(out['creep_speed']) < 1e-4 and out['rest_speed'] < 1e-2)
    else:
        out['holds'] = False
    return out


def _decay_rate(t, v, p, slope):
    """Exponential rate of v in the rolling phase (type B), from a log-linear fit [1/s]."""
    # type B adds little torque while slipping: the slip ends near its mu_r = 0 value
    t1, _ = analytic.slip_phase(p.v0, p.mu_s, 0.0, p.dim, analytic.G, slope)
    sel = (t > 2 * t1) & (v > 1e-4)
    if sel.sum() < 5:
        return None
    return float(-np.polyfit(t[sel], np.log(v[sel]), 1)[0])


# ---------------------------------------------------------------------------------------------
# Case 0: critical angle by a tilt sweep (bisection on the slope)

def critical_angle(model, p=None, t_hold=0.3, v_roll=1e-3, iterations=10):
    """Steepest slope on which a particle initially at rest stays (does not roll away).

    For each trial slope the particle starts at rest (in its equilibrium overlap) under gravity tilted
    by the slope; it counts as rolling if its speed after `t_hold` s exceeds `v_roll` [m/s]. A speed of
    1e-3 m/s after 0.3 s corresponds to tan(beta) - mu_r = 4.8e-4, so bisection resolves mu_r to
    about 0.25 % (documented). Bisection over [0, 2 arctan(mu_r)] in `iterations` steps.
    """
    p = p or Params()

    def rolls(beta):
        _, pid = particle_on_wall(model, p, beta)   # starts at rest: no velocity is set
        O.dt = dt
        O.run(int(t_hold / dt), True)
        return abs(O.bodies[pid].state.vel[0]) > v_roll

    particle_on_wall(model, p)
    dt = _choose_dt(p)

    t0 = time.time()
    lo, hi = 0.0, 2 * math.atan(max(p.mu_r, 1e-3))
    if not rolls(hi):
        beta = None
    else:
        for _ in range(iterations):
            mid = 0.5 * (lo + hi)
            if rolls(mid):
                hi = mid
            else:
                lo = mid
        beta = 0.5 * (lo + hi)
    res = Result(case='case0', model=model, params=dict(p.as_dict(), dt_used=dt), wall_time=time.time() - t0)
    res.analytic = dict(tan_beta=p.mu_r, beta_deg=math.degrees(analytic.critical_angle(p.mu_r)))
    res.measured = dict(tan_beta=(math.tan(beta) if beta is not None else None),
                        beta_deg=(math.degrees(beta) if beta is not None else None),
                        resolution_deg=math.degrees(hi - lo))
    return res


def lattice_on_box(n, mat, radius=0.005, spin=20.0, speed=0.0, workers=0, seed=7):
    """n x n x n spheres of `radius` [m] in a cubic lattice that overlaps by 1 % of the diameter,
    above a fixed box, with seeded random spins (each component within +-spin [rad/s]) and velocities
    (+-speed [m/s]): every contact loaded from the first step, in shear, rolling and twisting. With
    workers > 0, each sphere goes to the yade.mpy subdomain of its slab along x (1..workers) and the
    box stays on the master; without, none is set (a YADE_MPI build run serially computes only the
    pairs that have a body of the scene's own subdomain). Returns the box's id. The scene of the mpy
    test (tests/mpi/mpy_pour.py) and benchmark (bench/mpy_bench.py)."""
    import random
    R = radius
    O = yade.Omega()
    floor = O.bodies.append(utils.box((n * R, n * R, -R), (2 * n * R, 2 * n * R, R), fixed=True, material=mat))
    rng = random.Random(seed)
    pitch = 1.98 * R
    for i in range(n):
        for j in range(n):
            for k in range(n):
                b = utils.sphere((R + i * pitch, R + j * pitch, R * 0.98 + k * pitch), R, material=mat)
                b.state.vel = tuple(rng.uniform(-speed, speed) for _ in range(3))
                b.state.angVel = tuple(rng.uniform(-spin, spin) for _ in range(3))
                if workers:
                    b.subdomain = 1 + min(workers - 1, i * workers // n)
                O.bodies.append(b)
    return floor


def hold_below_critical(family, eta_r, below_deg, t=0.8, dt=1e-5, mu_r=0.2, rule='auto'):
    """Type C holding a sphere just below its critical slope: the second review's sphere (r = 5 mm,
    rho = 1056, E = 4e7, nu = 0.3, mu_s = 0.8) starts at rest in its equilibrium overlap on a wall,
    gravity tilted by arctan(mu_r) - below_deg, and runs `t` s at `dt` with the k_r rule `rule`
    (Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessRule). Returns how far it slipped while the load came
    on [um] and its final speed [m/s] (bench/hold_threshold.py, docs/models.md)."""
    p = Params(radius=0.005, density=1056, young=4e7, poisson=0.3, mu_s=0.8, mu_r=mu_r, eta_r=eta_r, family=family, stiffness_rule=rule)
    _, pid = particle_on_wall('C', p, math.atan(p.mu_r) - math.radians(below_deg))
    O = yade.Omega()
    O.dt = dt
    x0 = O.bodies[pid].state.pos[0]
    O.run(int(round(t / dt)), True)
    s = O.bodies[pid].state
    return dict(family=family, rule=rule, eta_r=eta_r, below_deg=below_deg, slip_um=abs(s.pos[0] - x0) * 1e6, v_end=s.vel.norm(),
                at_rest=s.vel.norm() < 1e-9)
