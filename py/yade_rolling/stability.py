"""Where a single type C contact really becomes unstable, against the rolling time-step estimate.

One contact at a constant overlap (the dynamic spheres' DOF along the normal is blocked, so the
normal spring does not move and cannot be what limits the step), spun by a tiny relative rolling
velocity, so that the rolling spring stays elastic (far below its cap) and the motion is that of the
linear oscillator whose explicit limit the estimate is. For a factor f, the contact is run at
Δt = f × estimate and called unstable when the relative rolling speed grows a thousandfold (a stable
oscillator never amplifies it by more than 1/sqrt(1 - (ωΔt/2)²), which is 1000 only within 1e-6 of
the line). The line is found by bisection on log f.

Cases: sphere on a wall, an equal pair, a 1:10 pair (radii); with the shear spring (k_s = ν k_n,
translations in the tangent plane free) and without it (ν = 0); η_r from 0 to 2.

    from yade_rolling import stability
    rows = stability.measure()          # list of dicts, one per case
"""
import math

import yade
import yade.wrapper as W
from yade import utils

from .models import Params, material, functors, stable_dt

O = yade.Omega()

GEOMETRIES = ('wall', 'pair 1:1', 'pair 1:10')
ETAS = (0.0, 0.3, 1.0, 2.0)
GROWTH = 1e3          # amplification of the relative rolling speed that counts as unstable
STEPS = 1500          # steps per trial: a mode 1 % beyond the line grows ~1e100 in them
F_RANGE = (1 / 16.0, 16.0)


def _sphere(center, r, mat, normal_blocked):
    b = utils.sphere(center, r, material=mat)
    if normal_blocked:
        b.state.blockedDOFs = 'z'
    return O.bodies.append(b)


def build(geometry, p, eta, shear):
    """The contact of `geometry` with the rolling stiffness of parameters `p`; returns (id1, id2),
    id1 the sphere that is spun. The contact is made by a first, tiny step."""
    O.reset()
    mat = O.materials.append(material(p, rollingDamping=eta, poisson=p.poisson if shear else 0.0))
    r = p.radius
    # a pair pressed together at a fixed distance is statically unstable (the tilted normal force pushes
    # the spheres apart sideways, a negative stiffness f_n/d): at 1e-3 r of overlap its slow growth
    # passed the thousandfold criterion within a trial and posed as a time-step limit; at 1e-6 r it
    # grows by less than e in a trial, and the elastic rolling range scales with it (the spin too)
    overlap = 1e-6 * r
    if geometry == 'wall':
        wall = O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
        s = _sphere((0, 0, r - overlap), r, mat, True)
        ids = (s, wall)
        bound, ig2 = [W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()], [W.Ig2_Wall_Sphere_ScGeom()]
    elif geometry.startswith('pair'):
        ratio = float(geometry.split(':')[1])
        r2 = r / ratio
        a = _sphere((0, 0, 0), r, mat, True)
        b = _sphere((0, 0, r + r2 - overlap), r2, mat, True)
        ids = (b, a)   # the smaller one spun
        bound, ig2 = [W.Bo1_Sphere_Aabb()], [W.Ig2_Sphere_Sphere_ScGeom()]
    else:
        raise ValueError("geometry must be one of %s, got %r" % (', '.join(GEOMETRIES), geometry))
    ip2, law2 = functors('C', p)
    ip2.timeStepCheck = 'off'   # the trials above the line are deliberate
    O.engines = [W.ForceResetter(), W.InsertionSortCollider(bound), W.InteractionLoop(ig2, [ip2], [law2]),
                 W.NewtonIntegrator(damping=0, gravity=(0, 0, 0))]
    O.dt = 1e-14
    O.step()
    return ids


def _relative_rolling(ids):
    w = O.bodies[ids[0]].state.angVel - O.bodies[ids[1]].state.angVel
    return math.hypot(w[0], w[1])   # the normal is z


