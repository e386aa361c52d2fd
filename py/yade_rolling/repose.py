"""The laboratory's angle-of-repose test in 3D: spheres poured into a cylinder standing on a rough
base (a layer of fixed spheres), the cylinder lifted slowly, the heap left to come to rest; the angle
is measured from the heap's free surface (pile_geometry.heap_angle_3d: a line through the highest
sphere of each ring about the heap's axis). One run is a yade-batch job (scripts/repose.py),
checkpointed like the triaxial runs: a killed run resumes from its newest checkpoint.

Phases: 'fill' (spheres dropped into the cylinder from a loose lattice settle under gravity),
'lift' (the cylinder rises at lift_speed until its lower edge clears the column, then it is removed),
'rest' (the heap runs until its kinetic energy falls below rest_energy of its potential energy above
the base, or for at most rest_time)."""
import math
import random
import time
from dataclasses import asdict

import yade
import yade.wrapper as W
from yade import geom, utils

from . import checkpoint, pile_geometry
from .provenance import utc_now
from .models import Params, functors, kinetic_energy, material
from .scenarios import advance
from .specs import ReposeSpec  # noqa: F401  (the spec of a run: yade_rolling.specs)

O = yade.Omega()



def build(model, spec):
    """The filled cylinder on its base; returns the cylinder's facet ids."""
    O.reset()
    p = Params(radius=spec.radius, density=spec.density, young=spec.young, poisson=spec.poisson, mu_s=spec.mu_s,
               mu_r=spec.mu_r, eta_r=spec.eta_r, family=spec.family)
    hertz = spec.family == 'hertz'
    # the normal dashpot: RollingMat's on the linear family, Mindlin's betan (the same fraction of
    # critical) on Hertz-Mindlin, where RollingMat.normalDamping is refused
    mat = O.materials.append(material(p, normalDamping=0.0 if hertz else spec.normal_damping))
    rng = random.Random(spec.seed)
    r = spec.radius
    # the rough base: fixed spheres of the mean radius on a square lattice with small gaps (no
    # sphere of the pour fits through one), their tops at z = 0
    pitch = 2.1 * r
    k = int(spec.base_radius / pitch)
    for i in range(-k, k + 1):
        for j in range(-k, k + 1):
            if math.hypot(i * pitch, j * pitch) <= spec.base_radius:
                O.bodies.append(utils.sphere((i * pitch, j * pitch, -r), r, fixed=True, material=mat))
    # the column: a loose lattice inside the cylinder, random radii, small random velocities
    rmax = r * (1 + spec.polydispersity)
    cell = 2.05 * rmax
    ring = int((spec.cylinder_radius - rmax) / cell)
    sites = [(i * cell, j * cell) for i in range(-ring, ring + 1) for j in range(-ring, ring + 1)
             if math.hypot(i * cell, j * cell) <= spec.cylinder_radius - rmax]
    layers = int(math.ceil(spec.n_spheres / len(sites)))
    height = (layers + 1) * cell
    placed = 0
    for layer in range(layers):
        for (x, y) in sites:
            if placed == spec.n_spheres:
                break
            b = utils.sphere((x, y, rmax + 0.2 * r + layer * cell), r * rng.uniform(1 - spec.polydispersity, 1 + spec.polydispersity), material=mat)
            b.state.vel = tuple(rng.uniform(-0.05, 0.05) for _ in range(3))
            O.bodies.append(b)
            placed += 1
    cylinder = O.bodies.append(geom.facetCylinder((0, 0, 0.5 * height), spec.cylinder_radius, height, segmentsNumber=24, wallMask=4,
                                                   material=mat, fixed=True))
    ip2, law2 = functors(model, p)
    if hertz:
        ip2.hertz.betan = spec.normal_damping
    O.engines = [W.ForceResetter(),
                 W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Facet_Aabb()], verletDist=0.1 * r),
                 W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Facet_Sphere_ScGeom()], [ip2], [law2]),
                 W.NewtonIntegrator(damping=0.0, gravity=(0, 0, -9.81), label='newton')]
    O.dt = spec.safety * utils.PWaveTimeStep()
    return cylinder


def _poured():
    return [b for b in O.bodies if b and isinstance(b.shape, W.Sphere) and b.dynamic]


def energies():
    """(kinetic, potential above the base) of the poured spheres [J]."""
    kin = pot = 0.0
    for b in _poured():
        kin += kinetic_energy(b.state)
        pot += b.state.mass * 9.81 * max(0.0, b.state.pos[2])
    return kin, pot


def drop_fallen(spec):
    """Erase the spheres that rolled off the base (they would fall for ever); returns how many."""
    gone = [b.id for b in _poured() if b.state.pos[2] < -4 * spec.radius]
    for i in gone:
        O.bodies.erase(i)
    return len(gone)


