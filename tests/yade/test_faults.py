"""Faults tried on purpose under YADE: bad values written to a live contact's state; a contact made
from Python between steps, then saved and loaded; checkpoints that do not load, a truncated record,
a job directory of another job; and a checkpointed job killed (SIGKILL) inside its own checkpoint
saves and at random moments, until it finishes with the uninterrupted run's record. The tooling
without YADE: tests/python/test_faults.py."""
import json
import math
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import yade
import yade.wrapper as W
from yade import utils

from yade_rolling import checkpoint, files
from yade_rolling.models import Params, functors, material

O = yade.Omega()
ENGINES = ['ForceResetter', 'InsertionSortCollider', 'InteractionLoop', 'NewtonIntegrator']
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, '..', '..'))


def pair(model='C', family='linear', twisting=False):
    """Two spheres in contact (1e-5 m overlap, r = 5 mm), one step made: the contact's phys exists."""
    O.reset()
    p = Params(young=4e7, mu_s=0.8, mu_r=0.2, eta_r=0.3, family=family, mu_tw=0.1 if twisting else 0.0)
    mat = O.materials.append(material(p))
    r = p.radius
    O.bodies.append([utils.sphere((0, 0, 0), r, material=mat), utils.sphere((0, 0, 2 * r - 1e-5), r, material=mat)])
    ip2, law2 = functors(model, p)
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb()]),
                 W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom()], [ip2], [law2]), W.NewtonIntegrator(damping=0, gravity=(0, 0, -9.81))]
    O.dt = 1e-6
    O.step()
    return O.interactions[0, 1].phys


class ContactState(unittest.TestCase):
    """Every writable attribute of a contact's state refuses NaN, inf and out-of-range values
    with a ValueError naming it and its range, and keeps its value."""

    BAD = dict(rollingFriction=(float('nan'), -0.1, 1e4, float('inf')), rollingRadius=(float('nan'), -1e-3), rollingInertia=(float('nan'), -1.0),
               normalDampingCoefficient=(float('nan'), -1.0), viscousRollingFriction=(float('nan'), -1.0),
               dampingCoefficient=(float('nan'), -1.0), plasticDamping=(float('nan'), -0.1, 1.5), rollingDamping=(float('nan'), -1.0),
               krPerKn=(float('nan'), -1.0), krPerKs=(float('nan'), -1.0))

    def check(self, obj, name, bad):
        if not hasattr(obj, name):
            return 0
        before = getattr(obj, name)
        for v in bad:
            with self.assertRaisesRegex(ValueError, r'%s\.%s = .* is outside its allowed range' % (type(obj).__name__, name)):
                setattr(obj, name, v)
            self.assertEqual(repr(getattr(obj, name)), repr(before))
        return 1

    def test_every_class_and_family(self):
        checked = 0
        for family in ('linear', 'hertz'):
            for model in 'ABCD':
                ph = pair(model, family, twisting=True)
                for name, bad in self.BAD.items():
                    checked += self.check(ph, name, bad)
                if ph.optional is None:
                    ph.optional = W.OptionalContactState()   # (what the law makes at its first step tracing energy)
                checked += self.check(ph.optional, 'twistingFriction', (float('nan'), -1.0, 1e4))
                checked += self.check(ph.optional, 'twistDampingCoefficient', (float('nan'), -1.0))
                checked += self.check(ph.optional, 'twistTorque', (float('nan'), float('inf')))
                if hasattr(ph, 'springTorque'):
                    with self.assertRaisesRegex(ValueError, 'springTorque must be finite'):
                        ph.springTorque = (0, float('nan'), 0)
                    checked += 1
                # good values are taken, and the law runs on them
                ph.rollingFriction = 0.3
                ph.rollingInertia = float('inf')   # (against a wall it is; meaningful)
                ph.rollingInertia = 1e-9
                self.assertEqual(ph.rollingFriction, 0.3)
                O.run(5, True)
        # each class's own attributes (4 to 9 per class and family), 3 of the optional state, on 8 classes
        self.assertEqual(checked, 40 + 8 * 3)

    def test_a_nan_cap_no_longer_runs_on(self):
        # before: rollingFriction = NaN made type C's cap NaN, never reached, the torque uncapped
        ph = pair('C')
        with self.assertRaises(ValueError):
            ph.rollingFriction = float('nan')
        O.run(20, True)
        self.assertTrue(all(math.isfinite(x) for x in ph.rollingTorque))


