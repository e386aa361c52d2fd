// The type C law (elastic-plastic spring-dashpot) of both contact families: Law2 over the linear law's forces and its
// Hertz-Mindlin counterpart (RollingLawEpsd.cpp; the base and the slots: RollingLaws.hpp).
#pragma once

#include "RollingLaws.hpp"

namespace yade {

// clang-format off
class Law2_ScGeom_EpsdPhys_Epsd : public Law2_ScGeom_RollingPhys_Rolling {
protected:
	// go() with the force slot given (SceneForces or AccumulatedForces)
	template <class Sink> bool goWith(const Sink&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*);
	template <class Family, class PhysT, bool Options, bool Dashpot> bool goImpl(Family, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*);
	// the copy with every optional effect compiled out (goImpl<Options = false>), whatever the
	// switches, for either force slot: what the benchmark references of bench/ run
	bool goWithoutOptions(const SceneForces&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*);
	bool goWithoutOptions(const AccumulatedForces&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*);

public:
	bool go(shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	bool goAccumulated(const AccumulatedForces&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	FUNCTOR2D(ScGeom,EpsdPhys);
	YADE_CLASS_BASE_DOC_ATTRS(Law2_ScGeom_EpsdPhys_Epsd,Law2_ScGeom_RollingPhys_Rolling,"Type C of [Ai2011]_, elastic-plastic spring-dashpot (their proposed model): $M^k\\leftarrow M^k-k_r\\omega_t\\Delta t$, capped at $\\mu_rR_rf_n$ by radial return; dashpot $-C_r\\omega_t$ below the cap and $-fC_r\\omega_t$ at full mobilisation. The stored torque is re-projected onto the current tangent plane with its magnitude kept. Degenerates into type A chatter when $|\\omega_t|\\Delta t>2\\theta^m$, $\\theta^m=\\mu_rR_rf_n/k_r$.",
	);
};
REGISTER_SERIALIZABLE(Law2_ScGeom_EpsdPhys_Epsd);

class Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin : public Law2_ScGeom_EpsdPhys_Epsd {
	// one pass over the contact, its own forces handed to the slot (SceneForces or AccumulatedForces)
	template <class Sink> bool hertzGo(const Sink&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*);

public:
	bool go(shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	bool goAccumulated(const AccumulatedForces&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	bool turnsWithTheLoop() const override { return false; }
	FUNCTOR2D(ScGeom,EpsdMindlinPhys);
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin,Law2_ScGeom_EpsdPhys_Epsd,"Type C of [Ai2011]_ on Hertz-Mindlin contacts: :yref:`Law2_ScGeom_EpsdPhys_Epsd`'s spring-dashpot, with $k_r$ and $C_r$ from the contact's current tangent stiffnesses (:yref:`EpsdMindlinPhys`) and $f_n$ the Hertz normal force, added to :yref:`Law2_ScGeom_MindlinPhys_Mindlin` (:yref:`hertz<Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin.hertz>`).",
		((shared_ptr<Law2_ScGeom_MindlinPhys_Mindlin>,hertz,shared_ptr<Law2_ScGeom_MindlinPhys_Mindlin>(new Law2_ScGeom_MindlinPhys_Mindlin),Attr::hidden,"The Hertz-Mindlin law this law applies the normal and shear forces of (shown to Python by the ``hertz`` property, with its scene set)."))
		, /* ctor */ adoptCurrentScene(hertz.get());
		, /* py */ YADE_ROLLING_HERTZ_LAW2_PY(Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin)
	);
};
REGISTER_SERIALIZABLE(Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin);

// clang-format on

} // namespace yade
