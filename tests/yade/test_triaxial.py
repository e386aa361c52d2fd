"""The periodic triaxial test at a reduced size: 300 spheres to 10 % axial strain. What is
asserted is the trend the literature reports and that survives this size: the critical-state friction
angle rises with mu_r (measured for C: 16.2 deg at mu_r = 0, 19.7 deg at 0.2; the scatter of a 300-sphere
cell is about a degree). The full-size record (2000 spheres, 30 %, every class and mu_r) is made by
`bash scripts/run.sh triaxial` and read by the report."""
import math
import unittest

from yade_rolling import triaxial


class ReducedTriaxial(unittest.TestCase):
    def test_critical_state_angle_rises_with_mu_r_for_C(self):
        rec = {mu: triaxial.run('C', triaxial.TriaxialSpec(n_spheres=300, mu_r=mu, axial_strain=0.1), progress=False) for mu in (0.0, 0.2)}
        for mu, r in rec.items():
            print('triaxial C mu_r=%g: phi_peak %.2f deg, phi_cs %.2f deg, psi_max %s, coordination %.2f, mobilised %s, %d steps, %.0f s'
                  % (mu, r['phi_peak_deg'], r['phi_cs_deg'], r['psi_max_deg'], r['coordination_final'], r['mobilised_final'], r['steps'], r['wall_time']))
            self.assertLess(r['inertial_number'], 1e-3)   # quasi-static, as stated
            self.assertGreater(r['rows'][-1]['axial'], 0.1)
            self.assertTrue(all(math.isfinite(x['sigma1']) for x in r['rows']))
            # the confining stress is held while z is compressed (the controller's tolerance, loosely)
            self.assertLess(abs(r['rows'][-1]['sigma3'] / 1e5 - 1), 0.05, r['rows'][-1])
            self.assertGreater(r['phi_peak_deg'], 10)
            # the cost record is there (its values depend on the machine's load: not asserted in a physics test)
            self.assertGreater(r['cpu_time'], 0)
            self.assertGreater(r['wall_time'], 0)
        self.assertGreater(rec[0.2]['phi_cs_deg'] - rec[0.0]['phi_cs_deg'], 1.5)
        self.assertIsNone(rec[0.0]['mobilised_final'])             # no cap at mu_r = 0
        self.assertGreater(rec[0.2]['mobilised_final'], 0.05)     # some contacts roll at the cap

    def test_chatter_of_A_in_spins_not_of_C(self):
        # the reduced version of records/triaxial_noise.json: a 300-sphere cell sheared to 3 %, then the
        # strain held. Spins that flip sign at every step give a jitter of 2 (A measured 1.70 here, 1.70
        # at full size); smoothly evolving spins give dt (d omega/dt)/omega << 1 (C measured 0.001, 0.016
        # at full size). The bounds sit far from both and from each other.
        jitter = {}
        for m in ('A', 'C'):
            triaxial.run(m, triaxial.TriaxialSpec(n_spheres=300, mu_r=0.2, axial_strain=0.03), progress=False)
            f = triaxial.fluctuations(steps=300, spin_every=5)
            print('triaxial %s mu_r=0.2 held: spin jitter %.4f, stress noise %.2e' % (m, f['spin_jitter'], f['stress_noise']))
            self.assertTrue(math.isfinite(f['stress_noise']) and f['stress_noise'] > 0)
            jitter[m] = f['spin_jitter']
        self.assertGreater(jitter['A'], 1.0)
        self.assertLess(jitter['C'], 0.1)
        with self.assertRaisesRegex(ValueError, 'window'):
            triaxial.fluctuations(steps=300, window=50)
        with self.assertRaisesRegex(ValueError, 'steps'):
            triaxial.fluctuations(steps=5)

    def test_hertz_family(self):
        # the same test on Hertz-Mindlin contacts (TriaxialSpec.family): type C's Hertz phys on every
        # contact, each contact's normal stiffness the Hertz tangent 3/2 k_no sqrt(u) of its overlap (to
        # round-off), the confining stress held; at the same E the contacts overlap more than the linear
        # ones (measured at 300 spheres, 10 %: 5.0 % of r against 0.9 %)
        r = triaxial.run('C', triaxial.TriaxialSpec(n_spheres=300, mu_r=0.2, axial_strain=0.03, family='hertz'), progress=False)
        self.assertEqual(r['family'], 'hertz')
        self.assertEqual(r['spec']['family'], 'hertz')
        self.assertLess(abs(r['rows'][-1]['sigma3'] / 1e5 - 1), 0.05, r['rows'][-1])
        self.assertGreater(r['phi_peak_deg'], 10)
        real = [I for I in triaxial.O.interactions if I.isReal]
        self.assertGreater(len(real), 300)
        overlaps = []
        for I in real:
            self.assertEqual(type(I.phys).__name__, 'EpsdMindlinPhys')
            u = I.geom.penetrationDepth
            self.assertAlmostEqual(I.phys.kn / (1.5 * I.phys.kno * math.sqrt(u)), 1.0, delta=1e-12)
            overlaps.append(u / min(I.geom.refR1, I.geom.refR2))
        print('triaxial C on Hertz, mu_r=0.2 to 3 %%: phi_peak %.2f deg, mean overlap %.2f %% of r' % (r['phi_peak_deg'], 100 * sum(overlaps) / len(overlaps)))

    def test_bad_input(self):
        with self.assertRaisesRegex(ValueError, 'mu_r'):
            triaxial.build('C', triaxial.TriaxialSpec(mu_r=-1))
        with self.assertRaisesRegex(ValueError, 'model'):
            triaxial.build('E', triaxial.TriaxialSpec())
        with self.assertRaisesRegex(ValueError, 'TriaxialSpec.family'):
            triaxial.build('C', triaxial.TriaxialSpec(family='hooke'))
        with self.assertRaisesRegex(ValueError, "'cohfrict'.*family must be 'linear'"):
            triaxial.build('cohfrict', triaxial.TriaxialSpec(family='hertz'))


if __name__ == '__main__':
    unittest.main()
