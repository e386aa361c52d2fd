"""An error met inside a step, and the Hertz family's edge cases: the error leaves nothing behind (no
dead integrator, no engine, nothing saved); the Hertz family's scene after O.load and its cap on the
elastic force; the time-step check without a pass per change of O.dt; a non-finite test that no
cancellation or zero torque can slip through."""
import math
import os
import tempfile
import unittest

import yade
import yade.wrapper as W
from yade import utils

from yade_rolling.models import Params, functors, fuse_loops, material, stable_dt

O = yade.Omega()
G = 9.81
ENGINE_NAMES = ['ForceResetter', 'InsertionSortCollider', 'InteractionLoop', 'NewtonIntegrator']


def falling_pair(model='C', fused=False, family='linear'):
    """Two free spheres in contact (1e-5 m overlap, r = 5 mm) falling together under gravity: the
    contact forces are internal, so the pair's centre of mass falls at g whatever the contact law."""
    O.reset()
    p = Params(young=4e7, mu_s=0.8, mu_r=0.2, eta_r=0.3, family=family)
    mat = O.materials.append(material(p))
    r = p.radius
    O.bodies.append([utils.sphere((0, 0, 0), r, material=mat), utils.sphere((0, 0, 2 * r - 1e-5), r, material=mat)])
    ip2, law2 = functors(model, p)
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb()]),
                 W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom()], [ip2], [law2]),
                 W.NewtonIntegrator(damping=0, gravity=(0, 0, -G))]
    O.dt = 1e-6
    if fused:
        fuse_loops()
    return law2


def engine_names():
    return [type(e).__name__.replace('FusedInteractionLoop', 'InteractionLoop') for e in O.engines]


def mean_vz():
    return 0.5 * (O.bodies[0].state.vel[2] + O.bodies[1].state.vel[2])


class NothingLeftBehind(unittest.TestCase):
    """A step that met a non-finite force leaves the scene as it was: NewtonIntegrator alive, no raiser
    in O.engines, so a checkpoint taken after it resumes as a scene that moves."""

    def clean(self):
        self.assertEqual(engine_names(), ENGINE_NAMES)
        self.assertFalse(any(e.dead for e in O.engines))
        self.assertEqual(O.subStep, -1)

    def bad_step(self, run):
        O.run(5, True)
        it, t = O.iter, O.time
        O.interactions[0, 1].phys.kn = float('inf')
        if run:
            try:
                O.run(1, True)   # raises RuntimeError, unless YADE's wait() misses the worker's error (test_api)
            except RuntimeError as e:
                self.assertIn('not finite', str(e))
        else:
            with self.assertRaises(ValueError) as ctx:
                O.step()
            self.assertIn('not finite', str(ctx.exception))
        self.assertEqual((O.iter, O.time), (it, t), 'the bad step is not counted')
        self.clean()

    def falls_at_g(self, steps=200):
        v0, it = mean_vz(), O.iter
        O.run(steps, True)
        self.assertEqual(O.iter, it + steps)
        dv = mean_vz() - v0
        # the pair falls freely: dv = -g n dt to round-off (the old code: dv = 0, integrator dead)
        self.assertAlmostEqual(dv / (-G * steps * O.dt), 1.0, delta=1e-9)

    def test_saved_after_the_bad_step_resumes(self):
        for fused in (False, True):
            for run in (True, False):
                falling_pair('C', fused=fused)
                self.bad_step(run)
                f = os.path.join(tempfile.mkdtemp(), 'after_bad_step.yade.gz')
                O.save(f)
                O.load(f)
                self.clean()
                self.assertEqual(type(O.engines[2]).__name__, 'FusedInteractionLoop' if fused else 'InteractionLoop')
                self.falls_at_g()

    def test_engines_set_between_the_bad_step_and_the_next(self):
        for fused in (False, True):
            law2 = falling_pair('A', fused=fused)
            self.bad_step(run=False)
            # the user's new list applies at once (the step is over), with the same integrator object
            newton = O.engines[3]
            O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb()]),
                         W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom()], [W.Ip2_RollingMat_RollingMat_ConstantTorquePhys()], [law2]),
                         newton]
            self.assertIs(O.engines[3], newton)
            self.clean()
            self.falls_at_g()

    def test_loop_last_in_the_engines(self):
        # nothing after the loop to take the place of: raised before anything of the next step runs,
        # with the refusal of that order; nothing left behind in the engines
        falling_pair('C')
        O.run(5, True)                               # the contact made (and its time-step check added)
        O.engines = O.engines[3:] + O.engines[:3]   # NewtonIntegrator first, the loop last
        names = [type(e).__name__ for e in O.engines]
        O.interactions[0, 1].phys.kn = float('inf')
        O.step()                                     # the loop meets it; no engine after it in this step
        it = O.iter
        with self.assertRaises(ValueError) as ctx:
            O.step()
        self.assertIn('not finite', str(ctx.exception))
        self.assertIn('is the last engine; put NewtonIntegrator', str(ctx.exception))
        self.assertEqual(O.iter, it)
        self.assertEqual([type(e).__name__ for e in O.engines], names)
        self.assertFalse(any(e.dead for e in O.engines))
        self.assertEqual(O.subStep, -1)
        O.step()
        self.assertEqual(O.iter, it + 1)

    def test_every_class_under_both_loops(self):
        for model in ('A', 'B', 'C', 'D'):
            for fused in (False, True):
                falling_pair(model, fused=fused)
                self.bad_step(run=False)
                self.falls_at_g(50)


