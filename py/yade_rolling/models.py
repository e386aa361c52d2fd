"""The four rolling-resistance classes as YADE functor pairs, the material, and the stable time step.

Every scenario and test builds its functors through `functors()`, so one place knows which Ip2/Law2
pair is which class.
"""
import math
from dataclasses import dataclass, field, asdict

import yade.wrapper as W

from .analytic import G

def _paired(ip2name, label):
    """(Ip2, its Law2, label): the pairing is the C++ Ip2's own (lawClass), not a second list here."""
    return ip2name, getattr(W, ip2name)().lawClass, label


MODELS = {
    'A': _paired('Ip2_RollingMat_RollingMat_ConstantTorquePhys', 'A: directional constant torque'),
    'B': _paired('Ip2_RollingMat_RollingMat_ViscousRollingPhys', 'B: viscous'),
    'C': _paired('Ip2_RollingMat_RollingMat_EpsdPhys', 'C: elastic-plastic spring-dashpot (EPSD)'),
    'D': _paired('Ip2_RollingMat_RollingMat_ParticleTorquePhys', 'D: contact-independent (reconstructed)'),
    # YADE's own laws, for cost and behaviour comparisons
    'none': ('Ip2_FrictMat_FrictMat_FrictPhys', 'Law2_ScGeom_FrictPhys_CundallStrack',
             'no rolling resistance (Law2_ScGeom_FrictPhys_CundallStrack)'),
}
ROLLING_MODELS = ('A', 'B', 'C', 'D')

# The same classes on Hertz-Mindlin contacts (the contact family is a choice of its own: Params.family),
# with YADE's Hertz-Mindlin law alone as the anchor
HERTZ_MODELS = {
    'A': _paired('Ip2_RollingMat_RollingMat_ConstantTorqueMindlinPhys', 'A on Hertz-Mindlin'),
    'B': _paired('Ip2_RollingMat_RollingMat_ViscousRollingMindlinPhys', 'B on Hertz-Mindlin'),
    'C': _paired('Ip2_RollingMat_RollingMat_EpsdMindlinPhys', 'C on Hertz-Mindlin'),
    'D': _paired('Ip2_RollingMat_RollingMat_ParticleTorqueMindlinPhys', 'D on Hertz-Mindlin'),
    'none': ('Ip2_FrictMat_FrictMat_MindlinPhys', 'Law2_ScGeom_MindlinPhys_Mindlin', 'no rolling resistance (Law2_ScGeom_MindlinPhys_Mindlin)'),
    # YADE's built-in rolling resistance, the report's anchor: an elastic-plastic spring without dashpot
    'moment': ('Ip2_FrictMat_FrictMat_MindlinPhys', 'Law2_ScGeom_MindlinPhys_Mindlin',
               "YADE's includeMoment (Law2_ScGeom_MindlinPhys_Mindlin)"),
}
FAMILIES = {'linear': MODELS, 'hertz': HERTZ_MODELS}


@dataclass
class Params:
    """Physical and numerical parameters of a scenario (reference defaults, SI units)."""
    radius: float = 0.005          # [m]
    density: float = 1056.0        # [kg/m^3]
    young: float = 1e7             # [Pa]; contact stiffness k_n = E r against a wall
    poisson: float = 0.3           # k_s/k_n ratio as in YADE's FrictMat [-]
    mu_s: float = 0.8              # sliding friction coefficient [-]
    mu_r: float = 0.2              # rolling friction coefficient [-]
    mu_rv: float = None            # viscous rolling coefficient [s/m]; None: numerically mu_r
    eta_r: float = 0.3             # rolling damping ratio [-]
    f: float = 0.0                 # dashpot factor at full mobilisation [-]
    v0: float = 1.0                # initial velocity [m/s]
    damping: float = 0.0           # NewtonIntegrator numerical damping [-]
    dim: str = '3D'                # '3D' spheres or '2D' discs (spheres confined to the x-z plane)
    dt: float = None               # time step [s]; None: safety * stable step
    safety: float = 0.1            # fraction of the stable step used when dt is None
    stiffness_rule: str = 'auto'   # type C rule, see Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessRule
    family: str = 'linear'         # contact law: 'linear' (CundallStrack) or 'hertz' (Hertz-Mindlin; poisson is then Poisson's ratio)
    twisting: bool = False         # optional twisting resistance
    mu_tw: float = 0.0             # twisting coefficient [-]
    limiter: bool = False          # type A one-step limiter
    law2: dict = field(default_factory=dict)  # extra Law2 attributes
    ip2: dict = field(default_factory=dict)   # extra Ip2 attributes

    def as_dict(self):
        return asdict(self)

    @property
    def viscous(self):
        return self.mu_r if self.mu_rv is None else self.mu_rv


