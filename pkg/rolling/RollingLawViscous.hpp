// The type B law (viscous) of both contact families: Law2 over the linear law's forces and its
// Hertz-Mindlin counterpart (RollingLawViscous.cpp; the base and the slots: RollingLaws.hpp).
#pragma once

#include "RollingLaws.hpp"

namespace yade {

// clang-format off
class Law2_ScGeom_ViscousRollingPhys_ViscousRolling : public Law2_ScGeom_RollingPhys_Rolling {
	std::string acceptedRollingSpeed = "objective";

protected:
	// go() with the force slot given (SceneForces or AccumulatedForces)
	template <class Sink> bool goWith(const Sink&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*);
	rolling::kernel::RollingSpeed speedDef = rolling::kernel::RollingSpeed::Objective; // rollingSpeed, parsed
	// Objective = true: the default speed, compiled without the others (they would share its registers)
	template <class Family, class PhysT, bool Options, bool Objective> bool goImpl(Family, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*);

public:
	void postLoad(Law2_ScGeom_ViscousRollingPhys_ViscousRolling&);
	bool go(shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	bool goAccumulated(const AccumulatedForces&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	FUNCTOR2D(ScGeom,ViscousRollingPhys);
	YADE_CLASS_BASE_DOC_ATTRS(Law2_ScGeom_ViscousRollingPhys_ViscousRolling,Law2_ScGeom_RollingPhys_Rolling,"Type B of [Ai2011]_, viscous: $M_r=-\\mu_{rv}R_rf_n|V_\\omega|\\,\\omega_t/|\\omega_t|$, linear in $\\omega$ with the default speed. Smooth through zero, but no resistance at rest: rolling decays exponentially, never stops, and creeps down any slope.",
		((string,rollingSpeed,"objective",Attr::triggerPostLoad,"Definition of the rolling speed $|V_\\omega|$ [m/s]: ``'objective'`` ($R_r|\\omega_t|$, default), ``'radiusWeighted'`` ($|(r_1\\omega_1-r_2\\omega_2)_t|$), ``'slidingRotational'`` ($|(r_1\\omega_1+r_2\\omega_2)\\times n|$, the rotational part of the sliding velocity). All equal $r|\\omega_t|$ against a wall."))
	);
};
REGISTER_SERIALIZABLE(Law2_ScGeom_ViscousRollingPhys_ViscousRolling);

class Law2_ScGeom_ViscousRollingMindlinPhys_ViscousRollingMindlin : public Law2_ScGeom_ViscousRollingPhys_ViscousRolling {
	// one pass over the contact, its own forces handed to the slot (SceneForces or AccumulatedForces)
	template <class Sink> bool hertzGo(const Sink&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*);

public:
	bool go(shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	bool goAccumulated(const AccumulatedForces&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	bool turnsWithTheLoop() const override { return false; }
	FUNCTOR2D(ScGeom,ViscousRollingMindlinPhys);
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Law2_ScGeom_ViscousRollingMindlinPhys_ViscousRollingMindlin,Law2_ScGeom_ViscousRollingPhys_ViscousRolling,"Type B of [Ai2011]_ on Hertz-Mindlin contacts: :yref:`Law2_ScGeom_ViscousRollingPhys_ViscousRolling`'s torque added to :yref:`Law2_ScGeom_MindlinPhys_Mindlin` (:yref:`hertz<Law2_ScGeom_ViscousRollingMindlinPhys_ViscousRollingMindlin.hertz>`).",
		((shared_ptr<Law2_ScGeom_MindlinPhys_Mindlin>,hertz,shared_ptr<Law2_ScGeom_MindlinPhys_Mindlin>(new Law2_ScGeom_MindlinPhys_Mindlin),Attr::hidden,"The Hertz-Mindlin law this law applies the normal and shear forces of (shown to Python by the ``hertz`` property, with its scene set)."))
		, /* ctor */ adoptCurrentScene(hertz.get());
		, /* py */ YADE_ROLLING_HERTZ_LAW2_PY(Law2_ScGeom_ViscousRollingMindlinPhys_ViscousRollingMindlin)
	);
};
REGISTER_SERIALIZABLE(Law2_ScGeom_ViscousRollingMindlinPhys_ViscousRollingMindlin);

// clang-format on

} // namespace yade