class HertzSceneAfterLoad(unittest.TestCase):
    """After O.load, law.hertz reads the loaded scene (not the one current while the law was loaded,
    freed since): its energy methods return the loaded contacts' energies."""

    def test_energy_methods_read_the_loaded_scene(self):
        law2 = falling_pair('C', family='hertz')
        O.bodies[1].state.vel = (1, 0, 0)    # the pair slides: Mindlin's isSliding (a saved attribute) is set
        law2.hertz.calcEnergy = True
        O.trackEnergy = True
        O.run(10, True)
        law = O.engines[2].lawDispatcher.functors[0]
        self.assertEqual(law.hertz.ratioSlidingContacts(), 1.0)
        energy = dict(O.energy.items())
        f = os.path.join(tempfile.mkdtemp(), 'hertz.yade.gz')
        O.save(f)
        O.load(f)
        law = O.engines[2].lawDispatcher.functors[0]
        # the loaded scene's one sliding contact (before the fix: the scene current while the law was
        # loaded, freed since, with no contact: 0/0)
        self.assertEqual(law.hertz.ratioSlidingContacts(), 1.0)
        self.assertEqual(dict(O.energy.items()), energy)
        # (normElastEnergy() needs one step: YADE does not save ScGeom.penetrationDepth, NaN until then)
        O.step()
        self.assertGreater(law.hertz.normElastEnergy(), 0)


