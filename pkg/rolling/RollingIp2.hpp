// The Ip2 functors of the rolling classes: one per class and contact family, the shared part (stiffnesses,
// rolling radius and inertia, mixed coefficients, optional twisting) in the base.
#pragma once

#include "RollingPhys.hpp"
#include "RollingKernels.hpp"
#include "RollingTimeStepCheck.hpp"

namespace yade {

class InteractionLoop;

// clang-format off
// ------------------------------------------------------------------------------------------------
// Ip2: the shared part (stiffnesses as Ip2_FrictMat_FrictMat_FrictPhys, rolling radius and inertia,
// mixed coefficients, optional twisting) lives in the base; each class adds its own few lines.
class Ip2_RollingMat_RollingMat_RollingPhys : public IPhysFunctor {
	Real acceptedTwistStiffnessFactor = 0.5;

protected:
	// the Law2 class that handles this Ip2's phys (checked when a contact is made)
	virtual const char* lawName() const { return "(none: a base class)"; }
	// the InteractionLoop whose Ip2 dispatcher holds this functor (null: none)
	InteractionLoop* ownLoop() const;
	// an error message if the loop running this functor has no rolling Law2 for phys, else empty
	std::string checkLawFor(const shared_ptr<IPhys>& phys, Interaction& I) const;
	// the common part of the phys; an error message if the contact cannot be used, else empty
	template <class PhysT> std::string fillCommon(PhysT& phys, const RollingMat& m1, const RollingMat& m2, const Interaction& I) const;
	// the parts every contact family shares: the geometry check, then radii, rolling inertia and mu_r
	std::string checkGeometry(const Interaction& I) const;
	template <class PhysT> void fillRolling(PhysT& phys, const RollingMat& m1, const RollingMat& m2, const Interaction& I) const;
	// Hertz-Mindlin family: the MindlinPhys part made by `hertz` (YADE's own Ip2), the rolling part
	// added; null after an input error (put aside)
	template <class PhysT>
	shared_ptr<PhysT> makeMindlinPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I, const shared_ptr<Ip2_FrictMat_FrictMat_MindlinPhys>& hertz) const;
	// a new phys of the class's type with the common part filled in; null after an input error
	template <class PhysT> shared_ptr<PhysT> makePhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const;
	// the phys of a new contact, once per contact (the base class refuses: it is not usable by itself)
	virtual void createPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const;
	// a contact that cannot be used: no force on it, the error raised from the next step (RollingInputError)
	void putAside(Interaction& I, const std::string& message) const;
	// A quantity derived from the materials when the contact is made, with the inputs it comes from.
	struct Derived {
		const char* name;
		Real        value;
		const char* unit;
		const char* inputs;
	};
	// An error message if a derived quantity (the common ones, then `own`) is not finite or negative
	// (k_n and R_r: not positive), else empty. Run once per new contact; nothing is checked per step.
	template <class PhysT> std::string checkDerived(const PhysT& phys, const RollingMat& m1, const RollingMat& m2, const Interaction& I, std::initializer_list<Derived> own) const;
	// the common quantities checked for each family, into out; their count (the first and the fourth,
	// the normal stiffness and R_r, must be > 0). A fixed array: this runs for every new contact.
	template <class PhysT> size_t commonDerived(const PhysT& phys, Derived (&out)[8]) const;
	// I.phys = phys if checkDerived passes, else the contact is put aside
	template <class PhysT> void install(Interaction& I, const shared_ptr<PhysT>& phys, const RollingMat& m1, const RollingMat& m2, std::initializer_list<Derived> own) const;

public:
	void postLoad(Ip2_RollingMat_RollingMat_RollingPhys&);
	void go(const shared_ptr<Material>&, const shared_ptr<Material>&, const shared_ptr<Interaction>&) final;
	FUNCTOR2D(RollingMat,RollingMat);
	// the contact geometries the laws accept, one entry per Ig2 functor: the only list (Python reads geometryFunctors)
	struct AcceptedGeometry {
		const char*           ig2;
		const std::type_info& shape1;
		const std::type_info& shape2;
		const std::type_info& geom;
	};
	static const std::vector<AcceptedGeometry>& acceptedGeometries();
	static std::vector<std::string>             acceptedGeometryFunctors();
	std::string                                 pyLawClass() const { return lawName(); }
	// the refusals of a contact, made for the loops of `engines` before any step (ValueError)
	static void pyCheckEngines(const std::vector<shared_ptr<Engine>>& engines);
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Ip2_RollingMat_RollingMat_RollingPhys,IPhysFunctor,"Base of the yade-rolling Ip2 functors; not usable by itself (use one of Ip2_RollingMat_RollingMat_ConstantTorquePhys, _ViscousRollingPhys, _EpsdPhys, _ParticleTorquePhys). Normal and shear stiffness and friction as :yref:`Ip2_FrictMat_FrictMat_FrictPhys` (harmonic average of $E_iR_i$, of $E_i\\nu_iR_i$, minimum friction angle). A contact is refused (no force; ``ValueError`` from the next ``O.step()``) when its geometry is not one of :yref:`geometryFunctors<Ip2_RollingMat_RollingMat_RollingPhys.geometryFunctors>`, when the loop has no Law2 of the same class for the phys made, or when a derived quantity is out of range. Clump members take the clump's mass and inertia.",
		((bool,twisting,false,,"Add the optional twisting resistance (3D; not part of [Ai2011]_): elastic-plastic spring about the normal with $k_{tw}$ = :yref:`twistStiffnessFactor<Ip2_RollingMat_RollingMat_RollingPhys.twistStiffnessFactor>` $k_sR_r^2$, cap $\\mu_{tw}R_rf_n$ and damping ratio :yref:`RollingMat::twistingDamping`. Off by default: a sphere spinning about the contact normal is then not slowed at all."))
		((Real,twistStiffnessFactor,0.5,Attr::triggerPostLoad,"Factor $c_{tw}$ [-] in $k_{tw}=c_{tw}k_sR_r^2$ (used only with twisting). Must be > 0."))
		((vector<string>,geometryFunctors,,(Attr::readonly|Attr::noSave),"The Ig2 functors whose contacts the yade-rolling laws accept (sphere against sphere, facet, box or wall, ScGeom or ScGeom6D; not grid or PFacet geometries, which derive from ScGeom but are not sphere contacts)."))
		, /* ctor */
		geometryFunctors = acceptedGeometryFunctors();
		, /* py */
		.add_property("lawClass", &Ip2_RollingMat_RollingMat_RollingPhys::pyLawClass, "The name of the Law2 class that handles this Ip2's phys (the only pairing: ``yade_rolling.models`` and the loop's check when a contact is made read it).")
		.def("checkEngines", &Ip2_RollingMat_RollingMat_RollingPhys::pyCheckEngines, (boost::python::arg("engines")), "checkEngines(engines): ``ValueError`` now for what the functors would refuse at the step: in each :yref:`InteractionLoop` of ``engines``, a base class (this one, :yref:`Law2_ScGeom_RollingPhys_Rolling`), a yade-rolling Ip2 whose phys no Law2 of the loop handles, or an Ig2 whose geometry the yade-rolling functors cannot use (:yref:`geometryFunctors<Ip2_RollingMat_RollingMat_RollingPhys.geometryFunctors>`). ``yade_rolling.models.check_engines()`` calls it with ``O.engines``.")
		.staticmethod("checkEngines")
	);
};
REGISTER_SERIALIZABLE(Ip2_RollingMat_RollingMat_RollingPhys);

