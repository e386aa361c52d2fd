"""Drained triaxial compression of a periodic packing of spheres: the macroscopic strength
and dilatancy that rolling resistance gives, per class and mu_r.

The test: a periodic cell of polydisperse spheres (a random cloud, radii uniform in r(1 +- fuzz)),
compressed isotropically to the confining stress by YADE's PeriTriaxController (dynCell), then
compressed along z at a constant strain rate while x and y keep the confining stress, to the final
axial strain. The classes A-D are this project's laws, on the linear contact (CundallStrack) or on
Hertz-Mindlin (TriaxialSpec.family; the same E, so at 100 kPa Hertz's contacts are softer and overlap
more: its k_n follows the overlap); 'cohfrict' is YADE's
Law2_ScGeom6D_CohFrictPhys_CohesionMoment (elastic-plastic rolling moment, no dashpot) as the built-in
anchor, with its strength and stiffness set to type C's for equal spheres (etaRoll = mu_r/2, since our
cap uses R_r = r1 r2/(r1+r2) and its r; alphaKr so that its k_s alphaKr r1 r2 is C's 2.25 k_n mu_r^2 R_r^2).

Choices (documented, parameters where users may disagree): NewtonIntegrator's local damping 0.2 (the
usual quasi-static YADE setting; it damps rotations too, for every class alike); the strain rate gives
an inertial number I = rate d sqrt(rho/p) stated in the record (below 1e-3 by default); friction during
the isotropic compression as during the shear (a medium-dense packing); stresses from the controller
(compressive negative in YADE, positive here).

Measured per run: stress ratio q/p and mobilised friction angle, volumetric strain (compression
positive), coordination number, the fraction of contacts at full rolling mobilisation (classes with a
cap), against axial strain; peak and critical-state friction angles (the mean over the last fifth of the
strain), the largest dilatancy angle.
"""
import math
import time
from dataclasses import asdict

import yade
import yade.wrapper as W
from yade import pack, utils

from . import checkpoint
from .provenance import utc_now
from .models import FAMILIES, Params, functors, fuse_loops, material
from .scenarios import advance
from .specs import TriaxialSpec  # noqa: F401  (the spec of a run: yade_rolling.specs)
from .strength import summary

O = yade.Omega()
MODELS = ('A', 'B', 'C', 'D', 'cohfrict', 'none')   # none: YADE's linear law alone, the no-rolling baseline


def _check(spec, model):
    if model not in MODELS:
        raise ValueError("model must be one of %s, got %r" % (', '.join(MODELS), model))
    for name, lo in (('n_spheres', 10), ('radius', 0), ('confining', 0), ('strain_rate', 0), ('axial_strain', 0)):
        v = getattr(spec, name)
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > lo):
            raise ValueError('TriaxialSpec.%s must be a finite number > %g, got %r' % (name, lo, v))
    lo, hi = W.RollingMat.frictionCoefficientRange()
    if not lo <= spec.mu_r <= hi:
        raise ValueError('TriaxialSpec.mu_r must be in [%g, %g], got %r' % (lo, hi, spec.mu_r))
    if spec.family not in FAMILIES:
        raise ValueError("TriaxialSpec.family must be one of %s, got %r" % (', '.join("'%s'" % f for f in FAMILIES), spec.family))
    if model == 'cohfrict' and spec.family != 'linear':
        raise ValueError("model 'cohfrict' (YADE's CohesionMoment law) has the linear contact only: TriaxialSpec.family must be 'linear'")


def build(model, spec):
    """The periodic cloud and the engines of the isotropic compression."""
    _check(spec, model)
    O.reset()
    O.periodic = True
    p = Params(radius=spec.radius, density=spec.density, young=spec.young, poisson=spec.poisson, mu_s=spec.mu_s, mu_r=spec.mu_r,
               mu_rv=spec.mu_r, eta_r=spec.eta_r, damping=spec.damping, family=spec.family)
    if model == 'cohfrict':
        mat = O.materials.append(W.CohFrictMat(young=spec.young, poisson=spec.poisson, frictionAngle=math.atan(spec.mu_s),
                                               density=spec.density, isCohesive=False, momentRotationLaw=True,
                                               etaRoll=spec.mu_r / 2, alphaKr=W.Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessRuleFactor('aigner3D') * spec.mu_r ** 2 / 4 / spec.poisson))
        geom = [W.Ig2_Sphere_Sphere_ScGeom6D()]
        ip2 = W.Ip2_CohFrictMat_CohFrictMat_CohFrictPhys()
        law2 = W.Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True, always_use_moment_law=True)
    else:
        mat = O.materials.append(material(p))
        geom = [W.Ig2_Sphere_Sphere_ScGeom()]
        ip2, law2 = functors(model, p)
    # a loose cloud: the cell's side from the spheres' volume at a packing fraction of 0.25
    volume = spec.n_spheres * 4.0 / 3.0 * math.pi * spec.radius ** 3 * (1 + spec.fuzz ** 2)
    side = (volume / 0.25) ** (1.0 / 3.0)
    sp = pack.SpherePack()
    sp.makeCloud((0, 0, 0), (side, side, side), rMean=spec.radius, rRelFuzz=spec.fuzz, num=spec.n_spheres, periodic=True, seed=spec.seed)
    O.cell.setBox(side, side, side)
    sp.toSimulation(material=mat)
    O.engines = [
        W.ForceResetter(),
        W.InsertionSortCollider([W.Bo1_Sphere_Aabb()]),
        W.InteractionLoop(geom, [ip2], [law2]),
        W.PeriTriaxController(label='triax', goal=(-spec.confining,) * 3, stressMask=7, dynCell=True, maxStrainRate=(10, 10, 10),
                              maxUnbalanced=0.01, relStressTol=1e-3, doneHook='import yade_rolling.triaxial as _t; _t._phase_done()'),
        W.NewtonIntegrator(damping=spec.damping),
    ]
    if spec.fused:
        fuse_loops()
    O.dt = spec.safety * utils.PWaveTimeStep()
    return len(sp)


