// The per-contact steps the four classes share, inlined into each class's go() (RollingLaw*.cpp): the
// linear law's forces and the torques applied (members of Law2_ScGeom_RollingPhys_Rolling), and the
// two contact families (the family slot of RollingLaws.hpp). Included by the laws' .cpp files only.
#pragma once

#include "RollingCommon.hpp"
#include "RollingInputError.hpp"
#include "RollingLaws.hpp"
#include <core/Cell.hpp>
#include <core/InteractionLoop.hpp>
#include <core/Scene.hpp>
#include <core/State.hpp>
#include <pkg/common/Sphere.hpp>

#include <sstream>
#include <string>

namespace yade {

ROLLING_ALWAYS_INLINE void Law2_ScGeom_RollingPhys_Rolling::splitRelativeRotation(const ScGeom& geom, Contact& c)
{
	c.rel = kr::splitRelativeRotation<Real>(c.s1->angVel - c.s2->angVel, geom.normal);
}

template <class PhysT> ROLLING_ALWAYS_INLINE void Law2_ScGeom_RollingPhys_Rolling::addTorquePair(PhysT& phys, Contact& c, const Vector3r& torqueOn1)
{
	phys.rollingTorque = torqueOn1;
	c.moment1          = torqueOn1; // moment2 = -moment1 is implied (finish<Options, /*Pair*/ true>)
}

template <class PhysT>
__attribute__((noinline, cold)) bool Law2_ScGeom_RollingPhys_Rolling::nonFinite(const Interaction* I, const PhysT& phys, const ScGeom& geom, Real normalForce) const
{
	auto num = [](Real v) {
		std::ostringstream o;
		o << static_cast<double>(v);
		return o.str();
	};
	const std::string message = "contact #" + std::to_string(I->getId1()) + "+#" + std::to_string(I->getId2()) + " (" + phys.getClassName() + ", "
	        + getClassName() + ") produced a force or torque that is not finite (or beyond 1e100 in magnitude, where the integration overflows) at iteration " + std::to_string(scene->iter)
	        + " (normal force " + num(normalForce) + " N); k_n = " + num(phys.kn)
	        + " N/m, k_s = " + num(phys.ks) + " N/m, k_r = " + num(phys.kr) + " N m/rad, mu_r = " + num(phys.rollingFriction) + ", overlap "
	        + num(geom.penetrationDepth) + " m, O.dt = " + num(scene->dt)
	        + " s. That step was not integrated: the bodies, O.iter and O.time are as at the end of the last good step, and the contact "
	          "is made anew from the materials at the next step. Usual causes: O.dt above the contact's stable step (see "
	          "yade_rolling.models.stable_dt()) or a stiffness or coefficient whose magnitude overflows.";
	RollingInputError::scheduleNonFinite(scene, RollingInputError::loopHolding(scene, this), message);
	return false;
}

template <class PhysT>
void Law2_ScGeom_RollingPhys_Rolling::addPairRollingWork(const Interaction* I, PhysT& phys, const Vector3r& lastTorque, const Vector3r& omegaNow, Real alsoDissipated)
{
	addRollingDissipation(I, alsoDissipated + lastStepWork(lastTorque, optionalState(phys).omegaPrev, omegaNow));
}

template <class PhysT>
void Law2_ScGeom_RollingPhys_Rolling::releaseOnOpening(
        PhysT& phys, const ScGeom& geom, const Interaction* I, Real rollingSpringEnergy, const Vector3r& lastDissipativeTorque, const Vector3r* torque2)
{
	Real        work     = rollingSpringEnergy;
	const auto& optional = phys.optional;
	if (optional) {
		// last step's dissipative torque acted up to now: counted as at any other step
		const auto& bodies = scene->bodies->body;
		const auto& w1     = bodies[I->getId1()]->state->angVel;
		const auto& w2     = bodies[I->getId2()]->state->angVel;
		if (torque2) work += lastStepWork(lastDissipativeTorque, optional->omegaPrev, w1) + lastStepWork(*torque2, optional->omega2Prev, w2);
		else
			work += lastStepWork(lastDissipativeTorque, optional->omegaPrev, kr::tangentialPart<Real>(w1 - w2, geom.normal));
		if (phys.ktw > 0) {
			const Real t = optional->twistTorque;
			if (t != 0) addEnergy(I, t * t / (2 * phys.ktw), energyKey::twistDissip, twistDissipIx, /*reset*/ false);
		}
	}
	addRollingDissipation(I, work);
}

// The contact-family slot ---------------------------------------------------------------------------
// contact(): the normal and shear part, filling c (fn, s1, s2); false when the contact is gone.
// finish(): the rolling torque (c.moment1, and c.moment2 when not Pair: type D) and the family's
// forces applied; false (nothing applied) for a non-finite result (Law2_ScGeom_RollingPhys_Rolling::
// nonFinite). rollingStiffness(): type C's k_r now. Options = false compiles every optional effect
// out (normal dashpot, twisting, energy): run when none is on (optionsOn), and by goWithoutOptions.

// Linear (Law2_ScGeom_FrictPhys_CundallStrack's arithmetic, fused with the rolling torque: one
// force and one torque per particle, handed to the loop slot, which also turns the contact's vectors)
template <class Sink> struct LinearFamily {
	Sink sink; // where the forces go: SceneForces (InteractionLoop) or AccumulatedForces (FusedInteractionLoop)
	template <bool Options, class Law, class PhysT>
	ROLLING_ALWAYS_INLINE bool contact(Law& law, shared_ptr<IGeom>&, shared_ptr<IPhys>&, ScGeom& geom, PhysT& phys, Interaction* I, Law2_ScGeom_RollingPhys_Rolling::Contact& c) const
	{
		// Normal and shear forces: the same arithmetic, in the same order, as
		// Law2_ScGeom_FrictPhys_CundallStrack::go (YADE 2025.2.0), so that with no rolling resistance the trajectory is
		// bit-for-bit that of YADE's linear law (tested); done here so that the rolling torque joins the
		// shear torque in a single addTorque per particle.
		if (geom.penetrationDepth < 0) {
			if (!law.neverErase) return false;
			phys.shearForce  = Vector3r::Zero();
			phys.normalForce = Vector3r::Zero();
		}
		// turned first, while no value is held in a register across ScGeom::rotate's call (it clobbers
		// them all); the same operations as after the normal force, so the same bits
		Vector3r&  shearForce = sink.rotate(geom, phys.shearForce);
		const Real un         = math::max(geom.penetrationDepth, Real(0));
		c.fn                  = phys.kn * un; // = |F_n|
		phys.normalForce      = c.fn * geom.normal;
		shearForce -= phys.ks * geom.shearIncrement();
		const Real maxFs = phys.normalForce.squaredNorm() * math::pow(phys.tangensOfFrictionAngle, 2);
		if (shearForce.squaredNorm() > maxFs) {
			const Real ratio = math::sqrt(maxFs) / shearForce.norm();
			// (Options = false runs only while O.trackEnergy is off: its test is compiled out there)
			if ((Options && law.scene->trackEnergy) || law.traceEnergy) {
				const Vector3r trial = shearForce;
				shearForce *= ratio;
				const Real dissip = ((1 / phys.ks) * (trial - shearForce)).dot(shearForce); // plastic slip times the force
				if (law.traceEnergy) law.plasticDissipation += dissip;
				else if (dissip > 0)
					law.addEnergy(I, dissip, energyKey::plastDissip, law.plastDissipIx, /*reset*/ false);
			} else
				shearForce *= ratio;
		}
		if ((Options && law.scene->trackEnergy) || law.traceEnergy) // as the linear law does
			law.addEnergy(I, 
			        0.5 * (phys.normalForce.squaredNorm() / phys.kn + shearForce.squaredNorm() / phys.ks), energyKey::elastPotential, law.elastPotentialIx, /*reset*/ true);

		// the body vector read directly: Body::byId is an out-of-line call into libyade (two per contact)
		const auto& bodies = law.scene->bodies->body;
		c.s1               = bodies[I->getId1()]->state.get();
		c.s2               = bodies[I->getId2()]->state.get();
		c.force            = -phys.normalForce - shearForce;

		if (Options) {
			c.normalDampingForce = 0;
			if (phys.normalDampingCoefficient > 0) {
				// approach speed of the centres along n (n points from 1 to 2); spin adds nothing along n.
				// Across a periodic boundary particle 2's image moves with the cell's velocity too (what
				// ScGeom::getIncidentVel adds for the shear increment). The dashpot acts along n through the
				// centres (no torque), never pulling harder than the elastic push (no tensile normal force).
				Vector3r relVel = c.s2->vel - c.s1->vel;
				if (law.scene->isPeriodic) relVel += law.scene->cell->intrShiftVel(I->cellDist);
				const Real vn        = relVel.dot(geom.normal);
				c.normalDampingForce = math::max(-phys.normalDampingCoefficient * vn, -c.fn);
				if (law.scene->trackEnergy) law.addEnergy(I, -c.normalDampingForce * vn * law.scene->dt, energyKey::normDampDissip, law.normDampDissipIx, /*reset*/ false);
			}
		}
		return true;
	}
	template <bool Options, bool Pair, class Law, class PhysT>
	ROLLING_ALWAYS_INLINE bool finish(Law& law, const Interaction* I, PhysT& phys, const ScGeom& geom, Law2_ScGeom_RollingPhys_Rolling::Contact& c) const
	{
		if (Options && phys.ktw > 0) {
			// (a ktw given from Python to a contact made without twisting finds a zero cap: no twisting torque)
			auto&          state = optionalState(phys);
			const Real     cap   = state.twistingFriction * phys.rollingRadius * c.fn;
			const auto     step  = kr::twistUpdate<Real>(state.twistTorque, c.rel.twistRate, phys.ktw, cap, state.twistDampingCoefficient, law.scene->dt);
			const Vector3r torque = (state.twistTorque + step.dampingTorque) * geom.normal;
			c.moment1 += torque;
			if (!Pair) c.moment2 -= torque;
			if (law.scene->trackEnergy) {
				const Real dissip = step.plasticWork - step.dampingTorque * c.rel.twistRate * law.scene->dt;
				if (dissip != 0) law.addEnergy(I, dissip, energyKey::twistDissip, law.twistDissipIx, false);
				law.addEnergy(I, state.twistTorque * state.twistTorque / (2 * phys.ktw), energyKey::twistElastic, law.twistElasticIx, /*reset*/ true);
			}
		}
		// The moments of the contact force, as Law2_ScGeom_FrictPhys_CundallStrack computes them, taken
		// only now: the rolling arithmetic above then runs with fewer values held in registers.
		Vector3r torque1, torque2;
		if (law.sphericalBodies) {
			torque1 = (geom.radius1 - 0.5 * geom.penetrationDepth) * geom.normal.cross(c.force) + c.moment1;
			torque2 = (geom.radius2 - 0.5 * geom.penetrationDepth) * geom.normal.cross(c.force);
		} else {
			const Vector3r pos2 = law.scene->isPeriodic ? Vector3r(c.s2->se3.position + law.scene->cell->hSize * I->cellDist.cast<Real>()) : c.s2->se3.position;
			torque1             = (geom.contactPoint - c.s1->se3.position).cross(c.force) + c.moment1;
			torque2             = -(geom.contactPoint - pos2).cross(c.force);
		}
		if (Pair) torque2 -= c.moment1;
		else
			torque2 += c.moment2;
		// the normal dashpot acts through the centres: in the force, not in the moments
		const Vector3r force1 = Options ? Vector3r(c.force - c.normalDampingForce * geom.normal) : c.force, force2 = -force1;
		// One test per contact for a result that is not finite or absurdly large: squared norms summed (no
		// term can cancel another, as the components of one vector can) of the force and the torque on 1,
		// and of D's own torque on 2 (for A, B, C the torque on 2 is the force's moment about 2 minus the
		// same rolling torque, bounded by the two). The bound is not the largest double but 1e100 (N, N m):
		// a finite torque of 1e296 turns into a spin whose square overflows NewtonIntegrator's rotation,
		// which is past this point; no physical contact comes within 80 orders of magnitude of it (a square
		// beyond 1e308 is inf: caught too).
		Real sum = force1.squaredNorm() + torque1.squaredNorm();
		if constexpr (!Pair) sum += c.moment2.squaredNorm(); // (adding a constant +0 is not free: -0 + 0 is +0)
		if (nonFiniteSum(sum)) return law.nonFinite(I, phys, geom, c.fn);
		// The sink takes references: handing it copies keeps c itself out of memory (were its
		// address to escape, every member written above would be stored to the stack first).
		sink.apply(I->getId1(), I->getId2(), force1, force2, torque1, torque2);
		return true;
	}
	template <class PhysT> static ROLLING_ALWAYS_INLINE Real rollingStiffness(PhysT& phys) { return phys.kr; }
};

// Hertz-Mindlin. For an overlapping contact without adhesion, energy terms or Mindlin's own moment,
// the family computes Law2_ScGeom_MindlinPhys_Mindlin's normal and shear forces itself, viscous
// damping included, in its order (bit for bit with mu_r = 0, tested), and applies them with the
// rolling torque: one addForce and one addTorque per particle, instead of Mindlin's own go() and two
// more addTorque calls (docs/performance.md). The other cases (adhesion, calcEnergy, includeMoment, a
// contact apart) go to Mindlin's own go(), the one implementation of those options, and only the
// rolling torques are added after it.
// (refuseOnHertz and adoptCurrentScene: RollingLaws.hpp)
template <class Sink> struct MindlinFamily {
	Law2_ScGeom_MindlinPhys_Mindlin* hertz;
	Sink                             sink; // where the family's own forces go (Mindlin's go() applies its own to the container)
	template <bool Options, class Law, class PhysT>
	ROLLING_ALWAYS_INLINE bool contact(Law& law, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, ScGeom& geom, PhysT& phys, Interaction* I, Law2_ScGeom_RollingPhys_Rolling::Contact& c) const
	{
		if (!hertz) {
			RollingInputError::schedule(law.scene, RollingInputError::loopHolding(law.scene, &law), law.getClassName() + ".hertz is None: give it a Law2_ScGeom_MindlinPhys_Mindlin.");
			return false;
		}
		adoptScene(*hertz, law.scene);
		const auto& bodies    = law.scene->bodies->body;
		const bool  ownForces = geom.penetrationDepth >= 0 && !hertz->includeAdhesion && !hertz->calcEnergy && !hertz->includeMoment;
		c.forceApplied        = !ownForces;
		if (!ownForces && !hertz->go(ig, ip, I)) return false;
		const Body& b1 = *bodies[I->getId1()];
		const Body& b2 = *bodies[I->getId2()];
		c.s1           = b1.state.get();
		c.s2           = b2.state.get();
		// the caps' load: the elastic Hertz force, in the arithmetic of the own-forces path (Mindlin's
		// normalForce carries its dashpot and adhesion here)
		if (!ownForces) c.fn = geom.penetrationDepth > 0 ? Vector3r((phys.kno * math::pow(geom.penetrationDepth, 1.5)) * geom.normal).norm() : Real(0);
		else if (phys.betan != 0. || phys.betas != 0. || phys.beta != 0.) // Mindlin's useDamping
			dampedHertzMindlin(law.scene, geom, phys, I, b1, b2, c);
		else
			plainHertzMindlin<false>(law.scene, geom, phys, I, b1, b2, c);
		return true;
	}
	// the damped case out of line: inlined beside the undamped one, its registers would be the
	// undamped contact's cost too (docs/performance.md)
	static __attribute__((noinline)) void dampedHertzMindlin(const Scene* scene, ScGeom& geom, MindlinPhys& phys, const Interaction* I, const Body& b1, const Body& b2, Law2_ScGeom_RollingPhys_Rolling::Contact& c)
	{
		plainHertzMindlin<true>(scene, geom, phys, I, b1, b2, c);
	}
	// Law2_ScGeom_MindlinPhys_Mindlin::go's arithmetic (YADE 2025.2.0) for an overlapping contact without adhesion,
	// energy or moment, in its order; Damped: its viscous damping (betan/betas or beta) on. c.force
	// is the force on particle 1, c.fn the magnitude of the elastic normal force (the caps' load;
	// Mindlin's normalForce keeps its viscous part)
	template <bool Damped>
	static ROLLING_ALWAYS_INLINE void plainHertzMindlin(const Scene* scene, ScGeom& geom, MindlinPhys& phys, const Interaction* I, const Body& b1, const Body& b2, Law2_ScGeom_RollingPhys_Rolling::Contact& c)
	{
		const Real dt     = scene->dt;
		const Real uN     = geom.penetrationDepth;
		const Real rootUn = math::pow(uN, 0.5); // Mindlin takes this power twice (kn, ks): the same value
		phys.normalForce  = (phys.kno * math::pow(uN, 1.5)) * geom.normal;
		phys.kn           = 3. / 2. * phys.kno * rootUn; // tangent stiffnesses, for the time stepper and type C
		phys.ks           = phys.kso * rootUn;
		Real cn = 0, cs = 0;
		if (Damped) {
			const State& s1 = *c.s1;
			const State& s2 = *c.s2;
			// the equivalent mass: the dynamic body's alone against a body that does not move
			const Real mbar = (!b1.isDynamic() && b2.isDynamic()) ? s2.mass
			                                                      : ((!b2.isDynamic() && b1.isDynamic()) ? s1.mass : (s1.mass * s2.mass / (s1.mass + s2.mass)));
			if (phys.betan != 0. || phys.betas != 0.) { // constant restitution (fractions of the critical damping)
				cn = 2. * math::sqrt(mbar * phys.kn) * phys.betan;
				cs = 2. * math::sqrt(mbar * phys.ks) * phys.betas;
			} else { // beta: restitution depending on the impact velocity
				const Real A = 2.0 * phys.beta * math::pow(phys.kno / mbar, -0.4) / 3;
				cn           = A * phys.kn;
				cs           = A * phys.kn;
			}
		}
		// Mindlin's shear displacement increment is (shearIncrement/dt)*dt, rounded as it rounds it
		const Vector3r incidentVs   = geom.shearIncrement() / dt;
		const Vector3r du           = incidentVs * dt;
		Vector3r&      shearElastic = geom.rotate(phys.shearElastic);
		shearElastic                = shearElastic - phys.ks * du;
		if (Damped) {
			c.fn = phys.normalForce.norm(); // the caps' load: elastic, before the dashpot
			// normal dashpot on the approach velocity (across a periodic boundary with the image's shift),
			// never pulling: at most cancelling the elastic force
			const Vector3r shift2     = scene->isPeriodic ? scene->cell->intrShiftPos(I->cellDist) : Vector3r::Zero();
			const Vector3r shiftVel   = scene->isPeriodic ? scene->cell->intrShiftVel(I->cellDist) : Vector3r::Zero();
			const Vector3r incidentV  = geom.getIncidentVel(c.s1, c.s2, dt, shift2, shiftVel, false);
			const Vector3r incidentVn = geom.normal.dot(incidentV) * geom.normal;
			phys.normalViscous        = cn * incidentVn;
			const Vector3r normTemp   = phys.normalForce - phys.normalViscous;
			if (normTemp.dot(geom.normal) < 0.0) {
				phys.normalForce   = Vector3r::Zero();
				phys.normalViscous = phys.normalViscous + normTemp;
			} else
				phys.normalForce -= phys.normalViscous;
		}
		Vector3r& usElastic = geom.rotate(phys.usElastic);
		usElastic -= du;
		geom.rotate(phys.usTotal) -= du; // elastic and plastic, kept as Mindlin keeps it
		phys.isSliding    = false;
		phys.shearViscous = Vector3r::Zero();
		// Mindlin's Coulomb cap is on the normal force with its dashpot
		const Real fnTotal = phys.normalForce.norm();
		if (!Damped) c.fn = fnTotal;
		const Real maxFs = fnTotal * phys.tangensOfFrictionAngle;
		if (shearElastic.squaredNorm() > maxFs * maxFs) {
			phys.isSliding   = true;
			const Real ratio = maxFs / shearElastic.norm();
			shearElastic *= ratio;
			usElastic *= ratio;
			phys.shearForce = shearElastic;
		} else if (Damped) { // the shear dashpot, below the Coulomb cap only
			phys.shearViscous = cs * incidentVs;
			phys.shearForce   = shearElastic - phys.shearViscous;
		} else
			phys.shearForce = shearElastic;
		c.force = -phys.normalForce - phys.shearForce;
	}
	template <bool Options, bool Pair, class Law, class PhysT>
	ROLLING_ALWAYS_INLINE bool finish(Law& law, const Interaction* I, PhysT& phys, const ScGeom& geom, Law2_ScGeom_RollingPhys_Rolling::Contact& c) const
	{
		Vector3r torque1 = c.moment1;
		Vector3r torque2 = Pair ? Vector3r(-c.moment1) : c.moment2;
		if (!c.forceApplied) {
			// the moments of the contact force as Mindlin takes them: about the centres from the contact
			// point, or in a periodic cell (positions not wrapped) from the radii
			if (!law.scene->isPeriodic) {
				torque1 += (geom.contactPoint - c.s1->se3.position).cross(c.force);
				torque2 -= (geom.contactPoint - c.s2->se3.position).cross(c.force);
			} else {
				torque1 += (geom.radius1 - 0.5 * geom.penetrationDepth) * geom.normal.cross(c.force);
				torque2 += (geom.radius2 - 0.5 * geom.penetrationDepth) * geom.normal.cross(c.force);
			}
		}
		// the same one test per contact as the linear family's: a non-finite force or rolling torque
		// leaves the sum non-finite
		// (Mindlin's go() applied its force itself: its normalForce and shearForce are that force)
		const Vector3r force = c.forceApplied ? Vector3r(phys.normalForce + phys.shearForce) : c.force;
		const Real     sum   = force.squaredNorm() + torque1.squaredNorm() + (Pair ? Real(0) : c.moment2.squaredNorm());
		if (nonFiniteSum(sum)) return law.nonFinite(I, phys, geom, c.fn);
		if (c.forceApplied) { // Mindlin's go() has applied the force and its moments: only the rolling torques
			law.scene->forces.addTorque(I->getId1(), torque1);
			law.scene->forces.addTorque(I->getId2(), torque2);
		} else
			sink.apply(I->getId1(), I->getId2(), c.force, Vector3r(-c.force), torque1, torque2);
		return true;
	}
	// the rule's k_r with this step's tangent stiffnesses (Law2_ScGeom_MindlinPhys_Mindlin stores
	// them in kn and ks), and the dashpot with it; 'given' keeps its constant k_r
	template <class PhysT> static ROLLING_ALWAYS_INLINE Real rollingStiffness(PhysT& phys)
	{
		if (phys.krPerKn != 0 || phys.krPerKs != 0) {
			phys.kr                 = phys.krPerKn * phys.kn + phys.krPerKs * phys.ks;
			phys.dampingCoefficient = kr::rollingDampingCoefficient<Real>(phys.rollingDamping, phys.rollingInertia, phys.kr);
		}
		return phys.kr;
	}
};

} // namespace yade