def material(p, **over):
    """A RollingMat (or FrictMat for the 'none' model) with the parameters of `p`."""
    kw = dict(young=p.young, poisson=p.poisson, frictionAngle=math.atan(p.mu_s), density=p.density,
              rollingFriction=p.mu_r, viscousRollingFriction=p.viscous, rollingDamping=p.eta_r,
              plasticDamping=p.f, twistingFriction=p.mu_tw)
    kw.update(over)
    return W.RollingMat(**kw)


def functors(model, p):
    """(Ip2, Law2) instances of `model` ('A', 'B', 'C', 'D' or 'none') on the
    contact family `p.family` ('linear' or 'hertz') for parameters `p`."""
    table = FAMILIES.get(p.family)
    if table is None:
        raise ValueError("Params.family must be one of %s, got %r" % (', '.join(FAMILIES), p.family))
    if model not in table:
        raise ValueError("model must be one of %s for the %s family, got %r" % (', '.join(table), p.family, model))
    ip2name, law2name, _ = table[model]
    ip2kw, law2kw = dict(p.ip2), dict(p.law2)
    if model in ROLLING_MODELS:
        ip2kw.setdefault('twisting', p.twisting)
    if model == 'C':
        ip2kw.setdefault('twoD', p.dim == '2D')
        ip2kw.setdefault('stiffnessRule', p.stiffness_rule)
    if model == 'A':
        law2kw.setdefault('limitToStep', p.limiter)
    if model == 'moment':
        # cap maxBendPl f_n with maxBendPl = eta (r1+r2)/2: eta = mu_r gives type C's cap mu_r R_r f_n
        # on walls and equal pairs; krot constant (its spring does not follow the Hertz stiffness)
        ip2kw.setdefault('eta', p.mu_r)
        ip2kw.setdefault('krot', moment_krot(p))
        law2kw.setdefault('includeMoment', True)
    return getattr(W, ip2name)(**ip2kw), getattr(W, law2name)(**law2kw)


def particle_mass_inertia(p):
    """Mass and centroidal inertia: a solid sphere, or a disc of thickness 2r (2D)."""
    r = p.radius
    if p.dim == '3D':
        m = p.density * 4.0 / 3.0 * math.pi * r ** 3
        return m, 0.4 * m * r * r
    if p.dim == '2D':
        m = p.density * math.pi * r * r * (2 * r)
        return m, 0.5 * m * r * r
    raise ValueError("Params.dim must be '2D' or '3D', got %r" % (p.dim,))


def hertz_wall_overlap(p, weight):
    """Overlap [m] at which a sphere of radius p.radius carries `weight` [N] on a wall with Hertz's
    f_n = k_no u^1.5, k_no = 4/3 E* sqrt(R*) (Ip2_FrictMat_FrictMat_MindlinPhys; against a wall it takes
    the sphere's radius for both sides: R* = r/2, E* = E/(2(1-nu^2)))."""
    return (weight / hertz_k_no(p)) ** (2.0 / 3.0)


def hertz_k_no(p):
    e_star = p.young / (2 * (1 - p.poisson ** 2))
    return 4.0 / 3.0 * e_star * math.sqrt(p.radius / 2)


