// RollingTimeStepCheck: O.dt against the stable step of the type C contacts (a callback of the loop).
#pragma once

#include <core/Callbacks.hpp>
#include <core/Interaction.hpp>
#include <core/Scene.hpp>

#include <limits>
#include <string>

namespace yade {

// clang-format off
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

// clang-format on

} // namespace yade