class SavedScene(unittest.TestCase):
    """A contact made from Python between steps leaves nothing in O.engines that O.save keeps."""

    def scene(self, family='linear', ip2=None):
        """Two spheres apart (no contact in the first step), one step made."""
        O.reset()
        p = Params(young=4e7, mu_s=0.8, mu_r=0.2, eta_r=0.3, family=family)
        mat = O.materials.append(material(p))
        O.bodies.append([utils.sphere((0, 0, 0), p.radius, material=mat), utils.sphere((0, 0, 3 * p.radius), p.radius, material=mat)])
        c_ip2, law2 = functors('C', p)
        O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb()]),
                     W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom()], [ip2 or c_ip2], [law2]), W.NewtonIntegrator(damping=0, gravity=(0, 0, -9.81))]
        O.dt = 1e-6
        O.step()
        self.assertEqual(O.interactions.countReal(), 0)

    def names(self):
        return [type(e).__name__ for e in O.engines]

    def test_create_interaction_then_save_and_load(self):
        for family in ('linear', 'hertz'):
            self.scene(family)
            utils.createInteraction(0, 1)   # the scene's first contact, made between steps: the Ip2 installs its time-step check
            self.assertEqual(self.names(), ENGINES)
            path = os.path.join(tempfile.mkdtemp(), 'scene.yade.gz')
            O.save(path)
            O.load(path)
            self.assertEqual(self.names(), ENGINES)   # before: NewtonIntegrator's place held the deferred-error engine
            O.run(10, True)
            self.assertEqual(O.iter, 11)
            loop = [e for e in O.engines if isinstance(e, W.InteractionLoop)][0]
            self.assertEqual(sum(1 for c in loop.callbacks if type(c).__name__ == 'RollingTimeStepCheck'), 1)

    def test_an_input_error_between_steps_is_raised_at_once(self):
        # the base class as Ip2: its contact is refused; made from Python, the error comes from createInteraction itself
        self.scene(ip2=W.Ip2_RollingMat_RollingMat_RollingPhys())
        with self.assertRaisesRegex(ValueError, 'is a base class'):
            utils.createInteraction(0, 1)
        self.assertEqual(self.names(), ENGINES)
        path = os.path.join(tempfile.mkdtemp(), 'scene.yade.gz')
        O.save(path)
        O.load(path)
        self.assertEqual(self.names(), ENGINES)

    def test_an_error_of_a_fused_loop_without_an_engine_after_it(self):
        # the loop is the last engine: nothing of the step runs after it, and it raises the error itself
        p = Params(young=4e7, mu_s=0.8, mu_r=0.2, eta_r=0.3)
        for loop, after in ((W.FusedInteractionLoop, []), (W.FusedInteractionLoop, [W.NewtonIntegrator()]), (W.InteractionLoop, [W.NewtonIntegrator()])):
            O.reset()
            mat = O.materials.append(material(p))
            O.bodies.append([utils.sphere((0, 0, 0), p.radius, material=mat), utils.sphere((0, 0, 2 * p.radius - 1e-5), p.radius, material=mat)])
            _, law2 = functors('C', p)
            O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb()], verletDist=0),
                         loop([W.Ig2_Sphere_Sphere_ScGeom()], [W.Ip2_RollingMat_RollingMat_RollingPhys()], [law2])] + after
            O.dt = 1e-6
            names = self.names()
            with self.assertRaisesRegex(ValueError, 'is a base class'):
                O.step()
            self.assertEqual((O.iter, self.names()), (0, names), loop)
            path = os.path.join(tempfile.mkdtemp(), 'scene.yade.gz')
            O.save(path)
            O.load(path)
            self.assertEqual(self.names(), names)
            with self.assertRaisesRegex(ValueError, 'is a base class'):
                O.step()   # (the same contact, refused again: nothing was kept of the last attempt)

    def test_a_plain_loop_without_an_engine_after_it_leaves_nothing_in_the_engines(self):
        # what its step met is raised before the next step runs; between the two, O.engines, a saved
        # scene and an assignment to O.engines are the user's own
        p = Params(young=4e7, mu_s=0.8, mu_r=0.2, eta_r=0.3)
        for ip2, error in ((W.Ip2_RollingMat_RollingMat_RollingPhys(), 'is a base class'), (functors('C', p)[0], None)):
            for between in ('nothing', 'save', 'assign'):
                O.reset()
                mat = O.materials.append(material(p))
                O.bodies.append([utils.sphere((0, 0, 0), p.radius, material=mat), utils.sphere((0, 0, 2 * p.radius - 1e-5), p.radius, material=mat)])
                O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb()], verletDist=0),
                             W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom()], [ip2], [functors('C', p)[1]])]
                O.dt = 1e-6
                names = self.names()
                O.step()   # the first contact (or its refusal); nothing after the loop in this step
                self.assertEqual((O.iter, self.names(), O._nextEngines), (1, names, []))
                path = os.path.join(tempfile.mkdtemp(), 'scene.xml')
                O.save(path)
                with open(path) as f:
                    self.assertNotIn('RollingInputError', f.read())
                if between == 'save':
                    O.load(path)   # a new scene: what the old one met is not raised for it
                    self.assertEqual(self.names(), names)
                    O.step()
                    continue
                if between == 'assign':
                    O.engines = O.engines + [W.NewtonIntegrator()]
                    self.assertEqual(self.names(), names + ['NewtonIntegrator'])
                if error is None and between == 'assign':
                    O.step()   # the order was mended in between: nothing to refuse, the time-step check installed
                    self.assertEqual(O.iter, 2)
                else:
                    expected = error or 'is the last engine; put NewtonIntegrator'
                    with self.assertRaisesRegex(ValueError, expected):
                        O.step()
                    self.assertEqual(O.iter, 1)
                self.assertEqual(self.names(), names + (['NewtonIntegrator'] if between == 'assign' else []))
                loop = O.engines[2]
                self.assertEqual(sum(1 for c in loop.callbacks if type(c).__name__ == 'RollingTimeStepCheck'), 0 if error else 1)

    def test_a_plain_loop_without_an_engine_after_it_is_refused_by_the_check(self):
        p = Params(young=4e7, mu_s=0.8, mu_r=0.2, eta_r=0.3)
        ip2, law2 = functors('C', p)
        engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb()]), W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom()], [ip2], [law2])]
        with self.assertRaisesRegex(ValueError, r'\(.*Law2_ScGeom_EpsdPhys_Epsd.*\) is the last engine; put NewtonIntegrator'):
            W.Ip2_RollingMat_RollingMat_RollingPhys.checkEngines(engines)
        W.Ip2_RollingMat_RollingMat_RollingPhys.checkEngines(engines + [W.NewtonIntegrator()])
        fused = W.FusedInteractionLoop([W.Ig2_Sphere_Sphere_ScGeom()], [ip2], [law2])
        W.Ip2_RollingMat_RollingMat_RollingPhys.checkEngines(engines[:2] + [fused])


