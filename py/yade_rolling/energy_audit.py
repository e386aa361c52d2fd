"""Where a scene's energy balance is lost: each contact ledger checked against the work its forces do.

YADE's energy tracker sums ledgers that the laws keep: the linear law's `elastPotential` (normal and
shear springs) and `plastDissip` (Coulomb slip), our `rollElastic`/`rollDissip` (rolling spring and its
dissipation), NewtonIntegrator's `kinetic` and `gravWork`. When the total drifts, the sum does not say
which ledger drifted. This audit does: step by step, it measures the work each part of every contact's
force does on the two bodies, as the leapfrog integrates it (the force of the step times the mean of
the velocities before and after it, which is what changes the kinetic energy, to round-off), and
compares it with what the matching ledger recorded:

    normal:  work of F_n                                  + change of sum 1/2 F_n^2/k_n              = error normal
    shear:   work of F_s (through the contact point)      + change of sum 1/2 F_s^2/k_s + plastDissip = error shear
    rolling: work of the rolling torques (D: each its own) + change of rollElastic + rollDissip       = error rolling

A ledger whose error is zero books exactly the work its force did; the total energy's drift is the sum
of the errors and of gravity's (`closure`, round-off of the kinetic energy against the work of every
force: `kinetic_closure`). Used by
tests/yade/test_stability.py to show in which ledger the impact's and the size ratio's losses lie
(docs/models.md, "Energy").
"""
import yade

from .models import kinetic_energy


def _mindlin(O):
    """The scene's Law2_ScGeom_MindlinPhys_Mindlin: YADE's own, or the one a Hertz-Mindlin law of ours
    holds (`hertz`); None on the linear family."""
    for e in O.engines:
        if isinstance(e, yade.wrapper.InteractionLoop):
            for f in e.lawDispatcher.functors:
                if isinstance(f, yade.wrapper.Law2_ScGeom_MindlinPhys_Mindlin):
                    return f
                if hasattr(type(f), 'hertz'):
                    return f.hertz
    return None


def _springs(O, mindlin):
    """(normal, shear) ledgers [J]: on the linear family the real contacts' 1/2 F^2/k (what
    elastPotential holds) and plastDissip; on Hertz-Mindlin its own energy terms (calcEnergy)."""
    if mindlin is not None:
        return mindlin.normElastEnergy(), mindlin.shearEnergy + mindlin.frictionDissipation
    en = es = 0.0
    for I in O.interactions:
        if I.isReal:
            en += 0.5 * I.phys.normalForce.squaredNorm() / I.phys.kn
            es += 0.5 * I.phys.shearForce.squaredNorm() / I.phys.ks if I.phys.ks > 0 else 0.0
    return en, es + dict(O.energy.items()).get('plastDissip', 0.0)


def _kinetic(O):
    return sum(kinetic_energy(b.state) for b in O.bodies if b.dynamic)


def run(steps):
    """Run `steps` steps of the current scene (O.trackEnergy on, no NewtonIntegrator damping, spheres and
    fixed walls or facets), auditing every contact. Returns a dict: `work` [J] done on the bodies by the
    normal, shear and rolling parts and by gravity, the `ledgers`' changes [J], their `errors` [J], the
    `drift` of O.energy.total() [J] from its `start`, `closure` and `kinetic_closure` (see the module)."""
    O = yade.Omega()
    ledger = lambda name: dict(O.energy.items()).get(name, 0.0)   # noqa: E731
    newton = [e for e in O.engines if isinstance(e, yade.wrapper.NewtonIntegrator)][0]
    g = yade.Vector3(newton.gravity)
    work = dict(normal=0.0, shear=0.0, rolling=0.0, gravity=0.0)
    mindlin = _mindlin(O)
    # the total: O.energy's, with Mindlin's own terms (they are not in O.energy)
    total = lambda: O.energy.total() + (sum(_springs(O, mindlin)) if mindlin is not None else 0.0)   # noqa: E731
    en0, es0 = _springs(O, mindlin)
    roll0, total0, ke0 = ledger('rollElastic') + ledger('rollDissip'), total(), _kinetic(O)
    dyn = [b for b in O.bodies if b.dynamic]
    # the arms the laws take the shear force's moments with: CundallStrack's sphericalBodies (r - u/2)n,
    # otherwise, and always on Mindlin (applyForceAtContactPoint), the contact point's
    spherical = mindlin is None and any(f.sphericalBodies for e in O.engines if isinstance(e, yade.wrapper.InteractionLoop)
                                        for f in e.lawDispatcher.functors)
    for _ in range(steps):
        before = {b.id: (yade.Vector3(b.state.vel), yade.Vector3(b.state.angVel)) for b in dyn}
        O.step()
        dt = O.dt
        # mean velocities over the step (zero for fixed bodies), and the centres the step's forces acted at
        vm, wm, x = {}, {}, {}
        for b in O.bodies:
            v0, w0 = before.get(b.id, (b.state.vel, b.state.angVel))
            vm[b.id], wm[b.id] = 0.5 * (v0 + b.state.vel), 0.5 * (w0 + b.state.angVel)
            x[b.id] = b.state.pos - b.state.vel * dt if b.dynamic else b.state.pos
            if b.dynamic:
                work['gravity'] += b.state.mass * g.dot(vm[b.id]) * dt
        for I in O.interactions:
            if not I.isReal:
                continue
            ph, geom, a, b = I.phys, I.geom, I.id1, I.id2
            fn, fs = ph.normalForce, ph.shearForce                   # on body 2 (body 1: the opposite)
            work['normal'] += fn.dot(vm[b] - vm[a]) * dt
            if spherical:
                r1, r2 = (getattr(O.bodies[i].shape, 'radius', 0.0) for i in (a, b))   # (a wall does not turn)
                arm1, arm2 = (r1 - 0.5 * geom.penetrationDepth) * geom.normal, -(r2 - 0.5 * geom.penetrationDepth) * geom.normal
            else:
                arm1, arm2 = geom.contactPoint - x[a], geom.contactPoint - x[b]
            # the shear force: its work on both centres and its moments about them
            work['shear'] += (fs.dot(vm[b] - vm[a]) + arm2.cross(fs).dot(wm[b]) - arm1.cross(fs).dot(wm[a])) * dt
            m1 = getattr(ph, 'rollingTorque', None)
            if m1 is not None:
                m2 = ph.torque2 if hasattr(ph, 'torque2') else -m1   # type D: each body its own torque
                work['rolling'] += (m1.dot(wm[a]) + m2.dot(wm[b])) * dt
    en1, es1 = _springs(O, mindlin)
    ledgers = dict(normal=en1 - en0, shear=es1 - es0, rolling=ledger('rollElastic') + ledger('rollDissip') - roll0)
    errors = {k: work[k] + ledgers[k] for k in ledgers}
    drift = total() - total0
    return dict(work=work, ledgers=ledgers, errors=errors, drift=drift, start=total0,
                closure=drift - sum(errors.values()), kinetic_closure=(_kinetic(O) - ke0) - sum(work.values()))
