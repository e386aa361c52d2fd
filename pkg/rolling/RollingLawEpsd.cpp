// Type C (elastic-plastic spring-dashpot): its per-contact step, goImpl, over the family and loop slots, and the
// dispatch of each family's law to it (RollingLawEpsd.hpp; the shared steps: RollingLawSteps.hpp).
#include "RollingLawEpsd.hpp"
#include "RollingLawSteps.hpp"

namespace yade {

YADE_PLUGIN((Law2_ScGeom_EpsdPhys_Epsd)(Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin));

// Type C ------------------------------------------------------------------------------------------
template <class Family, class PhysT, bool Options, bool Dashpot>
ROLLING_PER_CONTACT bool Law2_ScGeom_EpsdPhys_Epsd::goImpl(Family family, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	auto&      geom   = static_cast<ScGeom&>(*ig);
	auto&      phys   = static_cast<PhysT&>(*ip);
	const bool energy = Options && scene->trackEnergy;
	Vector3r   lastDamping; // last step's dashpot torque: what was applied minus its spring part (energy only)
	if (energy) lastDamping = phys.rollingTorque - phys.springTorque;
	Contact c;
	if (!family.template contact<Options>(*this, ig, ip, geom, phys, I, c)) {
		// the spring's energy is released, and the dashpot's last torque did its work
		if (energy) releaseOnOpening(phys, geom, I, kr::springEnergy<Real>(phys.springTorque, phys.kr), lastDamping);
		return false;
	}
	// M^k carried with the contact: onto this step's tangent plane, turned by the pair's mean spin about n
	kr::carryWithContact<Real>(phys.springTorque, geom.normal, (Real(0.5) * scene->dt) * geom.normal.dot(c.s1->angVel + c.s2->angVel));
	splitRelativeRotation(geom, c);
	const Real cap  = phys.rollingFriction * phys.rollingRadius * c.fn;
	const Real kr_  = Family::rollingStiffness(phys);
	const auto step = kr::epsdUpdate<Real, Dashpot>(phys.springTorque, c.rel.omegaRolling, kr_, cap, phys.dampingCoefficient, phys.plasticDamping, scene->dt);
	phys.fullyMobilised = step.fullyMobilised;
	if (energy) {
		addPairRollingWork(I, phys, lastDamping, c.rel.omegaRolling, step.plasticWork);
		addEnergy(I, kr::springEnergy<Real>(phys.springTorque, phys.kr), energyKey::rollElastic, rollElasticIx, /*reset*/ true);
	}
	if (Dashpot) addTorquePair(phys, c, phys.springTorque - step.dashpot * c.rel.omegaRolling);
	else
		addTorquePair(phys, c, phys.springTorque);
	return family.template finish<Options, true>(*this, I, phys, geom, c);
}

template <class Sink> ROLLING_ALWAYS_INLINE bool Law2_ScGeom_EpsdPhys_Epsd::goWith(const Sink& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using P           = EpsdPhys;
	using F           = LinearFamily<Sink>;
	const F     f     = { sink };
	const auto& phys  = static_cast<const P&>(*ip);
	if (optionsOn(phys)) return goImpl<F, P, true, true>(f, ig, ip, I); // the dashpot tested per contact inside
	return notPlusZero(phys.dampingCoefficient) ? goImpl<F, P, false, true>(f, ig, ip, I) : goImpl<F, P, false, false>(f, ig, ip, I);
}

bool Law2_ScGeom_EpsdPhys_Epsd::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return goWith(SceneForces { scene->forces }, ig, ip, I); }
bool Law2_ScGeom_EpsdPhys_Epsd::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return goWith(sink, ig, ip, I);
}

bool Law2_ScGeom_EpsdPhys_Epsd::goWithoutOptions(const SceneForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using F = LinearFamily<SceneForces>;
	return goImpl<F, EpsdPhys, false, false>(F { sink }, ig, ip, I);
}
bool Law2_ScGeom_EpsdPhys_Epsd::goWithoutOptions(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using F = LinearFamily<AccumulatedForces>;
	return goImpl<F, EpsdPhys, false, false>(F { sink }, ig, ip, I);
}

template <class Sink> bool Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin::hertzGo(const Sink& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using P   = EpsdMindlinPhys;
	using F   = MindlinFamily<Sink>;
	const F f = { hertz.get(), sink };
	// (the dashpot coefficient changes with k_r at every step: tested inside)
	return scene->trackEnergy ? goImpl<F, P, true, true>(f, ig, ip, I) : goImpl<F, P, false, true>(f, ig, ip, I);
}
bool Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return hertzGo(SceneForces { scene->forces }, ig, ip, I); }
bool Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return hertzGo(sink, ig, ip, I);
}

// (FusedInteractionLoop's contact arrays report type C's through it)
template bool Law2_ScGeom_RollingPhys_Rolling::nonFinite<EpsdPhys>(const Interaction*, const EpsdPhys&, const ScGeom&, Real) const;

} // namespace yade
