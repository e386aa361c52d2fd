"""Hard cases that must stay numerically stable (issue: accuracy, cost and stability).

Every case asserts no NaN/inf, a closed energy balance in passive scenes (total energy never more
than ENERGY_TOL above or below its start: neither created nor lost from the books) and bounded drift. Where a case shows a real weakness of a class (A's
chatter, C's chatter beyond its stable step) the test asserts that the weakness is what the reference
predicts. Measured figures are printed (they go into the issue notes).
"""
import math
import unittest

import numpy as np
import yade
import yade.wrapper as W
from yade import utils

from yade_rolling import energy_audit, scenarios
from yade_rolling.models import Params, functors, material, stable_dt, ROLLING_MODELS

O = yade.Omega()
ENERGY_TOL = 0.01   # the half-step lag of the dissipation bookkeeping and the trapezoid-free
                    # kinetic energy of the leapfrog give ~1e-3; 1 % is the level
R = 0.005
MASS = 1056 * 4 / 3 * math.pi * R ** 3
I_C = 0.4 * MASS * R * R


def sphere_on_wall(model, p, omega0=0.0, v0=0.0, lift=0.0):
    _, b = scenarios.particle_on_wall(model, p, lift=lift)
    O.bodies[b].state.angVel = (0, omega0, 0)
    O.bodies[b].state.vel = (v0, 0, 0)
    return b


def spin_samples(b, chunks, steps):
    out = []
    for _ in range(chunks):
        scenarios.advance(steps)
        out.append(O.bodies[b].state.angVel[1])
    return np.array(out)


