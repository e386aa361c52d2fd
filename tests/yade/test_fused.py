"""FusedInteractionLoop: the same trajectory as InteractionLoop with the same functors.
With one thread and no engine adding forces before the loop, every sum is taken in the same order,
so the trajectories must agree bit for bit: positions, spins, forces, energies."""
import math
import os
import random
import tempfile
import time
import unittest

import yade
import yade.wrapper as W
from yade import utils

from test_api import _spheres_in_box
from yade_rolling.models import HERTZ_MODELS, Params, ROLLING_MODELS, check_engines, compact_contacts, fuse_loops, functors, material

O = yade.Omega()


def state():
    return [tuple(b.state.pos) + tuple(b.state.angVel) + tuple(b.state.vel) for b in O.bodies]


def contacts():
    return sorted((I.id1, I.id2) + tuple(I.phys.normalForce) + tuple(I.phys.shearForce) + tuple(getattr(I.phys, 'rollingTorque', (0, 0, 0)))
                  for I in O.interactions if I.isReal)


def pair_counts():
    """Interactions (real or potential) between two spheres and between a wall and a sphere: the
    ones whose geometry the fused loop computes itself (with Ig2_Wall_Sphere_ScGeom not hertzian)."""
    shapes = [type(b.shape) for b in O.bodies]
    pairs = [{shapes[I.id1], shapes[I.id2]} for I in O.interactions.all(onlyReal=False)]
    return sum(1 for p in pairs if p == {W.Sphere}), sum(1 for p in pairs if p == {W.Wall, W.Sphere})


def fused_loop():
    return [e for e in O.engines if isinstance(e, W.FusedInteractionLoop)][0]


