"""The lifted-cylinder repose test (yade_rolling.repose) on both contact families, in miniature: the
scene it builds, its phases, its bookkeeping of spheres, and the finished record reused."""
import math
import os
import tempfile
import unittest

import yade
import yade.wrapper as W

from yade_rolling import repose

O = yade.Omega()
N = 200


def tiny(family, **kw):
    # 200 spheres, a short settling, a fast lift and a short rest: every phase in a few seconds
    return repose.ReposeSpec(n_spheres=N, family=family, settle_time=0.1, lift_speed=0.3, rest_time=0.3, **kw)


class Scene(unittest.TestCase):
    def test_column_in_its_cylinder_on_its_base(self):
        for family in ('linear', 'hertz'):
            spec = tiny(family)
            cylinder = repose.build('C', spec)
            poured = [b for b in O.bodies if isinstance(b.shape, W.Sphere) and b.dynamic]
            base = [b for b in O.bodies if isinstance(b.shape, W.Sphere) and not b.dynamic]
            self.assertEqual(len(poured), N)
            # every poured sphere inside the cylinder, above the base's tops (z = 0); radii within +-10 %
            for b in poured:
                self.assertLess(math.hypot(b.state.pos[0], b.state.pos[1]) + b.shape.radius, spec.cylinder_radius)
                self.assertGreater(b.state.pos[2] - b.shape.radius, 0.0)
                self.assertLessEqual(abs(b.shape.radius / spec.radius - 1), spec.polydispersity + 1e-12)
            # the base covers its disc: as many spheres as lattice sites within it, tops at 0
            self.assertGreater(len(base), 0.8 * math.pi * spec.base_radius ** 2 / (2.1 * spec.radius) ** 2)
            self.assertTrue(all(abs(b.state.pos[2] + b.shape.radius) < 1e-15 for b in base))
            self.assertEqual(len(cylinder), 2 * 24)   # two triangles per side segment
            O.run(3000, True)   # the lowest layer has landed: contacts made on the family's laws, no refusal
            real = [I for I in O.interactions if I.isReal]
            self.assertGreater(len(real), 50)
            # the normal dashpot where each family keeps it: Mindlin's betan, or RollingMat's
            if family == 'hertz':
                self.assertEqual(O.materials[0].normalDamping, 0.0)
                self.assertTrue(all(I.phys.betan == spec.normal_damping for I in real))
            else:
                self.assertTrue(all(I.phys.normalDampingCoefficient > 0 for I in real))

    def test_whole_run_and_its_record_reused(self):
        for family in ('linear', 'hertz'):
            with tempfile.TemporaryDirectory() as work:
                spec = tiny(family)
                rec = repose.run('C', spec, workdir=os.path.join(work, 'job'), progress=False)
                # the phases in order, the cylinder gone at the end, every sphere counted once
                phases = [r['phase'] for r in rec['rows']]
                self.assertEqual(phases[0], 'fill')
                self.assertEqual(sorted(set(phases), key=phases.index), ['fill', 'lift', 'rest'])
                self.assertFalse(any(isinstance(b.shape, W.Facet) for b in O.bodies if b))
                self.assertEqual(rec['spheres_on_base'] + rec['fallen'], N)
                self.assertIsNotNone(rec['angle_deg'])
                self.assertTrue(10 < rec['angle_deg'] < 45, rec['angle_deg'])   # a heap, not a heap's spill or a column
                self.assertGreater(rec['height_m'], 2 * spec.radius)
                self.assertEqual(len(rec['profile']['rho']), len(rec['profile']['top']))
                self.assertTrue(os.path.exists(os.path.join(work, 'job', 'record.json')))
                # started again, the finished job only reports its record: nothing is rerun
                again = repose.run('C', spec, workdir=os.path.join(work, 'job'), progress=False)
                self.assertEqual(again['angle_deg'], rec['angle_deg'])
                self.assertEqual(again['finished'], rec['finished'])


if __name__ == '__main__':
    unittest.main()
