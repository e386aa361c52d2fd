// The type A law (directional constant torque) of both contact families: Law2 over the linear law's forces and its
// Hertz-Mindlin counterpart (RollingLawConstantTorque.cpp; the base and the slots: RollingLaws.hpp).
#pragma once

#include "RollingLaws.hpp"

namespace yade {

// clang-format off
class Law2_ScGeom_ConstantTorquePhys_ConstantTorque : public Law2_ScGeom_RollingPhys_Rolling {
protected:
	// go() with the force slot given (SceneForces or AccumulatedForces)
	template <class Sink> bool goWith(const Sink&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*);
	// one pass over a contact of `family` (LinearFamily<slot> or MindlinFamily, by value: a pointer or two) whose phys is PhysT
	template <class Family, class PhysT, bool Options> bool goImpl(Family, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*);
	// the copy with every optional effect compiled out (goImpl<Options = false>), whatever the
	// switches, for either force slot: what the benchmark references of bench/ run
	bool goWithoutOptions(const SceneForces&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*);
	bool goWithoutOptions(const AccumulatedForces&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*);

public:
	bool go(shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	bool goAccumulated(const AccumulatedForces&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	FUNCTOR2D(ScGeom,ConstantTorquePhys);
	YADE_CLASS_BASE_DOC_ATTRS(Law2_ScGeom_ConstantTorquePhys_ConstantTorque,Law2_ScGeom_RollingPhys_Rolling,"Type A of [Ai2011]_, directional constant torque: $M_r=-\\mu_rR_rf_n\\,\\omega_t/|\\omega_t|$ on particle 1, $-M_r$ on particle 2; no history. Known weaknesses: chatter at rest (amplitude about $\\mu_rR_rf_n\\Delta t/I$), creep down slopes below $\\arctan\\mu_r$, heaps keep settling.",
		((bool,limitToStep,false,,"Optional one-step limiter (not Ai's model, off by default): $|M_r|\\le I_r|\\omega_t|/\\Delta t$, so that this torque alone never reverses the relative rolling velocity within a step."))
	);
};
REGISTER_SERIALIZABLE(Law2_ScGeom_ConstantTorquePhys_ConstantTorque);

class Law2_ScGeom_ConstantTorqueMindlinPhys_ConstantTorqueMindlin : public Law2_ScGeom_ConstantTorquePhys_ConstantTorque {
	// one pass over the contact, its own forces handed to the slot (SceneForces or AccumulatedForces)
	template <class Sink> bool hertzGo(const Sink&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*);

public:
	bool go(shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	bool goAccumulated(const AccumulatedForces&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	bool turnsWithTheLoop() const override { return false; }
	FUNCTOR2D(ScGeom,ConstantTorqueMindlinPhys);
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Law2_ScGeom_ConstantTorqueMindlinPhys_ConstantTorqueMindlin,Law2_ScGeom_ConstantTorquePhys_ConstantTorque,"Type A of [Ai2011]_ on Hertz-Mindlin contacts: :yref:`Law2_ScGeom_ConstantTorquePhys_ConstantTorque`'s torque, with $f_n$ the Hertz normal force, added to :yref:`Law2_ScGeom_MindlinPhys_Mindlin` (:yref:`hertz<Law2_ScGeom_ConstantTorqueMindlinPhys_ConstantTorqueMindlin.hertz>`).",
		((shared_ptr<Law2_ScGeom_MindlinPhys_Mindlin>,hertz,shared_ptr<Law2_ScGeom_MindlinPhys_Mindlin>(new Law2_ScGeom_MindlinPhys_Mindlin),Attr::hidden,"The Hertz-Mindlin law this law applies the normal and shear forces of (shown to Python by the ``hertz`` property, with its scene set)."))
		, /* ctor */ adoptCurrentScene(hertz.get());
		, /* py */ YADE_ROLLING_HERTZ_LAW2_PY(Law2_ScGeom_ConstantTorqueMindlinPhys_ConstantTorqueMindlin)
	);
};
REGISTER_SERIALIZABLE(Law2_ScGeom_ConstantTorqueMindlinPhys_ConstantTorqueMindlin);

// clang-format on

} // namespace yade