class SameTrajectory(unittest.TestCase):
    def run_box(self, model, fused, steps=20000, law2_kw=None, ip2_kw=None, energy=False, mu_r=0.3, eta_r=0.3):
        p = Params(mu_r=mu_r, eta_r=eta_r)
        ip2, law2 = functors(model, p)
        for k, v in (law2_kw or {}).items():
            setattr(law2, k, v)
        for k, v in (ip2_kw or {}).items():
            setattr(ip2, k, v)
        _spheres_in_box(model, law2, n=60, energy=energy, mu_r=mu_r, eta_r=eta_r, ip2=ip2)
        if fused:
            fuse_loops()
        O.run(steps, True)
        out = dict(state=state(), contacts=contacts(), real=O.interactions.countReal(), energy=dict(O.energy.items()) if energy else {})
        if fused:
            out['fused'], out['functor'], out['turned'] = fused_loop().fusedContacts, fused_loop().functorContacts, fused_loop().turnedContacts
            spheres, out['walls'] = pair_counts()
            out['own_geometry'] = spheres + out['walls']
        return out

    def assertSame(self, model, **kw):
        ref = self.run_box(model, False, **kw)
        got = self.run_box(model, True, **kw)
        msg = '%s %s' % (model, kw)
        # at 20,000 steps (0.2 s) the pour has landed: measured 56-85 contacts; 133-154 sphere-sphere and
        # wall-sphere interactions (real or potential; 3-6 of them with the walls) whose geometry the loop
        # computes, and 21-26 through the box and facet Ig2s
        self.assertGreater(ref['real'], 50, msg)
        self.assertGreater(got['fused'], 100, msg)
        self.assertEqual(got['fused'], got['own_geometry'], msg)
        self.assertGreater(got['walls'], 2, msg)
        self.assertGreater(got['functor'], 15, msg)
        # and the loop's own turn of the tangent plane for the existing sphere-sphere contacts of the
        # linear family's laws (none for YADE's own law, which uses ScGeom::rotate)
        if model == 'none':
            self.assertEqual(got['turned'], 0, msg)
        else:
            self.assertGreater(got['turned'], 30, msg)
        self.assertEqual(got['real'], ref['real'], msg)
        self.assertEqual(got['state'], ref['state'], msg)
        self.assertEqual(got['contacts'], ref['contacts'], msg)
        self.assertEqual(got['energy'], ref['energy'], msg)
        if kw.get('energy'):
            # (with energy off the dicts are both {}: the comparison above means something only here)
            self.assertIn('rollDissip', ref['energy'], msg)
            self.assertGreater(len(ref['energy']), 3, msg)

    def test_every_class_bit_for_bit(self):
        # the pour: contacts open and close, slide and roll
        for model in ROLLING_MODELS:
            self.assertSame(model)

    def test_optional_effects_bit_for_bit(self):
        # energy tracing, twisting, the normal dashpot, A's limiter, B's other speed, C's plastic damping
        self.assertSame('C', energy=True, ip2_kw=dict(twisting=True))
        self.assertSame('A', energy=True, law2_kw=dict(limitToStep=True))
        self.assertSame('B', law2_kw=dict(rollingSpeed='slidingRotational'))
        self.assertSame('D', energy=True, ip2_kw=dict(twisting=True))
        self.assertSame('C', eta_r=0.0, law2_kw=dict(sphericalBodies=False))

    def test_hertzian_walls_through_their_functor(self):
        # Ig2_Wall_Sphere_ScGeom with `hertzian` (its private factor on the wall's radius) is left to the
        # functor: the same trajectory, and its wall contacts counted among functorContacts
        runs = []
        for fused in (False, True):
            _spheres_in_box('C', functors('C', Params(mu_r=0.3))[1], n=60, mu_r=0.3)
            loop = [e for e in O.engines if isinstance(e, W.InteractionLoop)][0]
            for f in loop.geomDispatcher.functors:
                if isinstance(f, W.Ig2_Wall_Sphere_ScGeom):
                    f.hertzian = True
            if fused:
                fuse_loops()
            O.run(20000, True)
            runs.append((state(), contacts()))
            if fused:
                spheres, walls = pair_counts()
                self.assertGreater(walls, 2)
                self.assertEqual(fused_loop().fusedContacts, spheres)
        self.assertGreater(len(runs[0][1]), 50)
        self.assertEqual(runs[1], runs[0])

    def test_no_rolling_law_bit_for_bit(self):
        # YADE's own linear law in the fused loop: it goes through its functor, the geometry in the loop
        self.assertSame('none')

    def test_compacted_contacts_keep_the_trajectory(self):
        # compact_contacts copies every contact's geometry and phys: scattered (a shuffled order), then
        # compacted, mid-pour (contacts opening and closing after it), under both loops, every class;
        # the trajectory must stay the same bits
        for model in ROLLING_MODELS + ('none',):
            for fused in (False, True):
                ref = self.run_box(model, fused, steps=20000)
                p = Params(mu_r=0.3, eta_r=0.3)
                ip2, law2 = functors(model, p)
                _spheres_in_box(model, law2, n=60, mu_r=0.3, eta_r=0.3, ip2=ip2)
                if fused:
                    fuse_loops()
                O.run(16000, True)   # landed: the pour's first contacts
                moved = compact_contacts(shuffle_seed=1)
                O.run(2000, True)
                self.assertEqual(compact_contacts(), O.interactions.countReal())
                O.run(2000, True)
                msg = "%s fused=%s, %d contacts moved" % (model, fused, moved)
                self.assertGreater(moved, 10, msg)   # measured 17 (none) to 35 contacts: the first of the pour
                self.assertEqual(state(), ref['state'], msg)
                self.assertEqual(contacts(), ref['contacts'], msg)
        # running: it must refuse, not race the loop. (Stepping is awaited first: YADE's ThreadRunner
        # starts its thread without waiting for it, so pausing and resetting at once could free the
        # runner before its thread read it: the next test crashed in 5 of 11 runs measured)
        started = O.iter
        O.run()
        while O.iter == started:
            time.sleep(0.001)
        try:
            with self.assertRaisesRegex(RuntimeError, 'between steps'):
                compact_contacts()
        finally:
            O.pause()
            O.wait()

    def test_save_and_load_midway(self):
        # A run saved and loaded midway is not the uninterrupted run bit for bit under either loop (the
        # collider rebuilds the interactions in another order, so the sums per body are taken in
        # another order); what must hold is that the fused loop continues a loaded scene exactly as
        # InteractionLoop does, and that it comes back from the file as itself; every class, and YADE's
        # linear law
        for model in ROLLING_MODELS + ('none',):
            runs = []
            for fused in (False, True):
                _spheres_in_box(model, functors(model, Params(mu_r=0.3))[1], n=60, mu_r=0.3)
                if fused:
                    fuse_loops()
                O.run(15000, True)
                f = os.path.join(tempfile.mkdtemp(), 'mid.yade.gz')
                O.save(f)
                O.run(5000, True)
                O.load(f)
                if fused:
                    self.assertEqual(type(fused_loop()).__name__, 'FusedInteractionLoop')
                O.run(5000, True)
                runs.append((state(), contacts()))
            self.assertGreater(len(runs[0][1]), 50, model)
            self.assertEqual(runs[1], runs[0], model)

    def test_hertz_family_bit_for_bit(self):
        # the family's own forces and the rolling torque go to the loop's arrays, as the linear family's;
        # with Mindlin's calcEnergy, Mindlin's own go() applies them to the container, as under InteractionLoop
        # (a third run: fused, its contacts scattered then compacted midway, MindlinPhys copied by
        # compact_contacts: the same trajectory again)
        for model, calc_energy in (('A', False), ('C', False), ('C', True)):
            runs = []
            for fused, compacted in ((False, False), (True, False), (True, True)):
                p = Params(mu_r=0.3, family='hertz', poisson=0.3)
                ip2, law2 = functors(model, p)
                law2.hertz.calcEnergy = calc_energy
                _spheres_in_box(model, law2, n=60, mu_r=0.3, ip2=ip2)
                if fused:
                    fuse_loops()
                if compacted:
                    O.run(16000, True)
                    self.assertGreater(compact_contacts(shuffle_seed=2), 10, model)
                    O.run(2000, True)
                    compact_contacts()
                    O.run(2000, True)
                else:
                    O.run(20000, True)
                if fused:   # geometry in the loop, Mindlin's own turn of the tangent plane
                    self.assertGreater(fused_loop().fusedContacts, 100, model)
                    self.assertEqual(fused_loop().turnedContacts, 0, model)
                runs.append((state(), O.interactions.countReal(), law2.hertz.shearEnergy))
            self.assertGreater(runs[0][1], 50, model)
            self.assertEqual(runs[1], runs[0], model)
            self.assertEqual(runs[2], runs[0], model)
            self.assertEqual(runs[0][2] > 0, calc_energy)


