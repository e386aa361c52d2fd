"""FusedInteractionLoop.contactArrays: type C contacts stepped from the loop's own rows give
InteractionLoop's trajectory bit for bit at one thread, and Python sees (and changes) the same
contact state as under InteractionLoop between steps, in a PyRunner, across O.save/O.load, and
after contacts, bodies or values are changed from Python."""
import os
import tempfile
import unittest

import yade
import yade.wrapper as W

from test_api import _spheres_in_box
from test_fused import contacts, sheared_cell, state
from yade_rolling.models import Params, fuse_loops, functors

O = yade.Omega()


def loop():
    return [e for e in O.engines if isinstance(e, W.InteractionLoop)][0]


def box(arrays, eta_r=0.3, n=60):
    """The pour of test_fused (sphere-sphere, -box, -facet, -wall contacts), type C, linear family."""
    ip2, law2 = functors('C', Params(mu_r=0.3, eta_r=eta_r))
    _spheres_in_box('C', law2, n=n, mu_r=0.3, eta_r=eta_r, ip2=ip2)
    if arrays is not None:
        fuse_loops(arrays=arrays)


def snapshot():
    return dict(state=state(), contacts=contacts(), spring=sorted((I.id1, I.id2) + tuple(I.phys.springTorque) + (I.phys.fullyMobilised,)
                                                                    for I in O.interactions if I.isReal),
                geom=sorted((I.id1, I.id2, I.geom.penetrationDepth) + tuple(I.geom.normal) + tuple(I.geom.contactPoint) + tuple(I.geom.shearInc)
                            for I in O.interactions if I.isReal))


