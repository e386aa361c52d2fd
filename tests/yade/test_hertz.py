"""The four classes on Hertz-Mindlin contacts: the contact family is a choice of its own
(Params.family), the rolling arithmetic the linear family's (one goImpl per class over the family).

Tolerances as for the linear family (tests/yade/test_cases.py: 0.5 % on Case 1/2 stop time and
distance, 2 % on Case 0's mu_r): the stop time v0/(mu_r g) does not depend on the normal law."""
import math
import unittest

import yade
import yade.wrapper as W
from yade import utils

from yade_rolling import energy_audit, scenarios
from yade_rolling.models import HERTZ_MODELS, Params, ROLLING_MODELS, check_engines, functors, material

O = yade.Omega()
TOL = 0.005
ENERGY_TOL = 0.01   # as tests/yade/test_stability.py


def viscous(damping):
    """Mindlin's viscous damping: None (off), a number (betan = betas = it) or a dict of its attributes"""
    return {} if damping is None else (damping if isinstance(damping, dict) else dict(betan=damping, betas=damping))


def column(model, damping=None, mu_r=0.0, n=6, r=0.005):
    """n spheres dropped in a column on a box floor, alternately offset so that they roll off each
    other: normal and shear forces, rolling and collisions. Hertz-Mindlin functors of `model`."""
    O.reset()
    p = Params(family='hertz', young=1e7, poisson=0.3, mu_r=mu_r, eta_r=0.3)
    mat = O.materials.append(material(p))
    O.bodies.append(utils.box((0, 0, -r), (0.1, 0.1, r), fixed=True, material=mat))
    z = 0.999 * r
    for i in range(n):
        # touching from the start (an overlap of 1e-3 r), offset so that they push each other sideways
        x, y = 0.3 * r * (i % 2), 0.1 * r * (i % 3)
        if i:
            dx, dy = x - prev[0], y - prev[1]
            z = prev[2] + math.sqrt((1.999 * r) ** 2 - dx * dx - dy * dy)
        prev = (x, y, z)
        O.bodies.append(utils.sphere(prev, r, material=mat))
    ip2, law2 = functors(model, p)
    hertz_ip2 = ip2 if model == 'none' else ip2.hertz
    for k, v in viscous(damping).items():
        setattr(hertz_ip2, k, v)
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Box_Aabb()]),
                 W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Box_Sphere_ScGeom()], [ip2], [law2]),
                 W.NewtonIntegrator(damping=0, gravity=(0, 0, -9.81))]
    O.dt = 2e-6
    return p


def periodic_cloud(model, calc_energy=False, damping=None, L=0.02):
    """A 4 x 4 x 4 lattice of spheres pressed together (overlap about 1 % of r) in a periodic cube
    that its velocity gradient compresses and shears, positions jittered, with velocities and spins
    of their own, no gravity: contacts inside the cell and across each face, rolling and sliding.
    Hertz-Mindlin functors of `model` with mu_r = 0 (and mu_rv = 0)."""
    import random
    O.reset()
    O.periodic = True
    O.cell.setBox(L, L, L)
    O.cell.velGrad = ((-2.0, 0, 0.5), (0, -1.0, 0), (0, 0, -1.0))
    p = Params(family='hertz', young=1e7, poisson=0.3, mu_r=0.0, eta_r=0.3)
    mat = O.materials.append(material(p))
    O.materials[0].viscousRollingFriction = 0
    rnd = random.Random(3)
    s = L / 4
    for i in range(64):
        c = [s * (0.5 + (i // 4 ** k) % 4) + rnd.uniform(-0.002, 0.002) * s for k in range(3)]
        b = utils.sphere(c, 0.505 * s * rnd.uniform(0.99, 1.01), material=mat)
        b.state.vel = tuple(rnd.uniform(-0.05, 0.05) for _ in range(3))
        b.state.angVel = tuple(rnd.uniform(-20, 20) for _ in range(3))
        O.bodies.append(b)
    ip2, law2 = functors(model, p)
    mindlin = law2 if model == 'none' else law2.hertz
    mindlin.calcEnergy = calc_energy
    for k, v in viscous(damping).items():
        setattr(ip2 if model == 'none' else ip2.hertz, k, v)
    O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb()]),
                 W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom()], [ip2], [law2]),
                 W.NewtonIntegrator(damping=0, gravity=(0, 0, 0))]
    O.dt = 2e-6


def mindlin_energies(law):
    return (law.frictionDissipation, law.shearEnergy, law.normDampDissip, law.shearDampDissip)