_DONE = [False]


def _phase_done():
    _DONE[0] = True


def _controller():
    return [e for e in O.engines if isinstance(e, W.PeriTriaxController)][0]


def start_shear(spec):
    """From the isotropic state: x and y at the confining stress, z compressed at the strain rate."""
    c = _controller()
    # the controller's strains are log(F) from the reference cell: the goal is the strain now, less the test's
    c.goal = (-spec.confining, -spec.confining, c.strain[2] - spec.axial_strain * 1.0001)
    c.stressMask = 3
    c.maxStrainRate = (10, 10, spec.strain_rate)
    c.maxUnbalanced = 1e9   # do not wait for balance: the strain goal ends the test


def _rolling_mobilised():
    """Fraction of real contacts whose rolling torque is at its cap (classes A, C, D; None otherwise)."""
    n = full = 0
    for I in O.interactions:
        if not I.isReal:
            continue
        ph = I.phys
        if getattr(ph, 'rollingFriction', None) == 0:
            return None   # no cap at all (mu_r = 0)
        if hasattr(ph, 'fullyMobilised'):
            full += bool(ph.fullyMobilised)
        elif hasattr(ph, 'rollingTorque') and hasattr(ph, 'rollingFriction') and not hasattr(ph, 'viscousRollingFriction'):
            cap = ph.rollingFriction * ph.rollingRadius * ph.normalForce.norm()
            full += bool(cap > 0 and ph.rollingTorque.norm() >= 0.999 * cap)
        else:
            return None
        n += 1
    return full / n if n else None


def _stresses(c):
    """The controller's axial and lateral stress [Pa] (compression positive) and sin(phi) = (s1 - s3)/(s1 + s3)
    (None without compression)."""
    s1, s3 = -c.stress[2], -0.5 * (c.stress[0] + c.stress[1])
    return s1, s3, (s1 - s3) / (s1 + s3) if s1 + s3 > 0 else None


def sample(n_spheres, strain0):
    """One row of the record: axial and volumetric strain (from the start of the shear, compression
    positive), the principal stresses [Pa], q/p, the coordination number, the rolling mobilisation."""
    c = _controller()
    e = [-(c.strain[i] - strain0[i]) for i in range(3)]
    s1, s3, sin_phi = _stresses(c)
    contacts = sum(1 for I in O.interactions if I.isReal)
    return dict(axial=e[2], volumetric=e[0] + e[1] + e[2], sigma1=s1, sigma3=s3, sin_phi=sin_phi,
                coordination=2.0 * contacts / n_spheres, mobilised=_rolling_mobilised(), time=O.time)


