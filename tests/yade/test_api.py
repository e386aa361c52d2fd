"""Classes, parameter checks, save/load, threads, twisting, energy and the stable time step."""
import math
import os
import subprocess
import sys
import tempfile
import unittest

import yade
import yade.wrapper as W
from yade import utils

from yade_rolling import scenarios
from yade_rolling.models import Params, functors, material, rolling_stable_dt, stable_dt, ROLLING_MODELS

O = yade.Omega()
HERE = os.path.dirname(os.path.abspath(__file__))


class Classes(unittest.TestCase):
    def test_every_class_registered_with_docstring(self):
        for name in ('RollingMat', 'ConstantTorquePhys', 'ViscousRollingPhys', 'EpsdPhys', 'ParticleTorquePhys',
                     'Ip2_RollingMat_RollingMat_EpsdPhys', 'Law2_ScGeom_EpsdPhys_Epsd',
                     'Law2_ScGeom_ConstantTorquePhys_ConstantTorque', 'Law2_ScGeom_ViscousRollingPhys_ViscousRolling',
                     'Law2_ScGeom_ParticleTorquePhys_ParticleTorque'):
            cls = getattr(W, name)
            self.assertGreater(len(cls.__doc__ or ''), 40, name)
        # phys classes derive from RotStiffFrictPhys, so GlobalStiffnessTimeStepper sees kr
        self.assertIsInstance(W.EpsdPhys(), W.RotStiffFrictPhys)