class SameTrajectory(unittest.TestCase):
    def compare(self, between=None, steps=(20000, 3000, 3000), eta_r=0.3):
        """The pour run in pieces under InteractionLoop (None) and with rows (True); `between(k)`
        acts from Python after piece k. Returns the rows' count at the end."""
        out = {}
        for arrays in (None, True):
            box(arrays, eta_r=eta_r)
            snaps = []
            for k, n in enumerate(steps):
                O.run(n, True)
                snaps.append(snapshot())
                if between:
                    between(k)
            out[arrays] = snaps
            counted = loop().arrayContacts if arrays else None
        for k, (a, b) in enumerate(zip(out[None], out[True])):
            for key in a:
                self.assertEqual(a[key], b[key], 'piece %d: %s' % (k, key))
        return counted

    def test_bit_for_bit_with_and_without_the_dashpot(self):
        for eta_r in (0.3, 0.0):
            rows = self.compare(eta_r=eta_r)
            # the landed pour: 56-85 contacts, of which about 40 sphere-sphere ones (the rest with the box, the facet, the walls)
            self.assertGreater(rows, 25, eta_r)
            self.assertLess(rows, O.interactions.countReal())

    def test_values_set_from_python_between_runs(self):
        def between(k):
            real = [I for I in O.interactions if I.isReal and isinstance(O.bodies[I.id1].shape, W.Sphere) and isinstance(O.bodies[I.id2].shape, W.Sphere)]
            real.sort(key=lambda I: (I.id1, I.id2))
            if k == 0:
                real[0].phys.rollingFriction = 0.05
                real[1].phys.springTorque = (0, 0, 0)
                real[2].phys.kn = real[2].phys.kn * 2
                real[3].phys.shearForce = (0, 0, 0)
                g = real[4].geom   # (a YADE object: the normal the next step turns from)
                g.normal = (g.normal + yade.Vector3(0, 0, 1e-3)).normalized()
            elif k == 1:
                O.interactions.erase(real[0].id1, real[0].id2)   # a real contact erased: made anew by the collider
                O.bodies[real[1].id2].state.vel = (0, 0, 1)
                O.bodies[real[2].id1].shape.radius *= 1.01
        self.compare(between)

    def test_a_pyrunner_reads_and_writes_the_contacts(self):
        seen = {}

        def runner_scene(arrays):
            box(arrays)
            O.engines = O.engines + [W.PyRunner(iterPeriod=500, command='runner()')]

        def runner():
            key = O.iter
            real = sorted((I for I in O.interactions if I.isReal), key=lambda I: (I.id1, I.id2))
            seen.setdefault(key, []).append([tuple(I.phys.rollingTorque) + tuple(I.phys.shearForce) for I in real])
            if O.iter % 2000 == 0 and real:
                real[len(real) // 2].phys.rollingFriction = 0.1
        import builtins
        builtins.runner = runner
        final = []
        for arrays in (None, True):
            runner_scene(arrays)
            O.run(15000, True)
            final.append(snapshot())
        del builtins.runner
        self.assertEqual(final[0], final[1])
        for key, pair in seen.items():
            self.assertEqual(len(pair), 2, key)
            self.assertEqual(pair[0], pair[1], key)

    def test_values_set_by_yade_functions_between_runs_and_in_a_pyrunner(self):
        # YADE's setContactFriction writes every contact's phys in C++, unseen by Python's attributes
        from yade import utils

        def between(k):
            utils.setContactFriction(0.3 if k == 0 else 0.1)
        self.compare(between)
        got = []
        for arrays in (None, True):
            box(arrays)
            O.engines = O.engines + [W.PyRunner(iterPeriod=997, command='utils.setContactFriction(0.05 + 0.01 * (O.iter % 7))')]
            O.run(15000, True)
            got.append(snapshot())
            tan_phi = set(I.phys.tangensOfFrictionAngle for I in O.interactions if I.isReal)
            self.assertEqual(len(tan_phi), 1)
            self.assertLess(tan_phi.pop(), 0.5 * Params().mu_s)   # (the material's too: the last call's angle)
        self.assertEqual(got[0], got[1])

    def test_save_and_load_mid_run(self):
        # (a loaded scene's collider starts anew: its continuation is compared across the loops, not with the unsaved run)
        path = os.path.join(tempfile.mkdtemp(), 'scene.yade.gz')
        got = []
        for arrays in (None, True):
            box(arrays)
            O.run(20000, True)
            O.save(path)
            O.load(path)
            O.run(3000, True)
            got.append(snapshot())
            if arrays:
                self.assertTrue(loop().contactArrays)
                self.assertGreater(loop().arrayContacts, 25)
        self.assertEqual(got[0], got[1])

    def test_interactions_cleared_and_bodies_erased(self):
        def between(k):
            if k == 0:
                O.interactions.clear()
            elif k == 1:
                spheres = [b.id for b in O.bodies if isinstance(b.shape, W.Sphere)]
                O.bodies.erase(spheres[3])
                O.bodies.erase(spheres[10])
        self.compare(between)

    def test_a_non_finite_contact_is_refused_as_by_the_law(self):
        # (a NaN speed on a body in contact: no value of ours written from Python, the row is used)
        got = []
        for arrays in (None, True):
            box(arrays)
            O.run(20000, True)
            if arrays:
                self.assertGreater(loop().arrayContacts, 25)
            I = sorted((I for I in O.interactions if I.isReal and isinstance(O.bodies[I.id1].shape, W.Sphere)), key=lambda I: (I.id1, I.id2))[0]
            O.bodies[I.id2].state.vel = (float('nan'), 0, 0)
            with self.assertRaises(ValueError) as cm:
                O.step()
            got.append((O.iter, str(cm.exception)))
        self.assertIn('not finite', got[0][1])
        self.assertEqual(got[0], got[1])

    def test_paused_at_any_moment(self):
        # O.run() with no end, paused from Python at 12 moments: what Python reads is the rows' state
        # (O.save writes every row first), what YADE's C++ functions write right after the pause is
        # taken, and at the end the trajectory is that of InteractionLoop with the same writes
        import random
        import time
        from yade import utils
        rnd = random.Random(3)
        path = os.path.join(tempfile.mkdtemp(), 'scene.yade.gz')
        box(True)
        O.run(15000, True)
        writes = []
        for k in range(12):
            O.run()
            time.sleep(rnd.uniform(0.01, 0.05))
            O.pause()
            O.wait()
            while O.subStep >= 0:   # (O.wait() returns before the step under way ends: YADE's own race)
                time.sleep(1e-4)
            if k % 2 == 1:   # (before any Python read of a contact)
                writes.append((O.iter, 0.2 + 0.05 * k))
                utils.setContactFriction(writes[-1][1])
            read = snapshot()
            O.save(path)
            self.assertEqual(snapshot(), read, k)
        self.assertGreater(loop().arrayContacts, 25)
        it = O.iter
        box(None)
        for at, angle in writes + [(it, None)]:
            if at > O.iter:   # (O.run(0) would run without end)
                O.run(at - O.iter, True)
            if angle is not None:
                utils.setContactFriction(angle)
        self.assertEqual(snapshot(), read)

    def test_compacted_and_other_readers(self):
        from yade_rolling.models import compact_contacts
        got = []
        for arrays in (None, True):
            box(arrays)
            O.run(20000, True)
            compact_contacts()
            # a PyRunner on simulated time, and one on wall-clock time (which may fire at any step)
            O.engines = O.engines + [W.PyRunner(virtPeriod=1e-3, command='seen.append(O.interactions.countReal())'),
                                     W.PyRunner(realPeriod=0.01, command='pass')]
            import builtins
            builtins.seen = []
            O.run(3000, True)
            got.append((snapshot(), builtins.seen))
        self.assertEqual(got[0], got[1])

    def test_a_deforming_periodic_cell(self):
        # pairs across the boundary of a sheared cell, the normal dashpot on: the image's shift and speed
        got = []
        for arrays in (None, True):
            sheared_cell('C')
            if arrays:
                fuse_loops(arrays=True)
            O.run(2000, True)
            O.run(1000, True)
            across = sum(1 for I in O.interactions if I.isReal and tuple(I.cellDist) != (0, 0, 0))
            self.assertGreater(across, 20)
            if arrays:
                self.assertGreater(loop().arrayContacts, 100)
            got.append((snapshot(), tuple(O.cell.hSize)))
        self.assertEqual(got[0], got[1])

    def test_off_is_the_fused_loop(self):
        box(False)
        O.run(3000, True)
        self.assertEqual(loop().arrayContacts, 0)
        self.assertGreater(loop().fusedContacts, 25)


if __name__ == '__main__':
    unittest.main()
