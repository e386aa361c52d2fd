// YADE adapters for the rolling-resistance classes of Ai et al. (2011): one material, one IPhys,
// Ip2 and Law2 per class. The arithmetic lives in RollingKernels.hpp; these classes gather the
// contact's data, call a kernel and apply the result. Normal and tangential forces are those of
// Law2_ScGeom_FrictPhys_CundallStrack (the same arithmetic, bit for bit, in the base Law2), so the
// only difference between the classes, and against YADE's own linear law, is the rolling resistance.
#pragma once
#include <atomic>

#include <core/Dispatching.hpp>
#include <core/Callbacks.hpp>
#include <core/GlobalEngine.hpp>
#include <pkg/common/ElastMat.hpp>
#include <pkg/dem/ElasticContactLaw.hpp>
#include <pkg/dem/FrictPhys.hpp>
#include <pkg/dem/HertzMindlin.hpp>
#include <pkg/dem/ScGeom.hpp>

#include "RollingKernels.hpp"

#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <string>
#include <tuple>
#include <typeinfo>
#include <vector>

namespace yade {

class InteractionLoop;
class EpsdPhys;

// clang-format off
class RollingMat : public FrictMat {
	// the checked attributes as last accepted, restored when an assignment is rejected
	std::tuple<Real, Real, Real, Real, Real, Real, Real> accepted;
	auto checked() { return std::tie(rollingFriction, viscousRollingFriction, rollingDamping, plasticDamping, twistingFriction, twistingDamping, normalDamping); }

public:
	virtual ~RollingMat() = default;
	void postLoad(RollingMat&);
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

// ------------------------------------------------------------------------------------------------
// A mistake found by a functor inside a loop's OpenMP region cannot leave it as an exception (the
// process would terminate). The functor records it in this engine, which takes the place of the
// engine right after the loop in O.engines for the rest of the step; when the step reaches it, it puts
// that engine back and raises, so that the step stops before anything (NewtonIntegrator first) acts on
// the loop's forces. The error lives only until then: no flag, no engine, no rewind is left in the
// scene, in O.engines or in a saved simulation, whatever the user does after the exception.
// A FusedInteractionLoop holds it itself and delivers it at the end of its own step.
class RollingInputError : public GlobalEngine {
	shared_ptr<Engine> displaced;        // the engine whose place this one holds for the rest of the step
	size_t             slot         = 0; // its index in scene->engines
	bool               nextStep     = false; // no engine after the loop: at the front of the next step instead
	long               moreContacts = 0;     // non-finite contacts of the same step beyond the one named
	bool               nonFinite    = false;
	// callbacks to add to an InteractionLoop (which cannot change while it runs): done first, then
	// the error raised if there is one
	std::vector<std::pair<InteractionLoop*, shared_ptr<IntrCallback>>> installs;
	// the raiser of this step for `loop` (null: the first InteractionLoop), made if there is none;
	// call inside the critical section
	static RollingInputError& pending(Scene* scene, const Engine* loop);

public:
	// Called from inside the loop (any thread): schedule the error once for this step (the first one is named).
	static void schedule(Scene* scene, const Engine* loop, const std::string& message);
	// The same for a contact whose force or torque is not finite (the others of the step are counted).
	static void scheduleNonFinite(Scene* scene, const Engine* loop, const std::string& message);
	// Add cb to loop's callbacks once the loop has run (no error raised for it).
	static void scheduleInstall(Scene* scene, InteractionLoop* loop, const shared_ptr<IntrCallback>& cb);
	// Undo what this step has done to the scene's state before its engines (the periodic cell's
	// update), so that an exception leaves the scene at the end of the last good step; then raise.
	[[noreturn]] static void abandonStep(Scene* scene, const std::string& message);
	// the InteractionLoop (or FusedInteractionLoop) whose dispatchers hold functor, null if none
	static InteractionLoop* loopHolding(const Scene* scene, const Functor* functor);
	void                    action() override;
	YADE_CLASS_BASE_DOC_ATTRS(RollingInputError,GlobalEngine,"Raises an input error found by a yade-rolling functor inside :yref:`InteractionLoop` (for instance a rolling law given a contact geometry it cannot use, or a contact whose force came out infinite or NaN) as a Python ``ValueError`` from the ``O.step()`` that met it (``RuntimeError`` with the same message from ``O.run(..., wait=True)``/``O.wait()``, which is how YADE reports errors of a running simulation). Never needed in a script, and not seen in ``O.engines`` between steps while an engine follows the loop: the functor puts it in the place of the engine that follows the loop for the rest of the step; when the step reaches that place it puts the engine back and raises, so that no engine after the loop (:yref:`NewtonIntegrator`) runs in that step and ``O.iter``, ``O.time``, the bodies and a periodic cell stay as at the end of the last good step. A functor called from Python between steps (the Ip2 by ``utils.createInteraction``) raises at once instead. A :yref:`FusedInteractionLoop` raises its functors' errors itself at the end of its own step, and never puts this engine in ``O.engines``. (YADE's :yref:`InteractionLoop` with no engine after it: raised at the start of the next step; until then it is the first of the scene's next engines, which ``O.engines`` shows and ``O.save`` keeps, and an assignment to ``O.engines`` in between is replaced by them at that step. ``Ip2_RollingMat_RollingMat_RollingPhys.checkEngines`` refuses that order.)",
		((string,message,"",(Attr::readonly|Attr::noSave),"The error to raise."))
	);
};
REGISTER_SERIALIZABLE(RollingInputError);

// The time step against the stable step of every type C contact. A full pass over the contacts only
// when O.dt rises above the smallest stable step known (the last pass's, lowered by every contact made
// since) or a new contact is above its limit; a GlobalStiffnessTimeStepper changing O.dt at every step
// below that bound costs one comparison per step. Nothing per contact and step.
class RollingTimeStepCheck : public IntrCallback {
public:
	DECLARE_LOGGER;
	bool        recheck    = true; // a contact made during the last step is above its limit (set inside the loop)
	bool        followingContacts = false; // the Ip2 is Hertz-Mindlin's: k_r changes with the contact
	Real        knownBound = -std::numeric_limits<Real>::infinity(); // no contact has a smaller stable step [s] (-inf: not known yet, scan)
	FuncPtr     stepInit() override;
	// a new type C contact (inside the loop, any thread) whose stable step is s at the current dt
	void contactMade(Real dt, Real s);
	// the stable step of one type C contact [s] (inf: nothing that rolls), the formula of docs/models.md
	static Real stableStep(const Scene& scene, const Interaction& I);
	// (PhysT: EpsdPhys, or EpsdMindlinPhys with the k_r and C_r of the contact's last step)
	template <class PhysT> static Real stableStep(const Scene& scene, const Interaction& I, const PhysT& phys);
	// on Hertz-Mindlin k_r follows the contact's overlap: a pass at least this often [steps]
	static constexpr long followingContactsEvery = 100;
	// stableStep of a contact of the current scene (Python's models.stable_dt reads it: one formula)
	static Real pyContactStableStep(const shared_ptr<Interaction>& I);
	static Real pyStableTimeStep(Real kr, Real Ir, Real eta);
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(RollingTimeStepCheck,IntrCallback,"Checks ``O.dt`` against the stable step of the type C contacts (:yref:`Ip2_RollingMat_RollingMat_EpsdPhys.timeStepCheck`, on both contact families): added to the :yref:`InteractionLoop`'s callbacks by the Ip2 when it makes its first contact. On Hertz-Mindlin, where $k_r$ follows the contact's tangent stiffness and so its overlap, it also passes over the contacts every 100 steps. At the start of a step's loop it compares ``O.dt`` with the smallest stable step known (that of the last pass over the contacts, lowered by every contact made since); only when ``O.dt`` is above it, or a contact was made above its limit, does it pass over the contacts, find the one with the smallest stable step and warn (once, until a check passes again) or raise. So a :yref:`GlobalStiffnessTimeStepper` that changes ``O.dt`` at every step costs one comparison per step while ``O.dt`` stays below the bound. A contact's stiffness or a body's mass changed from Python after the contact was made is seen at the next pass. It adds nothing per contact (its per-interaction function is not activated).",
		((Real,checkedDt,NaN,(Attr::readonly|Attr::noSave),"O.dt of the last check [s]."))
		((Real,worstStableStep,NaN,(Attr::readonly|Attr::noSave),"Smallest stable step found at the last pass over the contacts [s] (inf: no type C contact)."))
		((Vector2i,worstContact,Vector2i(-1,-1),(Attr::readonly|Attr::noSave),"Bodies of the contact with that stable step."))
		((bool,warned,false,(Attr::readonly|Attr::noSave),"A warning has been given and no check has passed since."))
		((string,message,"",(Attr::readonly|Attr::noSave),"The last warning or error given (empty: none)."))
		((long,passes,0,(Attr::readonly|Attr::noSave),"Passes over the contacts made so far (a check answered by the bound makes none)."))
		((long,lastPass,-1,(Attr::readonly|Attr::noSave),"O.iter of the last pass over the contacts."))
		, /* ctor */
		, /* py */
		.def("contactStableStep", &RollingTimeStepCheck::pyContactStableStep, (boost::python::arg("interaction")), "contactStableStep(interaction): the stable step [s] of one contact of the current scene, the limit this check compares ``O.dt`` with (the rolling spring with the shear spring's coupling, docs/models.md); inf for a contact that is not type C or has no rolling spring. ``yade_rolling.models.stable_dt()['rolling_coupled']`` is its smallest value over the contacts.")
		.staticmethod("contactStableStep")
		.def("stableTimeStep", &RollingTimeStepCheck::pyStableTimeStep, (boost::python::arg("kr"), boost::python::arg("Ir"), boost::python::arg("eta")), "stableTimeStep(kr, Ir, eta): the explicit stability limit [s] of a damped oscillator of stiffness ``kr`` [N m/rad], inertia ``Ir`` [kg m²] and damping ratio ``eta`` [-], $(2/\\omega)(\\sqrt{1+\\eta^2}-\\eta)$ with $\\omega=\\sqrt{k_r/I_r}$ (inf for kr = 0): the formula of the contacts' check, for a rolling spring alone.")
		.staticmethod("stableTimeStep")
	);
};
REGISTER_SERIALIZABLE(RollingTimeStepCheck);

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
	// the check of this functor's loop, once added (see RollingTimeStepCheck)
	enum class CheckMode { Warn, Raise, Off } checkMode = CheckMode::Warn;
	mutable shared_ptr<RollingTimeStepCheck> check;
	mutable RollingTimeStepCheck*            checkFound = nullptr; // check.get() once found, read without the lock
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

// ------------------------------------------------------------------------------------------------
// Law2: the base computes the linear law's normal and shear forces (the arithmetic of
// Law2_ScGeom_FrictPhys_CundallStrack) and the shared kinematics once; each class's go() adds its
// rolling torque to the contact's torques, and the base applies force and torques with one addForce
// and one addTorque per particle, as the linear law alone does.
// The contact-family slot of the laws (RollingResistance.cpp): a family computes the normal and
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
	// Normal and shear forces of the linear law, optional normal dashpot, bodies' states; false: the contact is gone.
	// Options = false compiles every optional effect out: run when none is on (optionsOn), and by goWithoutOptions.
	template <bool Options, class Sink> bool linearContact(ScGeom& geom, RollingPhys& phys, Interaction* I, Contact& c, const Sink& sink);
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
	// Optional twisting (when phys.ktw > 0), then force and torques applied to both particles.
	// Pair: the torque on 2 is -moment1 (types A, B, C); otherwise moment2 (D).
	// False (nothing applied) if the force or a torque is not finite: see nonFinite.
	template <bool Options, bool Pair, class PhysT, class Sink> bool finish(const Interaction* I, PhysT& phys, const ScGeom& geom, Contact& c, const Sink& sink);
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

// The Hertz-Mindlin family's laws: each is its class's law (same rolling arithmetic, one go() written
// once over the family) with the normal and shear forces of YADE's own Law2_ScGeom_MindlinPhys_Mindlin,
// held in `hertz` (its options are read there): computed by the family in Mindlin's order and applied
// with the rolling torque, or, for Mindlin's adhesion, calcEnergy and includeMoment, by Mindlin's own
// go(), the rolling torque added after it (RollingResistance.cpp, MindlinFamily). Mindlin's energy keys are its own (its calcEnergy);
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