class BadInput(unittest.TestCase):
    def assertRaisesNaming(self, exc, words, fn, *a, **kw):
        with self.assertRaises(exc) as ctx:
            fn(*a, **kw)
        for w in words:
            self.assertIn(w, str(ctx.exception))

    def test_material_ranges(self):
        for attr, bad in (('rollingFriction', -0.1), ('viscousRollingFriction', -1), ('rollingDamping', -0.3),
                          ('plasticDamping', 1.5), ('plasticDamping', -0.1), ('rollingFriction', float('nan')),
                          ('rollingDamping', float('inf')), ('twistingFriction', -1)):
            self.assertRaisesNaming(ValueError, [attr, 'range'], W.RollingMat, **{attr: bad})
            m = W.RollingMat()
            self.assertRaisesNaming(ValueError, [attr], setattr, m, attr, bad)

    def test_functor_options(self):
        self.assertRaisesNaming(ValueError, ['stiffnessRule', 'aigner3D'], W.Ip2_RollingMat_RollingMat_EpsdPhys, stiffnessRule='bogus')
        self.assertRaisesNaming(ValueError, ['rollingStiffness'], W.Ip2_RollingMat_RollingMat_EpsdPhys, stiffnessRule='given')
        self.assertRaisesNaming(ValueError, ['rollingSpeed'], W.Law2_ScGeom_ViscousRollingPhys_ViscousRolling, rollingSpeed='fast')
        self.assertRaisesNaming(ValueError, ['omegaThreshold'], W.Law2_ScGeom_EpsdPhys_Epsd, omegaThreshold=-1)
        self.assertRaisesNaming(ValueError, ['stiffnessFactor'], W.Ip2_RollingMat_RollingMat_EpsdPhys, stiffnessFactor=float('nan'))

    def bad_scene(self, ig2, ip2, law2):
        O.reset()
        mat = O.materials.append(W.RollingMat(rollingFriction=0.2))
        O.bodies.append([utils.sphere((0, 0, 0), 1, material=mat), utils.sphere((0, 0, 1.9), 1, material=mat)])
        O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb()]), W.InteractionLoop([ig2], [ip2], [law2]),
                     W.NewtonIntegrator(gravity=(0, 0, -10))]
        O.dt = 1e-6
        return [e.__class__.__name__ for e in O.engines]

    def assertRaisedInRun(self, words, *functors):
        """The mistake is met inside InteractionLoop's OpenMP region; it must come out of O.step() as
        a ValueError and out of O.run() as YADE's RuntimeError, leave the engines as they were and
        put no force (let alone NaN) on the bodies."""
        engines = self.bad_scene(*functors)

        def steps(n):
            for _ in range(n):
                O.step()
        # met in step 0 and raised from it, before NewtonIntegrator: the step is not counted
        self.assertRaisesNaming(ValueError, words, steps, 2)
        self.assertEqual(O.iter, 0)
        self.assertEqual([e.__class__.__name__ for e in O.engines], engines)
        self.assertRaisesNaming(ValueError, words, steps, 3)     # continuing: still wrong, raised again
        self.bad_scene(*functors)
        try:
            O.run(10, True)
            raised = None
        except RuntimeError as e:
            raised = e
        if raised is None:
            # YADE's wait() returns without looking at the worker's error when the worker has already
            # stopped the first time it looks (an error in a run's first steps while other processes load
            # the machine: measured 4 runs in 6 with two sandpile jobs beside it); the error then comes
            # from the next O.run(..., True), and the run did stop at it. That run needs three steps: the
            # contact put aside is reset (1), made again and put aside again (2), the error raised (3)
            self.assertLess(O.iter, 3)
            with self.assertRaises(RuntimeError) as ctx:
                O.run(5, True)
            raised = ctx.exception
        for w in words:
            self.assertIn(w, str(raised))
        self.assertLess(O.iter, 6)
        self.assertEqual([e.__class__.__name__ for e in O.engines], engines)
        for b in O.bodies:
            self.assertTrue(all(math.isfinite(x) for x in tuple(b.state.pos) + tuple(b.state.vel)))
            self.assertEqual(tuple(O.forces.f(b.id)), (0, 0, 0))

    def test_geometry_the_law_cannot_use(self):
        # L6Geom (Ig2_Sphere_Sphere_L6Geom) is not an ScGeom: check_engines raises before the run ...
        from yade_rolling.models import check_engines
        self.bad_scene(W.Ig2_Sphere_Sphere_L6Geom(), W.Ip2_RollingMat_RollingMat_EpsdPhys(), W.Law2_ScGeom_EpsdPhys_Epsd())
        self.assertRaisesNaming(ValueError, ['Ig2_Sphere_Sphere_L6Geom', 'Law2_ScGeom_EpsdPhys_Epsd'], check_engines, O)
        self.bad_scene(W.Ig2_Sphere_Sphere_ScGeom(), W.Ip2_RollingMat_RollingMat_EpsdPhys(), W.Law2_ScGeom_EpsdPhys_Epsd())
        check_engines(O)
        # ... and a script that runs it anyway gets the error from O.step() / O.run()
        self.assertRaisedInRun(['L6Geom', 'ScGeom'], W.Ig2_Sphere_Sphere_L6Geom(), W.Ip2_RollingMat_RollingMat_EpsdPhys(),
                               W.Law2_ScGeom_EpsdPhys_Epsd())

    def test_base_classes_are_refused(self):
        from yade_rolling.models import check_engines
        for ip2, law2, word in ((W.Ip2_RollingMat_RollingMat_RollingPhys(), W.Law2_ScGeom_EpsdPhys_Epsd(), 'Ip2_RollingMat_RollingMat_RollingPhys'),
                                (W.Ip2_RollingMat_RollingMat_EpsdPhys(), W.Law2_ScGeom_RollingPhys_Rolling(), 'Law2_ScGeom_RollingPhys_Rolling')):
            self.bad_scene(W.Ig2_Sphere_Sphere_ScGeom(), ip2, law2)
            self.assertRaisesNaming(ValueError, [word, 'base class'], check_engines, O)
            self.assertRaisedInRun([word, 'base class'], W.Ig2_Sphere_Sphere_ScGeom(), ip2, law2)

    def test_rolling_stable_dt_validates(self):
        self.assertRaisesNaming(ValueError, ['kr'], rolling_stable_dt, -1.0, 1.0, 0.0)
        self.assertRaisesNaming(ValueError, ['eta'], rolling_stable_dt, 1.0, 1.0, float('nan'))


