// The Law2 base of the rolling classes (RollingLaws.hpp): its attributes' checks, the refusal of the
// base class as a law, the energy bookkeeping, and what the Hertz-Mindlin laws refuse from Python.
// The per-contact steps: RollingLawSteps.hpp; each class's law: RollingLaw<Class>.cpp.
#include "RollingCommon.hpp"
#include "RollingInputError.hpp"
#include "RollingLaws.hpp"
#include <core/InteractionLoop.hpp>
#include <core/Omega.hpp>
#include <core/Scene.hpp>

#include <stdexcept>
#include <string>
namespace yade {

YADE_PLUGIN((Law2_ScGeom_RollingPhys_Rolling));


// ------------------------------------------------------------------------------------------------
void Law2_ScGeom_RollingPhys_Rolling::postLoad(Law2_ScGeom_RollingPhys_Rolling&)
{
	acceptOrRestore(std::tie(omegaThreshold), std::tie(acceptedOmegaThreshold), [this] { requireRange("Law2_ScGeom_*Phys_*", "omegaThreshold", omegaThreshold, 0, inf); });
}

bool Law2_ScGeom_RollingPhys_Rolling::go(shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*)
{
	RollingInputError::schedule(
	        scene, RollingInputError::loopHolding(scene, this),
	        "Law2_ScGeom_RollingPhys_Rolling is a base class: use Law2_ScGeom_ConstantTorquePhys_ConstantTorque (A), "
	        "Law2_ScGeom_ViscousRollingPhys_ViscousRolling (B), Law2_ScGeom_EpsdPhys_Epsd (C) or Law2_ScGeom_ParticleTorquePhys_ParticleTorque (D).");
	return false;
}

bool Law2_ScGeom_RollingPhys_Rolling::goAccumulated(const AccumulatedForces&, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return go(ig, ip, I); }

void Law2_ScGeom_RollingPhys_Rolling::addEnergy(const Interaction* I, Real value, const char* name, int& index, bool reset)
{
#ifdef YADE_MPI
	// Split over yade.mpy's workers (scene->subdomain > 0), a contact whose bodies two workers own is
	// computed on both: its energy counts on the rank of its first body (on the rank of its second if
	// the first is the master's, a floor say, which only that worker computes), so that the ranks'
	// sums add up to the whole scene's, each contact once (yade_rolling.models.merged_energy).
	if (scene->subdomain > 0) {
		const auto& bodies = scene->bodies->body;
		const int   d1     = bodies[I->getId1()]->subdomain;
		if (d1 != scene->subdomain && !(d1 == 0 && bodies[I->getId2()]->subdomain == scene->subdomain)) return;
	}
#else
	(void)I;
#endif
	// EnergyTracker::add takes the name as a std::string, built at every call; it is needed only to
	// find the index, the first time
	if (index < 0) scene->energy->findId(name, index, reset);
	scene->energy->energies.add(index, value);
}

void Law2_ScGeom_RollingPhys_Rolling::addRollingDissipation(const Interaction* I, Real work)
{
	if (work != 0) addEnergy(I, work, energyKey::rollDissip, rollDissipIx, /*reset*/ false);
}

Real Law2_ScGeom_RollingPhys_Rolling::lastStepWork(const Vector3r& lastTorque, Vector3r& omegaPrev, const Vector3r& omegaNow) const
{
	// leapfrog: last step's torque acted while the spin went from omegaPrev to omegaNow
	const Real w = -lastTorque.dot(omegaPrev + omegaNow) * (0.5 * scene->dt);
	omegaPrev    = omegaNow;
	return w;
}

void refuseOnHertz(const char* what, const char* instead)
{
	throw std::invalid_argument(std::string("the Hertz-Mindlin laws have no ") + what + ": it " + instead + ".");
}

void adoptCurrentScene(Law2_ScGeom_MindlinPhys_Mindlin* hertz)
{
	if (hertz) adoptScene(*hertz, Omega::instance().getScene().get());
}

boost::python::tuple Law2_ScGeom_RollingPhys_Rolling::pyEnergyKeys()
{
	boost::python::list keys;
	for (const char* k : energyKey::all)
		keys.append(std::string(k));
	return boost::python::tuple(keys);
}

} // namespace yade