class HertzCapOnTheElasticForce(unittest.TestCase):
    """With Mindlin's dashpot on (betan) the rolling cap follows the elastic normal force, as on the
    linear family and in the docs, not normalForce, which carries the viscous part."""

    def test_cap_is_mu_r_R_r_k_no_u_1p5(self):
        for model in ('A', 'C'):
            for calc_energy in (False, True):   # our own Hertz arithmetic, and Mindlin's go()
                O.reset()
                p = Params(young=4e7, poisson=0.3, mu_s=0.8, mu_r=0.2, eta_r=0.3, family='hertz')
                mat = O.materials.append(material(p))
                floor = O.bodies.append(utils.wall((0, 0, 0), axis=2, material=mat))
                s = O.bodies.append(utils.sphere((0, 0, p.radius - 1e-5), p.radius, material=mat))
                ip2, law2 = functors(model, p)
                ip2.hertz.betan = 0.5
                law2.hertz.calcEnergy = calc_energy
                O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()]),
                             W.InteractionLoop([W.Ig2_Wall_Sphere_ScGeom()], [ip2], [law2]), W.NewtonIntegrator(damping=0)]
                O.dt = 1e-7
                # approaching the wall and spinning fast: the dashpot adds to the normal force, and
                # the rolling torque sits at its cap (C's spring within a few steps)
                O.bodies[s].state.vel = (0, 0, -0.5)
                O.bodies[s].state.angVel = (300, 0, 0)
                for _ in range(3000):
                    O.step()
                    I = O.interactions[floor, s]
                    if I.isReal and (model == 'A' or I.phys.fullyMobilised):
                        break
                self.assertTrue(model == 'A' or I.phys.fullyMobilised)
                ph = I.phys
                elastic = ph.kno * I.geom.penetrationDepth ** 1.5
                damped = ph.normalForce.norm()
                self.assertGreater(abs(damped / elastic - 1), 0.05, 'the dashpot is on')
                torque = (ph.springTorque if model == 'C' else ph.rollingTorque).norm()
                cap = ph.rollingFriction * ph.rollingRadius * elastic
                self.assertAlmostEqual(torque / cap, 1.0, delta=1e-9, msg=(model, calc_energy))


class TimeStepCheckOnHertz(unittest.TestCase):
    """The Hertz family's type C checks O.dt as its timeStepCheck says."""

    def scene(self, mode, mu_r):
        O.reset()
        p = Params(young=4e7, mu_s=0.8, mu_r=mu_r, eta_r=0.3, family='hertz')
        mat = O.materials.append(material(p))
        O.bodies.append(utils.wall((0, 0, 0), axis=2, material=mat))
        O.bodies.append(utils.sphere((0, 0, p.radius - 2e-6), p.radius, material=mat))
        ip2, law2 = functors('C', p)
        ip2.timeStepCheck = mode
        O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()]),
                     W.InteractionLoop([W.Ig2_Wall_Sphere_ScGeom()], [ip2], [law2]), W.NewtonIntegrator(damping=0.3, gravity=(0, 0, -G))]
        O.dt = 1e-7
        O.bodies[1].state.angVel = (50, 0, 0)

    def check(self):
        return [c for c in O.engines[2].callbacks if isinstance(c, W.RollingTimeStepCheck)][0]

    def test_warns_and_raises_on_hertz(self):
        # mu_r = 10 (a typo for 0.1): k_r = 2.25 mu_r^2 R^2 k_n with the Hertz tangent k_n of this small overlap
        self.scene('warn', 10.0)
        O.run(150, True)
        c = self.check()
        self.assertGreaterEqual(c.passes, 2, 'a pass every 100 steps: k_r follows the Hertz stiffness')
        limit = c.worstStableStep
        self.assertTrue(10 * O.dt < limit < 1e-3, limit)
        # the scene's own stable_dt agrees with the C++ check: the same formula, on a k_r that has moved
        # with the overlap since the pass 49 steps ago (measured 1.2e-5 relative)
        self.assertAlmostEqual(stable_dt()['rolling_coupled'] / limit, 1.0, delta=1e-4)
        self.assertFalse(c.warned, (O.dt, limit))
        O.dt = 1.5 * limit
        O.step()
        self.assertTrue(c.warned)
        self.assertIn('stable step of type C contact #0+#1', c.message)
        self.scene('raise', 10.0)
        O.run(150, True)
        O.dt = 1.5 * self.check().worstStableStep
        it = O.iter
        with self.assertRaises(ValueError):
            O.step()
        self.assertEqual(O.iter, it)