def _engines_on_wall(model, p):
    """Engines of the small scenes on a wall (spheres and one wall), no damping, Δt = 2e-6 s."""
    ip2, law2 = functors(model, p)
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()]),
                 W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Wall_Sphere_ScGeom()], [ip2], [law2]),
                 W.NewtonIntegrator(damping=0, gravity=(0, 0, -9.81))]
    O.dt = 2e-6


def _two_sphere_pile(model, n=6):
    """A small column of spheres with off-centre contacts so that stored torques are non-trivial."""
    p = Params(mu_r=0.3, eta_r=0.3)
    O.reset()
    mat = O.materials.append(material(p))
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    # a column in static equilibrium (overlaps carry the weight above), slightly off-axis and spun
    # so that rolling and tangential histories build up
    w = 1056 * 4 / 3 * math.pi * 0.005 ** 3 * 9.81
    z = 0.005 - n * w / (1e7 * 0.005)
    for i in range(n):
        if i:
            z += 0.01 - (n - i) * w / (1e7 * 0.005)
        b = O.bodies.append(utils.sphere((2e-6 * math.sin(i), 1.5e-6 * math.cos(2 * i), z), 0.005, material=mat))
        O.bodies[b].state.angVel = (0.3 * math.cos(i), 0.2 * math.sin(3 * i), 0.05)
    _engines_on_wall(model, p)



def _pyramid(model, family='linear'):
    """Four spheres at rest as a tetrahedron on a wall: every sphere has three or four contacts, so
    that the order in which YADE sums per-thread forces matters (with at most two terms per body, as
    in a column, any order gives the same bits). `family`: the contact law (Params.family)."""
    p = Params(mu_r=0.3, eta_r=0.3, family=family)
    O.reset()
    mat = O.materials.append(material(p))
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    r, d = 0.005, 0.00999      # centre distance slightly below 2r: the spheres touch
    base = [(d / math.sqrt(3) * math.cos(a), d / math.sqrt(3) * math.sin(a), r - 1e-6) for a in (0, 2 * math.pi / 3, 4 * math.pi / 3)]
    for i, c in enumerate(base + [(0, 0, r - 1e-6 + d * math.sqrt(2 / 3))]):
        b = O.bodies.append(utils.sphere(c, r, material=mat))
        O.bodies[b].state.angVel = (0.3 * math.cos(i), 0.2 * math.sin(3 * i), 0.05)
    _engines_on_wall(model, p)