def tiny_scene():
    O.reset()
    mat = O.materials.append(W.FrictMat(young=1e7, density=2500))
    O.bodies.append([utils.sphere((0, 0, 0.01 * i), 0.004, material=mat) for i in range(3)])
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb()]),
                 W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom()], [W.Ip2_FrictMat_FrictMat_FrictPhys()], [W.Law2_ScGeom_FrictPhys_CundallStrack()]),
                 W.NewtonIntegrator(gravity=(0, 0, -9.81))]
    O.dt = 1e-5


class Checkpoints(unittest.TestCase):
    """What cannot be used is set aside, never deleted, and the run's own saves are kept."""

    def setUp(self):
        self.dir = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, self.dir, True)
        self.log = []

    def bogus(self, it):
        # a checkpoint of an older build: a sidecar whose scene does not load
        with open(os.path.join(self.dir, 'ckpt-%d.yade.gz' % it), 'wb') as f:
            f.write(b'not a scene')
        files.write_json(os.path.join(self.dir, 'ckpt-%d.json' % it), dict(iter=it, scene_file='ckpt-%d.yade.gz' % it,
                                                                           scene_sha256=checkpoint.sha256(os.path.join(self.dir, 'ckpt-%d.yade.gz' % it))))

    def test_unusable_checkpoints_are_set_aside_and_new_saves_kept(self):
        self.bogus(999999)
        self.bogus(888888)
        self.assertIsNone(checkpoint.resume(self.dir, self.log.append))
        aside = sorted(os.listdir(os.path.join(self.dir, 'set-aside')))
        self.assertEqual(len(aside), 4, aside)   # both sidecars and both scenes, kept
        tiny_scene()
        kept = []
        for n in range(4):
            O.run(10, True)
            checkpoint.save(self.dir, dict(series=n))
            kept.append(sorted(int(p.split('-')[-1][:-5]) for p in checkpoint.checkpoints(self.dir)))
        # before: the two older build's files held the two places, each new save deleted at once
        self.assertEqual(kept, [[10], [10, 20], [20, 30], [30, 40]])
        self.assertEqual(checkpoint.resume(self.dir, self.log.append)['series'], 3)
        self.assertEqual(len(os.listdir(os.path.join(self.dir, 'set-aside'))), 4)

    def test_a_truncated_record_reruns_the_job(self):
        with open(os.path.join(self.dir, 'record.json'), 'w') as f:
            f.write('{"angle_deg": 2')
        done, meta = checkpoint.finished_or_resume(self.dir, self.log.append)
        self.assertEqual((done, meta), (None, None))
        self.assertFalse(os.path.exists(os.path.join(self.dir, 'record.json')))
        self.assertEqual(len(os.listdir(os.path.join(self.dir, 'set-aside'))), 1)
        self.assertTrue(any('unreadable' in m for m in self.log))

    def test_another_jobs_directory_is_refused(self):
        want = dict(kind='repose', model='C', spec=dict(mu_r=0.1234564, seed=1, n_spheres=2000))
        files.write_json(os.path.join(self.dir, 'record.json'), dict(kind='repose', model='C', spec=dict(mu_r=0.1234561, seed=1, n_spheres=2000)))
        with self.assertRaisesRegex(RuntimeError, r'spec\.mu_r \(0\.1234561 stored, 0\.1234564 asked for\)'):
            checkpoint.finished_or_resume(self.dir, self.log.append, want)
        self.assertTrue(os.path.exists(os.path.join(self.dir, 'record.json')))   # touched nothing
        done, _ = checkpoint.finished_or_resume(self.dir, self.log.append, dict(want, spec=dict(want['spec'], mu_r=0.1234561)))
        self.assertEqual(done['spec']['mu_r'], 0.1234561)