class HoldNearTheCriticalSlope(unittest.TestCase):
    """On Hertz-Mindlin, type C just below arctan mu_r comes to rest; at eta_r = 0.3 it first slips
    by a large fraction of a millimetre (the rolling spring, 60 x softer there than on the linear contact, overshoots
    its cap while the load comes on). Measured (records/hold_threshold.json): it comes to rest at every
    eta_r 0.05 and 0.01 deg below; how far it slips first falls with eta_r, to the spring's own
    deflection (3.9 um on Hertz, 0.08 um linear) from eta_r = 1."""

    def test_rests_and_slips_as_measured(self):
        from yade_rolling.scenarios import hold_below_critical
        for family, eta, below, slip in (('hertz', 0.3, 0.05, (100, 170)), ('hertz', 0.7, 0.01, (10, 35)), ('hertz', 1.0, 0.01, (3, 5)),
                                         ('linear', 0.3, 0.05, (2.5, 4.5)), ('linear', 1.0, 0.01, (0.05, 0.12))):
            r = hold_below_critical(family, eta, below)
            self.assertTrue(r['at_rest'], r)
            # bounds around the measured slip (131, 21.1, 3.88, 3.48, 0.08 um): the property, and a change of it
            self.assertTrue(slip[0] < r['slip_um'] < slip[1], r)


class HertzRefusals(unittest.TestCase):
    """The refusals on Hertz-Mindlin: the normal dashpot is refused there, and the linear law's
    attributes the Hertz laws inherit are not exposed as if they did something."""

    def test_normal_dashpot_refused_on_hertz(self):
        falling_pair('C', family='hertz')
        O.materials[0].normalDamping = 0.3
        with self.assertRaises(ValueError) as ctx:
            O.step()
        for words in ('normalDamping', 'betan', '#0+#1'):
            self.assertIn(words, str(ctx.exception))
        self.assertEqual(O.iter, 0)

    def test_linear_attributes_refused_on_hertz(self):
        for model in ('A', 'B', 'C', 'D'):
            law2 = functors(model, Params(family='hertz'))[1]
            with self.assertRaises(ValueError) as ctx:
                law2.elasticEnergy()
            self.assertIn('hertz.normElastEnergy()', str(ctx.exception))
            for attr, instead in (('neverErase', 'hertz.neverErase'), ('traceEnergy', 'hertz.calcEnergy'), ('sphericalBodies', 'contact point')):
                with self.assertRaises(ValueError) as ctx:
                    setattr(law2, attr, True)
                self.assertIn(instead, str(ctx.exception))
                with self.assertRaises(ValueError):
                    getattr(law2, attr)
        # the linear family keeps them
        law2 = functors('C', Params())[1]
        law2.neverErase = True
        self.assertTrue(law2.neverErase)


class TimeStepCheckWithoutPasses(unittest.TestCase):
    """Under GlobalStiffnessTimeStepper, which changes O.dt at nearly every step, the time-step check
    answers from its bound and passes over the contacts only when O.dt is above it."""

    def test_dt_changing_at_every_step(self):
        O.reset()
        p = Params(young=1e7, mu_s=0.5, mu_r=0.2, eta_r=0.3)
        mat = O.materials.append(material(p))
        O.bodies.append(utils.wall((0, 0, 0), axis=2, material=mat))
        def resting(x, y, r):
            # at the overlap that carries its weight (k_n = E r against a wall): the contact stays
            m = p.density * 4 / 3.0 * math.pi * r ** 3
            return utils.sphere((x, y, r - m * G / (p.young * r)), r, material=mat)
        for i in range(40):
            O.bodies.append(resting(0.011 * (i % 8), 0.011 * (i // 8), p.radius))
        ip2, law2 = functors('C', p)
        O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()]),
                     W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Wall_Sphere_ScGeom()], [ip2], [law2]),
                     W.NewtonIntegrator(damping=0.3, gravity=(0, 0, -G))]
        O.dt = 1e-9
        O.step()
        O.step()   # the check is added after the first step's loop, and passes over the contacts once
        check = [c for c in O.engines[2].callbacks if isinstance(c, W.RollingTimeStepCheck)][0]
        self.assertEqual(check.passes, 1)
        limit = check.worstStableStep
        # O.dt changed at every step, as GlobalStiffnessTimeStepper(timeStepUpdateInterval=1) changes
        # it in a settling packing (it writes the same O.dt), always below the stable step
        for k in range(200):
            O.dt = limit * (0.3 + 0.2 * math.sin(k))
            O.step()
        self.assertEqual(check.checkedDt, O.dt)
        self.assertFalse(check.warned)
        self.assertEqual(check.passes, 1, 'below the bound: answered without a pass over the contacts')
        self.assertEqual(O.interactions.countReal(), 40)
        # above the bound: one pass, which finds the worst contact
        O.dt = 1.5 * limit
        O.step()
        self.assertEqual(check.passes, 2)
        self.assertTrue(check.warned)
        # a new contact whose stable step is below O.dt (a sphere 10 x smaller: a 10 x smaller step): a pass
        O.dt = 0.5 * limit
        O.step()
        self.assertFalse(check.warned)
        small = O.bodies.append(resting(0.5, 0.5, 0.0005))
        O.step()
        O.step()
        self.assertEqual(check.passes, 3, "the new contact's step is below O.dt: a pass")
        self.assertTrue(check.warned)
        self.assertEqual(tuple(check.worstContact), (0, small))