class SaveLoadAndThreads(unittest.TestCase):
    def test_save_load_resumes_same_trajectory(self):
        for model in ROLLING_MODELS:
            _two_sphere_pile(model)
            O.run(3000, True)
            f = os.path.join(tempfile.mkdtemp(), 'mid.yade.gz')
            O.save(f)
            torques = [tuple(I.phys.rollingTorque) for I in O.interactions if I.isReal]
            O.run(2000, True)
            ref = [tuple(b.state.pos) + tuple(b.state.angVel) for b in O.bodies]
            O.load(f)
            self.assertEqual([tuple(I.phys.rollingTorque) for I in O.interactions if I.isReal], torques)
            if model == 'C':
                self.assertTrue(any(I.phys.springTorque.norm() > 0 for I in O.interactions if I.isReal))
            O.run(2000, True)
            got = [tuple(b.state.pos) + tuple(b.state.angVel) for b in O.bodies]
            for a, b in zip(ref, got):
                for x, y in zip(a, b):
                    self.assertAlmostEqual(x, y, delta=1e-12 * max(1, abs(x)), msg=model)

    def test_one_and_two_threads_agree(self):
        exe = os.environ.get('YADE_EXE') or sys.argv[0]
        # a box of 160 poured spheres per class (hundreds of contacts), saved, then continued by each run
        packed = os.path.join(tempfile.mkdtemp(), 'packed_')
        for model in ROLLING_MODELS:
            _spheres_in_box(model, functors(model, Params(mu_r=0.3))[1], n=160, mu_r=0.3)
            O.run(40000, True)   # measured 233-279 contacts by then
            self.assertGreater(O.interactions.countReal(), 200, model)
            O.save(packed + model + '.yade.gz')
        outs = []
        for j in ('1', '2'):
            env = dict(os.environ, OMP_NUM_THREADS=j)
            r = subprocess.run([exe, '-n', '-j', j, '-x', os.path.join(HERE, 'threads_probe.py'), HERE, packed], env=env,
                               capture_output=True, text=True, timeout=600)
            line = [l for l in r.stdout.splitlines() if l.startswith('PROBE')]
            self.assertTrue(line, r.stdout[-2000:] + r.stderr[-2000:])
            outs.append([[float(v) for v in l.split()[1:]] for l in line])
            arrays = [int(l.split()[1]) for l in r.stdout.splitlines() if l.startswith('ARRAYS')]
            self.assertEqual(len(arrays), 1)
            self.assertGreater(arrays[0], 100, j)   # most of the box's contacts between spheres stepped from rows, split between the threads
        # Every class agrees to round-off on the four scenes (column: at most two contacts per body, so
        # the bits are the same; pyramid, linear and Hertz-Mindlin: three or four, measured differences
        # <= 3.6e-15 rad/s on spins of ~15 rad/s; box: 300 steps from the same poured state, where a body's contacts are split between
        # the threads and its forces summed in another order). Each contact adds its force and its torque
        # (shear + rolling) once per body. Over a longer pour the two runs part as any perturbed granular
        # flow does (measured after 25,000 steps from the grid: positions apart by the spheres' size).
        self.assertEqual([len(x) for x in outs[0]], [len(x) for x in outs[1]])
        self.assertEqual(len(outs[0]), 21)
        names = (['column ' + m for m in 'ABCD'] + ['pyramid ' + m for m in 'ABCD'] + ['pyramid Hertz ' + m for m in 'ABCD']
                 + ['box ' + m for m in 'ABCD'] + ['box fused ' + m for m in 'ABCD'] + ['box arrays C'])
        # with the contact arrays too
        self.assertEqual(outs[0][names.index('box arrays C')], outs[0][names.index('box C')])
        # FusedInteractionLoop continues the same saved boxes: with one thread bit for bit InteractionLoop's
        for m in 'ABCD':
            self.assertEqual(outs[0][names.index('box fused ' + m)], outs[0][names.index('box ' + m)], m)
        worst = {}
        for name, one, two in zip(names, outs[0], outs[1]):
            worst[name] = max(abs(a - b) / max(1.0, abs(a)) for a, b in zip(one, two))
            print('threads: %s, 1 vs 2 threads differ by %.3g at most' % (name, worst[name]))
        # A and D where contacts are at rest (the box, and the Hertz pyramid, whose softer contacts at
        # this small overlap come to rest): their torque flips at rest (chatter), and a round-off
        # difference can decide a flip the other way, i.e. one chatter kick mu_r R_r f_n dt / I of spin
        # (~0.2 rad/s for the heaviest contacts of the box, ~3e-3 rad/s in the pyramid; measured in the
        # box 0.04 rad/s for D, 2e-7 for A, in the pyramid 4e-4 for A, 4e-5 for D); positions move by
        # such kicks times r dt per step. Bounds: spins within one kick of the heaviest contact (0.2 rad/s in
        # the box, 3e-3 rad/s in the pyramid: a flip decided the other way, never a force lost or counted
        # twice, which would move a body by a whole contact force); positions within 100 x the measured
        # (box 1e-9 m -> 1e-7 m, pyramid 2.2e-9 m -> 2e-7 m, a fifth of its overlaps): flips are rare, late
        # in the run, and far below the kick's 3e-6 m bound over the box's 300 steps
        chatter = {'box A': (1e-7, 0.2), 'box D': (1e-7, 0.2), 'pyramid Hertz A': (2e-7, 3e-3), 'pyramid Hertz D': (2e-7, 3e-3),
                   'box fused A': (1e-7, 0.2), 'box fused D': (1e-7, 0.2)}
        for name, w in worst.items():
            if name not in chatter:
                self.assertLess(w, 1e-12, name)
                continue
            one, two = outs[0][names.index(name)], outs[1][names.index(name)]
            pos = max(abs(one[i] - two[i]) for i in range(len(one)) if i % 6 < 3)
            spin = max(abs(one[i] - two[i]) for i in range(len(one)) if i % 6 >= 3)
            print('threads: %s, positions differ by %.3g m, spins by %.3g rad/s' % (name, pos, spin))
            self.assertLess(pos, chatter[name][0], name)
            self.assertLess(spin, chatter[name][1], name)