def moment_krot(p):
    """The constant k_r [N m/rad] given to YADE's includeMoment anchor: type C's 'auto' rule (3 k_n mu_r^2 r^2
    in 2D, 2.25 k_n mu_r^2 r^2 in 3D) with the Hertz tangent k_n = 3/2 k_no sqrt(u) of the scenarios'
    particle at rest on a flat wall, so that its spring is C's at rest in Cases 1 and 2."""
    m, _ = particle_mass_inertia(p)
    kn = 1.5 * hertz_k_no(p) * math.sqrt(hertz_wall_overlap(p, m * G))
    return W.Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessRuleFactor('ai2D' if p.dim == '2D' else 'aigner3D') * kn * p.mu_r ** 2 * p.radius ** 2


def label(model, family='linear'):
    return FAMILIES[family][model][2]


def stable_dt(O=None):
    """Stable time steps of the current scene [s], from its real interactions.

    Returns a dict:
    - 'rolling': min over contacts with a rolling spring of (2/w)(sqrt(1+eta^2)-eta) for the rolling
      oscillator about the particles' CENTRES, w = sqrt(k_r/I_c), I_c the centroidal inertias in
      series, and eta = C_r/(2 sqrt(I_c k_r)) the dashpot's damping ratio for that mode. When k_r
      dominates k_s r^2 (stiff rolling springs, the case where rolling limits dt at all) the particle
      turns about its centre, not about the contact point, so this is the limit that holds; it is
      smaller than the reference's contact-point estimate, which is returned too:
    - 'rolling_contact_point': the same with I_r (series of I + m r^2) and eta_r, the reference's
      formula (2/w_r)(sqrt(1+eta_r^2)-eta_r), w_r = sqrt(k_r/I_r);
    - 'rolling_coupled': the limit the Ip2's time-step check uses (read from RollingTimeStepCheck, the
      one implementation): the rolling spring with the shear spring's coupling, w^2 = k_r sum(1/I_c) +
      k_s sum(1/m + r^2/I_c) (the trace of M^-1 K of the contact's tangential oscillator, an upper
      bound of its largest eigenvalue), damping rate C_r sum(1/I_c), eta = rate/(2w), limit
      (2/w)(sqrt(1+eta^2)-eta). Measured single contacts become unstable within 0-3 % above it
      (docs/models.md, "Time step"); 'rolling' misses the coupling, which matters
      when k_r is not much larger than k_s r^2 (small mu_r);
    - 'normal': min of 2/w_n, w_n = sqrt(k_n/m_eff);
    - 'pwave': YADE's utils.PWaveTimeStep();
    - 'stable': the smallest of 'rolling', 'rolling_coupled', 'normal' and 'pwave'.
    Under yade.mpy, once the scene is split, every value is the whole scene's (the smallest over the
    ranks, on every rank): call it on every rank.
    """
    import yade
    from yade import utils
    O = O or yade.Omega()
    inf = float('inf')
    dt_roll, dt_roll_cp, dt_norm, dt_coupled = inf, inf, inf, inf
    for I in O.interactions:
        if not I.isReal:
            continue
        ph = I.phys
        b1, b2 = O.bodies[I.id1], O.bodies[I.id2]
        dyn = [b for b in (b1, b2) if b.dynamic]
        kr = getattr(ph, 'kr', 0.0)
        Ir = getattr(ph, 'rollingInertia', 0.0)
        if kr > 0 and Ir > 0 and dyn:
            inv = sum(1.0 / max(b.state.inertia) for b in dyn if isinstance(b.shape, W.Sphere))
            if inv > 0:
                Ic = 1.0 / inv
                eta_c = getattr(ph, 'dampingCoefficient', 0.0) / (2 * math.sqrt(Ic * kr))
                dt_roll = min(dt_roll, rolling_stable_dt(kr, Ic, eta_c))
            dt_roll_cp = min(dt_roll_cp, rolling_stable_dt(kr, Ir, getattr(ph, 'rollingDamping', 0.0)))
            dt_coupled = min(dt_coupled, coupled_stable_dt(I))
        if dyn and ph.kn > 0:
            masses = [b.state.mass for b in dyn]
            meff = masses[0] if len(masses) == 1 else masses[0] * masses[1] / (masses[0] + masses[1])
            dt_norm = min(dt_norm, 2.0 / math.sqrt(ph.kn / meff))
    try:
        pw = utils.PWaveTimeStep()
    except Exception:
        pw = inf
    out = dict(rolling=dt_roll, rolling_contact_point=dt_roll_cp, rolling_coupled=dt_coupled, normal=dt_norm, pwave=pw)
    out = _whole_scene_min(out)
    out['stable'] = min(out['rolling'], out['rolling_coupled'], out['normal'], out['pwave'])
    return out