def small_pour(model='C', clumps=False):
    """A few spheres (and, with clumps, two-sphere clumps) falling into a box of walls, spinning: the
    scene the loop comparisons below continue under both loops."""
    import random
    O.reset()
    p = Params(young=1e7, mu_s=0.5, mu_r=0.2, eta_r=0.3)
    mat = O.materials.append(material(p))
    for ax, sense, pos in ((2, 1, 0.0), (0, 1, 0.0), (0, -1, 0.05), (1, 1, 0.0), (1, -1, 0.05)):
        O.bodies.append(utils.wall(pos, axis=ax, sense=sense, material=mat))
    rng = random.Random(3)
    for i in range(24):
        # neighbours overlapping by 5 um (r = 4 mm), the lowest layer on the floor
        c = (0.006 + 0.007995 * (i % 4), 0.006 + 0.007995 * ((i // 4) % 3), 0.003999 + 0.007995 * (i // 12))
        if clumps and i % 3 == 0:
            cid, _ = O.bodies.appendClumped([utils.sphere((c[0] - 0.001, c[1], c[2] - 0.001), 0.003, material=mat),
                                             utils.sphere((c[0] + 0.001, c[1], c[2] - 0.001), 0.003, material=mat)])
            O.bodies[cid].state.angVel = (rng.uniform(-2, 2), rng.uniform(-2, 2), 0)
        else:
            b = O.bodies.append(utils.sphere(c, 0.004, material=mat))
            O.bodies[b].state.angVel = (rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-20, 20))
    ip2, law2 = functors(model, p)
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()]),
                 W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Wall_Sphere_ScGeom()], [ip2], [law2]),
                 W.NewtonIntegrator(damping=0.2, gravity=(0, 0, -G))]
    O.dt = 1e-5


def scene_state():
    return ([tuple(b.state.pos) + tuple(b.state.vel) + tuple(b.state.angVel) for b in O.bodies if b is not None],
            sorted((I.id1, I.id2) + tuple(I.phys.normalForce) + tuple(getattr(I.phys, 'rollingTorque', (0, 0, 0)))
                   for I in O.interactions if I.isReal))


