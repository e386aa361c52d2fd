// Type B (viscous): its per-contact step, goImpl, over the family and loop slots, and the
// dispatch of each family's law to it (RollingLawViscous.hpp; the shared steps: RollingLawSteps.hpp).
#include "RollingLawViscous.hpp"
#include "RollingLawSteps.hpp"

namespace yade {

YADE_PLUGIN((Law2_ScGeom_ViscousRollingPhys_ViscousRolling)(Law2_ScGeom_ViscousRollingMindlinPhys_ViscousRollingMindlin));

// Type B ------------------------------------------------------------------------------------------
void Law2_ScGeom_ViscousRollingPhys_ViscousRolling::postLoad(Law2_ScGeom_ViscousRollingPhys_ViscousRolling&)
{
	// (the base's postLoad is called before this one by YADE's callPostLoad)
	kr::RollingSpeed parsed = speedDef;
	acceptOrRestore(std::tie(rollingSpeed), std::tie(acceptedRollingSpeed), [&] { parsed = parseRollingSpeed(rollingSpeed); });
	speedDef = parsed;
}

template <class Family, class PhysT, bool Options, bool Objective>
ROLLING_PER_CONTACT bool Law2_ScGeom_ViscousRollingPhys_ViscousRolling::goImpl(Family family, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	auto&   geom = static_cast<ScGeom&>(*ig);
	auto&   phys = static_cast<PhysT&>(*ip);
	Contact c;
	if (!family.template contact<Options>(*this, ig, ip, geom, phys, I, c)) {
		if (Options && scene->trackEnergy) releaseOnOpening(phys, geom, I, 0, phys.rollingTorque);
		return false;
	}
	splitRelativeRotation(geom, c);
	Vector3r M;
	if (Objective)
		M = kr::viscousTorqueObjective<Real>(c.rel.omegaRolling, phys.viscousRollingFriction, phys.rollingRadius, c.fn, omegaThreshold);
	else {
		const Real speed = kr::rollingSpeed<Real>(
		        speedDef, c.rel.omegaRolling, phys.rollingRadius, c.s1->angVel, phys.radius1, c.s2->angVel, phys.radius2, geom.normal);
		M = kr::viscousTorque<Real>(c.rel.omegaRolling, phys.viscousRollingFriction, phys.rollingRadius, c.fn, speed, omegaThreshold);
	}
	if (Options && scene->trackEnergy) addPairRollingWork(I, phys, phys.rollingTorque, c.rel.omegaRolling);
	addTorquePair(phys, c, M);
	return family.template finish<Options, true>(*this, I, phys, geom, c);
}

template <class Sink> ROLLING_ALWAYS_INLINE bool Law2_ScGeom_ViscousRollingPhys_ViscousRolling::goWith(const Sink& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using P              = ViscousRollingPhys;
	using F              = LinearFamily<Sink>;
	const F    f         = { sink };
	const bool objective = speedDef == kr::RollingSpeed::Objective;
	if (optionsOn(static_cast<const RollingPhys&>(*ip))) return objective ? goImpl<F, P, true, true>(f, ig, ip, I) : goImpl<F, P, true, false>(f, ig, ip, I);
	return objective ? goImpl<F, P, false, true>(f, ig, ip, I) : goImpl<F, P, false, false>(f, ig, ip, I);
}

bool Law2_ScGeom_ViscousRollingPhys_ViscousRolling::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return goWith(SceneForces { scene->forces }, ig, ip, I); }
bool Law2_ScGeom_ViscousRollingPhys_ViscousRolling::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return goWith(sink, ig, ip, I);
}

template <class Sink> bool Law2_ScGeom_ViscousRollingMindlinPhys_ViscousRollingMindlin::hertzGo(const Sink& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using P              = ViscousRollingMindlinPhys;
	using F              = MindlinFamily<Sink>;
	const F    f         = { hertz.get(), sink };
	const bool objective = speedDef == kr::RollingSpeed::Objective;
	if (scene->trackEnergy) return objective ? goImpl<F, P, true, true>(f, ig, ip, I) : goImpl<F, P, true, false>(f, ig, ip, I);
	return objective ? goImpl<F, P, false, true>(f, ig, ip, I) : goImpl<F, P, false, false>(f, ig, ip, I);
}
bool Law2_ScGeom_ViscousRollingMindlinPhys_ViscousRollingMindlin::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return hertzGo(SceneForces { scene->forces }, ig, ip, I); }
bool Law2_ScGeom_ViscousRollingMindlinPhys_ViscousRollingMindlin::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return hertzGo(sink, ig, ip, I);
}

} // namespace yade