def _whole_scene_min(values):
    """Under yade.mpy (a split scene), each rank holds only its subdomain's contacts: the smallest of
    every rank's values, on every rank (a collective: every rank must call it, as every rank runs the
    script). Unchanged in a serial run; yade.mpy is not imported here (importing it starts MPI)."""
    mp = _split_mpy()
    if mp is None:
        return values
    return {k: mp.comm.allreduce(v, op=mp.MPI.MIN) for k, v in values.items()}


# the energy terms the contact laws add (ours, and the linear law's that our linear laws compute): the laws' own list
CONTACT_ENERGIES = W.Law2_ScGeom_RollingPhys_Rolling.energyKeys()


def merged_energy(O=None):
    """The whole scene's contact energy terms [J] (CONTACT_ENERGIES, those present) and its kinetic
    energy, each contact and body counted once. Serially: O.energy's and the bodies'. Under yade.mpy,
    once the scene is split, a contact that two workers compute (its bodies owned by both) is booked by
    the laws on one of them only, so that the ranks' terms add up to the whole scene's: this sums them
    over the ranks, and the kinetic energy over the bodies each rank owns (a collective: call it on every
    rank). Mindlin's own terms (hertz.normElastEnergy() and the like) are not merged."""
    import yade
    O = O or yade.Omega()
    energy = dict(O.energy.items())
    out = {k: energy.get(k, 0.0) for k in CONTACT_ENERGIES}
    mp = _split_mpy()
    mine = (lambda b: b.subdomain == mp.rank) if mp else (lambda b: True)
    out['kinetic'] = sum(kinetic_energy(b.state) for b in O.bodies if b and b.dynamic and not b.isClumpMember and mine(b))
    if mp:
        out = {k: mp.comm.allreduce(v, op=mp.MPI.SUM) for k, v in out.items()}
    return out


def kinetic_energy(state):
    """Kinetic energy of one body [J], translation and rotation (the spin taken in the principal axes)."""
    w = state.ori.conjugate() * state.angVel
    return 0.5 * state.mass * state.vel.squaredNorm() + 0.5 * sum(state.inertia[i] * w[i] ** 2 for i in range(3))


def _split_mpy():
    """yade.mpy's module when the current scene is split over its ranks, else None (yade.mpy is not
    imported here: importing it starts MPI)."""
    import sys
    mp = sys.modules.get('yade.mpy')
    # (O.splitted is a Python attribute of mpy's own Omega object; a new yade.Omega() has none)
    if mp is None or mp.comm is None or not (mp.numThreads or 1) > 1 or not getattr(getattr(mp, 'O', None), 'splitted', False):
        return None
    return mp


def coupled_stable_dt(I):
    """Stable step of one type C contact with the shear spring's coupling [s] (see stable_dt): the C++
    time-step check's own formula (RollingTimeStepCheck.contactStableStep), in the current scene."""
    return W.RollingTimeStepCheck.contactStableStep(I)