def _spheres_in_box(model, law2, n=40, spherical=True, energy=False, mu_r=0.0, eta_r=0.3, ip2=None):
    """Spheres with random spins dropped into a box (a Box floor, Facet and Wall sides): sphere-sphere,
    sphere-box, sphere-facet and sphere-wall contacts that slide, roll and open and close again."""
    import random
    rnd = random.Random(7)
    p = Params(mu_r=mu_r, eta_r=eta_r)
    O.reset()
    mat = O.materials.append(material(p))
    O.bodies.append(utils.box((0.02, 0.02, -0.005), (0.03, 0.03, 0.005), fixed=True, material=mat))
    O.bodies.append(utils.wall(0.0, axis=0, sense=1, material=mat))
    O.bodies.append(utils.wall(0.0, axis=1, sense=1, material=mat))
    O.bodies.append(utils.box((0.02, 0.05, 0.03), (0.03, 0.005, 0.04), fixed=True, material=mat))
    O.bodies.append(utils.facet(((0.04, -0.01, -0.01), (0.04, 0.06, -0.01), (0.04, 0.02, 0.1)), material=mat))
    for i in range(n):
        # a loose grid (3 x 4 per layer, 11 mm apart) with jitter: no overlap at the start
        x, y, z = 0.006 + 0.0105 * (i % 3), 0.005 + 0.011 * ((i // 3) % 4), 0.006 + 0.011 * (i // 12)
        j = lambda: rnd.uniform(-5e-4, 5e-4)
        b = O.bodies.append(utils.sphere((x + j(), y + j(), z + j()), 0.003 + 0.0015 * rnd.random(), material=mat))
        O.bodies[b].state.vel = (rnd.uniform(-0.2, 0.2), rnd.uniform(-0.2, 0.2), 0)
        O.bodies[b].state.angVel = (rnd.uniform(-20, 20), rnd.uniform(-20, 20), rnd.uniform(-20, 20))
    ip2 = ip2 or functors(model, p)[0]
    if not hasattr(law2, 'hertz'):
        law2.sphericalBodies = spherical   # (the Hertz family has none: Mindlin's moments come from the contact point)
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Box_Aabb(), W.Bo1_Wall_Aabb(), W.Bo1_Facet_Aabb()]),
                 W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Box_Sphere_ScGeom(), W.Ig2_Wall_Sphere_ScGeom(), W.Ig2_Facet_Sphere_ScGeom()],
                                   [ip2], [law2]),
                 W.NewtonIntegrator(damping=0.3, gravity=(0, 0, -9.81))]   # local damping: the pile settles, contacts persist
    O.dt = 1e-5
    O.trackEnergy = energy


