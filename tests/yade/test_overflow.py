"""Parameters that overflow or make a contact unstable are named, not a silent NaN:
derived quantities checked at contact creation, O.dt against the type C contacts' measured stable
step ('warn', 'raise', 'off'), and a non-finite force caught with the scene left at its last good step."""
import math
import unittest

import yade
import yade.wrapper as W
from yade import utils

from yade_rolling.models import Params, ROLLING_MODELS, functors, material, stable_dt

O = yade.Omega()


def sphere_on_floor(model, mode=None, spin=200.0, **over):
    """The issue's sphere (r = 5 mm, rho = 1056, E = 4e7, mu_s = 0.8) resting on a box floor under
    gravity, spun about x; dt 1e-6 s. Returns (floor id, sphere id, Ip2)."""
    O.reset()
    p = Params(**dict(dict(young=4e7, mu_s=0.8, mu_r=0.2, eta_r=0.3), **over))
    mat = O.materials.append(material(p))
    floor = O.bodies.append(utils.box((0, 0, -0.01), (0.1, 0.1, 0.01), fixed=True, material=mat))
    m = p.density * 4 / 3.0 * math.pi * p.radius ** 3
    overlap = max(m * 9.81 / (p.young * p.radius), 1e-9)   # (a contact even when E is huge)
    s = O.bodies.append(utils.sphere((0, 0, p.radius - overlap), p.radius, material=mat))
    ip2, law2 = functors(model, p)
    if mode is not None:
        ip2.timeStepCheck = mode
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Box_Aabb()]),
                 W.InteractionLoop([W.Ig2_Box_Sphere_ScGeom()], [ip2], [law2]),
                 W.NewtonIntegrator(damping=0, gravity=(0, 0, -9.81))]
    O.dt = 1e-6
    O.bodies[s].state.angVel = (spin, 0, 0)
    return floor, s, ip2


def state_of(ids):
    return [tuple(O.bodies[i].state.pos) + tuple(O.bodies[i].state.vel) + tuple(O.bodies[i].state.angVel)
            + tuple(O.bodies[i].state.ori) for i in ids]


def all_finite(ids):
    return all(math.isfinite(v) for s in state_of(ids) for v in s)


def the_check():
    cbs = [c for c in O.engines[2].callbacks if isinstance(c, W.RollingTimeStepCheck)]
    return cbs[0] if cbs else None


class DerivedQuantities(unittest.TestCase):
    """1. Checked once per new contact: the contact is put aside and O.step() names the quantity."""

    def test_mu_r_1e300(self):
        # rejected by the material, with its range: at 1e300, types A and D apply the cap mu_r R_r f_n
        # = 1e296 N m, finite, whose spin overflows NewtonIntegrator's rotation (|omega|^2): NaN in the
        # orientation, which no check of the law's torque sees (measured before the range existed)
        with self.assertRaises(ValueError) as ctx:
            material(Params(mu_r=1e300))
        self.assertIn('rollingFriction', str(ctx.exception))
        self.assertIn('[0.000000, 1000.000000]', str(ctx.exception))
        material(Params(mu_r=1e3))   # the bound itself is accepted

    def test_largest_mu_r_each_class(self):
        # mu_r = 1000 and mu_rv = 1e300 with a spin of 200 rad/s. C: dt above its stable step (warned);
        # B: its torque mu_rv R_r f_n |V| overflows at once, caught as non-finite (the bad step undone)
        for model in ROLLING_MODELS:
            floor, s, _ = sphere_on_floor(model, mu_r=1e3, mu_rv=1e300)
            raised = None
            for _ in range(20):
                before, it = state_of([s]), O.iter
                try:
                    O.step()
                except ValueError as e:
                    raised = str(e)
                    break
            if model == 'B':
                self.assertIn('not finite', raised)
                self.assertIn('contact #0+#1', raised)
                self.assertEqual(state_of([s]), before)
                self.assertEqual(O.iter, it)   # the bad step not counted: the O.step() that met it raised
            else:
                self.assertIsNone(raised, model)
            if model == 'C':
                # k_r = 2.25 k_n mu_r^2 R_r^2 at mu_r = 1000: O.dt = 1e-6 s is far above its stable step, warned
                check = the_check()
                self.assertTrue(check.warned)
                self.assertIn('stable step of type C contact #0+#1', check.message)
                self.assertLess(check.worstStableStep, 1e-7)
            self.assertTrue(all_finite([s]), model)

    def test_young_that_overflows_k_n(self):
        # k_n = 2 k_a k_b / (k_a + k_b) with k = E r: 2 k_a k_b overflows for E = 1e308
        for model in ROLLING_MODELS:
            sphere_on_floor(model, young=1e308)
            with self.assertRaises(ValueError) as ctx:
                O.step()
                O.step()
            self.assertIn('the derived k_n', str(ctx.exception))
            self.assertIn('young', str(ctx.exception))