def trial(geometry, p, eta, shear, f):
    """True if the contact is unstable at Δt = f × the 'rolling' estimate; also the estimates
    ('rolling' and 'rolling_coupled', the one the time-step check uses)."""
    ids = build(geometry, p, eta, shear)
    dts = stable_dt(O)
    est = dts['rolling']
    I = O.interactions[ids[0], ids[1]]
    # a rotation far inside the elastic range: theta = w0/omega stays 1e-9 of the cap's angle
    theta_m = I.phys.rollingFriction * I.phys.rollingRadius * I.phys.normalForce.norm() / I.phys.kr
    w0 = 1e-9 * theta_m * 2.0 / est
    O.bodies[ids[0]].state.angVel = (w0, 0, 0)
    O.dt = f * est
    peak = 0.0
    estimates = (est, dts['rolling_coupled'])
    for _ in range(STEPS // 100):
        O.run(100, True)
        peak = max(peak, _relative_rolling(ids))
        # (a contact lost: the spheres were thrown apart, which a stable step cannot do)
        if not math.isfinite(peak) or peak > GROWTH * w0 or not I.isReal or I.phys.fullyMobilised:
            return True, estimates
    return False, estimates


def line(geometry, p, eta, shear, iterations=12):
    """The measured limit as a factor of the 'rolling' estimate: (f_stable, f_unstable, (rolling,
    rolling_coupled) estimates [s])."""
    lo, hi = F_RANGE
    unstable_lo, est = trial(geometry, p, eta, shear, lo)
    if unstable_lo:
        return 0.0, lo, est
    if not trial(geometry, p, eta, shear, hi)[0]:
        return hi, math.inf, est
    for _ in range(iterations):
        mid = math.sqrt(lo * hi)
        if trial(geometry, p, eta, shear, mid)[0]:
            hi = mid
        else:
            lo = mid
    return lo, hi, est


MU_RS = (10.0, 1.0, 0.3)   # k_r / (k_s r^2) from 750 down to 0.7 (aigner3D rule, k_s = 0.3 k_n)


def measure(p=None, geometries=GEOMETRIES, etas=ETAS, mu_rs=MU_RS, iterations=12, progress=print):
    """The stability line of every case, a dict per case: the measured limit as factors of the
    'rolling' estimate (the rolling spring alone) and of 'rolling_coupled' (the check's)."""
    base = p or Params(young=4e7, stiffness_rule='aigner3D')
    rows = []
    for mu_r in mu_rs:
        p = Params(**dict(base.as_dict(), mu_r=mu_r))
        for geometry in geometries:
            for shear in (False, True):
                for eta in etas:
                    lo, hi, (est, coupled) = line(geometry, p, eta, shear, iterations)
                    row = dict(mu_r=mu_r, geometry=geometry, shear_spring=shear, eta_r=eta, estimate_s=est,
                               coupled_estimate_s=coupled, factor_stable=lo, factor_unstable=hi,
                               coupled_factor_stable=lo * est / coupled, coupled_factor_unstable=hi * est / coupled)
                    rows.append(row)
                    if progress:
                        progress('stability line: mu_r=%-4g %-9s shear=%-5s eta_r=%.1f  unstable above %.3f x rolling, %.3f x coupled'
                                 % (mu_r, geometry, shear, eta, hi, row['coupled_factor_unstable']))
    return rows


def spun_sphere_on_floor(dt, steps=2000, p=None, omega=200.0):
    """The issue's case: one sphere resting on a box floor under gravity, spun at `omega` [rad/s]
    about a horizontal axis, run `steps` at `dt`. Returns what explains it: the estimate, the
    fraction of steps the rolling spring spent at its cap, the final spin and the largest spin
    change in the last 100 steps (chatter)."""
    p = p or Params(young=4e7, mu_r=10.0, eta_r=0.3, mu_s=0.8)
    O.reset()
    mat = O.materials.append(material(p))
    floor = O.bodies.append(utils.box((0, 0, -0.01), (0.1, 0.1, 0.01), fixed=True, material=mat))
    m = p.density * 4 / 3.0 * math.pi * p.radius ** 3
    s = O.bodies.append(utils.sphere((0, 0, p.radius - m * 9.81 / (p.young * p.radius)), p.radius, material=mat))
    ip2, law2 = functors('C', p)
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Box_Aabb()]),
                 W.InteractionLoop([W.Ig2_Box_Sphere_ScGeom()], [ip2], [law2]),
                 W.NewtonIntegrator(damping=0, gravity=(0, 0, -9.81))]
    O.dt = 1e-12
    O.step()
    est = stable_dt(O)['rolling_coupled']
    O.bodies[s].state.angVel = (omega, 0, 0)
    O.dt = dt
    at_cap, spins = 0, []
    for i in range(steps):
        O.step()
        I = O.interactions[floor, s] if O.interactions.has(floor, s) else None
        if I is not None and I.isReal and I.phys.fullyMobilised:
            at_cap += 1
        spins.append(O.bodies[s].state.angVel.norm())
    last = spins[-100:]
    return dict(dt=dt, estimate_s=est, ratio=dt / est, fraction_at_cap=at_cap / float(steps),
                final_spin=spins[-1], spin_range_last_100=max(last) - min(last),
                chatter_amplitude=p.mu_r * p.radius * m * 9.81 * dt / (0.4 * m * p.radius ** 2))