class Ip2_RollingMat_RollingMat_ConstantTorquePhys : public Ip2_RollingMat_RollingMat_RollingPhys {
	const char* lawName() const override { return "Law2_ScGeom_ConstantTorquePhys_ConstantTorque"; }
	void createPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const override;

public:
	FUNCTOR2D(RollingMat,RollingMat);
	YADE_CLASS_BASE_DOC_ATTRS(Ip2_RollingMat_RollingMat_ConstantTorquePhys,Ip2_RollingMat_RollingMat_RollingPhys,"Create a :yref:`ConstantTorquePhys` (type A) from two :yref:`RollingMat`.",
	);
};
REGISTER_SERIALIZABLE(Ip2_RollingMat_RollingMat_ConstantTorquePhys);

class Ip2_RollingMat_RollingMat_ViscousRollingPhys : public Ip2_RollingMat_RollingMat_RollingPhys {
	const char* lawName() const override { return "Law2_ScGeom_ViscousRollingPhys_ViscousRolling"; }
	void createPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const override;

public:
	FUNCTOR2D(RollingMat,RollingMat);
	YADE_CLASS_BASE_DOC_ATTRS(Ip2_RollingMat_RollingMat_ViscousRollingPhys,Ip2_RollingMat_RollingMat_RollingPhys,"Create a :yref:`ViscousRollingPhys` (type B) from two :yref:`RollingMat`.",
	);
};
REGISTER_SERIALIZABLE(Ip2_RollingMat_RollingMat_ViscousRollingPhys);