def yade_exe():
    return os.environ.get('YADE_EXE') or sys.argv[0]


class KilledJob(unittest.TestCase):
    """A checkpointed job (the tiny sandpile of tests/batch/test_resume.sh)
    killed inside each step of its checkpoint saves and at random moments, started again after each
    kill, ends with a complete record: the uninterrupted run's, bit for bit up to its first resume, and
    the same trajectory to round-off just after it."""

    ARGS = ['--model=C', '--seed=3', '--discs=40', '--time=4', '--checkpoint=0.05', '--sample=0.005']
    JOB = 'C-seed3-n40-t4-s0.005'

    def run_job(self, runs, fault=None, kill_after=None):
        env = dict(os.environ, YADE_ROLLING_RUNS=runs, OMP_NUM_THREADS='1')
        env.pop('YADE_ROLLING_FAULT', None)
        if fault:
            env['YADE_ROLLING_FAULT'] = fault
        p = subprocess.Popen([yade_exe(), '-n', '-x', os.path.join(ROOT, 'scripts', 'sandpile_full.py')] + self.ARGS, env=env,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if kill_after is not None:
            try:
                p.wait(timeout=kill_after)
            except subprocess.TimeoutExpired:
                p.send_signal(signal.SIGKILL)   # our own child, by its pid
        out = p.communicate()[0]
        return p.returncode, out

    def test_killed_anywhere_it_finishes_with_the_same_record(self):
        work = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, work, True)
        t0 = time.time()
        rc, out = self.run_job(os.path.join(work, 'straight'))
        self.assertEqual(rc, 0, out[-2000:])
        straight = time.time() - t0
        a = json.load(open(os.path.join(work, 'straight', self.JOB, 'record.json')))
        runs = os.path.join(work, 'killed')
        rng = random.Random(38)
        # each point of a checkpoint's save (scene written, renamed, sidecar written), each half of a
        # whole-file write (the sidecar's), then kills at random moments
        faults = [('save:scene-written:2', None), ('save:scene-renamed:2', None), ('save:sidecar-written:3', None),
                  ('write:half:2', None), ('write:before-rename:3', None)]
        faults += [(None, rng.uniform(0.25, 0.45) * straight) for _ in range(3)]
        kills, resumed, logs = 0, [], []
        for fault, after in faults:
            rc, out = self.run_job(runs, fault, after)
            logs.append(out)
            if os.path.exists(os.path.join(runs, self.JOB, 'record.json')):
                break
            self.assertEqual(rc, -signal.SIGKILL, out[-2000:])
            kills += 1
            m = re.search(r'resumed from .* \(t = ([0-9.]+) s\)', out)
            if m:
                resumed.append(float(m.group(1)))
        rc, out = self.run_job(runs)
        logs.append(out)
        self.assertEqual(rc, 0, out[-2000:])
        m = re.search(r'resumed from .* \(t = ([0-9.]+) s\)', out)
        if m:
            resumed.append(float(m.group(1)))
        b = json.load(open(os.path.join(runs, self.JOB, 'record.json')))
        print('%d kills (%s), resumed at t = %s s; the straight run %.1f s' % (kills, ', '.join(f or 'random' for f, _ in faults[:kills]),
                                                                             ', '.join('%.3f' % t for t in resumed), straight))
        self.assertGreaterEqual(kills, 6)   # every point of a save and of a write, and a random moment at least (a loaded machine may finish before the later ones)
        self.assertTrue(resumed)
        self.assertEqual(len(a['t']), len(b['t']))
        self.assertLess(max(abs(x - y) for x, y in zip(a['t'], b['t'])), 1e-9)
        first = resumed[0]
        before = [i for i, t in enumerate(a['t']) if t <= first + 1e-6]
        self.assertEqual([a['kinetic'][i] for i in before], [b['kinetic'][i] for i in before])
        self.assertEqual([a['height'][i] for i in before], [b['height'][i] for i in before])
        k = len(before)
        self.assertLess(abs(a['kinetic'][k] - b['kinetic'][k]) / abs(a['kinetic'][k]), 1e-9)
        # each part of the run names the code that computed it
        self.assertEqual(len(b['provenance']['segments']), len(b['sessions']))
        # nothing left that a later run would take for a checkpoint
        for side in checkpoint.checkpoints(os.path.join(runs, self.JOB)):
            self.assertIsNotNone(files.read_json(side))


if __name__ == '__main__':
    unittest.main()