def run(model, spec=None, workdir=None, checkpoint_every=0.02, label=None, provenance=None, progress=True):
    """The whole test; returns the record (dict). With `workdir`, checkpointed every
    `checkpoint_every` of axial strain (and once at the end of the isotropic compression), resumed
    from its newest usable checkpoint when started again, and the record written to workdir/record.json."""
    spec = spec or TriaxialSpec()
    label = label or model
    wall0, cpu0 = time.time(), time.process_time()

    log = checkpoint.job_logger('triaxial', label, progress)
    done, meta = checkpoint.open_job(workdir, log, dict(kind='triaxial', model=model, spec=asdict(spec)))
    if done is not None:
        return done
    if meta is None:
        n = build(model, spec)
        meta = dict(kind='triaxial', model=model, spec=asdict(spec), n=n, phase='compress', strain0=None, rows=[], wall_time=0.0, cpu_time=0.0,
                    started=utc_now(), provenance=dict(provenance or {}))
        log('new run: %d spheres, dt = %.3g s, mu_r = %g, inertial number %.2g' % (n, O.dt, spec.mu_r, spec.inertial_number()))
    checkpoint.start_segment(meta)
    done_wall = meta['wall_time']
    # CPU time of this process, summed over resumptions: unlike wall time it hardly depends on what
    # else the machine runs, so runs made at different loads compare (None: the run began before
    # it was recorded)
    done_cpu = meta.get('cpu_time')

    def times():
        return dict(wall_time=done_wall + time.time() - wall0, cpu_time=None if done_cpu is None else done_cpu + time.process_time() - cpu0)
    _DONE[0] = False
    chunk = 200
    if meta['phase'] == 'compress':
        while not _DONE[0]:
            advance(chunk)
            if O.iter % 20000 < chunk:
                c = _controller()
                log('isotropic compression: stress %.3g Pa (goal %.3g), unbalanced %.3g' % (-sum(c.stress) / 3, spec.confining, c.currUnbalanced))
        start_shear(spec)
        meta.update(phase='shear', strain0=list(_controller().strain), **times())
        meta['rows'].append(sample(meta['n'], meta['strain0']))
        log('isotropic state at %.3g Pa: coordination %.2f, %d steps' % (spec.confining, meta['rows'][-1]['coordination'], O.iter))
        if workdir:
            checkpoint.save(workdir, meta)
    steps = max(1, int(round(spec.sample_strain / spec.strain_rate / O.dt)))
    next_ckpt = meta['rows'][-1]['axial'] + checkpoint_every
    while meta['rows'][-1]['axial'] < spec.axial_strain:
        advance(steps)
        meta['rows'].append(sample(meta['n'], meta['strain0']))
        meta.update(times())
        r = meta['rows'][-1]
        if workdir and r['axial'] >= next_ckpt:
            checkpoint.save(workdir, meta)
            next_ckpt += checkpoint_every
            log('axial strain %.3f / %.3f: sin(phi) %.3f, volumetric %.4f, coordination %.2f, wall %.0f s'
                % (r['axial'], spec.axial_strain, r['sin_phi'] or 0, r['volumetric'], r['coordination'], meta['wall_time']))
    record = dict(kind='triaxial', model=model, family=meta['spec'].get('family', 'linear'), spec=meta['spec'], n=meta['n'], dt=O.dt, steps=O.iter, inertial_number=spec.inertial_number(),
                  wall_time=meta['wall_time'], cpu_time=meta.get('cpu_time'), started=meta['started'],
                  finished=utc_now(), provenance=meta['provenance'],
                  rows=meta['rows'], **summary(meta['rows']))
    if workdir:
        checkpoint.write_record(workdir, record)
    log('finished: phi_peak %.2f deg, phi_cs %.2f deg, wall %.0f s' % (record.get('phi_peak_deg', float('nan')), record.get('phi_cs_deg', float('nan')), record['wall_time']))
    return record


def fluctuations(steps=3000, extra_strain=0.0, spin_every=10, window=51):
    """Step-scale fluctuations from the current (sheared) state, the signature of at-rest chatter:
    runs `steps` steps, the axial strain advanced by `extra_strain` over them (0: held where the
    controller's goal left it, i.e. at a vanishing strain rate), sampling the stress every step and the
    spins every `spin_every` steps. Returns the rms of sin(phi) about its moving mean over `window`
    steps (stress noise [-]), the mean step-to-step change of the spheres' angular velocities relative
    to their mean magnitude (spin jitter [-]: about 2 when spins flip sign at every step, as type A's
    torque makes a resting contact's do, much less than 1 when they evolve smoothly), and the wall time [s]."""
    import numpy as np
    if not (isinstance(steps, int) and steps >= 10):
        raise ValueError('steps must be an int >= 10, got %r' % (steps,))
    if not (isinstance(spin_every, int) and 1 <= spin_every < steps):
        raise ValueError('spin_every must be an int in [1, steps), got %r' % (spin_every,))
    if not (isinstance(window, int) and window >= 3 and window % 2 == 1 and window < steps):
        raise ValueError('window must be an odd int in [3, steps), got %r' % (window,))
    c = _controller()
    if c.stressMask != 3:
        raise ValueError('fluctuations: the scene must be in the shear phase (start_shear), controller stressMask is %d' % c.stressMask)
    c.goal = (c.goal[0], c.goal[1], c.strain[2] - extra_strain)
    spheres = [b for b in O.bodies if isinstance(b.shape, W.Sphere)]
    sin_phi, jitter, spin = [], [], []
    wall0 = time.time()
    for i in range(steps):
        if i % spin_every == 0:
            prev = np.array([b.state.angVel for b in spheres])
            O.step()
            now = np.array([b.state.angVel for b in spheres])
            mag = np.linalg.norm(now, axis=1).mean()
            if mag > 0:
                jitter.append(np.linalg.norm(now - prev, axis=1).mean() / mag)
            spin.append(mag)
        else:
            O.step()
        sin_phi.append(_stresses(c)[2])
    # noise at the step scale: the residual about a centred moving mean over `window` steps, which
    # follows the slower drift (the relaxation when the strain is held, the shear's trend)
    y = np.array(sin_phi)
    residual = y[window // 2:len(y) - window // 2] - np.convolve(y, np.ones(window) / window, mode='valid')
    return dict(steps=steps, extra_strain=extra_strain, window=window, sin_phi_mean=float(y.mean()), stress_noise=float(np.sqrt((residual ** 2).mean())),
                spin_jitter=float(np.mean(jitter)) if jitter else None, spin_mean=float(np.mean(spin)), wall_time=time.time() - wall0)