class Ip2_RollingMat_RollingMat_EpsdPhys : public Ip2_RollingMat_RollingMat_RollingPhys {
	const char* lawName() const override { return "Law2_ScGeom_EpsdPhys_Epsd"; }

protected:
	// stiffnessRule and twoD, parsed once when they are set (the Hertz-Mindlin Ip2 reads them too)
	rolling::kernel::StiffnessRule rule = rolling::kernel::StiffnessRule::Aigner3D;
	std::tuple<bool, std::string, Real, Real, std::string> accepted { false, "auto", 2.25, 0, "warn" };
	auto checked() { return std::tie(twoD, stiffnessRule, stiffnessFactor, rollingStiffness, timeStepCheck); }
	// the check made for a loop that had none, until the loop's callbacks hold it (see RollingTimeStepCheck)
	enum class CheckMode { Warn, Raise, Off } checkMode = CheckMode::Warn;
	mutable shared_ptr<RollingTimeStepCheck> check;
	mutable const InteractionLoop*           checkLoop = nullptr; // the loop it was made for
	// at a new contact (inside the loop): the check added to the loop if it is not yet, told to run if I is above its limit
	void checkTimeStep(const Interaction& I) const;

	void createPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const override;

public:
	void postLoad(Ip2_RollingMat_RollingMat_EpsdPhys&);
	static Real pyStiffnessRuleFactor(const std::string& rule);
	FUNCTOR2D(RollingMat,RollingMat);
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Ip2_RollingMat_RollingMat_EpsdPhys,Ip2_RollingMat_RollingMat_RollingPhys,"Create an :yref:`EpsdPhys` (type C) from two :yref:`RollingMat`: rolling stiffness by :yref:`stiffnessRule<Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessRule>`, rolling inertia by the series formula, dashpot $C_r=\\eta_r2\\sqrt{I_rk_r}$.",
		((bool,twoD,false,Attr::triggerPostLoad,"The scene is 2D (discs): selects the 2D rule of [Ai2011]_ when :yref:`stiffnessRule<Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessRule>` is ``'auto'``."))
		((string,stiffnessRule,"auto",Attr::triggerPostLoad,"How $k_r$ [N m/rad] is computed: ``'auto'`` (``'ai2D'`` if :yref:`twoD<Ip2_RollingMat_RollingMat_EpsdPhys.twoD>`, else ``'aigner3D'``), ``'ai2D'`` ($3k_n\\mu_r^2R_r^2$, Ai 2011), ``'aigner3D'`` ($2.25k_n\\mu_r^2R_r^2$, LIGGGHTS epsd), ``'shear'`` ($k_sR_r^2$, Iwashita & Oda, LIGGGHTS epsd2), ``'factor'`` ($c\\,k_n\\mu_r^2R_r^2$ with $c$ = :yref:`stiffnessFactor<Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessFactor>`, LIGGGHTS epsd3), ``'given'`` (:yref:`rollingStiffness<Ip2_RollingMat_RollingMat_EpsdPhys.rollingStiffness>`)."))
		((Real,stiffnessFactor,2.25,Attr::triggerPostLoad,"Factor $c$ [-] of the ``'factor'`` rule. Must be > 0."))
		((Real,rollingStiffness,0,Attr::triggerPostLoad,"$k_r$ [N m/rad] of the ``'given'`` rule. Must be > 0 when that rule is used."))
		((string,timeStepCheck,"warn",Attr::triggerPostLoad,"What to do when ``O.dt`` is above a contact's stable step (the rolling spring with the shear spring's coupling, docs/models.md; above it the spring cannot come to rest and chatters at its cap): ``'warn'`` (default: one warning naming the worst contact, its limit and what to change, repeated only after a check has passed again), ``'raise'`` (``ValueError`` from the next ``O.step()``, before anything moves) or ``'off'``. Checked when a contact is made and when ``O.dt`` changes, by :yref:`RollingTimeStepCheck`; nothing per contact and step."))
		, /*ctor*/, /*py*/
		.def("stiffnessRuleFactor", &Ip2_RollingMat_RollingMat_EpsdPhys::pyStiffnessRuleFactor, (boost::python::arg("rule")), "stiffnessRuleFactor(rule): the factor $c$ [-] of a rule with a fixed one, $k_r=c\\,k_n\\mu_r^2R_r^2$: 3 for ``'ai2D'``, 2.25 for ``'aigner3D'`` (the rules' one definition, which the scenarios' analytic answers read).")
		.staticmethod("stiffnessRuleFactor")
	);
};
REGISTER_SERIALIZABLE(Ip2_RollingMat_RollingMat_EpsdPhys);