def rolling_stable_dt(kr, Ir, eta):
    """(2/w_r)(sqrt(1+eta^2)-eta), w_r = sqrt(kr/Ir): explicit limit of the rolling oscillator [s]; the
    laws' formula (RollingTimeStepCheck.stableTimeStep), which refuses negative or non-finite values."""
    return W.RollingTimeStepCheck.stableTimeStep(kr, Ir, eta)


def geometry_functors():
    """The Ig2 functors whose contacts the yade-rolling laws accept: the C++ list, which the
    functors themselves check each new contact against (Ip2_RollingMat_RollingMat_RollingPhys.geometryFunctors)."""
    return list(W.Ip2_RollingMat_RollingMat_RollingPhys().geometryFunctors)


def run_steps(steps, O=None):
    """Run `steps` steps as one O.run and wait for its end, looking every 0.2 ms (O.run(n, True) looks
    every 40 ms, which would dominate short chunks). The chunk is one run: FusedInteractionLoop's
    contact arrays write their contacts' objects at its end, where O.step() would have them written at
    every step. An error of a step is raised as YADE raises those of a run (RuntimeError, O.wait())."""
    import time
    import yade
    O = O or yade.Omega()
    O.run(steps)
    while O.running:
        time.sleep(2e-4)
    O.wait()


def fuse_loops(O=None, arrays=False):
    """Replace every InteractionLoop of O.engines by a FusedInteractionLoop with the same functors,
    callbacks and thread count (the same trajectory, at a lower cost per contact; docs/performance.md),
    with its contactArrays mode if `arrays`. Returns the new engines. A loop that is already fused is
    kept."""
    import yade
    O = O or yade.Omega()
    engines, fused = list(O.engines), []
    for i, e in enumerate(engines):
        if type(e) is W.InteractionLoop:
            f = W.FusedInteractionLoop(list(e.geomDispatcher.functors), list(e.physDispatcher.functors), list(e.lawDispatcher.functors))
            f.callbacks, f.ompThreads, f.loopOnSortedInteractions, f.label = list(e.callbacks), e.ompThreads, e.loopOnSortedInteractions, e.label
            f.dead, f.contactArrays = e.dead, arrays
            engines[i] = f
            fused.append(f)
    O.engines = engines
    return fused


def compact_contacts(shuffle_seed=-1):
    """Reallocate every real contact's geometry and phys in the current scene, copies made in the
    order of O.interactions (the order the loops visit) before any is swapped in, as O.save then
    O.load would leave them (FusedInteractionLoop.compactContacts, which works whichever loop the scene
    uses). Contacts made and broken over a long run leave these objects scattered over the heap, and
    the step then waits on memory (docs/performance.md). The trajectory does not change (tested).
    Caveat: a Python reference to an old I.geom or I.phys, held across the call, keeps the old object,
    which no longer follows the contact; read I.phys anew. shuffle_seed >= 0: copies in a shuffled
    order instead (a scattered heap, to measure what scatter costs). Returns the number of contacts moved."""
    # copies made in C++: objects made from Python would be released by the loop without the GIL
    return W.FusedInteractionLoop().compactContacts(shuffleSeed=shuffle_seed)


def check_engines(O=None):
    """Raise ValueError before the run if an InteractionLoop
    - lists one of the base classes Ip2_RollingMat_RollingMat_RollingPhys / Law2_ScGeom_RollingPhys_Rolling;
    - has a rolling Ip2 whose phys no Law2 of the same class handles (the phys would reach no law, or
      one without rolling resistance);
    - pairs a yade-rolling law with an Ig2 functor whose geometry it cannot use.
    The same mistakes met during the run are raised from O.step()/O.run() at the step after they are
    met (the functors put the contact aside and schedule RollingInputError); this finds them before
    any step, by the functors' own rules (Ip2_RollingMat_RollingMat_RollingPhys.checkEngines)."""
    import yade
    O = O or yade.Omega()
    W.Ip2_RollingMat_RollingMat_RollingPhys.checkEngines(list(O.engines))
