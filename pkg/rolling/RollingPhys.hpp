// The yade-rolling material (RollingMat) and the contact state of each rolling class, one IPhys per
// class and contact family (linear: RollingPhys and its four subclasses; Hertz-Mindlin: the four
// *MindlinPhys), with their optional state and the energy keys the laws add to.
#pragma once

#include <atomic>

#include <core/Dispatching.hpp>
#include <pkg/common/ElastMat.hpp>
#include <pkg/dem/FrictPhys.hpp>
#include <pkg/dem/HertzMindlin.hpp>

#include <limits>
#include <string>

namespace yade {

// clang-format off
class RollingMat : public FrictMat {
	// the checked attributes as last accepted, restored when an assignment is rejected
	std::tuple<Real, Real, Real, Real, Real, Real, Real> accepted;
	auto checked() { return std::tie(rollingFriction, viscousRollingFriction, rollingDamping, plasticDamping, twistingFriction, twistingDamping, normalDamping); }

public:
	virtual ~RollingMat() = default;
	void postLoad(RollingMat&);
	// YADE's check of the bodies before a step, where an error a loop could not raise in its own step is raised
	bool stateTypeOk(State* state) const override;
	static boost::python::tuple pyFrictionCoefficientRange();
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(RollingMat,FrictMat,"Frictional material carrying the rolling-resistance coefficients of [Ai2011]_ for the yade-rolling laws (types A, B, C, D). Walls, facets and boxes touching such particles must use this material too.\n\nMixing rule for unlike materials: every coefficient below takes the smaller of the two values (the weaker surface governs, as :yref:`Ip2_FrictMat_FrictMat_FrictPhys` does for the friction angle). Negative, NaN or infinite values raise ``ValueError``, and the rejected assignment leaves the material as it was.",
		((Real,rollingFriction,0,Attr::triggerPostLoad,"Coefficient of rolling resistance $\\mu_r=\\tan\\beta$ [-] (types A, C, D); the torque cap is $\\mu_r R_r f_n$. Must be in [0, 1000] (1000 is $\\beta$ = 89.94°; larger values come only from typos, and overflow the rotation of types A and D)."))
		((Real,viscousRollingFriction,0,Attr::triggerPostLoad,"Viscous rolling coefficient $\\mu_{rv}$ [s/m] (type B): $M_r=-\\mu_{rv} R_r f_n |V_\\omega|\\,\\omega_t/|\\omega_t|$. Must be >= 0."))
		((Real,rollingDamping,0,Attr::triggerPostLoad,"Rolling damping ratio $\\eta_r$ [-] (type C): $C_r=\\eta_r\\,2\\sqrt{I_r k_r}$. Must be >= 0."))
		((Real,plasticDamping,0,Attr::triggerPostLoad,"Factor $f$ in [0, 1] [-] (type C) applied to the rolling dashpot once the spring torque is fully mobilised (Ai's default 0)."))
		((Real,twistingFriction,0,Attr::triggerPostLoad,"Coefficient of twisting resistance $\\mu_{tw}$ [-] (optional twisting, all types): cap $\\mu_{tw} R_r f_n$. Must be in [0, 1000]."))
		((Real,twistingDamping,0,Attr::triggerPostLoad,"Twisting damping ratio $\\eta_{tw}$ [-] (optional twisting). Must be >= 0."))
		((Real,normalDamping,0,Attr::triggerPostLoad,"Optional normal viscous damping ratio $\\beta_n$ [-] (all types; not part of the rolling models, off by default): a dashpot $c_n=2\\beta_n\\sqrt{k_nm_{eff}}$ along the normal, never making the normal force tensile. Restitution $e=\\exp(-\\pi\\beta_n/\\sqrt{1-\\beta_n^2})$. Must be in [0, 1). Not supported in periodic cells yet (the contact is refused with an error)."))
		,
		createIndex();
		accepted = checked();
		, /*py*/
		.def("frictionCoefficientRange", &RollingMat::pyFrictionCoefficientRange, "frictionCoefficientRange(): the (lowest, highest) value [-] allowed for :yref:`rollingFriction<RollingMat.rollingFriction>` and :yref:`twistingFriction<RollingMat.twistingFriction>` (and for the contacts' mixed values), the range every checked parameter of a test made of them must keep.")
		.staticmethod("frictionCoefficientRange")
	);
	REGISTER_CLASS_INDEX(RollingMat,FrictMat);
};
REGISTER_SERIALIZABLE(RollingMat);

// The state of a contact's optional effects: twisting (when ktw > 0) and the energy bookkeeping (when
// O.trackEnergy). A contact that has none of them carries an empty pointer instead of their fields:
// a large scene's step pays for every byte of phys it streams (docs/performance.md).
// Python's assignment to an attribute of a contact's state (the phys classes below and
// OptionalContactState): the value is checked against the attribute's range before it is set, so that
// a NaN or negative value from Python is a ValueError naming it, never a law run on silently. Set as
// the classes' __setattr__ (the attributes stay as declared; the ranges are those of the materials'
// and functors' attributes these values come from).
void rollingCheckedSetattr(boost::python::object self, const std::string& name, const boost::python::object& value);
// attribute writes from Python to yade-rolling objects so far: FusedInteractionLoop's contact arrays
// take their rows again when it changes
extern std::atomic<long> rollingPythonWrites;
#define YADE_ROLLING_CHECKED_SETATTR .def("__setattr__", &rollingCheckedSetattr)

// The keys of O.energy the laws add to, the one list of them (Python reads it:
// Law2_ScGeom_RollingPhys_Rolling.energyKeys()).
namespace energyKey {
	constexpr const char plastDissip[] = "plastDissip", elastPotential[] = "elastPotential", normDampDissip[] = "normDampDissip",
	                     twistDissip[] = "twistDissip", twistElastic[] = "twistElastic", rollDissip[] = "rollDissip", rollElastic[] = "rollElastic";
	constexpr const char* all[] = { rollDissip, rollElastic, twistDissip, twistElastic, normDampDissip, elastPotential, plastDissip };
}

class OptionalContactState : public Serializable {
public:
	virtual ~OptionalContactState() = default;
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(OptionalContactState,Serializable,"State of the optional effects of one yade-rolling contact, :yref:`RollingPhys::optional`: created with the phys when the contact has twisting, or by the law at the first step it traces energy; None otherwise, so that a contact pays no memory for effects its scene does not use.",
		((Real,twistingFriction,0,,"Mixed $\\mu_{tw}$ [-]; cap of the twisting torque is $\\mu_{tw}R_rf_n$."))
		((Real,twistDampingCoefficient,0,,"Twisting dashpot coefficient [N m s/rad]."))
		((Real,twistTorque,0,,"Stored elastic twisting torque along the normal, acting on particle 1 [N m]."))
		((Vector3r,omegaPrev,Vector3r::Zero(),(Attr::readonly),"Energy bookkeeping (only with O.trackEnergy): the rolling velocity seen at the previous step (particle 1's own for type D) [rad/s]. The work of a step's dissipative torque is counted one step later with the mean of the velocities before and after it, so that chatter (a torque flipping a near-zero spin) is not counted as dissipation."))
		((Vector3r,omega2Prev,Vector3r::Zero(),(Attr::readonly),"Energy bookkeeping, type D only: particle 2's tangential spin at the previous step [rad/s]."))
		, /*ctor*/, /*py*/ YADE_ROLLING_CHECKED_SETATTR
	);
};
REGISTER_SERIALIZABLE(OptionalContactState);

// Only what every law reads or writes at every step is declared here; the attributes that few steps
// touch (radii, rolling inertia, the optional state) are listed by each phys class after its
// own, so that the attributes a step reads share cache lines (docs/performance.md).
class RollingPhys : public RotStiffFrictPhys {
public:
	virtual ~RollingPhys() = default;
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(RollingPhys,RotStiffFrictPhys,"Common part of the yade-rolling interaction physics: :yref:`FrictPhys` (normal and shear as :yref:`Law2_ScGeom_FrictPhys_CundallStrack`) plus the rolling geometry. :yref:`RotStiffFrictPhys::kr` is the rolling stiffness (zero for types without a spring), :yref:`RotStiffFrictPhys::ktw` the twisting stiffness (zero: twisting off). Every class derived from it also has ``radius1``, ``radius2``, ``rollingInertia`` and ``optional`` (:yref:`OptionalContactState`: twisting and energy bookkeeping, None when the contact has neither).",
		((Real,rollingRadius,0,,"Rolling radius $R_r=r_1r_2/(r_1+r_2)$, or the particle's radius against a wall [m]."))
		((Real,rollingFriction,0,,"Mixed $\\mu_r$ [-]."))
		((Real,normalDampingCoefficient,0,,"Normal dashpot $c_n$ [N s/m] (0: off)."))
		((Vector3r,rollingTorque,Vector3r::Zero(),(Attr::readonly),"Rolling-resistance torque applied to particle 1 at the last step (particle 2 receives the opposite, except for type D) [N m]."))
		,
		createIndex();
		, /*py*/ YADE_ROLLING_CHECKED_SETATTR
	);
	REGISTER_CLASS_INDEX(RollingPhys,RotStiffFrictPhys);
};
REGISTER_SERIALIZABLE(RollingPhys);

class ConstantTorquePhys : public RollingPhys {
public:
	virtual ~ConstantTorquePhys() = default;
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(ConstantTorquePhys,RollingPhys,"Interaction physics of the type A (directional constant torque) rolling resistance, see :yref:`Law2_ScGeom_ConstantTorquePhys_ConstantTorque`.",
		((Real,radius1,0,(Attr::readonly),"Radius of particle 1, 0 if it is not a sphere (wall, facet, box) [m]; found by the Ip2 when the contact is made."))
		((Real,radius2,0,(Attr::readonly),"Radius of particle 2, 0 if it is not a sphere [m]; found by the Ip2 when the contact is made."))
		((Real,rollingInertia,0,,"Rolling inertia $I_r=[1/(I_1+m_1r_1^2)+1/(I_2+m_2r_2^2)]^{-1}$, a single term against a wall or a non-dynamic body [kg m²]."))
		((shared_ptr<OptionalContactState>,optional,,,"State of the contact's optional effects (twisting, energy bookkeeping), None while it has neither; see :yref:`OptionalContactState`."))
		,
		createIndex();
		, /*py*/ YADE_ROLLING_CHECKED_SETATTR
	);
	REGISTER_CLASS_INDEX(ConstantTorquePhys,RollingPhys);
};
REGISTER_SERIALIZABLE(ConstantTorquePhys);


class ViscousRollingPhys : public RollingPhys {
public:
	virtual ~ViscousRollingPhys() = default;
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(ViscousRollingPhys,RollingPhys,"Interaction physics of the type B (viscous) rolling resistance, see :yref:`Law2_ScGeom_ViscousRollingPhys_ViscousRolling`.",
		((Real,viscousRollingFriction,0,,"Mixed $\\mu_{rv}$ [s/m]."))
		((Real,radius1,0,(Attr::readonly),"Radius of particle 1, 0 if it is not a sphere (wall, facet, box) [m]; found by the Ip2 when the contact is made."))
		((Real,radius2,0,(Attr::readonly),"Radius of particle 2, 0 if it is not a sphere [m]; found by the Ip2 when the contact is made."))
		((Real,rollingInertia,0,,"Rolling inertia $I_r=[1/(I_1+m_1r_1^2)+1/(I_2+m_2r_2^2)]^{-1}$, a single term against a wall or a non-dynamic body [kg m²]."))
		((shared_ptr<OptionalContactState>,optional,,,"State of the contact's optional effects (twisting, energy bookkeeping), None while it has neither; see :yref:`OptionalContactState`."))
		,
		createIndex();
		, /*py*/ YADE_ROLLING_CHECKED_SETATTR
	);
	REGISTER_CLASS_INDEX(ViscousRollingPhys,RollingPhys);
};
REGISTER_SERIALIZABLE(ViscousRollingPhys);

class EpsdPhys : public RollingPhys {
public:
	virtual ~EpsdPhys() = default;
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(EpsdPhys,RollingPhys,"Interaction physics of the type C (elastic-plastic spring-dashpot, EPSD) rolling resistance, see :yref:`Law2_ScGeom_EpsdPhys_Epsd`. The spring torque is stored per contact and reset when the contact is created. The dashpot torque of the last step is :yref:`RollingPhys::rollingTorque` minus :yref:`springTorque<EpsdPhys.springTorque>`.",
		((Vector3r,springTorque,Vector3r::Zero(),,"Stored elastic rolling torque $M^k$ acting on particle 1, kept in the tangent plane [N m]."))
		((Real,dampingCoefficient,0,,"Rolling dashpot coefficient $C_r=\\eta_r 2\\sqrt{I_rk_r}$ [N m s/rad]."))
		((Real,plasticDamping,0,,"Mixed factor $f$ [-] on the dashpot at full mobilisation."))
		((bool,fullyMobilised,false,(Attr::readonly),"Whether $|M^k|$ reached $\\mu_rR_rf_n$ at the last step."))
		((Real,radius1,0,(Attr::readonly),"Radius of particle 1, 0 if it is not a sphere (wall, facet, box) [m]; found by the Ip2 when the contact is made."))
		((Real,radius2,0,(Attr::readonly),"Radius of particle 2, 0 if it is not a sphere [m]; found by the Ip2 when the contact is made."))
		((Real,rollingInertia,0,,"Rolling inertia $I_r=[1/(I_1+m_1r_1^2)+1/(I_2+m_2r_2^2)]^{-1}$, a single term against a wall or a non-dynamic body [kg m²]."))
		((shared_ptr<OptionalContactState>,optional,,,"State of the contact's optional effects (twisting, energy bookkeeping), None while it has neither; see :yref:`OptionalContactState`."))
		((Real,rollingDamping,0,,"Mixed damping ratio $\\eta_r$ [-] (kept for the stable time step)."))
		,
		createIndex();
		, /*py*/ YADE_ROLLING_CHECKED_SETATTR
	);
	REGISTER_CLASS_INDEX(EpsdPhys,RollingPhys);
};
REGISTER_SERIALIZABLE(EpsdPhys);

class ParticleTorquePhys : public RollingPhys {
public:
	virtual ~ParticleTorquePhys() = default;
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(ParticleTorquePhys,RollingPhys,"Interaction physics of the type D (contact-independent, particle-based) rolling resistance, see :yref:`Law2_ScGeom_ParticleTorquePhys_ParticleTorque`. :yref:`RollingPhys::rollingTorque` holds the torque on particle 1; particle 2's own torque is in ``torque2``.",
		((Vector3r,torque2,Vector3r::Zero(),(Attr::readonly),"Torque applied to particle 2 at the last step [N m]."))
		((Real,radius1,0,(Attr::readonly),"Radius of particle 1, 0 if it is not a sphere (wall, facet, box) [m]; found by the Ip2 when the contact is made."))
		((Real,radius2,0,(Attr::readonly),"Radius of particle 2, 0 if it is not a sphere [m]; found by the Ip2 when the contact is made."))
		((Real,rollingInertia,0,,"Rolling inertia $I_r=[1/(I_1+m_1r_1^2)+1/(I_2+m_2r_2^2)]^{-1}$, a single term against a wall or a non-dynamic body [kg m²]."))
		((shared_ptr<OptionalContactState>,optional,,,"State of the contact's optional effects (twisting, energy bookkeeping), None while it has neither; see :yref:`OptionalContactState`."))
		,
		createIndex();
		, /*py*/ YADE_ROLLING_CHECKED_SETATTR
	);
	REGISTER_CLASS_INDEX(ParticleTorquePhys,RollingPhys);
};
REGISTER_SERIALIZABLE(ParticleTorquePhys);

// The Hertz-Mindlin family: MindlinPhys (normal and shear as Law2_ScGeom_MindlinPhys_Mindlin) plus
// the same rolling attributes as the linear family's classes (kr, ktw: RotStiffFrictPhys, its base).
class ConstantTorqueMindlinPhys : public MindlinPhys {
public:
	virtual ~ConstantTorqueMindlinPhys() = default;
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(ConstantTorqueMindlinPhys,MindlinPhys,"Type A (directional constant torque) on Hertz-Mindlin contacts: :yref:`MindlinPhys` plus the attributes of :yref:`ConstantTorquePhys`; see :yref:`Law2_ScGeom_ConstantTorqueMindlinPhys_ConstantTorqueMindlin`.",
		((Real,rollingRadius,0,,"Rolling radius $R_r=r_1r_2/(r_1+r_2)$, or the particle's radius against a wall [m]."))
		((Real,rollingFriction,0,,"Mixed $\\mu_r$ [-]; the cap is $\\mu_rR_rf_n$ with $f_n$ the elastic Hertz normal force $k_{no}u_n^{3/2}$ (without the viscous part of ``betan``/``en`` and without adhesion, as on the linear family; 0 while the particles are apart)."))
		((Vector3r,rollingTorque,Vector3r::Zero(),(Attr::readonly),"Rolling-resistance torque applied to particle 1 at the last step (particle 2 receives the opposite, except for type D) [N m]."))
		((Real,radius1,0,(Attr::readonly),"Radius of particle 1, 0 if it is not a sphere (wall, facet, box) [m]; found by the Ip2 when the contact is made."))
		((Real,radius2,0,(Attr::readonly),"Radius of particle 2, 0 if it is not a sphere [m]; found by the Ip2 when the contact is made."))
		((Real,rollingInertia,0,,"Rolling inertia $I_r=[1/(I_1+m_1r_1^2)+1/(I_2+m_2r_2^2)]^{-1}$, a single term against a wall or a non-dynamic body [kg m²]."))
		((shared_ptr<OptionalContactState>,optional,,,"State of the contact's optional effects (twisting, energy bookkeeping), None while it has neither; see :yref:`OptionalContactState`."))
		,
		createIndex();
		, /*py*/ YADE_ROLLING_CHECKED_SETATTR
	);
	REGISTER_CLASS_INDEX(ConstantTorqueMindlinPhys,MindlinPhys);
};
REGISTER_SERIALIZABLE(ConstantTorqueMindlinPhys);

class ViscousRollingMindlinPhys : public MindlinPhys {
public:
	virtual ~ViscousRollingMindlinPhys() = default;
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(ViscousRollingMindlinPhys,MindlinPhys,"Type B (viscous) on Hertz-Mindlin contacts: :yref:`MindlinPhys` plus the attributes of :yref:`ViscousRollingPhys`; see :yref:`Law2_ScGeom_ViscousRollingMindlinPhys_ViscousRollingMindlin`.",
		((Real,rollingRadius,0,,"Rolling radius $R_r=r_1r_2/(r_1+r_2)$, or the particle's radius against a wall [m]."))
		((Real,rollingFriction,0,,"Mixed $\\mu_r$ [-]; the cap is $\\mu_rR_rf_n$ with $f_n$ the elastic Hertz normal force $k_{no}u_n^{3/2}$ (without the viscous part of ``betan``/``en`` and without adhesion, as on the linear family; 0 while the particles are apart)."))
		((Vector3r,rollingTorque,Vector3r::Zero(),(Attr::readonly),"Rolling-resistance torque applied to particle 1 at the last step (particle 2 receives the opposite, except for type D) [N m]."))
		((Real,viscousRollingFriction,0,,"Mixed $\\mu_{rv}$ [s/m]."))
		((Real,radius1,0,(Attr::readonly),"Radius of particle 1, 0 if it is not a sphere (wall, facet, box) [m]; found by the Ip2 when the contact is made."))
		((Real,radius2,0,(Attr::readonly),"Radius of particle 2, 0 if it is not a sphere [m]; found by the Ip2 when the contact is made."))
		((Real,rollingInertia,0,,"Rolling inertia $I_r=[1/(I_1+m_1r_1^2)+1/(I_2+m_2r_2^2)]^{-1}$, a single term against a wall or a non-dynamic body [kg m²]."))
		((shared_ptr<OptionalContactState>,optional,,,"State of the contact's optional effects (twisting, energy bookkeeping), None while it has neither; see :yref:`OptionalContactState`."))
		,
		createIndex();
		, /*py*/ YADE_ROLLING_CHECKED_SETATTR
	);
	REGISTER_CLASS_INDEX(ViscousRollingMindlinPhys,MindlinPhys);
};
REGISTER_SERIALIZABLE(ViscousRollingMindlinPhys);

class EpsdMindlinPhys : public MindlinPhys {
public:
	virtual ~EpsdMindlinPhys() = default;
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(EpsdMindlinPhys,MindlinPhys,"Type C (EPSD) on Hertz-Mindlin contacts: :yref:`MindlinPhys` plus the attributes of :yref:`EpsdPhys`. The rolling stiffness follows the contact's current stiffness: at every step $k_r$ = ``krPerKn`` $k_n$ + ``krPerKs`` $k_s$ with the tangent stiffnesses of that step (as LIGGGHTS's epsd models on Hertz), unless the rule is ``'given'``, and $C_r=\\eta_r2\\sqrt{I_rk_r}$ with it; see :yref:`Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin`.",
		((Real,rollingRadius,0,,"Rolling radius $R_r=r_1r_2/(r_1+r_2)$, or the particle's radius against a wall [m]."))
		((Real,rollingFriction,0,,"Mixed $\\mu_r$ [-]; the cap is $\\mu_rR_rf_n$ with $f_n$ the elastic Hertz normal force $k_{no}u_n^{3/2}$ (without the viscous part of ``betan``/``en`` and without adhesion, as on the linear family; 0 while the particles are apart)."))
		((Vector3r,rollingTorque,Vector3r::Zero(),(Attr::readonly),"Rolling-resistance torque applied to particle 1 at the last step (particle 2 receives the opposite, except for type D) [N m]."))
		((Vector3r,springTorque,Vector3r::Zero(),,"Stored elastic rolling torque $M^k$ acting on particle 1, kept in the tangent plane [N m]."))
		((Real,dampingCoefficient,0,,"Rolling dashpot coefficient $C_r=\\eta_r 2\\sqrt{I_rk_r}$ [N m s/rad]."))
		((Real,plasticDamping,0,,"Mixed factor $f$ [-] on the dashpot at full mobilisation."))
		((bool,fullyMobilised,false,(Attr::readonly),"Whether $|M^k|$ reached $\\mu_rR_rf_n$ at the last step."))
		((Real,krPerKn,0,,"$k_r/k_n$ of the stiffness rule [m²/rad] ($c\\mu_r^2R_r^2$), 0 for the ``'shear'`` and ``'given'`` rules."))
		((Real,krPerKs,0,,"$k_r/k_s$ of the stiffness rule [m²/rad] ($R_r^2$ for ``'shear'``), 0 otherwise."))
		((Real,radius1,0,(Attr::readonly),"Radius of particle 1, 0 if it is not a sphere (wall, facet, box) [m]; found by the Ip2 when the contact is made."))
		((Real,radius2,0,(Attr::readonly),"Radius of particle 2, 0 if it is not a sphere [m]; found by the Ip2 when the contact is made."))
		((Real,rollingInertia,0,,"Rolling inertia $I_r=[1/(I_1+m_1r_1^2)+1/(I_2+m_2r_2^2)]^{-1}$, a single term against a wall or a non-dynamic body [kg m²]."))
		((shared_ptr<OptionalContactState>,optional,,,"State of the contact's optional effects (twisting, energy bookkeeping), None while it has neither; see :yref:`OptionalContactState`."))
		((Real,rollingDamping,0,,"Mixed damping ratio $\\eta_r$ [-] (kept for the stable time step)."))
		,
		createIndex();
		, /*py*/ YADE_ROLLING_CHECKED_SETATTR
	);
	REGISTER_CLASS_INDEX(EpsdMindlinPhys,MindlinPhys);
};
REGISTER_SERIALIZABLE(EpsdMindlinPhys);

class ParticleTorqueMindlinPhys : public MindlinPhys {
public:
	virtual ~ParticleTorqueMindlinPhys() = default;
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(ParticleTorqueMindlinPhys,MindlinPhys,"Type D (contact-independent, reconstructed) on Hertz-Mindlin contacts: :yref:`MindlinPhys` plus the attributes of :yref:`ParticleTorquePhys`; see :yref:`Law2_ScGeom_ParticleTorqueMindlinPhys_ParticleTorqueMindlin`.",
		((Real,rollingRadius,0,,"Rolling radius $R_r=r_1r_2/(r_1+r_2)$, or the particle's radius against a wall [m]."))
		((Real,rollingFriction,0,,"Mixed $\\mu_r$ [-]; the cap is $\\mu_rR_rf_n$ with $f_n$ the elastic Hertz normal force $k_{no}u_n^{3/2}$ (without the viscous part of ``betan``/``en`` and without adhesion, as on the linear family; 0 while the particles are apart)."))
		((Vector3r,rollingTorque,Vector3r::Zero(),(Attr::readonly),"Rolling-resistance torque applied to particle 1 at the last step (particle 2 receives the opposite, except for type D) [N m]."))
		((Vector3r,torque2,Vector3r::Zero(),(Attr::readonly),"Torque applied to particle 2 at the last step [N m]."))
		((Real,radius1,0,(Attr::readonly),"Radius of particle 1, 0 if it is not a sphere (wall, facet, box) [m]; found by the Ip2 when the contact is made."))
		((Real,radius2,0,(Attr::readonly),"Radius of particle 2, 0 if it is not a sphere [m]; found by the Ip2 when the contact is made."))
		((Real,rollingInertia,0,,"Rolling inertia $I_r=[1/(I_1+m_1r_1^2)+1/(I_2+m_2r_2^2)]^{-1}$, a single term against a wall or a non-dynamic body [kg m²]."))
		((shared_ptr<OptionalContactState>,optional,,,"State of the contact's optional effects (twisting, energy bookkeeping), None while it has neither; see :yref:`OptionalContactState`."))
		,
		createIndex();
		, /*py*/ YADE_ROLLING_CHECKED_SETATTR
	);
	REGISTER_CLASS_INDEX(ParticleTorqueMindlinPhys,MindlinPhys);
};
REGISTER_SERIALIZABLE(ParticleTorqueMindlinPhys);

// The optional state of a contact (the member optional of every phys class above), created at its
// first use: by the Ip2 for a contact with twisting, by a law at its first step tracing energy (or
// with a ktw given from Python). Inside InteractionLoop's parallel loop only the thread of this
// contact touches its phys, and allocation is thread-safe.
template <class PhysT> OptionalContactState& optionalState(PhysT& phys)
{
	if (!phys.optional) phys.optional = boost::make_shared<OptionalContactState>();
	return *phys.optional;
}

// clang-format on

} // namespace yade