class Ip2_RollingMat_RollingMat_ParticleTorquePhys : public Ip2_RollingMat_RollingMat_RollingPhys {
	const char* lawName() const override { return "Law2_ScGeom_ParticleTorquePhys_ParticleTorque"; }
	void createPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const override;

public:
	FUNCTOR2D(RollingMat,RollingMat);
	YADE_CLASS_BASE_DOC_ATTRS(Ip2_RollingMat_RollingMat_ParticleTorquePhys,Ip2_RollingMat_RollingMat_RollingPhys,"Create a :yref:`ParticleTorquePhys` (type D) from two :yref:`RollingMat`.",
	);
};
REGISTER_SERIALIZABLE(Ip2_RollingMat_RollingMat_ParticleTorquePhys);

// The Hertz-Mindlin family's Ip2s: each is its class's Ip2 (same rolling attributes and checks) with
// the normal and shear part made by YADE's own Ip2_FrictMat_FrictMat_MindlinPhys, held in `hertz`
// (its attributes: betan, betas, en, es, gamma...), so that the stiffnesses are exactly YADE's.

class Ip2_RollingMat_RollingMat_ConstantTorqueMindlinPhys : public Ip2_RollingMat_RollingMat_ConstantTorquePhys {
	const char* lawName() const override { return "Law2_ScGeom_ConstantTorqueMindlinPhys_ConstantTorqueMindlin"; }
	void        createPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const override;

public:
	FUNCTOR2D(RollingMat,RollingMat);
	YADE_CLASS_BASE_DOC_ATTRS(Ip2_RollingMat_RollingMat_ConstantTorqueMindlinPhys,Ip2_RollingMat_RollingMat_ConstantTorquePhys,"Create a :yref:`ConstantTorqueMindlinPhys` (type A on Hertz-Mindlin) from two :yref:`RollingMat`: the Hertz-Mindlin part by :yref:`hertz<Ip2_RollingMat_RollingMat_ConstantTorqueMindlinPhys.hertz>` (YADE's :yref:`Ip2_FrictMat_FrictMat_MindlinPhys`, where ``poisson`` is Poisson's ratio), the rolling part as :yref:`Ip2_RollingMat_RollingMat_ConstantTorquePhys`. Twisting and ``RollingMat.normalDamping`` are not available on this family (Hertz-Mindlin has its own damping).",
		((shared_ptr<Ip2_FrictMat_FrictMat_MindlinPhys>,hertz,shared_ptr<Ip2_FrictMat_FrictMat_MindlinPhys>(new Ip2_FrictMat_FrictMat_MindlinPhys),,"YADE's Hertz-Mindlin Ip2 that computes the normal and shear part of the phys (set its damping, ``betan``/``en``..., there). Its rolling-moment attributes (``krot``, ``eta``) must stay 0: the rolling resistance is this class's."))
	);
};
REGISTER_SERIALIZABLE(Ip2_RollingMat_RollingMat_ConstantTorqueMindlinPhys);

