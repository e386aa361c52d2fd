// RollingMat's checks and the Ip2 functors of both contact families (RollingIp2.hpp).
#include "RollingCommon.hpp"
#include "RollingInputError.hpp"
#include "RollingIp2.hpp"
#include <core/Cell.hpp>
#include <core/InteractionLoop.hpp>
#include <core/Omega.hpp>
#include <core/Scene.hpp>
#include <core/State.hpp>
#include <pkg/dem/NewtonIntegrator.hpp>
#include <pkg/common/Box.hpp>
#include <pkg/common/Facet.hpp>
#include <pkg/common/Sphere.hpp>
#include <pkg/common/Wall.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <type_traits>
namespace yade {

YADE_PLUGIN((Ip2_RollingMat_RollingMat_RollingPhys)(Ip2_RollingMat_RollingMat_ConstantTorquePhys)(Ip2_RollingMat_RollingMat_ViscousRollingPhys)(Ip2_RollingMat_RollingMat_EpsdPhys)(Ip2_RollingMat_RollingMat_ParticleTorquePhys)(Ip2_RollingMat_RollingMat_ConstantTorqueMindlinPhys)(Ip2_RollingMat_RollingMat_ViscousRollingMindlinPhys)(Ip2_RollingMat_RollingMat_EpsdMindlinPhys)(Ip2_RollingMat_RollingMat_ParticleTorqueMindlinPhys));


// ------------------------------------------------------------------------------------------------
void RollingMat::postLoad(RollingMat&)
{
	acceptOrRestore(checked(), accepted, [this] {
		// mu_r = tan(beta): 1e3 is beta = 89.94 deg. Larger values come only from a typo or a unit
		// mix-up, and types A and D apply the cap mu_r R_r f_n directly: at 1e300 the spin it gives
		// overflows the integrator's rotation (|omega|^2), which no check of the law's torque can see.
		requireRange("RollingMat", "rollingFriction", rollingFriction, 0, maxFrictionCoefficient);
		requireRange("RollingMat", "viscousRollingFriction", viscousRollingFriction, 0, inf);
		requireRange("RollingMat", "rollingDamping", rollingDamping, 0, inf);
		requireRange("RollingMat", "plasticDamping", plasticDamping, 0, 1);
		requireRange("RollingMat", "twistingFriction", twistingFriction, 0, maxFrictionCoefficient);
		requireRange("RollingMat", "twistingDamping", twistingDamping, 0, inf);
		requireRange("RollingMat", "normalDamping", normalDamping, 0, 0.999999);
	});
}

bool RollingMat::stateTypeOk(State* state) const
{
	RollingInputError::beforeStep(); // (RollingInputError::pending)
	return FrictMat::stateTypeOk(state);
}

// ------------------------------------------------------------------------------------------------
void Ip2_RollingMat_RollingMat_RollingPhys::postLoad(Ip2_RollingMat_RollingMat_RollingPhys&)
{
	acceptOrRestore(std::tie(twistStiffnessFactor), std::tie(acceptedTwistStiffnessFactor), [this] {
		requireRange("Ip2_RollingMat_RollingMat_*", "twistStiffnessFactor", twistStiffnessFactor, 0, inf, true);
	});
}

const std::vector<Ip2_RollingMat_RollingMat_RollingPhys::AcceptedGeometry>& Ip2_RollingMat_RollingMat_RollingPhys::acceptedGeometries()
{
	// sphere contacts only: the laws read the sphere's radius, and treat a partner that is not a
	// sphere as a wall (rolling radius = the sphere's, rolling inertia of the sphere alone)
	// (exact dynamic types, compared at each new contact without building names)
	static const std::vector<AcceptedGeometry> list {
		{ "Ig2_Sphere_Sphere_ScGeom", typeid(Sphere), typeid(Sphere), typeid(ScGeom) },
		{ "Ig2_Sphere_Sphere_ScGeom6D", typeid(Sphere), typeid(Sphere), typeid(ScGeom6D) },
		{ "Ig2_Facet_Sphere_ScGeom", typeid(Facet), typeid(Sphere), typeid(ScGeom) },
		{ "Ig2_Facet_Sphere_ScGeom6D", typeid(Facet), typeid(Sphere), typeid(ScGeom6D) },
		{ "Ig2_Box_Sphere_ScGeom", typeid(Box), typeid(Sphere), typeid(ScGeom) },
		{ "Ig2_Box_Sphere_ScGeom6D", typeid(Box), typeid(Sphere), typeid(ScGeom6D) },
		{ "Ig2_Wall_Sphere_ScGeom", typeid(Wall), typeid(Sphere), typeid(ScGeom) },
	};
	return list;
}

std::vector<std::string> Ip2_RollingMat_RollingMat_RollingPhys::acceptedGeometryFunctors()
{
	std::vector<std::string> names;
	for (const auto& g : acceptedGeometries())
		names.push_back(g.ig2);
	return names;
}

InteractionLoop* Ip2_RollingMat_RollingMat_RollingPhys::ownLoop() const { return RollingInputError::loopHolding(scene, this); }

// Called for every contact at every step: nothing but the test, so that an existing contact costs
// a few instructions (creating the phys has a stack frame of its own).
void Ip2_RollingMat_RollingMat_RollingPhys::go(const shared_ptr<Material>& a, const shared_ptr<Material>& b, const shared_ptr<Interaction>& I)
{
	if (!I->phys) createPhys(static_cast<const RollingMat&>(*a), static_cast<const RollingMat&>(*b), *I);
}

void Ip2_RollingMat_RollingMat_RollingPhys::createPhys(const RollingMat&, const RollingMat&, Interaction& I) const
{
	putAside(I,
	         "Ip2_RollingMat_RollingMat_RollingPhys is a base class: use Ip2_RollingMat_RollingMat_ConstantTorquePhys (A), _ViscousRollingPhys (B), "
	         "_EpsdPhys (C) or _ParticleTorquePhys (D).");
}

namespace {
	// Law of a contact put aside after an input error: applies nothing, asks for the contact to go.
	class DiscardLaw : public LawFunctor {
	public:
		bool go(shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override { return false; }
	};
} // namespace

void Ip2_RollingMat_RollingMat_RollingPhys::putAside(Interaction& I, const std::string& message) const
{
	// a phys so that the loop can go on, and a law that applies nothing, so that YADE's law dispatch
	// (which would stop the process for a geometry no law accepts) is not reached; then the error
	// is raised at the start of the next step, outside the OpenMP region
	static const shared_ptr<LawFunctor> discard(new DiscardLaw);
	if (!I.phys) I.phys = shared_ptr<RollingPhys>(new RollingPhys);
	I.functorCache.constLaw = discard;
	RollingInputError::schedule(scene, ownLoop(), message);
}

std::string Ip2_RollingMat_RollingMat_RollingPhys::checkGeometry(const Interaction& I) const
{
	const Body& b1 = *Body::byId(I.getId1(), scene);
	const Body& b2 = *Body::byId(I.getId2(), scene);
	// exact classes: grid and PFacet geometries derive from ScGeom (and GridNode from Sphere) but are
	// not sphere contacts
	bool accepted = false;
	if (I.geom) {
		const std::type_info &g = typeid(*I.geom), &s1 = typeid(*b1.shape), &s2 = typeid(*b2.shape);
		for (const auto& a : acceptedGeometries())
			accepted = accepted || (g == a.geom && ((s1 == a.shape1 && s2 == a.shape2) || (s1 == a.shape2 && s2 == a.shape1)));
	}
	if (accepted) return std::string();
	const std::string g = I.geom ? I.geom->getClassName() : std::string("no geometry"), sh1 = b1.shape->getClassName(), sh2 = b2.shape->getClassName();
	std::string       names;
	for (const auto& n : acceptedGeometryFunctors())
		names += (names.empty() ? "" : ", ") + n;
	return "the rolling laws accept sphere contacts made by " + names + "; contact #" + std::to_string(I.getId1()) + "+#" + std::to_string(I.getId2())
	        + " is " + sh1 + "-" + sh2 + " with " + g + ".";
}

template <class PhysT> void Ip2_RollingMat_RollingMat_RollingPhys::fillRolling(PhysT& phys, const RollingMat& m1, const RollingMat& m2, const Interaction& I) const
{
	const Body&   b1   = *Body::byId(I.getId1(), scene);
	const Body&   b2   = *Body::byId(I.getId2(), scene);
	const ScGeom* geom = static_cast<const ScGeom*>(I.geom.get());
	phys.radius1       = sphereRadius(b1);
	phys.radius2       = sphereRadius(b2);
	phys.rollingRadius = (phys.radius1 > 0 && phys.radius2 > 0) ? kr::rollingRadius(phys.radius1, phys.radius2) : math::max(phys.radius1, phys.radius2);

	// The rigid body a particle moves with (rigidBody). A body that is not dynamic (held by the user) acts like a wall:
	// infinite inertia. The centroidal inertia is the largest principal value (spheres are isotropic;
	// a 2D disc is given its m r^2/2 about the out-of-plane axis, which is then the largest).
	auto rigid = [this](const Body& b) -> const Body& { return rigidBody(*scene, b); };
	// from the rigid body's centre of mass to the particle's surface point at the contact (n points from 1 to 2)
	auto arm = [&](const Body& b, Real r, Real side) -> Vector3r { return b.state->pos - rigid(b).state->pos + side * r * geom->normal; };
	auto contactInertia = [&](const Body& b, Real r, Real side) -> Real {
		const Body& body = rigid(b);
		if (r <= 0 || !body.isDynamic()) return inf;
		if (!b.isClumpMember()) return kr::inertiaAboutContact<Real>(b.state->inertia.maxCoeff(), b.state->mass, r);
		// about an axis through the contact point in the tangent plane, the arm's part perpendicular to
		// the axis counts: all of its normal part, and of its tangential part half, the mean over the
		// plane's directions (the rolling axis turns with the motion; for a lone sphere the arm is
		// normal and this is I + m r^2)
		const Vector3r a  = arm(b, r, side);
		const Real     an = a.dot(geom->normal);
		return body.state->inertia.maxCoeff() + body.state->mass * (an * an + 0.5 * (a.squaredNorm() - an * an));
	};
	phys.rollingInertia = inSeries(contactInertia(b1, phys.radius1, 1), contactInertia(b2, phys.radius2, -1));
	if (std::isinf(static_cast<double>(phys.rollingInertia))) phys.rollingInertia = 0; // two fixed bodies: nothing rolls
	phys.rollingFriction = math::min(m1.rollingFriction, m2.rollingFriction);
}

template <class PhysT> std::string Ip2_RollingMat_RollingMat_RollingPhys::fillCommon(PhysT& phys, const RollingMat& m1, const RollingMat& m2, const Interaction& I) const
{
	const Body& b1      = *Body::byId(I.getId1(), scene);
	const Body& b2      = *Body::byId(I.getId2(), scene);
	const std::string wrong = checkGeometry(I);
	if (!wrong.empty()) return wrong;
	const ScGeom* geom = static_cast<const ScGeom*>(I.geom.get());
	// Normal/shear stiffness and friction exactly as Ip2_FrictMat_FrictMat_FrictPhys::go (YADE 2025.2.0), so that the
	// comparison against Law2_ScGeom_FrictPhys_CundallStrack differs only by the rolling torque.
	const Real Ra = geom->refR1 > 0 ? geom->refR1 : geom->refR2;
	const Real Rb = geom->refR2 > 0 ? geom->refR2 : geom->refR1;
	const Real kna = m1.young * Ra, knb = m2.young * Rb;
	const Real ksa = kna * m1.poisson, ksb = knb * m2.poisson;
	phys.kn                     = 2 * kna * knb / (kna + knb);
	phys.ks                     = (ksa + ksb) > 0 ? 2 * ksa * ksb / (ksa + ksb) : 0;
	phys.tangensOfFrictionAngle = math::tan(math::min(m1.frictionAngle, m2.frictionAngle));

	fillRolling(phys, m1, m2, I);
	auto rigid = [this](const Body& b) -> const Body& { return rigidBody(*scene, b); };
	const Real betaN     = math::min(m1.normalDamping, m2.normalDamping);
	if (betaN > 0) {
		auto       invMass = [&](const Body& b) -> Real { return rigid(b).isDynamic() ? 1 / rigid(b).state->mass : 0; };
		const Real inv     = invMass(b1) + invMass(b2);
		if (inv > 0) phys.normalDampingCoefficient = 2 * betaN * math::sqrt(phys.kn / inv);
	}
	if (twisting) {
		phys.ktw               = twistStiffnessFactor * phys.ks * phys.rollingRadius * phys.rollingRadius;
		auto& state            = optionalState(phys);
		state.twistingFriction = math::min(m1.twistingFriction, m2.twistingFriction);
		// twisting turns both particles about the common normal: inertias about that axis in series
		// (a clump's about the normal through the member's centre, parallel axes)
		auto twistInertia = [&](const Body& b, Real r) -> Real {
			const Body& body = rigid(b);
			if (r <= 0 || !body.isDynamic()) return inf;
			if (!b.isClumpMember()) return b.state->inertia.maxCoeff();
			const Vector3r off = b.state->pos - body.state->pos;
			return body.state->inertia.maxCoeff() + body.state->mass * kr::tangentialPart<Real>(off, geom->normal).squaredNorm();
		};
		const Real J   = inSeries(twistInertia(b1, phys.radius1), twistInertia(b2, phys.radius2));
		const Real eta = math::min(m1.twistingDamping, m2.twistingDamping);
		state.twistDampingCoefficient = std::isinf(static_cast<double>(J)) ? 0 : kr::rollingDampingCoefficient<Real>(eta, J, phys.ktw);
	}
	return std::string();
}

template <class PhysT> shared_ptr<PhysT> Ip2_RollingMat_RollingMat_RollingPhys::makePhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const
{
	auto        phys  = shared_ptr<PhysT>(new PhysT);
	std::string error = fillCommon(*phys, m1, m2, I);
	if (error.empty()) error = checkLawFor(phys, I);
	if (error.empty()) return phys;
	putAside(I, error);
	return nullptr;
}

template <class PhysT>
shared_ptr<PhysT> Ip2_RollingMat_RollingMat_RollingPhys::makeMindlinPhys(
        const RollingMat& m1, const RollingMat& m2, Interaction& I, const shared_ptr<Ip2_FrictMat_FrictMat_MindlinPhys>& hertz) const
{
	std::string error = checkGeometry(I);
	// (messages built only on error: this runs for every new contact)
	auto contact = [&I] { return "contact #" + std::to_string(I.getId1()) + "+#" + std::to_string(I.getId2()); };
	if (error.empty() && !hertz) error = getClassName() + ".hertz is None: give it an Ip2_FrictMat_FrictMat_MindlinPhys.";
	if (error.empty() && (hertz->krot != 0 || hertz->ktwist != 0 || hertz->eta != 0))
		error = getClassName() + ".hertz has krot, ktwist or eta set: Hertz-Mindlin's own rolling moment would be added to this class's; set them to 0.";
	if (error.empty() && twisting) error = getClassName() + ": twisting is not available on the Hertz-Mindlin family yet (use the linear one, or twisting=False).";
	if (error.empty() && (m1.normalDamping > 0 || m2.normalDamping > 0))
		error = "RollingMat.normalDamping is the linear family's dashpot; on Hertz-Mindlin (" + contact()
		        + ") set the damping on the Ip2's hertz (betan, en) and normalDamping = 0.";
	if (!error.empty()) {
		putAside(I, error);
		return nullptr;
	}
	// YADE's own Ip2 makes the MindlinPhys (it reads the materials and the geometry), copied into ours;
	// its go() wants shared pointers: non-owning ones to objects that outlive the call
	const shared_ptr<Material>    a(shared_ptr<Material>(), const_cast<RollingMat*>(&m1));
	const shared_ptr<Material>    b(shared_ptr<Material>(), const_cast<RollingMat*>(&m2));
	const shared_ptr<Interaction> in(shared_ptr<Interaction>(), &I);
	adoptScene(*hertz, scene);
	hertz->go(a, b, in);
	auto phys = shared_ptr<PhysT>(new PhysT);
	static_cast<MindlinPhys&>(*phys) = static_cast<const MindlinPhys&>(*I.phys);
	I.phys.reset();
	fillRolling(*phys, m1, m2, I);
	error = checkLawFor(phys, I);
	if (error.empty()) return phys;
	putAside(I, error);
	return nullptr;
}

template <class PhysT> size_t Ip2_RollingMat_RollingMat_RollingPhys::commonDerived(const PhysT& p, Derived (&out)[8]) const
{
	// (the first must be > 0, and the fourth: the normal stiffness and R_r)
	size_t n   = 0;
	auto   add = [&](const char* name, Real value, const char* unit, const char* inputs) { out[n++] = Derived { name, value, unit, inputs }; };
	if constexpr (std::is_base_of_v<MindlinPhys, PhysT>) {
		add("k_no (Hertz: f_n = k_no u_n^1.5)", p.kno, "N/m^1.5", "young, poisson, the radii");
		add("k_so (Mindlin)", p.kso, "N/m^0.5", "young, poisson, the radii");
	} else {
		add("k_n", p.kn, "N/m", "young, the radii");
		add("k_s", p.ks, "N/m", "young, poisson, the radii");
	}
	add("tan(frictionAngle)", p.tangensOfFrictionAngle, "-", "frictionAngle");
	add("R_r", p.rollingRadius, "m", "the radii");
	add("mu_r R_r (cap per newton of f_n)", p.rollingFriction * p.rollingRadius, "m", "rollingFriction, the radii");
	add("I_r", p.rollingInertia, "kg m^2", "the masses, inertias and radii");
	if constexpr (!std::is_base_of_v<MindlinPhys, PhysT>) {
		add("c_n", p.normalDampingCoefficient, "N s/m", "normalDamping, k_n, the masses");
		add("k_tw", p.ktw, "N m/rad", "twistStiffnessFactor, k_s, R_r");
	}
	return n;
}

template <class PhysT>
std::string Ip2_RollingMat_RollingMat_RollingPhys::checkDerived(
        const PhysT& p, const RollingMat& m1, const RollingMat& m2, const Interaction& I, std::initializer_list<Derived> own) const
{
	Derived      common[8];
	const size_t count = commonDerived(p, common);
	auto         bad   = [](const Derived& d, bool positive) {
                const double v = static_cast<double>(d.value);
                return !std::isfinite(v) || v < 0 || (positive && !(v > 0));
	};
	const Derived* failed = nullptr;
	for (size_t i = 0; i < count; ++i)
		if (!failed && bad(common[i], /*the normal stiffness and R_r must be > 0*/ i == 0 || i == 3)) failed = &common[i];
	for (const auto& d : own)
		if (!failed && bad(d, false)) failed = &d;
	if (!failed) return std::string();
	auto num = [](Real v) {
		std::ostringstream o;
		o << static_cast<double>(v);
		return o.str();
	};
	auto mat = [&](const RollingMat& m) {
		return "young=" + num(m.young) + ", poisson=" + num(m.poisson) + ", rollingFriction=" + num(m.rollingFriction)
		        + ", viscousRollingFriction=" + num(m.viscousRollingFriction) + ", rollingDamping=" + num(m.rollingDamping);
	};
	return "contact #" + std::to_string(I.getId1()) + "+#" + std::to_string(I.getId2()) + ": the derived " + failed->name + " = " + num(failed->value)
	        + " " + failed->unit + " is not a finite number >= 0 (from " + failed->inputs + "; materials: " + mat(m1) + " | " + mat(m2)
	        + "). Check those parameters' magnitudes.";
}

template <class PhysT>
void Ip2_RollingMat_RollingMat_RollingPhys::install(
        Interaction& I, const shared_ptr<PhysT>& phys, const RollingMat& m1, const RollingMat& m2, std::initializer_list<Derived> own) const
{
	const std::string error = checkDerived(*phys, m1, m2, I, own);
	if (error.empty()) I.phys = phys;
	else
		putAside(I, error);
}

void Ip2_RollingMat_RollingMat_ConstantTorquePhys::createPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const
{
	if (auto phys = makePhys<ConstantTorquePhys>(m1, m2, I)) install(I, phys, m1, m2, {});
}

void Ip2_RollingMat_RollingMat_ViscousRollingPhys::createPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const
{
	auto phys = makePhys<ViscousRollingPhys>(m1, m2, I);
	if (!phys) return;
	phys->viscousRollingFriction = math::min(m1.viscousRollingFriction, m2.viscousRollingFriction);
	install(I, phys, m1, m2, { { "mu_rv R_r", phys->viscousRollingFriction * phys->rollingRadius, "s", "viscousRollingFriction, the radii" } });
}

void Ip2_RollingMat_RollingMat_EpsdPhys::postLoad(Ip2_RollingMat_RollingMat_EpsdPhys&)
{
	kr::StiffnessRule parsed = rule;
	acceptOrRestore(checked(), accepted, [&] {
		parsed = parseStiffnessRule(stiffnessRule, twoD);
		requireRange("Ip2_RollingMat_RollingMat_EpsdPhys", "stiffnessFactor", stiffnessFactor, 0, inf, true);
		requireRange("Ip2_RollingMat_RollingMat_EpsdPhys", "rollingStiffness", rollingStiffness, 0, inf);
		if (stiffnessRule == "given" && !(rollingStiffness > 0))
			throw std::invalid_argument("Ip2_RollingMat_RollingMat_EpsdPhys.rollingStiffness must be > 0 [N m/rad] with stiffnessRule='given'.");
		if (timeStepCheck != "warn" && timeStepCheck != "raise" && timeStepCheck != "off")
			throw std::invalid_argument("Ip2_RollingMat_RollingMat_EpsdPhys.timeStepCheck = '" + timeStepCheck + "' is not one of 'warn', 'raise', 'off'.");
	});
	rule      = parsed;
	checkMode = timeStepCheck == "off" ? CheckMode::Off : (timeStepCheck == "raise" ? CheckMode::Raise : CheckMode::Warn);
}

void Ip2_RollingMat_RollingMat_EpsdPhys::checkTimeStep(const Interaction& I) const
{
	if (checkMode == CheckMode::Off || !I.phys) return;
	// The check of the loop running this functor, looked up at each new contact (the functor may have
	// been put in another loop or scene since): the one in the loop's callbacks (a scene saved and
	// loaded has it too), else one made now and added once the loop has run (no callback can be added
	// while the loop iterates them). No thread changes the callbacks during the loop.
	const InteractionLoop* loop = ownLoop();
	if (!loop) return; // not run by an InteractionLoop
	RollingTimeStepCheck* c = nullptr;
	for (const auto& cb : loop->callbacks)
		if (!c) c = dynamic_cast<RollingTimeStepCheck*>(cb.get());
	if (!c) {
#pragma omp critical(yade_rolling_time_step_check)
		{
			if (!check || checkLoop != loop) {
				check     = shared_ptr<RollingTimeStepCheck>(new RollingTimeStepCheck);
				checkLoop = loop;
				RollingInputError::scheduleInstall(scene, const_cast<InteractionLoop*>(loop), check);
			}
			c = check.get();
		}
	}
	c->contactMade(scene->dt, RollingTimeStepCheck::stableStep(*scene, I));
}

void Ip2_RollingMat_RollingMat_EpsdPhys::createPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const
{
	auto phys = makePhys<EpsdPhys>(m1, m2, I);
	if (!phys) return;
	phys->kr = kr::rollingStiffness<Real>(rule, phys->kn, phys->ks, phys->rollingFriction, phys->rollingRadius, stiffnessFactor, rollingStiffness);
	phys->rollingDamping     = math::min(m1.rollingDamping, m2.rollingDamping);
	phys->plasticDamping     = math::min(m1.plasticDamping, m2.plasticDamping);
	phys->dampingCoefficient = kr::rollingDampingCoefficient<Real>(phys->rollingDamping, phys->rollingInertia, phys->kr);
	install(I, phys, m1, m2,
	        { { "k_r", phys->kr, "N m/rad", "rollingFriction, stiffnessRule, k_n, R_r" },
	          { "C_r", phys->dampingCoefficient, "N m s/rad", "rollingDamping, k_r, I_r" } });
	if (I.phys == phys) checkTimeStep(I);
}

void Ip2_RollingMat_RollingMat_ParticleTorquePhys::createPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const
{
	if (auto phys = makePhys<ParticleTorquePhys>(m1, m2, I)) install(I, phys, m1, m2, {});
}

// Hertz-Mindlin family: the same class-specific lines on the phys YADE's own Ip2 made
void Ip2_RollingMat_RollingMat_ConstantTorqueMindlinPhys::createPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const
{
	if (auto phys = makeMindlinPhys<ConstantTorqueMindlinPhys>(m1, m2, I, hertz)) install(I, phys, m1, m2, {});
}

void Ip2_RollingMat_RollingMat_ViscousRollingMindlinPhys::createPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const
{
	auto phys = makeMindlinPhys<ViscousRollingMindlinPhys>(m1, m2, I, hertz);
	if (!phys) return;
	phys->viscousRollingFriction = math::min(m1.viscousRollingFriction, m2.viscousRollingFriction);
	install(I, phys, m1, m2, { { "mu_rv R_r", phys->viscousRollingFriction * phys->rollingRadius, "s", "viscousRollingFriction, the radii" } });
}

void Ip2_RollingMat_RollingMat_EpsdMindlinPhys::createPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const
{
	auto phys = makeMindlinPhys<EpsdMindlinPhys>(m1, m2, I, hertz);
	if (!phys) return;
	// k_r = krPerKn k_n + krPerKs k_s at every step with the tangent stiffnesses of that step (the rule
	// is linear in them); 'given': constant
	if (rule == kr::StiffnessRule::Given) phys->kr = rollingStiffness;
	else {
		phys->krPerKn = kr::rollingStiffness<Real>(rule, 1, 0, phys->rollingFriction, phys->rollingRadius, stiffnessFactor, rollingStiffness);
		phys->krPerKs = kr::rollingStiffness<Real>(rule, 0, 1, phys->rollingFriction, phys->rollingRadius, stiffnessFactor, rollingStiffness);
	}
	phys->rollingDamping     = math::min(m1.rollingDamping, m2.rollingDamping);
	phys->plasticDamping     = math::min(m1.plasticDamping, m2.plasticDamping);
	phys->dampingCoefficient = kr::rollingDampingCoefficient<Real>(phys->rollingDamping, phys->rollingInertia, phys->kr);
	install(I, phys, m1, m2,
	        { { "k_r/k_n", phys->krPerKn, "m^2/rad", "rollingFriction, stiffnessRule, R_r" },
	          { "k_r/k_s", phys->krPerKs, "m^2/rad", "stiffnessRule, R_r" },
	          { "k_r", phys->kr, "N m/rad", "rollingStiffness" } });
	if (I.phys == phys) checkTimeStep(I);
}

void Ip2_RollingMat_RollingMat_ParticleTorqueMindlinPhys::createPhys(const RollingMat& m1, const RollingMat& m2, Interaction& I) const
{
	if (auto phys = makeMindlinPhys<ParticleTorqueMindlinPhys>(m1, m2, I, hertz)) install(I, phys, m1, m2, {});
}


Real Ip2_RollingMat_RollingMat_EpsdPhys::pyStiffnessRuleFactor(const std::string& rule)
{
	const kr::StiffnessRule r = parseStiffnessRule(rule, false);
	if (r != kr::StiffnessRule::Ai2D && r != kr::StiffnessRule::Aigner3D)
		throw std::invalid_argument("Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessRuleFactor: the rule '" + rule + "' has no fixed factor (only 'ai2D' and 'aigner3D' do).");
	return kr::stiffnessRuleFactor<Real>(r);
}

} // namespace yade
