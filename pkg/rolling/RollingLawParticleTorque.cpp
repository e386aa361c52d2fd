// Type D (contact-independent): its per-contact step, goImpl, over the family and loop slots, and the
// dispatch of each family's law to it (RollingLawParticleTorque.hpp; the shared steps: RollingLawSteps.hpp).
#include "RollingLawParticleTorque.hpp"
#include "RollingLawSteps.hpp"

namespace yade {

YADE_PLUGIN((Law2_ScGeom_ParticleTorquePhys_ParticleTorque)(Law2_ScGeom_ParticleTorqueMindlinPhys_ParticleTorqueMindlin));

// Type D ------------------------------------------------------------------------------------------
template <class Family, class PhysT, bool Options>
ROLLING_PER_CONTACT bool Law2_ScGeom_ParticleTorquePhys_ParticleTorque::goImpl(Family family, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	auto&   geom = static_cast<ScGeom&>(*ig);
	auto&   phys = static_cast<PhysT&>(*ip);
	Contact c;
	if (!family.template contact<Options>(*this, ig, ip, geom, phys, I, c)) {
		if (Options && scene->trackEnergy) releaseOnOpening(phys, geom, I, 0, phys.rollingTorque, &phys.torque2);
		return false;
	}
	// no relative rolling here: each sphere's own spin; the relative twist only if twisting is on
	if (Options) c.rel.twistRate = phys.ktw > 0 ? (c.s1->angVel - c.s2->angVel).dot(geom.normal) : 0;
	// each sphere's torque from its own angular velocity and its own radius; no reaction. A wall or
	// facet has radius 0, hence a zero cap and a zero torque: no test needed.
	const auto M = kr::particleTorques<Real>(c.s1->angVel, c.s2->angVel, geom.normal, phys.rollingFriction, c.fn, phys.radius1, phys.radius2, omegaThreshold);
	if (Options && scene->trackEnergy) {
		auto& state = optionalState(phys);
		addRollingDissipation(I, lastStepWork(phys.rollingTorque, state.omegaPrev, c.s1->angVel) + lastStepWork(phys.torque2, state.omega2Prev, c.s2->angVel));
	}
	phys.rollingTorque = M.onParticle1;
	phys.torque2       = M.onParticle2;
	c.moment1          = M.onParticle1;
	c.moment2          = M.onParticle2;
	return family.template finish<Options, false>(*this, I, phys, geom, c);
}

template <class Sink> ROLLING_ALWAYS_INLINE bool Law2_ScGeom_ParticleTorquePhys_ParticleTorque::goWith(const Sink& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using P   = ParticleTorquePhys;
	using F   = LinearFamily<Sink>;
	const F f = { sink };
	return optionsOn(static_cast<const RollingPhys&>(*ip)) ? goImpl<F, P, true>(f, ig, ip, I) : goImpl<F, P, false>(f, ig, ip, I);
}

bool Law2_ScGeom_ParticleTorquePhys_ParticleTorque::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return goWith(SceneForces { scene->forces }, ig, ip, I); }
bool Law2_ScGeom_ParticleTorquePhys_ParticleTorque::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return goWith(sink, ig, ip, I);
}

template <class Sink> bool Law2_ScGeom_ParticleTorqueMindlinPhys_ParticleTorqueMindlin::hertzGo(const Sink& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using P   = ParticleTorqueMindlinPhys;
	using F   = MindlinFamily<Sink>;
	const F f = { hertz.get(), sink };
	return scene->trackEnergy ? goImpl<F, P, true>(f, ig, ip, I) : goImpl<F, P, false>(f, ig, ip, I);
}
bool Law2_ScGeom_ParticleTorqueMindlinPhys_ParticleTorqueMindlin::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return hertzGo(SceneForces { scene->forces }, ig, ip, I); }
bool Law2_ScGeom_ParticleTorqueMindlinPhys_ParticleTorqueMindlin::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return hertzGo(sink, ig, ip, I);
}

} // namespace yade