class Ip2_RollingMat_RollingMat_ViscousRollingMindlinPhys : public Ip2_RollingMat_RollingMat_ViscousRollingPhys {
	const char* lawName() const override { return "Law2_ScGeom_ViscousRollingMindlinPhys_ViscousRollingMindlin"; }
	void        createPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const override;

public:
	FUNCTOR2D(RollingMat,RollingMat);
	YADE_CLASS_BASE_DOC_ATTRS(Ip2_RollingMat_RollingMat_ViscousRollingMindlinPhys,Ip2_RollingMat_RollingMat_ViscousRollingPhys,"Create a :yref:`ViscousRollingMindlinPhys` (type B on Hertz-Mindlin); see :yref:`Ip2_RollingMat_RollingMat_ConstantTorqueMindlinPhys` for the Hertz-Mindlin part.",
		((shared_ptr<Ip2_FrictMat_FrictMat_MindlinPhys>,hertz,shared_ptr<Ip2_FrictMat_FrictMat_MindlinPhys>(new Ip2_FrictMat_FrictMat_MindlinPhys),,"YADE's Hertz-Mindlin Ip2 that computes the normal and shear part of the phys (set its damping, ``betan``/``en``..., there). Its rolling-moment attributes (``krot``, ``eta``) must stay 0: the rolling resistance is this class's."))
	);
};
REGISTER_SERIALIZABLE(Ip2_RollingMat_RollingMat_ViscousRollingMindlinPhys);

class Ip2_RollingMat_RollingMat_EpsdMindlinPhys : public Ip2_RollingMat_RollingMat_EpsdPhys {
	const char* lawName() const override { return "Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin"; }
	void        createPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const override;

public:
	FUNCTOR2D(RollingMat,RollingMat);
	YADE_CLASS_BASE_DOC_ATTRS(Ip2_RollingMat_RollingMat_EpsdMindlinPhys,Ip2_RollingMat_RollingMat_EpsdPhys,"Create an :yref:`EpsdMindlinPhys` (type C on Hertz-Mindlin); see :yref:`Ip2_RollingMat_RollingMat_ConstantTorqueMindlinPhys` for the Hertz-Mindlin part. The stiffness rules (:yref:`stiffnessRule<Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessRule>`) use the contact's current tangent stiffnesses, updated at every step by the law.",
		((shared_ptr<Ip2_FrictMat_FrictMat_MindlinPhys>,hertz,shared_ptr<Ip2_FrictMat_FrictMat_MindlinPhys>(new Ip2_FrictMat_FrictMat_MindlinPhys),,"YADE's Hertz-Mindlin Ip2 that computes the normal and shear part of the phys (set its damping, ``betan``/``en``..., there). Its rolling-moment attributes (``krot``, ``eta``) must stay 0: the rolling resistance is this class's."))
	);
};
REGISTER_SERIALIZABLE(Ip2_RollingMat_RollingMat_EpsdMindlinPhys);

class Ip2_RollingMat_RollingMat_ParticleTorqueMindlinPhys : public Ip2_RollingMat_RollingMat_ParticleTorquePhys {
	const char* lawName() const override { return "Law2_ScGeom_ParticleTorqueMindlinPhys_ParticleTorqueMindlin"; }
	void        createPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const override;

public:
	FUNCTOR2D(RollingMat,RollingMat);
	YADE_CLASS_BASE_DOC_ATTRS(Ip2_RollingMat_RollingMat_ParticleTorqueMindlinPhys,Ip2_RollingMat_RollingMat_ParticleTorquePhys,"Create a :yref:`ParticleTorqueMindlinPhys` (type D on Hertz-Mindlin); see :yref:`Ip2_RollingMat_RollingMat_ConstantTorqueMindlinPhys` for the Hertz-Mindlin part.",
		((shared_ptr<Ip2_FrictMat_FrictMat_MindlinPhys>,hertz,shared_ptr<Ip2_FrictMat_FrictMat_MindlinPhys>(new Ip2_FrictMat_FrictMat_MindlinPhys),,"YADE's Hertz-Mindlin Ip2 that computes the normal and shear part of the phys (set its damping, ``betan``/``en``..., there). Its rolling-moment attributes (``krot``, ``eta``) must stay 0: the rolling resistance is this class's."))
	);
};
REGISTER_SERIALIZABLE(Ip2_RollingMat_RollingMat_ParticleTorqueMindlinPhys);

// clang-format on

} // namespace yade