def trajectory(steps=3000):
    O.run(steps, True)
    return [tuple(b.state.pos) + tuple(b.state.vel) + tuple(b.state.angVel) for b in O.bodies]


class HertzFamily(unittest.TestCase):
    def test_no_rolling_resistance_is_mindlin_bit_for_bit(self):
        # mu_r = 0 (and mu_rv = 0): each class adds a zero torque to Law2_ScGeom_MindlinPhys_Mindlin's
        # forces: the same trajectory, bit for bit, without Mindlin's damping and with each of its two
        for damping in (None, 0.2, dict(betan=0.3), dict(beta=0.5)):
            column('none', damping)
            ref = trajectory()
            self.assertGreater(len([i for i in O.interactions if i.isReal]), 3)
            for model in ROLLING_MODELS:
                column(model, damping)
                O.materials[0].viscousRollingFriction = 0
                got = trajectory()
                self.assertEqual(got, ref, '%s, damping %s' % (model, damping))
        # (and the comparison can fail: with mu_r = 0.2, type C's torque changes the trajectory)
        column('C', None, mu_r=0.2)
        self.assertNotEqual(trajectory(), ref)

    def test_periodic_cell_and_mindlin_options_bit_for_bit(self):
        # The family computes Mindlin's forces itself (its viscous damping too) and hands the contact
        # to Mindlin's own go() for adhesion, energy terms and moment: both paths against Mindlin
        # alone, mu_r = 0, in a deforming periodic cell (the moments from the radii, the dashpot's
        # velocity with the image's shift, pairs across the boundary), and with Mindlin's calcEnergy
        # (Mindlin's path), energies compared too
        for calc_energy, damping in ((False, None), (False, 0.2), (True, 0.2)):
            periodic_cloud('none', calc_energy, damping)
            ref = trajectory(2000)
            ref_energy = mindlin_energies(O.engines[2].lawDispatcher.functors[0])
            crossing = [i for i in O.interactions if i.isReal and i.cellDist != (0, 0, 0)]
            self.assertGreater(len(crossing), 0)
            for model in ROLLING_MODELS:
                periodic_cloud(model, calc_energy, damping)
                got = trajectory(2000)
                self.assertEqual(got, ref, '%s, calcEnergy %s, damping %s' % (model, calc_energy, damping))
                self.assertEqual(mindlin_energies(O.engines[2].lawDispatcher.functors[0].hertz), ref_energy, model)
            if calc_energy:
                self.assertGreater(ref_energy[1], 0)   # the energy terms were computed (shear energy, normal dashpot)
                self.assertGreater(ref_energy[2], 0)

    def test_engines_pair_and_families_do_not_mix(self):
        column('C', mu_r=0.2)
        check_engines(O)
        # Hertz Ip2 with the linear family's Law2: refused before the run, and by the functors
        p = Params(family='hertz')
        ip2 = functors('C', p)[0]
        O.engines[2].lawDispatcher.functors = [W.Law2_ScGeom_EpsdPhys_Epsd()]
        O.engines[2].physDispatcher.functors = [ip2]
        with self.assertRaises(ValueError) as ctx:
            check_engines(O)
        self.assertIn('Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin', str(ctx.exception))
        with self.assertRaises(ValueError):
            for _ in range(3):
                O.step()

    def test_refused_options(self):
        for ip2kw, words in ((dict(twisting=True), 'twisting'), ):
            column('A', mu_r=0.2)
            for k, v in ip2kw.items():
                setattr(O.engines[2].physDispatcher.functors[0], k, v)
            with self.assertRaises(ValueError) as ctx:
                for _ in range(3):
                    O.step()
            self.assertIn(words, str(ctx.exception))
        column('C', mu_r=0.2)
        O.engines[2].physDispatcher.functors[0].hertz.krot = 1.0
        with self.assertRaises(ValueError) as ctx:
            for _ in range(3):
                O.step()
        self.assertIn('krot', str(ctx.exception))

    def test_type_C_stiffness_follows_the_contact(self):
        # k_r = 2.25 k_n mu_r^2 R_r^2 with the Hertz tangent k_n of this step, C_r with it
        column('C', mu_r=0.2)
        O.run(2000, True)
        checked = 0
        for I in O.interactions:
            if not I.isReal or I.phys.kn <= 0:
                continue
            ph = I.phys
            self.assertAlmostEqual(ph.kr / (2.25 * ph.kn * 0.04 * ph.rollingRadius ** 2), 1.0, delta=1e-12)
            self.assertAlmostEqual(ph.dampingCoefficient / (0.3 * 2 * math.sqrt(ph.rollingInertia * ph.kr)), 1.0, delta=1e-12)
            checked += 1
        self.assertGreater(checked, 3)

    def test_save_load_resumes_same_trajectory(self):
        import tempfile, os
        column('C', mu_r=0.2)
        O.run(1000, True)
        f = os.path.join(tempfile.mkdtemp(), 'h.yade')
        O.save(f)
        ref = trajectory(1000)
        O.load(f)
        self.assertEqual(trajectory(1000), ref)