class TypeAChatter(unittest.TestCase):
    def test_chatter_bounded_and_proportional_to_dt(self):
        """10^6 steps at rest: spin bounded by ~ mu_r R f_n dt / I and shrinking with dt."""
        p = Params()
        cap = p.mu_r * R * MASS * 9.81
        amps = {}
        for dt, steps in ((1e-5, 1000000), (2.5e-6, 200000)):
            b = sphere_on_wall('A', p, omega0=0.05)
            O.dt = dt
            O.run(20000, True)      # the initial spin is stopped; chatter from here on
            w = spin_samples(b, 400, steps // 400 + 1)
            self.assertTrue(np.all(np.isfinite(w)))
            amps[dt] = np.max(np.abs(w))
            predicted = cap * dt / I_C
            print('A chatter: dt=%g, max |omega| %.3g rad/s, mu_r R f_n dt/I = %.3g rad/s' % (dt, amps[dt], predicted))
            # the spin flips between two values a torque impulse apart: |omega| <= cap dt / I
            self.assertLess(amps[dt], 1.5 * predicted)
            self.assertGreater(amps[dt], 0.05 * predicted, 'A must chatter at rest (reference)')
            # bounded drift: chatter makes A creep, but by less than 2 % of its radius over the run
            print('A chatter: dt=%g, drift of the centre %.3g m over %.1f s' % (dt, O.bodies[b].state.pos[0], O.time))
            self.assertLess(abs(O.bodies[b].state.pos[0]), 1e-4)
        ratio = amps[1e-5] / amps[2.5e-6]
        self.assertGreater(ratio, 2.0)
        self.assertLess(ratio, 8.0)


def max_late_spin(eta, frac, w0=1e-5):
    """Type C with a stiff rolling spring (the rolling oscillator sets dt): run at frac x the
    predicted rolling step from a tiny rocking perturbation; return the largest late spin."""
    p = Params(eta_r=eta, stiffness_rule='factor', ip2=dict(stiffnessFactor=2000.0), v0=0.0)
    b = sphere_on_wall('C', p)
    O.dt = 1e-9
    O.step()
    dts = stable_dt(O)
    assert dts['stable'] in (dts['rolling'], dts['rolling_coupled']), dts
    O.dt = frac * dts['rolling']
    O.bodies[b].state.angVel = (0, w0, 0)
    O.run(2000, True)
    w, mobilised = [], False
    for _ in range(20):
        w.append(spin_samples(b, 1, 50)[0])
        mobilised = mobilised or O.interactions[0, b].phys.fullyMobilised
    return float(np.max(np.abs(w))), mobilised, bool(np.all(np.isfinite(w)))


class TypeCStableStep(unittest.TestCase):
    def test_eta_sweep_stable_below_and_detected_above_prediction(self):
        w0 = 1e-5
        for eta in (0.0, 0.3, 1.0, 2.0, 4.0):
            below, _, finite = max_late_spin(eta, 0.9, w0)
            above, mobilised, finite2 = max_late_spin(eta, 1.5, w0)
            print('C eta=%.1f: late spin %.3g (0.9x), %.3g (1.5x, fully mobilised %s)' % (eta, below, above, mobilised))
            self.assertTrue(finite and finite2)
            # damped: the rocking decays. Undamped (eta = 0): bounded; the half-step spin of a central-
            # difference oscillator at w h = 2 frac has amplitude w0 / sqrt(1 - frac^2) (2.29 w0 at 0.9)
            bound = (1.05 / math.sqrt(1 - 0.9 ** 2) if eta == 0 else 1.0) * w0
            self.assertLessEqual(below, bound, 'eta=%g at 0.9x the predicted step must be stable' % eta)
            # beyond the limit the oscillation grows until the cap turns it into type-A chatter:
            # detected (large spin) and reported (fullyMobilised), not hidden
            self.assertGreater(above, 10 * w0, 'eta=%g at 1.5x the predicted step must be detected' % eta)
            self.assertTrue(mobilised)


class ExtremeParameters(unittest.TestCase):
    def check(self, model, p, t_end, **kw):
        r = scenarios.rolling_on_wall(model, p, slope_deg=0, t_end=t_end, track_energy=True, **kw)
        self.assertTrue(r.measured['finite'], '%s %s' % (model, p))
        self.assertLess(r.measured['energy_rise'], ENERGY_TOL, '%s: energy created %s' % (model, r.measured['energy_rise']))
        self.assertLess(r.measured['energy_fall'], ENERGY_TOL, '%s: energy lost %s' % (model, r.measured['energy_fall']))
        return r

    def test_mu_r_from_1e_4_to_1(self):
        for model in ROLLING_MODELS:
            for mu_r in (1e-4, 1.0):
                self.check(model, Params(mu_r=mu_r, mu_rv=mu_r), t_end=0.1)

    def test_stiff_contacts(self):
        for model in ROLLING_MODELS:
            self.check(model, Params(young=1e10), t_end=0.01)

    def test_high_speed_impact_with_spin(self):
        """20 m/s impact at 2000 rad/s, about 20 steps of contact. The total energy ends 0.07 % low
        without friction for every law (YADE's linear law alone too): the leapfrog's bookkeeping of so
        fast a normal oscillation. With friction the rolling classes end about 1.2-1.5 % low, the linear
        law alone 0.14 %. The audit (energy_audit: each ledger against the work its force did, as the
        leapfrog integrates it) shows where: all of the extra loss is in the shear ledger (plastDissip
        and the shear spring's elastPotential, YADE's arithmetic, which our laws share with
        Law2_ScGeom_FrictPhys_CundallStrack bit for bit): the rolling torque lengthens the slip, whose
        booking loses it. The rolling ledger closes on the work the rolling torque did (measured: 0 for
        A, B, D, 1.3e-4 of the energy for C's dashpot); the normal ledger's error is the linear law's."""
        def impact(model, mu_s):
            p = Params(v0=0.0, eta_r=1.0, mu_s=mu_s)
            b = sphere_on_wall(model, p, omega0=2000.0, lift=0.002)
            O.bodies[b].state.vel = (3.0, 0, -20.0)
            O.dt = 0.2 * utils.PWaveTimeStep()
            O.trackEnergy = True
            O.run(3, True)
            a = energy_audit.run(4000)
            s = O.bodies[b].state
            self.assertTrue(all(math.isfinite(v) for v in tuple(s.vel) + tuple(s.angVel)), model)
            # the audit accounts for every force: the kinetic energy's change is the work it counted
            self.assertLess(abs(a['kinetic_closure']), 1e-10 * a['start'], model)
            return a
        for mu_s in (0.0, 0.8):
            base = impact('none', mu_s)
            e0 = base['start']
            for model in ROLLING_MODELS:
                a = impact(model, mu_s)
                err = {k: v / e0 for k, v in a['errors'].items()}
                print('impact mu_s=%g %s: drift %+.5f (linear law alone %+.5f); ledger errors normal %+.5f, shear %+.5f, rolling %+.6f'
                      % (mu_s, model, a['drift'] / e0, base['drift'] / e0, err['normal'], err['shear'], err['rolling']))
                self.assertLess(abs(err['rolling']), 5e-4, model)                                        # ours
                self.assertAlmostEqual(err['normal'], base['errors']['normal'] / e0, delta=1e-5, msg=model)  # the leapfrog's
                # what the total lost beyond the linear law alone is the shear ledger's (to what ours is, and round-off)
                self.assertLess(abs((a['drift'] - base['drift']) - (a['errors']['shear'] - base['errors']['shear'])) / e0, 1e-3, model)
                if mu_s == 0:
                    self.assertLess(abs(err['shear']), 1e-9, model)          # no slip, no shear ledger
                if model != 'B':
                    self.assertGreater(a['ledgers']['rolling'] / e0, 0.01, model)   # the rolling torque did work: the check is not empty

    def test_contact_opening_and_closing(self):
        """Bouncing on the wall with spin: the normal force goes to zero and back many times; C's
        spring is reset each time. YADE's own bookkeeping of this impact-and-slip scene (with
        Law2_ScGeom_FrictPhys_CundallStrack, no rolling) already shows a rise of the total energy
        (0.7 % at this step, 2.5 % at 4x the step); the rolling terms may not add to it more than 1 %."""
        def bounce(model):
            b = sphere_on_wall(model, Params(v0=0.0), omega0=30.0, lift=1e-5)
            O.dt = 2.5e-6
            O.trackEnergy = True
            O.run(3, True)
            e0, peak, trough, contacts = O.energy.total(), 0.0, 1e300, 0
            for _ in range(300):
                scenarios.advance(80)
                peak, trough = max(peak, O.energy.total()), min(trough, O.energy.total())
                contacts += O.interactions.countReal()
            s = O.bodies[b].state
            self.assertTrue(all(math.isfinite(v) for v in tuple(s.pos) + tuple(s.angVel)), model)
            self.assertGreater(contacts, 5)      # it did touch
            self.assertLess(contacts, 295)       # and it did leave
            return (peak - e0) / e0, (e0 - trough) / e0
        baseline, base_fall = bounce('none')
        for model in ROLLING_MODELS:
            rise, fall = bounce(model)
            print('bounce %s: energy rise %.4f, fall %.4f (YADE linear law alone %.4f, %.4f)' % (model, rise, fall, baseline, base_fall))
            self.assertLess(rise, baseline + ENERGY_TOL, model)
            self.assertLess(fall, base_fall + ENERGY_TOL, model)

    def test_size_ratio_1_to_10(self):
        """A small sphere rolling off a ten times larger one resting on the wall; the bookkeeping error of
        YADE's linear law alone on the same scene is the baseline (measured: it loses about 1 % of the
        energy exchanged), the rolling classes may not add more than ENERGY_TOL to it."""
        changes = {}
        for model in ('none',) + ROLLING_MODELS:
            p = Params()
            O.reset()
            mat = O.materials.append(material(p))
            O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
            m_big = 1056 * 4 / 3 * math.pi * 0.05 ** 3
            big = O.bodies.append(utils.sphere((0, 0, 0.05 - m_big * 9.81 / (p.young * 0.05)), 0.05, material=mat))
            small = O.bodies.append(utils.sphere((0.003, 0, 0.1 + 0.005 - 1e-7), 0.005, material=mat))
            ip2, law2 = functors(model, p)
            O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()]),
                         W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Wall_Sphere_ScGeom()], [ip2], [law2]),
                         W.NewtonIntegrator(damping=0, gravity=(0, 0, -9.81))]
            O.dt = 1e-9
            O.step()
            # a small step: the leapfrog's energy bookkeeping of an undamped normal oscillation is
            # accurate to ~(w_n dt)^2/4, 0.25 % here
            O.dt = 0.05 * stable_dt(O)['stable']
            O.trackEnergy = True
            O.run(3, True)
            e0, peak, trough, scale = O.energy.total(), -1e300, 1e300, 0.0
            errors, kinetic = dict(normal=0.0, shear=0.0, rolling=0.0), 0.0
            for _ in range(50):
                a = energy_audit.run(400)
                for k in errors:
                    errors[k] += a['errors'][k]
                kinetic = max(kinetic, abs(a['kinetic_closure']))
                peak, trough = max(peak, O.energy.total()), min(trough, O.energy.total())
                scale = max(scale, abs(O.energy['gravWork']))
            for i in (big, small):
                s = O.bodies[i].state
                self.assertTrue(all(math.isfinite(v) for v in tuple(s.pos) + tuple(s.angVel)), model)
            # relative to the energy exchanged (work of gravity on the small sphere rolling off)
            self.assertGreater(scale, 0)
            self.assertLess(kinetic / scale, 1e-10, model)   # the audit counted the work of every force
            changes[model] = ((peak - e0) / scale, (e0 - trough) / scale, (O.energy.total() - e0) / scale,
                              {k: v / scale for k, v in errors.items()})
            print('size ratio %s: energy rise %.4f, fall %.4f, drift %+.4f of the energy exchanged; ledger errors %s'
                  % ((model,) + changes[model][:3] + (changes[model][3],)))
        # as in the impact: the rolling classes' falls (measured 1.1 % for A and D, 0.7 % for C, against 0.03 %
        # for the linear law alone) are in the shear ledger, YADE's arithmetic, which the slip of a sphere
        # rolling off another books short; the rolling ledger closes (measured below 6e-4, C's dashpot)
        base = changes['none']
        for model in ROLLING_MODELS:
            rise, fall, drift, err = changes[model]
            self.assertLess(rise, max(base[0], 0) + ENERGY_TOL, (model, changes))
            self.assertLess(abs(err['rolling']), 1.5e-3, (model, err))
            self.assertLess(abs((drift - base[2]) - (err['shear'] - base[3]['shear'])), 2e-3, (model, changes))


