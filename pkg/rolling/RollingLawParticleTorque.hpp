// The type D law (contact-independent) of both contact families: Law2 over the linear law's forces and its
// Hertz-Mindlin counterpart (RollingLawParticleTorque.cpp; the base and the slots: RollingLaws.hpp).
#pragma once

#include "RollingLaws.hpp"

namespace yade {

// clang-format off
class Law2_ScGeom_ParticleTorquePhys_ParticleTorque : public Law2_ScGeom_RollingPhys_Rolling {
protected:
	// go() with the force slot given (SceneForces or AccumulatedForces)
	template <class Sink> bool goWith(const Sink&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*);
	template <class Family, class PhysT, bool Options> bool goImpl(Family, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*);

public:
	bool go(shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	bool goAccumulated(const AccumulatedForces&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	FUNCTOR2D(ScGeom,ParticleTorquePhys);
	YADE_CLASS_BASE_DOC_ATTRS(Law2_ScGeom_ParticleTorquePhys_ParticleTorque,Law2_ScGeom_RollingPhys_Rolling,"Type D (contact-independent), a RECONSTRUCTION: the paper's exact form is not available. Each sphere receives $-\\mu_rr_if_n\\,\\omega_{i,t}/|\\omega_{i,t}|$ from its OWN angular velocity (tangential part), with no reaction on the partner (Sakaguchi-style particle-based torque). Expected weaknesses: angular momentum not conserved, rigid co-rotation resisted, chatter at rest like type A.",
	);
};
REGISTER_SERIALIZABLE(Law2_ScGeom_ParticleTorquePhys_ParticleTorque);

class Law2_ScGeom_ParticleTorqueMindlinPhys_ParticleTorqueMindlin : public Law2_ScGeom_ParticleTorquePhys_ParticleTorque {
	// one pass over the contact, its own forces handed to the slot (SceneForces or AccumulatedForces)
	template <class Sink> bool hertzGo(const Sink&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*);

public:
	bool go(shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	bool goAccumulated(const AccumulatedForces&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	bool turnsWithTheLoop() const override { return false; }
	FUNCTOR2D(ScGeom,ParticleTorqueMindlinPhys);
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Law2_ScGeom_ParticleTorqueMindlinPhys_ParticleTorqueMindlin,Law2_ScGeom_ParticleTorquePhys_ParticleTorque,"Type D (reconstructed) on Hertz-Mindlin contacts: :yref:`Law2_ScGeom_ParticleTorquePhys_ParticleTorque`'s torques added to :yref:`Law2_ScGeom_MindlinPhys_Mindlin` (:yref:`hertz<Law2_ScGeom_ParticleTorqueMindlinPhys_ParticleTorqueMindlin.hertz>`).",
		((shared_ptr<Law2_ScGeom_MindlinPhys_Mindlin>,hertz,shared_ptr<Law2_ScGeom_MindlinPhys_Mindlin>(new Law2_ScGeom_MindlinPhys_Mindlin),Attr::hidden,"The Hertz-Mindlin law this law applies the normal and shear forces of (shown to Python by the ``hertz`` property, with its scene set)."))
		, /* ctor */ adoptCurrentScene(hertz.get());
		, /* py */ YADE_ROLLING_HERTZ_LAW2_PY(Law2_ScGeom_ParticleTorqueMindlinPhys_ParticleTorqueMindlin)
	);
};
REGISTER_SERIALIZABLE(Law2_ScGeom_ParticleTorqueMindlinPhys_ParticleTorqueMindlin);

// clang-format on

} // namespace yade