class Scenarios(unittest.TestCase):
    def test_sandpile_on_the_fused_loop(self):
        # SandpileSpec.fused: the same pile (facets, walls, the normal dashpot), bit for bit
        from yade_rolling import sandpile
        runs = []
        for fused, arrays in ((False, False), (True, False), (True, True)):
            r = sandpile.run('C', sandpile.SandpileSpec(n_discs=60, t_flow=0.4, fused=fused, arrays=arrays), progress=False)
            runs.append((r.series['height'], r.series['final']))
            if fused:
                # measured 21 of its 22 contacts at 0.4 s: 10 between discs, 11 with the front and back walls
                self.assertGreater(fused_loop().turnedContacts, 15)
                self.assertEqual(fused_loop().functorContacts, 0)   # no facet reached yet: every geometry the loop's own
                # the contacts between discs from the loop's rows (with the normal dashpot), the walls' through the law
                if arrays:
                    self.assertGreater(fused_loop().arrayContacts, 5)
                else:
                    self.assertEqual(fused_loop().arrayContacts, 0)
        self.assertGreater(max(runs[0][0]), 0)
        self.assertEqual(runs[1], runs[0])
        self.assertEqual(runs[2], runs[0])


def sheared_cell(model):
    """125 spinning spheres in a periodic cell that deforms (velGrad), the normal dashpot on, under
    InteractionLoop: pairs across the boundary, the image's shift and speed."""
    rnd = random.Random(3)
    O.reset()
    O.periodic = True
    O.cell.setBox(0.05, 0.05, 0.05)
    O.cell.velGrad = ((-0.5, 0.3, 0), (0, 0.2, 0), (0.1, 0, 0.2))
    p = Params(mu_r=0.3, young=1e6)
    mat = O.materials.append(material(p, normalDamping=0.2))
    for i in range(5 * 5 * 5):
        c = (0.005 + 0.01 * (i % 5) + rnd.uniform(-1e-3, 1e-3), 0.005 + 0.01 * ((i // 5) % 5) + rnd.uniform(-1e-3, 1e-3),
             0.005 + 0.01 * (i // 25) + rnd.uniform(-1e-3, 1e-3))
        b = O.bodies.append(utils.sphere(c, 0.0056, material=mat))
        O.bodies[b].state.angVel = (rnd.uniform(-5, 5), rnd.uniform(-5, 5), rnd.uniform(-5, 5))
    ip2, law2 = functors(model, p)
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb()], verletDist=1e-4),
                 W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom()], [ip2], [law2]), W.NewtonIntegrator(damping=0.2)]
    O.dt = 2e-5


