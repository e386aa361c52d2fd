// Type A (directional constant torque): its per-contact step, goImpl, over the family and loop slots, and the
// dispatch of each family's law to it (RollingLawConstantTorque.hpp; the shared steps: RollingLawSteps.hpp).
#include "RollingLawConstantTorque.hpp"
#include "RollingLawSteps.hpp"

namespace yade {

YADE_PLUGIN((Law2_ScGeom_ConstantTorquePhys_ConstantTorque)(Law2_ScGeom_ConstantTorqueMindlinPhys_ConstantTorqueMindlin));

// Type A ------------------------------------------------------------------------------------------
template <class Family, class PhysT, bool Options>
ROLLING_PER_CONTACT bool Law2_ScGeom_ConstantTorquePhys_ConstantTorque::goImpl(Family family, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	auto&   geom = static_cast<ScGeom&>(*ig);
	auto&   phys = static_cast<PhysT&>(*ip);
	Contact c;
	if (!family.template contact<Options>(*this, ig, ip, geom, phys, I, c)) {
		if (Options && scene->trackEnergy) releaseOnOpening(phys, geom, I, 0, phys.rollingTorque);
		return false;
	}
	splitRelativeRotation(geom, c);
	const Vector3r M = kr::constantTorque<Real>(
	        c.rel.omegaRolling, phys.rollingFriction * phys.rollingRadius * c.fn, omegaThreshold, Options && limitToStep, phys.rollingInertia, scene->dt);
	if (Options && scene->trackEnergy) addPairRollingWork(I, phys, phys.rollingTorque, c.rel.omegaRolling);
	addTorquePair(phys, c, M);
	return family.template finish<Options, true>(*this, I, phys, geom, c);
}

template <class Sink> ROLLING_ALWAYS_INLINE bool Law2_ScGeom_ConstantTorquePhys_ConstantTorque::goWith(const Sink& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using P       = ConstantTorquePhys;
	using F       = LinearFamily<Sink>;
	const F f     = { sink };
	return (limitToStep || optionsOn(static_cast<const RollingPhys&>(*ip))) ? goImpl<F, P, true>(f, ig, ip, I) : goImpl<F, P, false>(f, ig, ip, I);
}

bool Law2_ScGeom_ConstantTorquePhys_ConstantTorque::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return goWith(SceneForces { scene->forces }, ig, ip, I); }
bool Law2_ScGeom_ConstantTorquePhys_ConstantTorque::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return goWith(sink, ig, ip, I);
}

bool Law2_ScGeom_ConstantTorquePhys_ConstantTorque::goWithoutOptions(const SceneForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using F = LinearFamily<SceneForces>;
	return goImpl<F, ConstantTorquePhys, false>(F { sink }, ig, ip, I);
}
bool Law2_ScGeom_ConstantTorquePhys_ConstantTorque::goWithoutOptions(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using F = LinearFamily<AccumulatedForces>;
	return goImpl<F, ConstantTorquePhys, false>(F { sink }, ig, ip, I);
}

template <class Sink> bool Law2_ScGeom_ConstantTorqueMindlinPhys_ConstantTorqueMindlin::hertzGo(const Sink& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using P = ConstantTorqueMindlinPhys;
	using F = MindlinFamily<Sink>;
	const F family { hertz.get(), sink };
	return (limitToStep || scene->trackEnergy) ? goImpl<F, P, true>(family, ig, ip, I) : goImpl<F, P, false>(family, ig, ip, I);
}
bool Law2_ScGeom_ConstantTorqueMindlinPhys_ConstantTorqueMindlin::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return hertzGo(SceneForces { scene->forces }, ig, ip, I); }
bool Law2_ScGeom_ConstantTorqueMindlinPhys_ConstantTorqueMindlin::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return hertzGo(sink, ig, ip, I);
}

} // namespace yade
