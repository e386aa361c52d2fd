// RollingTimeStepCheck: O.dt against the type C contacts' stable step (RollingTimeStepCheck.hpp).
#include "RollingCommon.hpp"
#include "RollingInputError.hpp"
#include "RollingIp2.hpp"
#include "RollingTimeStepCheck.hpp"
#include <core/Cell.hpp>
#include <core/InteractionLoop.hpp>
#include <core/Omega.hpp>
#include <core/Scene.hpp>
#include <core/State.hpp>
#include <pkg/dem/NewtonIntegrator.hpp>
#include <pkg/common/Box.hpp>
#include <pkg/common/Facet.hpp>
#include <pkg/common/Sphere.hpp>
#include <pkg/common/Wall.hpp>

#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <type_traits>
namespace yade {

YADE_PLUGIN((RollingTimeStepCheck));


// ------------------------------------------------------------------------------------------------
CREATE_LOGGER(RollingTimeStepCheck);

namespace {
	// f(phys) for a type C phys of either family, `otherwise` for any other phys
	template <class F> Real onEpsdPhys(const IPhys* phys, F f, Real otherwise)
	{
		if (const auto* p = dynamic_cast<const EpsdPhys*>(phys)) return f(*p);
		if (const auto* p = dynamic_cast<const EpsdMindlinPhys*>(phys)) return f(*p);
		return otherwise;
	}
} // namespace

Real RollingTimeStepCheck::pyStableTimeStep(Real kr_, Real Ir, Real eta)
{
	requireRange("RollingTimeStepCheck.stableTimeStep", "kr", kr_, 0, inf);
	requireRange("RollingTimeStepCheck.stableTimeStep", "Ir", Ir, 0, inf, true);
	requireRange("RollingTimeStepCheck.stableTimeStep", "eta", eta, 0, inf);
	return kr::stableTimeStep(kr_, Ir, eta);
}

Real RollingTimeStepCheck::stableStep(const Scene& scene, const Interaction& I)
{
	return onEpsdPhys(I.phys.get(), [&](const auto& phys) { return stableStep(scene, I, phys); }, inf);
}

Real RollingTimeStepCheck::pyContactStableStep(const shared_ptr<Interaction>& I)
{
	if (!I) throw std::invalid_argument("RollingTimeStepCheck.contactStableStep: interaction is None");
	if (!I->isReal()) return inf;
	return stableStep(*Omega::instance().getScene(), *I);
}

template <class PhysT> Real RollingTimeStepCheck::stableStep(const Scene& scene, const Interaction& I, const PhysT& phys)
{
	if (!(phys.kr > 0)) return inf;
	// Explicit limit of the contact's tangential oscillator: rolling spring on the relative rotation
	// and shear spring on the contact point's relative displacement, coupled through the arms. The
	// trace of M^-1 K bounds its largest eigenvalue from above (docs/models.md, "Time step"); the
	// rolling dashpot's rate C_r/I damps the rotation.
	Real invI = 0, invM = 0, armsOverI = 0;
	for (const Body::id_t id : { I.getId1(), I.getId2() }) {
		const Body& b    = *scene.bodies->body[id];
		const Body& body = rigidBody(scene, b);
		if (!body.isDynamic()) continue;
		const Real r  = id == I.getId1() ? phys.radius1 : phys.radius2; // 0 for a wall, facet or box
		const Real Ic = body.state->inertia.maxCoeff() + (b.isClumpMember() ? body.state->mass * (b.state->pos - body.state->pos).squaredNorm() : Real(0));
		invI += 1 / Ic;
		invM += 1 / body.state->mass;
		armsOverI += r * r / Ic;
	}
	const Real omega2 = phys.kr * invI + phys.ks * (invM + armsOverI);
	if (!(omega2 > 0)) return inf;
	const Real omega = math::sqrt(omega2), eta = phys.dampingCoefficient * invI / (2 * omega);
	return kr::stableTimeStepAt(omega, eta);
}

IntrCallback::FuncPtr RollingTimeStepCheck::stepInit()
{
	// on Hertz-Mindlin the contacts' stable steps fall as their overlaps grow: a pass every so often
	const bool due = followingContacts && scene->iter - lastPass >= followingContactsEvery;
	if (scene->dt == checkedDt && !recheck && !due) return nullptr;
	// O.dt changed, but not above any stable step known: passes without looking at the contacts
	if (!recheck && !due && scene->dt <= knownBound) {
		checkedDt = scene->dt;
		warned    = false;
		return nullptr;
	}
	recheck = false;
	// the mode of the Ip2 whose loop this check is in
	const Ip2_RollingMat_RollingMat_EpsdPhys* ip2 = nullptr;
	for (const auto& e : scene->engines)
		if (const auto* loop = dynamic_cast<const InteractionLoop*>(e.get())) {
			bool mine = false;
			for (const auto& c : loop->callbacks)
				mine = mine || c.get() == this;
			if (mine)
				for (const auto& f : loop->physDispatcher->functors)
					if (!ip2) ip2 = dynamic_cast<const Ip2_RollingMat_RollingMat_EpsdPhys*>(f.get());
		}
	checkedDt         = scene->dt;
	followingContacts = dynamic_cast<const Ip2_RollingMat_RollingMat_EpsdMindlinPhys*>(ip2) != nullptr;
	if (!ip2 || ip2->timeStepCheck == "off") return nullptr;
	worstStableStep = inf;
	worstContact    = Vector2i(-1, -1);
	const Interaction* worst = nullptr;
	for (const auto& I : *scene->interactions) {
		if (!I->isReal()) continue;
		const Real s = stableStep(*scene, *I);
		if (s < worstStableStep) {
			worstStableStep = s;
			worstContact    = Vector2i(I->getId1(), I->getId2());
			worst           = I.get();
		}
	}
	++passes;
	lastPass   = scene->iter;
	knownBound = worstStableStep;
	if (!(scene->dt > worstStableStep)) {
		warned = false;
		return nullptr;
	}
	const auto& p   = static_cast<const RotStiffFrictPhys&>(*worst->phys);
	const Real  Cr  = onEpsdPhys(worst->phys.get(), [](const auto& phys) { return phys.dampingCoefficient; }, std::numeric_limits<Real>::quiet_NaN());
	auto        num = [](Real v) {
                std::ostringstream o;
                o << static_cast<double>(v);
                return o.str();
	};
	message = "O.dt = " + num(scene->dt) + " s is " + num(scene->dt / worstStableStep) + " times the stable step of type C contact #"
	        + std::to_string(worstContact[0]) + "+#" + std::to_string(worstContact[1]) + ", " + num(worstStableStep) + " s (k_r = " + num(p.kr)
	        + " N m/rad, k_s = " + num(p.ks) + " N/m, C_r = " + num(Cr)
	        + " N m s/rad): above it the rolling spring cannot come to rest and chatters at its cap, like type A. Lower O.dt below "
	        + num(worstStableStep) + " s (yade_rolling.models.stable_dt()['stable']), or k_r (rollingFriction, Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessRule), or set "
	          "Ip2_RollingMat_RollingMat_EpsdPhys.timeStepCheck = 'off'.";
	if (ip2->timeStepCheck == "raise") {
		checkedDt = std::numeric_limits<Real>::quiet_NaN(); // raised again at the next step until it is fixed
		// (serial, before the loop's parallel region: the step is abandoned before any force)
		RollingInputError::abandonStep(scene, message);
	}
	if (!warned) LOG_WARN(message);
	warned = true;
	return nullptr;
}

void RollingTimeStepCheck::contactMade(Real dt, Real s)
{
	Real bound;
	__atomic_load(&knownBound, &bound, __ATOMIC_RELAXED);
	if (s < bound) {
#pragma omp critical(yade_rolling_time_step_bound)
		if (s < knownBound) __atomic_store(&knownBound, &s, __ATOMIC_RELAXED);
	}
	if (dt > s) __atomic_store_n(&recheck, true, __ATOMIC_RELAXED);
}

} // namespace yade