class Periodic(unittest.TestCase):
    def run_cell(self, model, fused, steps=3000):
        sheared_cell(model)
        if fused:
            fuse_loops()
        O.trackEnergy = True
        O.run(steps, True)
        across = sum(1 for I in O.interactions if I.isReal and tuple(I.cellDist) != (0, 0, 0))
        if fused:
            self.assertGreater(fused_loop().turnedContacts, 50, model)
        return state(), contacts(), dict(O.energy.items()), across

    def test_deforming_cell_bit_for_bit(self):
        for model in ROLLING_MODELS:
            ref = self.run_cell(model, False)
            got = self.run_cell(model, True)
            self.assertGreater(ref[3], 10, model)   # pairs across the boundary
            self.assertEqual(got, ref, model)


class Api(unittest.TestCase):
    def test_is_an_interaction_loop(self):
        _spheres_in_box('C', functors('C', Params(mu_r=0.3))[1], n=10, mu_r=0.3)
        old = [e for e in O.engines if isinstance(e, W.InteractionLoop)][0]
        fuse_loops()
        loop = fused_loop()
        self.assertIsInstance(loop, W.InteractionLoop)
        self.assertEqual([type(f).__name__ for f in loop.geomDispatcher.functors], [type(f).__name__ for f in old.geomDispatcher.functors])
        self.assertEqual(len([e for e in O.engines if type(e).__name__ == 'InteractionLoop']), 0)
        check_engines()   # the checks see it as an InteractionLoop
        # constructed as InteractionLoop is, from three lists
        W.FusedInteractionLoop([W.Ig2_Sphere_Sphere_ScGeom()], [W.Ip2_RollingMat_RollingMat_EpsdPhys()], [W.Law2_ScGeom_EpsdPhys_Epsd()])

    def test_a_missing_law_is_an_error(self):
        # the Ip2's law check finds the fused loop as it finds InteractionLoop: ValueError from the step
        _spheres_in_box('C', W.Law2_ScGeom_ConstantTorquePhys_ConstantTorque(), n=10, mu_r=0.3)
        fuse_loops()
        with self.assertRaises(ValueError) as e:
            for _ in range(2000):
                O.step()
        self.assertIn('Law2_ScGeom_EpsdPhys_Epsd', str(e.exception))


if __name__ == '__main__':
    unittest.main()