class HertzCases(unittest.TestCase):
    def test_case1_stop_A_C(self):
        # C's spring is loaded elastically before it slips at the cap, by theta_m = mu_r R_r f_n / k_r.
        # On Hertz at this load (E = 1e7 Pa, f_n = m g) the tangent k_n is 1.3e3 N/m, 37 times the
        # linear family's E r, so theta_m is 37 times larger (1.8e-3 rad) and C stops 0.5 % early:
        # with a stiffer material (E = 1e9 Pa: k_n 21.5 times larger) C is within the linear family's
        # 0.5 %; at E = 1e7 the tolerance is 1 %, A and D (no spring) keep 0.5 %.
        # (D against a wall is A bit for bit: tests/yade/test_cases.py; not run again here)
        for model, young, tol in (('A', 1e7, TOL), ('C', 1e7, 2 * TOL), ('C', 1e9, TOL)):
            r = scenarios.rolling_on_wall(model, Params(family='hertz', dim='3D', young=young), slope_deg=0, t_after=0.15)
            for key in ('t_stop', 'distance'):
                err = r.error(key)
                print('hertz case 1 %s E=%g %s: measured %.6g, analytic %.6g, error %.3f %%'
                      % (model, young, key, r.measured[key], r.analytic[key], 100 * err))
                self.assertLess(abs(err), tol)

    def test_case1_B_never_stops(self):
        r = scenarios.rolling_on_wall('B', Params(family='hertz', dim='3D', mu_rv=2.0), slope_deg=0, t_after=0.0)
        self.assertIsNone(r.measured['t_stop'])
        rate, expected = r.measured['decay_rate'], r.analytic['decay_rate']
        print('hertz case 1 B: decay rate %.5g, analytic %.5g' % (rate, expected))
        self.assertLess(abs(rate - expected) / expected, 0.02)

    def test_case2_C_holds_A_creeps(self):
        rc = scenarios.rolling_on_wall('C', Params(family='hertz', dim='3D'), slope_deg=10, t_after=0.4)
        ra = scenarios.rolling_on_wall('A', Params(family='hertz', dim='3D'), slope_deg=10, t_after=0.4)
        for r in (rc, ra):
            for key in ('t_stop', 'distance'):
                print('hertz case 2 %s %s: error %.3f %%' % (r.model, key, 100 * r.error(key)))
                self.assertLess(abs(r.error(key)), TOL)
        self.assertTrue(rc.measured['holds'], 'C must hold below arctan mu_r on Hertz: creep %g' % rc.measured['creep_speed'])
        self.assertLess(ra.measured['creep_speed'], -10 * max(abs(rc.measured['creep_speed']), 1e-7))

    def test_case0_recovers_mu_r(self):
        # type C, the class with the elastic phase the normal law changes (A's torque does not depend on it)
        for model in ('C',):
            r = scenarios.critical_angle(model, Params(family='hertz', dim='3D', mu_r=0.2), iterations=9)
            err = abs(r.measured['tan_beta'] - 0.2) / 0.2
            print('hertz case 0 %s: tan(beta) %.4f' % (model, r.measured['tan_beta']))
            self.assertLess(err, 0.02)


def mindlin_law():
    """The Law2_ScGeom_MindlinPhys_Mindlin doing the Hertz-Mindlin part of the scene's law."""
    law = [e for e in O.engines if isinstance(e, W.InteractionLoop)][0].lawDispatcher.functors[0]
    return law.hertz if hasattr(law, 'hertz') else law


def hertz_energy_total():
    """O.energy.total() (kinetic, gravity, the rolling terms) plus Mindlin's own books (calcEnergy):
    normal elastic energy, shear elastic energy, sliding and viscous dissipation."""
    h = mindlin_law()
    return O.energy.total() + h.normElastEnergy() + h.shearEnergy + h.frictionDissipation + h.normDampDissip + h.shearDampDissip