class LinearLaw(unittest.TestCase):
    """Our laws compute the normal and shear forces themselves (in one pass with the rolling torque);
    with no rolling resistance they must give YADE's linear law bit for bit."""

    def run_scene(self, model, law2, **kw):  # noqa: D401
        _spheres_in_box(model, law2, **kw)
        O.run(20000, True)
        contacts = O.interactions.countReal()
        state = [tuple(b.state.pos) + tuple(b.state.angVel) for b in O.bodies]
        return state, contacts, dict(O.energy.items()) if O.trackEnergy else {}

    def test_no_rolling_resistance_is_cundall_strack_bit_for_bit(self):
        for spherical in (True, False):
            for model in ROLLING_MODELS:
                # YADE's own linear contact (its Ip2 and Law2) on the same RollingMat particles: our Ip2
                # must give its stiffnesses and our Law2 its forces (a rolling Ip2 with CundallStrack is
                # refused: it would silently apply no rolling resistance)
                ref, contacts, e_ref = self.run_scene(model, W.Law2_ScGeom_FrictPhys_CundallStrack(), spherical=spherical, energy=True,
                                                      ip2=W.Ip2_FrictMat_FrictMat_FrictPhys())
                self.assertGreater(contacts, 20)
                self.assertGreater(e_ref['plastDissip'], 0)
                got, _, e_got = self.run_scene(model, functors(model, Params(mu_r=0.0))[1], spherical=spherical, energy=True)
                msg = '%s, sphericalBodies=%s' % (model, spherical)
                self.assertEqual(got, ref, msg)
                for key in ('elastPotential', 'plastDissip'):
                    self.assertEqual(e_got[key], e_ref[key], key + ' ' + msg)

    def test_bare_references_equal_the_laws_with_options_off(self):
        # the benchmark references (optional effects compiled out) must be the same law, or timing
        # them against the real ones would not measure the cost of the switches
        names = ('Law2_ScGeom_ConstantTorquePhys_ConstantTorqueBare', 'Law2_ScGeom_EpsdPhys_EpsdBare')
        for name in names:   # (bench/RollingBareLaws.cpp: `bash scripts/run.sh test` builds and installs it)
            self.assertTrue(hasattr(W, name), name + ': the benchmark plugin is not installed (scripts/run.sh test installs it)')
        for model, bare in zip('AC', (getattr(W, name) for name in names)):
            runs = []
            for law2 in (functors(model, Params())[1], bare()):
                _spheres_in_box(model, law2, mu_r=0.3, eta_r=0.0)
                O.run(20000, True)
                runs.append([tuple(b.state.pos) + tuple(b.state.angVel) for b in O.bodies])
            self.assertEqual(runs[0], runs[1], model)
            self.assertGreater(max(abs(I.phys.rollingTorque.norm()) for I in O.interactions if I.isReal), 0, model)

    def test_tracing_energy_does_not_change_the_trajectory(self):
        # with O.trackEnergy each law runs its copy with the optional effects compiled in, without it
        # the copy with them compiled out (one test per contact chooses): the same physics, bit for bit
        for model in ROLLING_MODELS:
            runs = []
            for energy in (False, True):
                _spheres_in_box(model, functors(model, Params(mu_r=0.3, eta_r=0.3))[1], mu_r=0.3, eta_r=0.3, energy=energy)
                O.run(5000, True)
                runs.append([tuple(b.state.pos) + tuple(b.state.angVel) for b in O.bodies])
            self.assertEqual(runs[0], runs[1], model)
            self.assertGreater(O.energy['rollDissip'], 0, model)

    def test_optional_state_only_when_asked_for(self):
        # a contact pays no memory for the optional effects its scene does not use; energy switched on
        # mid-run gives every contact its bookkeeping at the next step
        for model in ROLLING_MODELS:
            _spheres_in_box(model, functors(model, Params(mu_r=0.3, eta_r=0.3))[1], mu_r=0.3, eta_r=0.3)
            O.run(20000, True)
            contacts = [I for I in O.interactions if I.isReal]
            self.assertGreater(len(contacts), 40, model)
            self.assertTrue(all(I.phys.optional is None for I in contacts), model)
            O.trackEnergy = True
            O.run(2, True)
            contacts = [I for I in O.interactions if I.isReal]
            self.assertTrue(all(I.phys.optional is not None for I in contacts), model)
            self.assertGreater(max(I.phys.optional.omegaPrev.norm() for I in contacts), 0, model)
            self.assertTrue(all(I.phys.optional.twistTorque == 0 for I in contacts), model)