def measure(spec):
    """Angle of repose [deg], height [m] and profile of the heap now."""
    bs = _poured()
    xs, ys, zs = ([b.state.pos[k] for b in bs] for k in range(3))
    rs = [b.shape.radius for b in bs]
    angle, height, (rho, top) = pile_geometry.heap_angle_3d(xs, ys, zs, rs, floor=0.0, band=(0.2, 0.7), axis=(0.0, 0.0))
    return angle, height, [float(v) for v in rho], [float(v) for v in top], len(bs)


def run(model, spec=None, workdir=None, checkpoint_every=0.1, label=None, provenance=None, progress=True):
    """The whole test; returns the record (dict). With `workdir`, checkpointed every
    `checkpoint_every` s of simulated time, resumed from its newest usable checkpoint when started
    again, and the record written to workdir/record.json."""
    spec = spec or ReposeSpec()
    label = label or model
    wall0, cpu0 = time.time(), time.process_time()

    log = checkpoint.job_logger('repose', label, progress)
    done, meta = checkpoint.open_job(workdir, log, dict(kind='repose', model=model, spec=asdict(spec)))
    if done is not None:
        return done
    if meta is None:
        cylinder = build(model, spec)
        meta = dict(kind='repose', model=model, spec=asdict(spec), phase='fill', cylinder=cylinder, fallen=0, rows=[], wall_time=0.0, cpu_time=0.0,
                    started=utc_now(), provenance=dict(provenance or {}))
        log('new run: %d spheres, %s family, mu_r = %g, dt = %.3g s' % (spec.n_spheres, spec.family, spec.mu_r, O.dt))
    checkpoint.start_segment(meta)
    done_wall, done_cpu = meta['wall_time'], meta['cpu_time']

    def times():
        return dict(wall_time=done_wall + time.time() - wall0, cpu_time=done_cpu + time.process_time() - cpu0)

    chunk = max(1, int(round(0.01 / O.dt)))   # 10 ms of simulated time between checks
    next_ckpt = O.time + checkpoint_every
    while meta['phase'] != 'done':
        advance(chunk)
        meta['fallen'] += drop_fallen(spec)
        kin, pot = energies()
        meta['rows'].append(dict(t=O.time, phase=meta['phase'], kinetic=kin, potential=pot))
        if meta['phase'] == 'fill' and O.time >= spec.settle_time:
            O.engines = O.engines + [W.TranslationEngine(ids=list(meta['cylinder']), translationAxis=(0, 0, 1), velocity=spec.lift_speed, label='lift')]
            meta['phase'], meta['lift_started'] = 'lift', O.time
            log('column settled (kinetic %.3g J): lifting the cylinder at %g m/s' % (kin, spec.lift_speed))
        elif meta['phase'] == 'lift':
            top = max(b.state.pos[2] + b.shape.radius for b in _poured())
            # the cylinder's lower edge: its facets' lowest vertex (relative to each facet's centroid)
            edge = min(O.bodies[i].state.pos[2] + min(v[2] for v in O.bodies[i].shape.vertices) for i in meta['cylinder'])
            if edge > top + spec.radius:
                for i in meta['cylinder']:
                    O.bodies.erase(i)
                O.engines = [e for e in O.engines if not isinstance(e, W.TranslationEngine)]
                meta['phase'], meta['rest_started'] = 'rest', O.time
                log('cylinder cleared the heap at t = %.3f s: resting' % O.time)
        elif meta['phase'] == 'rest':
            if (pot > 0 and kin < spec.rest_energy * pot) or O.time - meta['rest_started'] >= spec.rest_time:
                meta['phase'], meta['at_rest'] = 'done', bool(pot > 0 and kin < spec.rest_energy * pot)
        meta.update(times())
        if workdir and meta['phase'] != 'done' and O.time >= next_ckpt:
            checkpoint.save(workdir, meta)
            next_ckpt = O.time + checkpoint_every
            angle = measure(spec)[0] if meta['phase'] == 'rest' else None
            log('%s, t = %.2f s: kinetic %.3g J (%.2g of potential)%s, wall %.0f s'
                % (meta['phase'], O.time, kin, kin / pot if pot else 0, '' if angle is None else ', angle %.1f deg' % angle, meta['wall_time']))
    angle, height, rho, top, n = measure(spec)
    record = dict(kind='repose', model=model, family=spec.family, spec=meta['spec'], angle_deg=angle, height_m=height, spheres_on_base=n, fallen=meta['fallen'],
                  at_rest=meta['at_rest'], t_end=O.time, dt=O.dt, steps=O.iter, profile=dict(rho=rho, top=top),
                  wall_time=meta['wall_time'], cpu_time=meta['cpu_time'], started=meta['started'],
                  finished=utc_now(), provenance=meta['provenance'], rows=meta['rows'])
    log('done: angle %s deg, height %.4f m, %d steps, wall %.0f s' % ('%.2f' % angle if angle is not None else 'n/a', height, O.iter, meta['wall_time']))
    if workdir:
        checkpoint.write_record(workdir, record)
    return record