class TimeStepAgainstTheStableStep(unittest.TestCase):
    """2. O.dt against the type C contacts' stable step, at contact creation and when O.dt changes."""

    def limit(self):
        O.dt = 1e-12
        O.step()
        return stable_dt(O)['rolling_coupled']

    def test_warn_above_not_below(self):
        # mu_r = 10 (a typo for 0.1): k_r = 100x, the stable step 10x smaller (2.59e-6 s here)
        for frac, expect in ((0.8, False), (1.5, True)):
            floor, s, _ = sphere_on_floor('C', mu_r=10.0)
            lim = self.limit()
            O.dt = frac * lim
            O.run(20, True)
            check = the_check()
            self.assertIsNotNone(check, 'the Ip2 adds its check to the loop')
            self.assertEqual(check.warned, expect, (frac, check.message))
            self.assertAlmostEqual(check.worstStableStep / lim, 1.0, delta=1e-12)   # C++ and stable_dt agree
            if expect:
                for words in ('contact #0+#1', 'O.dt', 'timeStepCheck', 'stable step'):
                    self.assertIn(words, check.message)
            self.assertTrue(all_finite([s]))

    def test_raise_before_anything_moves(self):
        floor, s, _ = sphere_on_floor('C', mode='raise', mu_r=10.0)
        lim = self.limit()
        O.step()            # the check is added to the loop, and passes at dt = 1e-12 s
        self.assertIsNotNone(the_check())
        before, it = state_of([s]), O.iter
        O.dt = 1.5 * lim    # checked at the start of the next step's loop, before any force
        with self.assertRaises(ValueError) as ctx:
            O.step()
        self.assertIn('stable step of type C contact #0+#1', str(ctx.exception))
        self.assertEqual(state_of([s]), before)
        self.assertEqual(O.iter, it)
        # raised again until fixed; then it runs on
        with self.assertRaises(ValueError):
            O.step()
        O.dt = 0.5 * lim
        O.step()
        O.step()
        self.assertGreater(O.iter, it)

    def test_off(self):
        floor, s, _ = sphere_on_floor('C', mode='off', mu_r=10.0)
        O.dt = 1.5 * self.limit()
        O.run(20, True)
        self.assertIsNone(the_check(), "'off' adds nothing to the loop")

    def test_dt_raised_mid_run(self):
        floor, s, _ = sphere_on_floor('C', mu_r=10.0)
        lim = self.limit()
        O.dt = 0.5 * lim
        O.run(50, True)
        self.assertFalse(the_check().warned)
        O.dt = 3 * lim      # by hand; GlobalStiffnessTimeStepper writes the same O.dt
        O.run(5, True)
        check = the_check()
        self.assertTrue(check.warned)
        self.assertEqual(check.checkedDt, O.dt)
        O.dt = 0.5 * lim    # a passing check re-arms the warning
        O.run(5, True)
        self.assertFalse(check.warned)

    def test_bad_mode_named(self):
        with self.assertRaises(ValueError) as ctx:
            W.Ip2_RollingMat_RollingMat_EpsdPhys(timeStepCheck='sometimes')
        self.assertIn("'warn', 'raise', 'off'", str(ctx.exception))
        ip2 = W.Ip2_RollingMat_RollingMat_EpsdPhys(timeStepCheck='raise')
        with self.assertRaises(ValueError):
            ip2.timeStepCheck = 'never'
        self.assertEqual(ip2.timeStepCheck, 'raise')


class NonFiniteForce(unittest.TestCase):
    """3. A law producing a non-finite force or torque raises from the step that produced it, naming the
    contact, and the bodies, O.iter and O.time are those of the last good step."""

    def provoke(self, model, attr):
        floor, s, _ = sphere_on_floor(model, mu_r=0.2, spin=5.0)
        O.run(10, True)
        good, it, t = state_of([s]), O.iter, O.time
        I = O.interactions[floor, s]
        setattr(I.phys, attr, float('inf'))   # whatever the cause: here a stiffness set from Python
        with self.assertRaises(ValueError) as ctx:
            O.step()                          # the bad step: met in the loop, raised before NewtonIntegrator
        msg = str(ctx.exception)
        for words in ('contact #0+#1', 'not finite', 'last good step', 'k_n'):
            self.assertIn(words, msg)
        self.assertEqual(state_of([s]), good)
        self.assertEqual((O.iter, O.time), (it, t))
        self.assertTrue(all_finite([s]))
        self.assertTrue(O.engines[-1].dead is False, 'NewtonIntegrator never switched off')
        self.assertEqual([type(e).__name__ for e in O.engines], ['ForceResetter', 'InsertionSortCollider', 'InteractionLoop', 'NewtonIntegrator'])
        self.assertEqual(O.subStep, -1)
        return s, good

    def test_each_class(self):
        for model in ROLLING_MODELS:
            self.provoke(model, 'kn')

    def test_rolling_stiffness(self):
        self.provoke('C', 'kr')

    def test_continue_after_the_fix(self):
        # the contact is made anew from the materials: the next steps are finite and move on
        s, good = self.provoke('C', 'kn')
        O.run(20, True)
        self.assertTrue(all_finite([s]))
        self.assertNotEqual(state_of([s]), good)


if __name__ == '__main__':
    unittest.main()