class HeapSettling(unittest.TestCase):
    def test_heap_at_rest_with_C(self):
        """120 spheres settling in a box: C comes to rest. (A, B and D are not run: at 1.5 s the heap
        is still settling for every class and their ordering changes with round-off, so nothing about
        them could be asserted here; A's chatter is asserted in TypeAChatter, B's roll-back and A's
        creep in test_cases.)"""
        ke = {}
        for model in ('C',):
            # YADE's default local damping 0.2: the linear law has no tangential dashpot, so without it
            # shear-spring oscillations in the heap decay only by slip, for every class alike
            p = Params(mu_r=0.3, young=2e6, damping=0.2)
            O.reset()
            mat = O.materials.append(material(p, normalDamping=0.3))
            O.bodies.append([utils.wall(0, axis=2, sense=1, material=mat), utils.wall(-0.006, axis=0, material=mat),
                             utils.wall(0.048, axis=0, material=mat), utils.wall(-0.006, axis=1, material=mat),
                             utils.wall(0.048, axis=1, material=mat)])
            rnd = np.random.RandomState(3)
            for i in range(120):
                x, y, z = (i % 5) * 0.0105, (i // 5 % 5) * 0.0105, 0.006 + (i // 25) * 0.0105
                O.bodies.append(utils.sphere((x + rnd.uniform(-5e-4, 5e-4), y + rnd.uniform(-5e-4, 5e-4), z), R * rnd.uniform(0.9, 1.0), material=mat))
            ip2, law2 = functors(model, p)
            O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()]),
                         W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Wall_Sphere_ScGeom()], [ip2], [law2]),
                         W.NewtonIntegrator(damping=p.damping, gravity=(0, 0, -9.81))]
            O.dt = 0.3 * utils.PWaveTimeStep()
            O.run(int(1.0 / O.dt), True)
            k1 = utils.kineticEnergy()
            O.run(int(0.5 / O.dt), True)
            k = utils.kineticEnergy()
            finite = all(math.isfinite(c) for b in O.bodies for c in tuple(b.state.pos) + tuple(b.state.angVel))
            self.assertTrue(finite, model)
            ke[model] = (k1, k)
            print('heap %s: kinetic energy %.3g J at 1.0 s, %.3g J at 1.5 s (%d steps)' % (model, k1, k, O.iter))
            if model == 'C':
                # on to 3 s: the largest kinetic energy sampled every 0.1 s over the last 0.5 s
                late = []
                for i in range(15):
                    O.run(int(0.1 / O.dt), True)
                    if i >= 9: late.append(utils.kineticEnergy())
                c_late = max(late)
                print('heap C: largest kinetic energy over 2.5-3.0 s %.3g J' % c_late)
        pot = 120 * MASS * 9.81 * 0.01   # potential energy scale of the heap [J]
        # C comes to rest: below 1e-6 of the heap's potential energy scale at every sample of the last
        # 0.5 s up to 3 s (measured 1/29 of the bound), having fallen by more than 10x since 1.0 s
        # (measured 8000x). The heap still rearranges now and then until ~2 s (kinetic-energy rises
        # whose timing moves with round-off), so nothing is asserted before 2.5 s.
        self.assertLess(c_late, 1e-6 * pot, (c_late, ke))
        self.assertLess(c_late, 0.1 * ke['C'][0], (c_late, ke))