class HertzStability(unittest.TestCase):
    """tests/yade/test_stability.py's hard cases that apply, on Hertz-Mindlin contacts: stiff contacts,
    a fast impact with spin, a contact opening and closing, a heap at rest. The energy balance is
    hertz_energy_total(); the baseline is Law2_ScGeom_MindlinPhys_Mindlin alone on the same scene."""

    def sphere(self, model, p, omega0=0.0, v0=0.0, lift=0.0):
        _, b = scenarios.particle_on_wall(model, p, lift=lift)
        O.bodies[b].state.angVel = (0, omega0, 0)
        O.bodies[b].state.vel = (v0, 0, 0)
        mindlin_law().calcEnergy = True
        if model != 'none':
            # hertz's energy methods before any step and contact (crashed before our law set hertz's scene;
            # YADE's own law alone has no scene until its first step, so it is not called there)
            self.assertEqual(mindlin_law().normElastEnergy(), 0.0)
        return b

    def books(self, b, chunks, steps):
        """(relative rise, relative fall, relative change at the end, contacts counted) of hertz_energy_total."""
        O.trackEnergy = True
        O.run(3, True)
        e0 = hertz_energy_total()
        peak = trough = e0
        contacts = 0
        for _ in range(chunks):
            scenarios.advance(steps)
            e = hertz_energy_total()
            peak, trough = max(peak, e), min(trough, e)
            contacts += O.interactions.countReal()
        s = O.bodies[b].state
        self.assertTrue(all(math.isfinite(v) for v in tuple(s.pos) + tuple(s.vel) + tuple(s.angVel)))
        return (peak - e0) / e0, (e0 - trough) / e0, (hertz_energy_total() - e0) / e0, contacts

    def test_stiff_contacts(self):
        # Case 1 at E = 1e10 Pa for 0.01 s (slip and rolling): the books close to 1e-5 for every class
        for model in ('none',) + ROLLING_MODELS:
            b = self.sphere(model, Params(family='hertz', young=1e10), v0=1.0)
            O.dt = 0.1 * utils.PWaveTimeStep()
            rise, fall, _, _ = self.books(b, 20, int(0.0005 / O.dt))
            print('hertz stiff %s: energy rise %.2g, fall %.2g' % (model, rise, fall))
            self.assertLess(rise, 1e-4, model)
            self.assertLess(fall, 1e-4, model)
            self.assertLess(O.bodies[b].state.vel[0], 0.99, model)   # it did slip and slow down

    def test_high_speed_impact_with_spin(self):
        """20 m/s impact at 2000 rad/s, about 20 steps of contact, audited ledger by ledger (energy_audit:
        each ledger against the work its force did). Without sliding friction every ledger but C's closes
        (Mindlin alone: 6e-5, the normal ledger's); C's rolling ledger gains 0.4 %: its k_r follows the
        Hertz tangent k_n, which changes by tens of times within the impact, and an incremental spring
        whose stiffness falls while it unloads gives back more than it took (not rescaled when k_r
        falls, as LAMMPS's mindlin_rescale does for the shear spring; docs/models.md). With friction,
        Mindlin's own shear ledger is off by itself (alone +2.1 %: its sliding dissipation misses the
        energy the shrinking cap takes from the shear spring), and the rolling torque changes the slip
        it books (A and D -2.7 %, B and C -0.2 %): the audit puts every per cent of that difference in
        Mindlin's shear ledger, and none in the rolling ledger except C's 0.7 %."""
        def impact(model, mu_s):
            b = self.sphere(model, Params(family='hertz', v0=0.0, eta_r=1.0, mu_s=mu_s), omega0=2000.0, lift=0.002)
            O.bodies[b].state.vel = (3.0, 0, -20.0)
            O.dt = 0.2 * utils.PWaveTimeStep()
            O.trackEnergy = True
            O.run(3, True)
            a = energy_audit.run(4000)
            self.assertGreater(O.bodies[b].state.vel[2], 0, model)   # it bounced off the wall
            self.assertLess(abs(a['kinetic_closure']), 1e-10 * a['start'], model)   # the audit counted every force
            return a
        for mu_s in (0.0, 0.8):
            base = impact('none', mu_s)
            e0 = base['start']
            for model in ROLLING_MODELS:
                a = impact(model, mu_s)
                err = {k: v / e0 for k, v in a['errors'].items()}
                print('hertz impact mu_s=%g %s: drift %+.5f (Mindlin alone %+.5f); ledger errors normal %+.5f, shear %+.5f, rolling %+.6f'
                      % (mu_s, model, a['drift'] / e0, base['drift'] / e0, err['normal'], err['shear'], err['rolling']))
                # ours: exact for A, B, D (measured 0); C's falling-stiffness spring (measured +0.41 %, +0.67 %)
                self.assertLess(abs(err['rolling']), 1e-2 if model == 'C' else 1e-6, model)
                self.assertAlmostEqual(err['normal'], base['errors']['normal'] / e0, delta=1e-5, msg=model)
                # the rest of the difference from Mindlin alone is in Mindlin's shear ledger
                rest = (a['drift'] - base['drift']) - (a['errors']['shear'] - base['errors']['shear']) - a['errors']['rolling']
                self.assertLess(abs(rest) / e0, 1e-4, model)
                if model != 'B':
                    self.assertGreater(a['ledgers']['rolling'], 0, model)

    def test_contact_opening_and_closing(self):
        # bouncing with spin: the contact opens and closes many times (C's spring reset each time);
        # Mindlin alone books a rise of 2.1 %, the rolling terms may add at most ENERGY_TOL either way
        def bounce(model):
            b = self.sphere(model, Params(family='hertz', v0=0.0), omega0=30.0, lift=1e-5)
            O.dt = 2.5e-6
            rise, fall, _, contacts = self.books(b, 300, 80)
            self.assertGreater(contacts, 5)
            self.assertLess(contacts, 295)
            return rise, fall
        base_rise, base_fall = bounce('none')
        for model in ROLLING_MODELS:
            rise, fall = bounce(model)
            print('hertz bounce %s: energy rise %.4f, fall %.4f (Mindlin alone %.4f, %.4f)' % (model, rise, fall, base_rise, base_fall))
            self.assertLess(rise, base_rise + ENERGY_TOL, model)
            self.assertLess(fall, base_fall + ENERGY_TOL, model)

    def test_heap_at_rest_with_C(self):
        """120 spheres settling in a box on Hertz-Mindlin with type C (local damping 0.2 as the linear
        family's heap; Mindlin's viscous damping off, its default). Its slowest mode, a rocking of the
        heap with a period near 0.2 s, decays slowly: measured largest kinetic energy 1.4e-7 J over
        0.5-1.0 s, 4.5e-10 J over 2.5-3.0 s (1/15 of the bound below), 203 contacts. (Mindlin alone,
        without rolling resistance, rolls into a denser heap of 284 contacts at rest.)"""
        import numpy as np
        p = Params(family='hertz', mu_r=0.3, young=2e6, damping=0.2)
        O.reset()
        mat = O.materials.append(material(p))
        O.bodies.append([utils.wall(0, axis=2, sense=1, material=mat), utils.wall(-0.006, axis=0, material=mat),
                         utils.wall(0.048, axis=0, material=mat), utils.wall(-0.006, axis=1, material=mat),
                         utils.wall(0.048, axis=1, material=mat)])
        rnd = np.random.RandomState(3)
        r = 0.005
        for i in range(120):
            x, y, z = (i % 5) * 0.0105, (i // 5 % 5) * 0.0105, 0.006 + (i // 25) * 0.0105
            O.bodies.append(utils.sphere((x + rnd.uniform(-5e-4, 5e-4), y + rnd.uniform(-5e-4, 5e-4), z), r * rnd.uniform(0.9, 1.0), material=mat))
        ip2, law2 = functors('C', p)
        O.engines = [W.ForceResetter(), W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()]),
                     W.InteractionLoop([W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Wall_Sphere_ScGeom()], [ip2], [law2]),
                     W.NewtonIntegrator(damping=p.damping, gravity=(0, 0, -9.81))]
        O.dt = 0.3 * utils.PWaveTimeStep()
        ke = []
        for _ in range(30):
            O.run(int(0.1 / O.dt), True)
            ke.append(utils.kineticEnergy())
        early, late = max(ke[4:10]), max(ke[24:30])   # 0.5-1.0 s and 2.5-3.0 s
        finite = all(math.isfinite(c) for b in O.bodies for c in tuple(b.state.pos) + tuple(b.state.angVel))
        self.assertTrue(finite)
        pot = 120 * 1056 * 4 / 3 * math.pi * r ** 3 * 9.81 * 0.01   # potential energy scale of the heap [J]
        print('hertz heap C: largest kinetic energy %.3g J over 0.5-1.0 s, %.3g J over 2.5-3.0 s (%d steps, %d contacts)'
              % (early, late, O.iter, O.interactions.countReal()))
        self.assertGreater(O.interactions.countReal(), 150)
        self.assertLess(late, 1e-6 * pot, ke)
        self.assertLess(late, 0.1 * early, ke)


if __name__ == '__main__':
    unittest.main()
