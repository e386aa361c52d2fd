// The Law2 functors of the rolling classes over two slots: the contact family (linear, Hertz-Mindlin)
// and the loop (where forces go: SceneForces for InteractionLoop, AccumulatedForces for
// FusedInteractionLoop). The arithmetic lives in RollingKernels.hpp.
#pragma once

#include "RollingPhys.hpp"
#include "RollingKernels.hpp"

#include <pkg/dem/ElasticContactLaw.hpp>
#include <pkg/dem/ScGeom.hpp>

#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <tuple>
#include <typeinfo>
#include <vector>

namespace yade {

class EpsdPhys;

// clang-format off
// ------------------------------------------------------------------------------------------------
// Law2: the base computes the linear law's normal and shear forces (the arithmetic of
// Law2_ScGeom_FrictPhys_CundallStrack) and the shared kinematics once; each class's go() adds its
// rolling torque to the contact's torques, and the base applies force and torques with one addForce
// and one addTorque per particle, as the linear law alone does.
// The contact-family slot of the laws (RollingLawSteps.hpp): a family computes the normal and
// shear part of a contact and applies the result; the rolling classes' go() is written once over it.
template <class Sink> struct LinearFamily;
template <class Sink> struct MindlinFamily;

// The loop slot of the laws: where a contact's forces and torques go, and how its shear force turns
// with it. InteractionLoop's functors hand the forces to the scene's ForceContainer (four calls per
// contact) and turn the shear force by the geometry's ScGeom::rotate;
// FusedInteractionLoop gives the laws its thread's own arrays, which it adds to the container once per
// body at the end of the loop, and the rotation of the contact it computed itself in the loop.
struct SceneForces {
	ForceContainer& forces;
	Vector3r&       rotate(const ScGeom& geom, Vector3r& v) const { return geom.rotate(v); }
	void            apply(Body::id_t id1, Body::id_t id2, const Vector3r& force1, const Vector3r& force2, const Vector3r& torque1, const Vector3r& torque2) const
	{
		forces.addForce(id1, force1);
		forces.addForce(id2, force2);
		forces.addTorque(id1, torque1);
		forces.addTorque(id2, torque2);
	}
};
struct AccumulatedForces {
	Vector3r*       force;  // indexed by body id, this thread's sums
	Vector3r*       torque;
	const Vector3r* turn;   // this step's turn of the contact: the axes of ScGeom::rotate, computed by the loop (null: the geometry's own)
	Vector3r&       rotate(const ScGeom& geom, Vector3r& v) const
	{
		if (!turn) return geom.rotate(v);
		// ScGeom::rotate's arithmetic (YADE 2025.2.0), in its order
		v -= v.cross(turn[0]);
		v -= v.cross(turn[1]);
		return v;
	}
	void      apply(Body::id_t id1, Body::id_t id2, const Vector3r& force1, const Vector3r& force2, const Vector3r& torque1, const Vector3r& torque2) const
	{
		force[id1] += force1;
		force[id2] += force2;
		torque[id1] += torque1;
		torque[id2] += torque2;
	}
};

class Law2_ScGeom_RollingPhys_Rolling : public Law2_ScGeom_FrictPhys_CundallStrack {
	Real acceptedOmegaThreshold = 1e-12;
	template <class Sink> friend struct LinearFamily;
	template <class Sink> friend struct MindlinFamily;
	friend class FusedInteractionLoop; // (its contact arrays report a non-finite result as the law does)

protected:
	struct Contact {
		State*                                   s1;
		State*                                   s2;
		Real                                     fn;                 // elastic |F_n| >= 0, the load of the rolling and twisting caps (no dashpot, no adhesion) [N]
		rolling::kernel::ContactKinematics<Real> rel;                // rolling part and twist rate of omega_1 - omega_2 (D: twist rate only)
		Vector3r                                 force;              // elastic-frictional force on particle 1 (particle 2: the opposite) [N]
		Real                                     normalDampingForce; // normal dashpot on 2 along n [N] (set only with Options)
		Vector3r                                 moment1;            // rolling and twisting torques on particles 1 and 2 [N m]
		Vector3r                                 moment2;            // (types A, B, C: -moment1, not stored)
		bool                                     forceApplied;       // Hertz-Mindlin only: Mindlin's own go() applied the force (set by its family)
	};
	// Whether an optional effect of the base may be on for this contact (energy tracing, normal dashpot, twisting).
	// Each law has a copy compiled without them (goImpl<false>) that runs when none is: an effect
	// switched off then costs this one test per contact, not a test at every place it acts. The test
	// is conservative (a coefficient that is not +0 selects the full copy, which tests each effect
	// itself), so both copies always apply the same effects.
	bool optionsOn(const RollingPhys& phys) const { return scene->trackEnergy || notPlusZero(phys.normalDampingCoefficient, phys.ktw); }
	// Whether a or b is anything but +0: one integer test on the OR of the bit patterns instead of
	// two floating-point comparisons (-0, NaN, negative values all count as not +0).
	static bool notPlusZero(const Real& a, const Real& b = Real(0))
	{
		if constexpr (sizeof(Real) == sizeof(std::uint64_t)) {
			std::uint64_t x, y;
			std::memcpy(&x, &a, sizeof x);
			std::memcpy(&y, &b, sizeof y);
			return (x | y) != 0;
		} else
			return a != 0 || b != 0;
	}
	// Rolling part and twist rate of omega_1 - omega_2 into c.rel (types A, B, C; D uses each sphere's own spin).
	static void splitRelativeRotation(const ScGeom& geom, Contact& c);
	// A contact whose force or torque is not finite (an overflowing parameter, an unstable step):
	// nothing applied, this step not integrated, the error raised from the next step naming the
	// contact (RollingInputError::scheduleNonFinite); false, so that the loop removes the contact.
	// (scalars only: a vector handed by reference would be stored to memory on the hot path too)
	template <class PhysT> bool nonFinite(const Interaction* I, const PhysT& phys, const ScGeom& geom, Real normalForce) const;
	// Rolling torque on 1, its reaction on 2 (types A, B, C).
	template <class PhysT> static void addTorquePair(PhysT& phys, Contact& c, const Vector3r& torqueOn1);
	// scene->energy->add(value, name, index, reset), the name built only while the index is unknown;
	// under yade.mpy only on the rank that counts contact I (see the definition)
	void        addEnergy(const Interaction* I, Real value, const char* name, int& index, bool reset);
	void        addRollingDissipation(const Interaction* I, Real work);
	// work dissipated by last step's torque on particle 1 (pair: on the relative rotation), counted
	// with the mean velocity over that step; stores the current velocity for the next call
	Real lastStepWork(const Vector3r& lastTorque, Vector3r& omegaPrev, const Vector3r& omegaNow) const;
	// energy only, a contact opening (the law returns false): what its springs stored and the work of
	// last step's dissipative torque go to rollDissip / twistDissip, so that the total stays balanced
	// (torque2: type D's last torque on particle 2, whose own spin it did work on; null for a pair)
	template <class PhysT>
	void releaseOnOpening(PhysT& phys, const ScGeom& geom, const Interaction* I, Real rollingSpringEnergy, const Vector3r& lastDissipativeTorque, const Vector3r* torque2 = nullptr);
	// energy only, types A, B, C: rollDissip += alsoDissipated + the work of last step's torque on the
	// relative rolling, whose previous velocity is kept in the contact's optional state
	template <class PhysT> void addPairRollingWork(const Interaction* I, PhysT& phys, const Vector3r& lastTorque, const Vector3r& omegaNow, Real alsoDissipated = 0);

public:
	void postLoad(Law2_ScGeom_RollingPhys_Rolling&);
	static boost::python::tuple pyEnergyKeys();
	bool go(shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	// go() with the forces added to the given arrays instead of the scene's ForceContainer
	// (FusedInteractionLoop); the same arithmetic in the same order (the Hertz-Mindlin family's too; a
	// contact it hands to Mindlin's own go() applies its forces to the container, as under go()).
	virtual bool goAccumulated(const AccumulatedForces&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*);
	// whether goAccumulated turns the contact's vectors by AccumulatedForces::turn (the Hertz-Mindlin
	// family does not: it turns them as Mindlin's law does, by the geometry's own ScGeom::rotate)
	virtual bool turnsWithTheLoop() const { return true; }
	FUNCTOR2D(ScGeom,RollingPhys);
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Law2_ScGeom_RollingPhys_Rolling,Law2_ScGeom_FrictPhys_CundallStrack,"Base of the yade-rolling laws; not usable by itself. Normal and shear forces are those of :yref:`Law2_ScGeom_FrictPhys_CundallStrack` (same arithmetic, same attributes :yref:`neverErase<Law2_ScGeom_FrictPhys_CundallStrack.neverErase>`, :yref:`sphericalBodies<Law2_ScGeom_FrictPhys_CundallStrack.sphericalBodies>`, :yref:`traceEnergy<Law2_ScGeom_FrictPhys_CundallStrack.traceEnergy>`, same energy keys ``plastDissip`` and ``elastPotential``), computed in one pass with the rolling torque; rolling torque by the derived class; optional twisting when :yref:`RotStiffFrictPhys::ktw` > 0. Optional normal dashpot when :yref:`RollingPhys::normalDampingCoefficient` > 0. With :yref:`O.trackEnergy<Omega.trackEnergy>`: ``normDampDissip``, ``rollDissip`` (energy dissipated by rolling resistance), ``rollElastic`` (energy stored in rolling springs), ``twistDissip``, ``twistElastic``.",
		((Real,omegaThreshold,1e-12,Attr::triggerPostLoad,"Zero-velocity guard [rad/s]: types A, B and D apply no torque while $|\\omega_t|$ is at most this value (their direction $\\omega_t/|\\omega_t|$ is undefined at rest). Must be >= 0."))
		((int,rollDissipIx,-1,(Attr::hidden|Attr::noSave),"Energy index (rolling dissipation)"))
		((int,rollElasticIx,-1,(Attr::hidden|Attr::noSave),"Energy index (rolling spring)"))
		((int,twistDissipIx,-1,(Attr::hidden|Attr::noSave),"Energy index (twisting dissipation)"))
		((int,twistElasticIx,-1,(Attr::hidden|Attr::noSave),"Energy index (twisting spring)"))
		((int,normDampDissipIx,-1,(Attr::hidden|Attr::noSave),"Energy index (normal dashpot)"))
		, /*ctor*/, /*py*/
		.def("energyKeys", &Law2_ScGeom_RollingPhys_Rolling::pyEnergyKeys, "energyKeys(): the keys of :yref:`O.energy<Omega.energy>` the yade-rolling laws add to (with :yref:`O.trackEnergy<Omega.trackEnergy>`), those of :yref:`Law2_ScGeom_FrictPhys_CundallStrack` among them.")
		.staticmethod("energyKeys")
	);
};
REGISTER_SERIALIZABLE(Law2_ScGeom_RollingPhys_Rolling);

// The Hertz-Mindlin family's laws: each is its class's law (same rolling arithmetic, one go() written
// once over the family) with the normal and shear forces of YADE's own Law2_ScGeom_MindlinPhys_Mindlin,
// held in `hertz` (its options are read there): computed by the family in Mindlin's order and applied
// with the rolling torque, or, for Mindlin's adhesion, calcEnergy and includeMoment, by Mindlin's own
// go(), the rolling torque added after it (RollingLawSteps.hpp, MindlinFamily). Mindlin's energy keys are its own (its calcEnergy);
// the rolling ones as for the linear family. The linear family's attributes inherited from
// Law2_ScGeom_FrictPhys_CundallStrack (neverErase, sphericalBodies, traceEnergy) do not apply: use
// hertz's.
// `hertz` is not one of the dispatcher's functors, so the dispatcher never sets its scene: it is set
// when the law is made, loaded or given a new `hertz`, and at every contact, so that Python calls of
// its energy methods before the first contact do not read a dangling scene
void adoptCurrentScene(Law2_ScGeom_MindlinPhys_Mindlin* hertz);
// `hertz` as Python sees it: its scene set to the current one at each access, so that its energy
// methods read the scene of the law (after O.load too: the law's postLoad runs while the loaded scene
// is not yet the current one)
template <class Law> shared_ptr<Law2_ScGeom_MindlinPhys_Mindlin> pyHertz(Law& law)
{
	adoptCurrentScene(law.hertz.get());
	return law.hertz;
}
template <class Law> void pySetHertz(Law& law, const shared_ptr<Law2_ScGeom_MindlinPhys_Mindlin>& hertz)
{
	law.hertz = hertz;
	adoptCurrentScene(hertz.get());
}
// What the Hertz-Mindlin laws inherit from the linear family's base but cannot use, refused from
// Python with where to look instead (a Hertz law shows only what applies to it).
[[noreturn]] void refuseOnHertz(const char* what, const char* instead);
inline Real pyHertzElasticEnergy(const Law2_ScGeom_RollingPhys_Rolling&)
{
	refuseOnHertz("elasticEnergy()", "is the linear law's 1/2 F^2/k; on Hertz-Mindlin use hertz.normElastEnergy() + hertz.shearEnergy (hertz.calcEnergy = True)");
}
inline bool pyHertzNeverErase(const Law2_ScGeom_RollingPhys_Rolling&) { refuseOnHertz("neverErase", "is the linear law's; set hertz.neverErase"); }
inline void pyHertzSetNeverErase(Law2_ScGeom_RollingPhys_Rolling&, bool) { refuseOnHertz("neverErase", "is the linear law's; set hertz.neverErase"); }
inline bool pyHertzTraceEnergy(const Law2_ScGeom_RollingPhys_Rolling&) { refuseOnHertz("traceEnergy", "is the linear law's; set hertz.calcEnergy (and O.trackEnergy for the rolling terms)"); }
inline void pyHertzSetTraceEnergy(Law2_ScGeom_RollingPhys_Rolling&, bool) { refuseOnHertz("traceEnergy", "is the linear law's; set hertz.calcEnergy (and O.trackEnergy for the rolling terms)"); }
inline bool pyHertzSphericalBodies(const Law2_ScGeom_RollingPhys_Rolling&) { refuseOnHertz("sphericalBodies", "is the linear law's; Mindlin's moments are taken from the contact point"); }
inline void pyHertzSetSphericalBodies(Law2_ScGeom_RollingPhys_Rolling&, bool) { refuseOnHertz("sphericalBodies", "is the linear law's; Mindlin's moments are taken from the contact point"); }
#define YADE_ROLLING_HERTZ_DOC "YADE's Hertz-Mindlin law whose normal and shear forces this law applies, with its options (set ``neverErase``, ``calcEnergy``, ``includeAdhesion`` there; its energy methods, e.g. ``hertz.normElastEnergy()``, read the current scene). Without adhesion, ``calcEnergy`` and ``includeMoment`` this law computes those forces itself, with Mindlin's arithmetic in its order (the same numbers, viscous damping included) and applied with the rolling torque; with any of them it calls this law's ``go()``, then adds the rolling torque. Its ``includeMoment`` must stay False: the rolling resistance is this class's."
// what Python sees of a Hertz-Mindlin law beyond its attributes: `hertz` with its scene set, and the
// linear family's attributes that do not apply, refused
#define YADE_ROLLING_HERTZ_LAW2_PY(Name) \
		.add_property("hertz", &pyHertz<Name>, &pySetHertz<Name>, YADE_ROLLING_HERTZ_DOC) \
		.def("elasticEnergy", &pyHertzElasticEnergy, "Not on Hertz-Mindlin (ValueError): use ``hertz.normElastEnergy()`` + ``hertz.shearEnergy``.") \
		.add_property("neverErase", &pyHertzNeverErase, &pyHertzSetNeverErase, "Not on Hertz-Mindlin (ValueError): set ``hertz.neverErase``.") \
		.add_property("traceEnergy", &pyHertzTraceEnergy, &pyHertzSetTraceEnergy, "Not on Hertz-Mindlin (ValueError): set ``hertz.calcEnergy``.") \
		.add_property("sphericalBodies", &pyHertzSphericalBodies, &pyHertzSetSphericalBodies, "Not on Hertz-Mindlin (ValueError): Mindlin takes the moments from the contact point.")

// clang-format on

} // namespace yade