class Twisting(unittest.TestCase):
    def spin_on_wall(self, model, twisting, steps=5000):
        _, b = scenarios.particle_on_wall(model, Params(twisting=twisting, mu_tw=0.2))
        O.bodies[b].state.angVel = (0, 0, 50.0)   # spin about the contact normal
        O.dt = 1e-5
        O.run(steps, True)
        return O.bodies[b].state.angVel[2]

    def test_spin_not_slowed_without_twisting(self):
        for model in ROLLING_MODELS:
            self.assertAlmostEqual(self.spin_on_wall(model, False), 50.0, delta=1e-9, msg=model)
            self.assertTrue(all(I.phys.optional is None for I in O.interactions if I.isReal), model)

    def test_spin_slowed_with_twisting(self):
        # the cap mu_tw R f_n (R = r against a wall, f_n = m g) decelerates the spin at
        # mu_tw m g r / (2/5 m r^2) = mu_tw g / (0.4 r) = 981 rad/s^2; over 0.02 s, 19.6 rad/s lost
        expected = 0.2 * 9.81 / (0.4 * 0.005)
        for model in ROLLING_MODELS:
            w = self.spin_on_wall(model, True, steps=2000)
            rate = (50.0 - w) / 0.02
            self.assertLess(abs(rate / expected - 1), 0.01, '%s: %g rad/s^2, expected %g' % (model, rate, expected))
            states = [I.phys.optional for I in O.interactions if I.isReal]
            self.assertEqual(len(states), 1, model)
            self.assertEqual(states[0].twistingFriction, 0.2, model)

    def test_twisting_state_saved_and_loaded(self):
        _, b = scenarios.particle_on_wall('C', Params(twisting=True, mu_tw=0.2))
        O.bodies[b].state.angVel = (0, 0, 50.0)
        O.dt = 1e-5
        O.run(200, True)   # still spinning: the twisting spring at its cap
        f = os.path.join(tempfile.mkdtemp(), 'twist.yade.gz')
        O.save(f)
        saved = [I.phys.optional.twistTorque for I in O.interactions if I.isReal]
        self.assertNotEqual(saved[0], 0)
        O.run(300, True)
        ref = tuple(O.bodies[b].state.angVel)
        O.load(f)
        self.assertEqual([I.phys.optional.twistTorque for I in O.interactions if I.isReal], saved)
        O.run(300, True)
        self.assertEqual(tuple(O.bodies[b].state.angVel), ref)


class Energy(unittest.TestCase):
    def test_passive_balance_closes_within_1_percent(self):
        for model in ('A', 'C'):
            r = scenarios.rolling_on_wall(model, Params(), slope_deg=0, t_after=0.05, track_energy=True)
            e = r.measured['energy']
            self.assertIn('rollDissip', e, model)
            if model == 'C':
                self.assertIn('rollElastic', e)
            e0 = 0.5 * r.params['v0'] ** 2 * (1056 * 4 / 3 * math.pi * 0.005 ** 3)
            total = sum(e.values())
            self.assertLess(abs(total - e0) / e0, 0.01, '%s: %s' % (model, e))
            # rolling dissipation is a real share of the budget (slip dissipates the rest)
            self.assertGreater(e['rollDissip'] / e0, 0.3)


if __name__ == '__main__':
    unittest.main()