class FusedLoopAlignedWithInteractionLoop(unittest.TestCase):
    """What YADE's InteractionLoop does between steps and on odd input, the fused loop does the same,
    bit for bit with one thread."""

    def same(self, story, **kw):
        runs = []
        for fused in (False, True):
            small_pour(**kw)
            if fused:
                fuse_loops()
            O.run(3000, True)   # settled onto the floor and each other (the overlaps of the start pushed them apart)
            story()
            runs.append(scene_state())
        self.assertGreater(len(runs[0][1]), 4, 'contacts to compare')
        self.assertEqual(runs[1], runs[0])

    def test_erased_bodies(self):
        def story():
            O.run(1500, True)
            for i in (7, 12, 20):
                O.bodies.erase(i)
            O.run(500, True)
        self.same(story)

    def test_interaction_created_from_python(self):
        def story():
            O.run(1000, True)
            # the first and the last sphere, apart: utils.createInteraction makes the pair real through the
            # loop's functors (a contact at a distance, which the law then lets go)
            spheres = [b.id for b in O.bodies if isinstance(b.shape, W.Sphere)]
            self.assertFalse(O.interactions.has(spheres[0], spheres[-1]))
            utils.createInteraction(spheres[0], spheres[-1])
            self.assertTrue(O.interactions[spheres[0], spheres[-1]].isReal)
            O.run(500, True)
        self.same(story)

    def test_change_of_thread_count(self):
        def story():
            O.run(800, True)
            O.engines[2].ompThreads = 2
            O.run(400, True)
            O.engines[2].ompThreads = 1
            O.run(400, True)
        self.same(story)

    def test_refused_contact_that_reforms(self):
        def story():
            O.run(800, True)
            # the material made unusable: the next new contact is refused, and the step raises
            O.materials[0].young = 1e308
            for I in list(O.interactions):
                O.interactions.erase(I.id1, I.id2)
            with self.assertRaises(ValueError):
                O.step()
            # fixed by the user: the contacts form again from the materials, and the run goes on
            O.materials[0].young = 1e7
            O.run(600, True)
        self.same(story)

    def test_clumps(self):
        self.same(lambda: O.run(3000, True), clumps=True)


class NonFiniteTestHasNoBlindSpot(unittest.TestCase):
    """The non-finite test sees a huge finite force with no torque (an axis-aligned wall, no shear),
    components that cancel, and the force Mindlin's own go() applies."""

    def wall_contact(self, model, family, fused, calc_energy=False):
        O.reset()
        p = Params(young=4e7, mu_s=0.8, mu_r=1000.0, eta_r=0.3, family=family)
        mat = O.materials.append(material(p))
        floor = O.bodies.append(utils.wall((0, 0, 0), axis=2, material=mat))
        s = O.bodies.append(utils.sphere((0, 0, p.radius - 1e-5), p.radius, material=mat))
        ip2, law2 = functors(model, p)
        if family == 'hertz':
            law2.hertz.calcEnergy = calc_energy
        O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()]),
                     W.InteractionLoop([W.Ig2_Wall_Sphere_ScGeom()], [ip2], [law2]), W.NewtonIntegrator(damping=0)]
        if fused:
            fuse_loops()
        O.dt = 1e-7
        O.step()
        return floor, s

    def assertCaught(self):
        state = [tuple(b.state.pos) + tuple(b.state.vel) + tuple(b.state.angVel) for b in O.bodies]
        with self.assertRaises(ValueError) as ctx:
            O.step()
        self.assertIn('not finite', str(ctx.exception))
        self.assertEqual([tuple(b.state.pos) + tuple(b.state.vel) + tuple(b.state.angVel) for b in O.bodies], state)

    def test_huge_normal_force_with_zero_torque(self):
        # k_n = 1e200 N/m: F = 1e195 N along the normal through the centre, no torque at all
        for fused in (False, True):
            floor, s = self.wall_contact('C', 'linear', fused)
            O.interactions[floor, s].phys.kn = 1e200
            self.assertCaught()

    def test_torque_components_that_cancel(self):
        # type A at its cap mu_r R_r f_n = 5e194 N m about (1, -1, 0)/sqrt 2: components +a, -a, 0
        for fused in (False, True):
            floor, s = self.wall_contact('A', 'linear', fused)
            O.bodies[s].state.angVel = (10, -10, 0)
            O.interactions[floor, s].phys.kn = 1e200
            self.assertCaught()

    def test_force_applied_by_mindlins_go(self):
        for calc_energy in (False, True):
            floor, s = self.wall_contact('C', 'hertz', False, calc_energy=calc_energy)
            O.interactions[floor, s].phys.kno = 1e200
            self.assertCaught()


if __name__ == '__main__':
    unittest.main()