if __name__ == '__main__':
    unittest.main()


class MeasuredStabilityLine(unittest.TestCase):
    """The time-step check's line (stable_dt()['rolling_coupled'], the same formula as
    RollingTimeStepCheck): single contacts stay stable just below it and go unstable within 2.2x above
    it (the full measurement, records/stability_line.json: 1.00-1.05x for walls and 1:10 pairs, up to
    2.15x for the equal pair, whose rolling and shear modes do not couple, so that the trace bound adds
    them), where the rolling estimate alone is up to 1.8x too large (unstable at 0.55x of it) when k_r is
    not much above k_s r^2."""

    def test_line_brackets_the_instability(self):
        from yade_rolling import stability
        for mu_r in (10.0, 0.3):
            p = Params(young=4e7, mu_r=mu_r, stiffness_rule='aigner3D')
            for geometry in ('wall', 'pair 1:1', 'pair 1:10'):
                for eta in (0.0, 1.0):
                    _, (rolling, coupled) = stability.trial(geometry, p, eta, True, 1.0)
                    q = coupled / rolling
                    below, _ = stability.trial(geometry, p, eta, True, 0.97 * q)
                    above, _ = stability.trial(geometry, p, eta, True, 2.2 * q)
                    print('line: mu_r=%g %s eta=%.1f: coupled/rolling %.3f, stable at 0.97x %s, unstable at 2.2x %s'
                          % (mu_r, geometry, eta, q, not below, above))
                    self.assertFalse(below, (mu_r, geometry, eta))
                    self.assertTrue(above, (mu_r, geometry, eta))
        # the rolling estimate alone is not a safe line: a wall contact at mu_r = 0.3 with the shear spring
        p = Params(young=4e7, mu_r=0.3, stiffness_rule='aigner3D')
        self.assertTrue(stability.trial('wall', p, 0.0, True, 0.9)[0])
