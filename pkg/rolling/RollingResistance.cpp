// YADE adapters of the rolling-resistance kernels; see RollingResistance.hpp.
#include "RollingResistance.hpp"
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

#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace yade {

YADE_PLUGIN((RollingInputError)(RollingTimeStepCheck)(RollingMat)(OptionalContactState)(RollingPhys)(ConstantTorquePhys)(ViscousRollingPhys)(EpsdPhys)(ParticleTorquePhys)(Ip2_RollingMat_RollingMat_RollingPhys)(
        Ip2_RollingMat_RollingMat_ConstantTorquePhys)(Ip2_RollingMat_RollingMat_ViscousRollingPhys)(Ip2_RollingMat_RollingMat_EpsdPhys)(
        Ip2_RollingMat_RollingMat_ParticleTorquePhys)(Law2_ScGeom_RollingPhys_Rolling)(Law2_ScGeom_ConstantTorquePhys_ConstantTorque)(
        Law2_ScGeom_ViscousRollingPhys_ViscousRolling)(Law2_ScGeom_EpsdPhys_Epsd)(Law2_ScGeom_ParticleTorquePhys_ParticleTorque)(Law2_ScGeom_ConstantTorquePhys_ConstantTorqueBare)(Law2_ScGeom_EpsdPhys_EpsdBare)(ConstantTorqueMindlinPhys)(ViscousRollingMindlinPhys)(
        EpsdMindlinPhys)(ParticleTorqueMindlinPhys)(Ip2_RollingMat_RollingMat_ConstantTorqueMindlinPhys)(Ip2_RollingMat_RollingMat_ViscousRollingMindlinPhys)(
        Ip2_RollingMat_RollingMat_EpsdMindlinPhys)(Ip2_RollingMat_RollingMat_ParticleTorqueMindlinPhys)(Law2_ScGeom_ConstantTorqueMindlinPhys_ConstantTorqueMindlin)(
        Law2_ScGeom_ViscousRollingMindlinPhys_ViscousRollingMindlin)(Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin)(Law2_ScGeom_ParticleTorqueMindlinPhys_ParticleTorqueMindlin));

namespace kr = rolling::kernel;

// The per-contact helpers of the laws, inlined into each class's go(): GCC declines on size (four
// callers), and out of line they are PLT calls of this shared library (docs/performance.md).
#define ROLLING_ALWAYS_INLINE inline __attribute__((always_inline))
// The per-contact bodies of the laws: no stack canary. -fstack-protector-strong (YADE's flags) guards
// every function that passes a local by address, here the force and torque vectors handed to the
// ForceContainer by const reference; nothing writes through those.
#define ROLLING_PER_CONTACT __attribute__((no_stack_protector))

namespace {
	// A functor's scene pointer, written from inside the loop by whichever thread meets the functor
	// first after a change of scene: atomic accesses, so that concurrent writes of the same value are
	// well-defined; a plain load and no store at every other contact.
	inline void adoptScene(Functor& f, Scene* scene)
	{
		if (__atomic_load_n(&f.scene, __ATOMIC_RELAXED) != scene) __atomic_store_n(&f.scene, scene, __ATOMIC_RELAXED);
	}

	// Parameter checks shared by every class: a clear ValueError naming the parameter and its range.
	void requireRange(const char* cls, const char* name, Real v, Real lo, Real hi, bool loOpen = false)
	{
		const bool ok = std::isfinite(static_cast<double>(v)) && (loOpen ? v > lo : v >= lo) && v <= hi;
		if (ok) return;
		std::string range = std::string(loOpen ? "(" : "[") + std::to_string(static_cast<double>(lo)) + ", "
		        + (std::isinf(static_cast<double>(hi)) ? std::string("inf)") : std::to_string(static_cast<double>(hi)) + "]");
		throw std::invalid_argument(
		        std::string(cls) + "." + name + " = " + std::to_string(static_cast<double>(v)) + " is outside its allowed range " + range
		        + " (finite values only).");
	}
	const Real inf                    = std::numeric_limits<Real>::infinity();
	const Real maxFrictionCoefficient = 1e3; // of rolling and twisting, see RollingMat::postLoad
	const Real absurdMagnitude        = 1e100; // of a contact's forces [N] and torques [N m], see Law2_ScGeom_RollingPhys_Rolling::finish
	// The one test per contact of both families: a sum of squared norms not finite or beyond
	// absurdMagnitude squared
	inline bool nonFiniteSum(Real squares) { return __builtin_expect(!(absurdMagnitude * absurdMagnitude >= squares), 0); }
	// The rigid body a particle moves with: its clump for a clump member (whose own mass and inertia
	// do not move), else itself
	inline const Body& rigidBody(const Scene& scene, const Body& b) { return b.isClumpMember() ? *scene.bodies->body[b.clumpId] : b; }

	// Run the checks of a postLoad; if one fails, put the checked attributes back to their last
	// accepted values before the error reaches Python (YADE's setter has already assigned the new
	// value), so that a rejected assignment leaves the object as it was.
	template <class Current, class Accepted, class Check> void acceptOrRestore(Current current, Accepted&& accepted, Check check)
	{
		try {
			check();
		} catch (...) {
			current = accepted;
			throw;
		}
		accepted = current;
	}

	kr::StiffnessRule parseStiffnessRule(const std::string& s, bool twoD)
	{
		if (s == "auto") return twoD ? kr::StiffnessRule::Ai2D : kr::StiffnessRule::Aigner3D;
		if (s == "ai2D") return kr::StiffnessRule::Ai2D;
		if (s == "aigner3D") return kr::StiffnessRule::Aigner3D;
		if (s == "shear") return kr::StiffnessRule::ShearStiffness;
		if (s == "factor") return kr::StiffnessRule::Factor;
		if (s == "given") return kr::StiffnessRule::Given;
		throw std::invalid_argument(
		        "Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessRule = '" + s + "' is not one of 'auto', 'ai2D', 'aigner3D', 'shear', 'factor', 'given'.");
	}

	kr::RollingSpeed parseRollingSpeed(const std::string& s)
	{
		if (s == "objective") return kr::RollingSpeed::Objective;
		if (s == "radiusWeighted") return kr::RollingSpeed::RadiusWeighted;
		if (s == "slidingRotational") return kr::RollingSpeed::SlidingRotational;
		throw std::invalid_argument(
		        "Law2_ScGeom_ViscousRollingPhys_ViscousRolling.rollingSpeed = '" + s
		        + "' is not one of 'objective', 'radiusWeighted', 'slidingRotational'.");
	}

	// Two inertias in series, where an infinite one (wall, fixed body) drops out; inf if both are.
	Real inSeries(Real a, Real b)
	{
		if (std::isinf(static_cast<double>(a))) return b;
		if (std::isinf(static_cast<double>(b))) return a;
		return kr::rollingInertia(a, b);
	}

	// Radius of a body if it is a sphere, 0 otherwise (facet, box, wall).
	Real sphereRadius(const Body& b)
	{
		const Sphere* s = dynamic_cast<const Sphere*>(b.shape.get());
		return s ? s->radius : 0;
	}
} // namespace

// ------------------------------------------------------------------------------------------------
namespace {
	// The range of each writable attribute of a contact's state that this module declares, by name
	// (one name, one meaning, in every phys class): those of the material and functor attributes the
	// value is mixed or derived from. infOk: an infinite value is meaningful (an inertia against a
	// wall). YADE's own (kn, ks, kr, ktw, the forces) stay YADE's: a bad value there makes a
	// non-finite force, which the laws' test per contact raises at the step.
	struct AttrRange {
		const char* name;
		Real        lo, hi;
		bool        infOk;
	};
	const AttrRange* attrRange(const std::string& name)
	{
		static const AttrRange ranges[] = {
			{ "rollingRadius", 0, inf, false },
			{ "rollingFriction", 0, maxFrictionCoefficient, false },
			{ "viscousRollingFriction", 0, inf, false },
			{ "normalDampingCoefficient", 0, inf, false },
			{ "dampingCoefficient", 0, inf, false },
			{ "plasticDamping", 0, 1, false },
			{ "rollingDamping", 0, inf, false },
			{ "rollingInertia", 0, inf, true },
			{ "krPerKn", 0, inf, false },
			{ "krPerKs", 0, inf, false },
			{ "twistingFriction", 0, maxFrictionCoefficient, false },
			{ "twistDampingCoefficient", 0, inf, false },
			{ "twistTorque", -inf, inf, false },
		};
		for (const auto& r : ranges)
			if (name == r.name) return &r;
		return nullptr;
	}
	// the vectors of a contact's state a law integrates: any direction, finite
	const char* const finiteVectors[] = { "springTorque" };
} // namespace

void rollingCheckedSetattr(boost::python::object self, const std::string& name, const boost::python::object& value)
{
	namespace py = boost::python;
	const std::string cls = py::extract<std::string>(self.attr("__class__").attr("__name__"));
	if (const AttrRange* r = attrRange(name)) {
		py::extract<Real> x(value);
		if (x.check()) {
			const Real v = x();
			const bool ok = (std::isfinite(static_cast<double>(v)) || (r->infOk && std::isinf(static_cast<double>(v)) && v > 0)) && v >= r->lo
			        && v <= r->hi;
			if (!ok) {
				std::string range = std::isinf(static_cast<double>(r->lo)) ? "(-inf, " : "[" + std::to_string(static_cast<double>(r->lo)) + ", ";
				range += std::isinf(static_cast<double>(r->hi)) ? std::string(r->infOk ? "inf]" : "inf)") : std::to_string(static_cast<double>(r->hi)) + "]";
				throw std::invalid_argument(
				        cls + "." + name + " = " + std::to_string(static_cast<double>(v)) + " is outside its allowed range " + range
				        + (r->infOk ? "" : " (finite values only)") + "; the contact is left as it was.");
			}
		}
	} else
		for (const char* vec : finiteVectors)
			if (name == vec) {
				py::extract<Vector3r> x(value);
				if (x.check() && !x().allFinite())
					throw std::invalid_argument(cls + "." + name + " must be finite in every component; the contact is left as it was.");
			}
	// (a value of the wrong type: the attribute's own setter raises YADE's TypeError)
	py::str pyName(name);
	if (PyObject_GenericSetAttr(self.ptr(), pyName.ptr(), value.ptr()) != 0) py::throw_error_already_set();
}

// ------------------------------------------------------------------------------------------------
InteractionLoop* RollingInputError::loopHolding(const Scene* scene, const Functor* functor)
{
	for (const auto& e : scene->engines)
		if (auto* loop = dynamic_cast<InteractionLoop*>(e.get())) {
			for (const auto& f : loop->physDispatcher->functors)
				if (f.get() == functor) return loop;
			for (const auto& f : loop->lawDispatcher->functors)
				if (f.get() == functor) return loop;
		}
	return nullptr;
}

RollingInputError& RollingInputError::pending(Scene* scene, const Engine* loop)
{
	auto& engines = scene->engines;
	size_t at     = engines.size();
	for (size_t i = 0; i < engines.size() && at == engines.size(); i++)
		if (engines[i].get() == loop || (!loop && dynamic_cast<const InteractionLoop*>(engines[i].get()))) at = i + 1;
	// already there: this step has an error (or an install) for this loop
	if (at < engines.size())
		if (auto* r = dynamic_cast<RollingInputError*>(engines[at].get())) return *r;
	if (at >= engines.size() && !scene->_nextEngines.empty())
		if (auto* r = dynamic_cast<RollingInputError*>(scene->_nextEngines.front().get())) return *r;
	auto raiser = shared_ptr<RollingInputError>(new RollingInputError);
	if (at < engines.size()) {
		// the loop is running: its own element of the vector is not touched, and the vector is not
		// resized, so Scene::moveToNextTimeStep's iteration over it meets the raiser at the next place
		raiser->slot      = at;
		raiser->displaced = engines[at];
		engines[at]       = raiser;
	} else {
		// nothing after the loop in this step: the front of the next one
		raiser->nextStep = true;
		std::vector<shared_ptr<Engine>> next = scene->_nextEngines.empty() ? engines : scene->_nextEngines;
		next.insert(next.begin(), raiser);
		scene->_nextEngines = next;
	}
	return *raiser;
}

// Outside a step (a functor called from Python, as utils.createInteraction calls the Ip2) no engine
// runs after the functor: the error is raised at once, and nothing enters O.engines, where O.save
// would keep it. YADE's Scene::moveToNextTimeStep (2025.2.0) holds subStep at 0 or more while it runs engines.
static bool outsideStep(const Scene* scene) { return !scene || scene->subStep < 0; }

void RollingInputError::schedule(Scene* scene, const Engine* loop, const std::string& message)
{
	if (outsideStep(scene)) throw std::invalid_argument("yade-rolling: " + message);
#pragma omp critical(yade_rolling_input_error)
	{
		RollingInputError& r = pending(scene, loop);
		if (r.message.empty()) r.message = message; // the first error is kept
	}
}

void RollingInputError::scheduleNonFinite(Scene* scene, const Engine* loop, const std::string& message)
{
	if (outsideStep(scene)) throw std::invalid_argument("yade-rolling: " + message);
#pragma omp critical(yade_rolling_input_error)
	{
		RollingInputError& r = pending(scene, loop);
		if (r.nonFinite) ++r.moreContacts;
		else {
			r.nonFinite = true;
			r.message   = r.message.empty() ? message : r.message + " Also: " + message; // an input error found earlier in this step
		}
	}
}

void RollingInputError::scheduleInstall(Scene* scene, InteractionLoop* loop, const shared_ptr<IntrCallback>& cb)
{
	if (outsideStep(scene)) {
		// no loop is iterating its callbacks: added now
		for (const auto& c : loop->callbacks)
			if (c == cb) return;
		loop->callbacks.push_back(cb);
		return;
	}
#pragma omp critical(yade_rolling_input_error)
	pending(scene, loop).installs.emplace_back(loop, cb);
}

void RollingInputError::abandonStep(Scene* scene, const std::string& message)
{
	if (scene->isPeriodic) {
		// this step's prologue has moved the cell: hSize = F prevHSize and trsf = F trsf_before with one F
		Cell& cell = *scene->cell;
		cell.trsf  = cell.prevHSize * cell.hSize.inverse() * cell.trsf;
		cell.hSize = cell.prevHSize;
		cell.integrateAndUpdate(0); // its derived quantities
	}
	// outside the engine loop again: O.engines set by the user applies at once, and the next step
	// starts with its prologue (a subStep left at 0 would make YADE skip it)
	scene->subStep = -1;
#ifdef YADE_MPI
	// A scene split over yade.mpy's ranks: the other ranks would wait for this one at the next exchange
	// of states until mpy's timeout, and the job would end as a hang. End every rank now, the message
	// printed first (what LAMMPS's error->one does for an error met on one rank).
	// (the class by its name: core/Subdomain.hpp would bring mpi4py's headers into the build's longest compile)
	if (scene->subD && scene->subD->getClassName() == "Subdomain") {
		int initialised = 0, finalised = 0;
		MPI_Initialized(&initialised);
		MPI_Finalized(&finalised);
		if (initialised && !finalised) {
			const MPI_Comm comm = MPI_COMM_WORLD; // (mpy's communicator under mpiexec; spawned workers are one job with the master)
			int            size = 1, rank = 0;
			MPI_Comm_size(comm, &size);
			MPI_Comm_rank(comm, &rank);
			if (size > 1) {
				std::cerr << "yade-rolling, rank " << rank << " of " << size << ": " << message
				          << " [yade.mpy: the error of one rank ends every rank (MPI_Abort, error code 2)]" << std::endl;
				MPI_Abort(comm, 2);
			}
		}
	}
#endif
	throw std::invalid_argument("yade-rolling: " + message);
}

void RollingInputError::action()
{
	// out of the engines first (kept alive until this returns)
	shared_ptr<Engine> self;
	if (nextStep) {
		std::vector<shared_ptr<Engine>> rest;
		for (const auto& e : scene->engines)
			if (e.get() != this) rest.push_back(e);
			else
				self = e;
		scene->_nextEngines = rest;
	} else if (slot < scene->engines.size() && scene->engines[slot].get() == this) {
		self                 = scene->engines[slot];
		scene->engines[slot] = displaced;
	}
	for (auto& [loop, cb] : installs) {
		bool present = false;
		for (const auto& c : loop->callbacks)
			present = present || c == cb;
		if (!present) loop->callbacks.push_back(cb);
	}
	installs.clear();
	if (message.empty()) {
		// only an install: the step goes on with the engine whose place this was
		if (displaced && !displaced->dead && displaced->isActivated()) {
			displaced->scene = scene;
			displaced->action();
		}
		return;
	}
	std::string text = message;
	if (moreContacts > 0) text += " (" + std::to_string(moreContacts) + " more contact(s) of the same step were non-finite too.)";
	// (at the front of a step, nextStep, only that step's prologue has run: undone the same way)
	abandonStep(scene, text);
}

// ------------------------------------------------------------------------------------------------
CREATE_LOGGER(RollingTimeStepCheck);

namespace {
	// f(phys) for a type C phys of either family, `otherwise` for any other phys
	template <class F> Real onEpsdPhys(const IPhys* phys, F f, Real otherwise)
	{
		if (const auto* p = dynamic_cast<const EpsdPhys*>(phys)) return f(*p);
		if (const auto* p = dynamic_cast<const EpsdMindlinPhys*>(phys)) return f(*p);
		return otherwise;
	}
} // namespace

Real RollingTimeStepCheck::pyStableTimeStep(Real kr_, Real Ir, Real eta)
{
	requireRange("RollingTimeStepCheck.stableTimeStep", "kr", kr_, 0, inf);
	requireRange("RollingTimeStepCheck.stableTimeStep", "Ir", Ir, 0, inf, true);
	requireRange("RollingTimeStepCheck.stableTimeStep", "eta", eta, 0, inf);
	return kr::stableTimeStep(kr_, Ir, eta);
}

boost::python::tuple RollingMat::pyFrictionCoefficientRange() { return boost::python::make_tuple(Real(0), maxFrictionCoefficient); }

Real Ip2_RollingMat_RollingMat_EpsdPhys::pyStiffnessRuleFactor(const std::string& rule)
{
	const kr::StiffnessRule r = parseStiffnessRule(rule, false);
	if (r != kr::StiffnessRule::Ai2D && r != kr::StiffnessRule::Aigner3D)
		throw std::invalid_argument("Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessRuleFactor: the rule '" + rule + "' has no fixed factor (only 'ai2D' and 'aigner3D' do).");
	return kr::stiffnessRuleFactor<Real>(r);
}

boost::python::tuple Law2_ScGeom_RollingPhys_Rolling::pyEnergyKeys()
{
	boost::python::list keys;
	for (const char* k : energyKey::all)
		keys.append(std::string(k));
	return boost::python::tuple(keys);
}

Real RollingTimeStepCheck::stableStep(const Scene& scene, const Interaction& I)
{
	return onEpsdPhys(I.phys.get(), [&](const auto& phys) { return stableStep(scene, I, phys); }, inf);
}

Real RollingTimeStepCheck::pyContactStableStep(const shared_ptr<Interaction>& I)
{
	if (!I) throw std::invalid_argument("RollingTimeStepCheck.contactStableStep: interaction is None");
	if (!I->isReal()) return inf;
	return stableStep(*Omega::instance().getScene(), *I);
}

template <class PhysT> Real RollingTimeStepCheck::stableStep(const Scene& scene, const Interaction& I, const PhysT& phys)
{
	if (!(phys.kr > 0)) return inf;
	// Explicit limit of the contact's tangential oscillator: rolling spring on the relative rotation
	// and shear spring on the contact point's relative displacement, coupled through the arms. The
	// trace of M^-1 K bounds its largest eigenvalue from above (docs/models.md, "Time step"); the
	// rolling dashpot's rate C_r/I damps the rotation.
	Real invI = 0, invM = 0, armsOverI = 0;
	for (const Body::id_t id : { I.getId1(), I.getId2() }) {
		const Body& b    = *scene.bodies->body[id];
		const Body& body = rigidBody(scene, b);
		if (!body.isDynamic()) continue;
		const Real r  = id == I.getId1() ? phys.radius1 : phys.radius2; // 0 for a wall, facet or box
		const Real Ic = body.state->inertia.maxCoeff() + (b.isClumpMember() ? body.state->mass * (b.state->pos - body.state->pos).squaredNorm() : Real(0));
		invI += 1 / Ic;
		invM += 1 / body.state->mass;
		armsOverI += r * r / Ic;
	}
	const Real omega2 = phys.kr * invI + phys.ks * (invM + armsOverI);
	if (!(omega2 > 0)) return inf;
	const Real omega = math::sqrt(omega2), eta = phys.dampingCoefficient * invI / (2 * omega);
	return kr::stableTimeStepAt(omega, eta);
}

IntrCallback::FuncPtr RollingTimeStepCheck::stepInit()
{
	// on Hertz-Mindlin the contacts' stable steps fall as their overlaps grow: a pass every so often
	const bool due = followingContacts && scene->iter - lastPass >= followingContactsEvery;
	if (scene->dt == checkedDt && !recheck && !due) return nullptr;
	// O.dt changed, but not above any stable step known: passes without looking at the contacts
	if (!recheck && !due && scene->dt <= knownBound) {
		checkedDt = scene->dt;
		warned    = false;
		return nullptr;
	}
	recheck = false;
	// the mode of the Ip2 whose loop this check is in
	const Ip2_RollingMat_RollingMat_EpsdPhys* ip2 = nullptr;
	for (const auto& e : scene->engines)
		if (const auto* loop = dynamic_cast<const InteractionLoop*>(e.get())) {
			bool mine = false;
			for (const auto& c : loop->callbacks)
				mine = mine || c.get() == this;
			if (mine)
				for (const auto& f : loop->physDispatcher->functors)
					if (!ip2) ip2 = dynamic_cast<const Ip2_RollingMat_RollingMat_EpsdPhys*>(f.get());
		}
	checkedDt         = scene->dt;
	followingContacts = dynamic_cast<const Ip2_RollingMat_RollingMat_EpsdMindlinPhys*>(ip2) != nullptr;
	if (!ip2 || ip2->timeStepCheck == "off") return nullptr;
	worstStableStep = inf;
	worstContact    = Vector2i(-1, -1);
	const Interaction* worst = nullptr;
	for (const auto& I : *scene->interactions) {
		if (!I->isReal()) continue;
		const Real s = stableStep(*scene, *I);
		if (s < worstStableStep) {
			worstStableStep = s;
			worstContact    = Vector2i(I->getId1(), I->getId2());
			worst           = I.get();
		}
	}
	++passes;
	lastPass   = scene->iter;
	knownBound = worstStableStep;
	if (!(scene->dt > worstStableStep)) {
		warned = false;
		return nullptr;
	}
	const auto& p   = static_cast<const RotStiffFrictPhys&>(*worst->phys);
	const Real  Cr  = onEpsdPhys(worst->phys.get(), [](const auto& phys) { return phys.dampingCoefficient; }, std::numeric_limits<Real>::quiet_NaN());
	auto        num = [](Real v) {
                std::ostringstream o;
                o << static_cast<double>(v);
                return o.str();
	};
	message = "O.dt = " + num(scene->dt) + " s is " + num(scene->dt / worstStableStep) + " times the stable step of type C contact #"
	        + std::to_string(worstContact[0]) + "+#" + std::to_string(worstContact[1]) + ", " + num(worstStableStep) + " s (k_r = " + num(p.kr)
	        + " N m/rad, k_s = " + num(p.ks) + " N/m, C_r = " + num(Cr)
	        + " N m s/rad): above it the rolling spring cannot come to rest and chatters at its cap, like type A. Lower O.dt below "
	        + num(worstStableStep) + " s (yade_rolling.models.stable_dt()['stable']), or k_r (rollingFriction, Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessRule), or set "
	          "Ip2_RollingMat_RollingMat_EpsdPhys.timeStepCheck = 'off'.";
	if (ip2->timeStepCheck == "raise") {
		checkedDt = std::numeric_limits<Real>::quiet_NaN(); // raised again at the next step until it is fixed
		// (serial, before the loop's parallel region: the step is abandoned before any force)
		RollingInputError::abandonStep(scene, message);
	}
	if (!warned) LOG_WARN(message);
	warned = true;
	return nullptr;
}

void RollingTimeStepCheck::contactMade(Real dt, Real s)
{
	Real bound;
	__atomic_load(&knownBound, &bound, __ATOMIC_RELAXED);
	if (s < bound) {
#pragma omp critical(yade_rolling_time_step_bound)
		if (s < knownBound) __atomic_store(&knownBound, &s, __ATOMIC_RELAXED);
	}
	if (dt > s) __atomic_store_n(&recheck, true, __ATOMIC_RELAXED);
}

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

std::string Ip2_RollingMat_RollingMat_RollingPhys::checkLawFor(const shared_ptr<IPhys>& phys, Interaction& I) const
{
	// the InteractionLoop this functor runs in (none: called from elsewhere, nothing to check)
	if (const InteractionLoop* loop = ownLoop()) {
		shared_ptr<IGeom> geom = I.geom;
		shared_ptr<IPhys> ph   = phys;
		bool              swap = false;
		const auto        law  = loop->lawDispatcher->getFunctor2D(geom, ph, swap);
		if (law && dynamic_cast<const Law2_ScGeom_RollingPhys_Rolling*>(law.get())) return std::string();
		// (the message only when it is needed: this runs for every new contact)
		const std::string pair = getClassName() + " makes " + phys->getClassName() + ", which only " + lawName() + " handles";
		if (!law) return pair + ": no Law2 functor of the InteractionLoop accepts it (add " + lawName() + ").";
		return pair + "; the InteractionLoop would give it to " + law->getClassName() + ", which applies no rolling resistance (use " + lawName()
		        + ").";
	}
	return std::string();
}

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
	// `check` is found or made once, under the lock; the threads that come later read checkFound,
	// published after it (acquire/release), never the shared_ptr itself
	RollingTimeStepCheck* c = __atomic_load_n(&checkFound, __ATOMIC_ACQUIRE);
	if (!c) {
#pragma omp critical(yade_rolling_time_step_check)
		{
			if (!check) {
				// the check of this loop: the one it has (a scene saved and loaded), or a new one added once the loop has run
				if (InteractionLoop* loop = ownLoop()) {
					for (const auto& cb : loop->callbacks)
						if (!check) check = boost::dynamic_pointer_cast<RollingTimeStepCheck>(cb);
					if (!check) {
						check = shared_ptr<RollingTimeStepCheck>(new RollingTimeStepCheck);
						RollingInputError::scheduleInstall(scene, loop, check);
					}
				}
			}
			c = check.get();
			if (c) __atomic_store_n(&checkFound, c, __ATOMIC_RELEASE);
		}
		if (!c) return; // not run by an InteractionLoop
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

// ------------------------------------------------------------------------------------------------
void Law2_ScGeom_RollingPhys_Rolling::postLoad(Law2_ScGeom_RollingPhys_Rolling&)
{
	acceptOrRestore(std::tie(omegaThreshold), std::tie(acceptedOmegaThreshold), [this] { requireRange("Law2_ScGeom_*Phys_*", "omegaThreshold", omegaThreshold, 0, inf); });
}

bool Law2_ScGeom_RollingPhys_Rolling::go(shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*)
{
	RollingInputError::schedule(
	        scene, RollingInputError::loopHolding(scene, this),
	        "Law2_ScGeom_RollingPhys_Rolling is a base class: use Law2_ScGeom_ConstantTorquePhys_ConstantTorque (A), "
	        "Law2_ScGeom_ViscousRollingPhys_ViscousRolling (B), Law2_ScGeom_EpsdPhys_Epsd (C) or Law2_ScGeom_ParticleTorquePhys_ParticleTorque (D).");
	return false;
}

bool Law2_ScGeom_RollingPhys_Rolling::goAccumulated(const AccumulatedForces&, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return go(ig, ip, I); }

template <bool Options, class Sink>
ROLLING_ALWAYS_INLINE bool Law2_ScGeom_RollingPhys_Rolling::linearContact(ScGeom& geom, RollingPhys& phys, Interaction* I, Contact& c, const Sink& sink)
{
	// Normal and shear forces: the same arithmetic, in the same order, as
	// Law2_ScGeom_FrictPhys_CundallStrack::go (YADE 2025.2.0), so that with no rolling resistance the trajectory is
	// bit-for-bit that of YADE's linear law (tested); done here so that the rolling torque joins the
	// shear torque in a single addTorque per particle.
	if (geom.penetrationDepth < 0) {
		if (!neverErase) return false;
		phys.shearForce  = Vector3r::Zero();
		phys.normalForce = Vector3r::Zero();
	}
	// turned first, while no value is held in a register across ScGeom::rotate's call (it clobbers
	// them all); the same operations as after the normal force, so the same bits
	Vector3r&  shearForce = sink.rotate(geom, phys.shearForce);
	const Real un         = math::max(geom.penetrationDepth, Real(0));
	c.fn                  = phys.kn * un; // = |F_n|
	phys.normalForce      = c.fn * geom.normal;
	shearForce -= phys.ks * geom.shearIncrement();
	const Real maxFs = phys.normalForce.squaredNorm() * math::pow(phys.tangensOfFrictionAngle, 2);
	if (shearForce.squaredNorm() > maxFs) {
		const Real ratio = math::sqrt(maxFs) / shearForce.norm();
		// (Options = false runs only while O.trackEnergy is off: its test is compiled out there)
		if ((Options && scene->trackEnergy) || traceEnergy) {
			const Vector3r trial = shearForce;
			shearForce *= ratio;
			const Real dissip = ((1 / phys.ks) * (trial - shearForce)).dot(shearForce); // plastic slip times the force
			if (traceEnergy) plasticDissipation += dissip;
			else if (dissip > 0)
				addEnergy(I, dissip, energyKey::plastDissip, plastDissipIx, /*reset*/ false);
		} else
			shearForce *= ratio;
	}
	if ((Options && scene->trackEnergy) || traceEnergy) // as the linear law does
		addEnergy(I, 
		        0.5 * (phys.normalForce.squaredNorm() / phys.kn + shearForce.squaredNorm() / phys.ks), energyKey::elastPotential, elastPotentialIx, /*reset*/ true);

	// the body vector read directly: Body::byId is an out-of-line call into libyade (two per contact)
	const auto& bodies = scene->bodies->body;
	c.s1               = bodies[I->getId1()]->state.get();
	c.s2               = bodies[I->getId2()]->state.get();
	c.force            = -phys.normalForce - shearForce;

	if (Options) {
		c.normalDampingForce = 0;
		if (phys.normalDampingCoefficient > 0) {
			// approach speed of the centres along n (n points from 1 to 2); spin adds nothing along n.
			// Across a periodic boundary particle 2's image moves with the cell's velocity too (what
			// ScGeom::getIncidentVel adds for the shear increment). The dashpot acts along n through the
			// centres (no torque), never pulling harder than the elastic push (no tensile normal force).
			Vector3r relVel = c.s2->vel - c.s1->vel;
			if (scene->isPeriodic) relVel += scene->cell->intrShiftVel(I->cellDist);
			const Real vn        = relVel.dot(geom.normal);
			c.normalDampingForce = math::max(-phys.normalDampingCoefficient * vn, -c.fn);
			if (scene->trackEnergy) addEnergy(I, -c.normalDampingForce * vn * scene->dt, energyKey::normDampDissip, normDampDissipIx, /*reset*/ false);
		}
	}
	return true;
}

ROLLING_ALWAYS_INLINE void Law2_ScGeom_RollingPhys_Rolling::splitRelativeRotation(const ScGeom& geom, Contact& c)
{
	c.rel = kr::splitRelativeRotation<Real>(c.s1->angVel - c.s2->angVel, geom.normal);
}

template <class PhysT> ROLLING_ALWAYS_INLINE void Law2_ScGeom_RollingPhys_Rolling::addTorquePair(PhysT& phys, Contact& c, const Vector3r& torqueOn1)
{
	phys.rollingTorque = torqueOn1;
	c.moment1          = torqueOn1; // moment2 = -moment1 is implied (finish<Options, /*Pair*/ true>)
}

template <bool Options, bool Pair, class PhysT, class Sink>
ROLLING_ALWAYS_INLINE bool Law2_ScGeom_RollingPhys_Rolling::finish(const Interaction* I, PhysT& phys, const ScGeom& geom, Contact& c, const Sink& sink)
{
	if (Options && phys.ktw > 0) {
		// (a ktw given from Python to a contact made without twisting finds a zero cap: no twisting torque)
		auto&          state = optionalState(phys);
		const Real     cap   = state.twistingFriction * phys.rollingRadius * c.fn;
		const auto     step  = kr::twistUpdate<Real>(state.twistTorque, c.rel.twistRate, phys.ktw, cap, state.twistDampingCoefficient, scene->dt);
		const Vector3r torque = (state.twistTorque + step.dampingTorque) * geom.normal;
		c.moment1 += torque;
		if (!Pair) c.moment2 -= torque;
		if (scene->trackEnergy) {
			const Real dissip = step.plasticWork - step.dampingTorque * c.rel.twistRate * scene->dt;
			if (dissip != 0) addEnergy(I, dissip, energyKey::twistDissip, twistDissipIx, false);
			addEnergy(I, state.twistTorque * state.twistTorque / (2 * phys.ktw), energyKey::twistElastic, twistElasticIx, /*reset*/ true);
		}
	}
	// The moments of the contact force, as Law2_ScGeom_FrictPhys_CundallStrack computes them, taken
	// only now: the rolling arithmetic above then runs with fewer values held in registers.
	Vector3r torque1, torque2;
	if (sphericalBodies) {
		torque1 = (geom.radius1 - 0.5 * geom.penetrationDepth) * geom.normal.cross(c.force) + c.moment1;
		torque2 = (geom.radius2 - 0.5 * geom.penetrationDepth) * geom.normal.cross(c.force);
	} else {
		const Vector3r pos2 = scene->isPeriodic ? Vector3r(c.s2->se3.position + scene->cell->hSize * I->cellDist.cast<Real>()) : c.s2->se3.position;
		torque1             = (geom.contactPoint - c.s1->se3.position).cross(c.force) + c.moment1;
		torque2             = -(geom.contactPoint - pos2).cross(c.force);
	}
	if (Pair) torque2 -= c.moment1;
	else
		torque2 += c.moment2;
	// the normal dashpot acts through the centres: in the force, not in the moments
	const Vector3r force1 = Options ? Vector3r(c.force - c.normalDampingForce * geom.normal) : c.force, force2 = -force1;
	// One test per contact for a result that is not finite or absurdly large: squared norms summed (no
	// term can cancel another, as the components of one vector can) of the force and the torque on 1,
	// and of D's own torque on 2 (for A, B, C the torque on 2 is the force's moment about 2 minus the
	// same rolling torque, bounded by the two). The bound is not the largest double but 1e100 (N, N m):
	// a finite torque of 1e296 turns into a spin whose square overflows NewtonIntegrator's rotation,
	// which is past this point; no physical contact comes within 80 orders of magnitude of it (a square
	// beyond 1e308 is inf: caught too).
	Real sum = force1.squaredNorm() + torque1.squaredNorm();
	if constexpr (!Pair) sum += c.moment2.squaredNorm(); // (adding a constant +0 is not free: -0 + 0 is +0)
	if (nonFiniteSum(sum)) return nonFinite(I, phys, geom, c.fn);
	// The sink takes references: handing it copies keeps c itself out of memory (were its
	// address to escape, every member written above would be stored to the stack first).
	sink.apply(I->getId1(), I->getId2(), force1, force2, torque1, torque2);
	return true;
}

template <class PhysT>
__attribute__((noinline, cold)) bool Law2_ScGeom_RollingPhys_Rolling::nonFinite(const Interaction* I, const PhysT& phys, const ScGeom& geom, Real normalForce) const
{
	auto num = [](Real v) {
		std::ostringstream o;
		o << static_cast<double>(v);
		return o.str();
	};
	const std::string message = "contact #" + std::to_string(I->getId1()) + "+#" + std::to_string(I->getId2()) + " (" + phys.getClassName() + ", "
	        + getClassName() + ") produced a force or torque that is not finite (or beyond 1e100 in magnitude, where the integration overflows) at iteration " + std::to_string(scene->iter)
	        + " (normal force " + num(normalForce) + " N); k_n = " + num(phys.kn)
	        + " N/m, k_s = " + num(phys.ks) + " N/m, k_r = " + num(phys.kr) + " N m/rad, mu_r = " + num(phys.rollingFriction) + ", overlap "
	        + num(geom.penetrationDepth) + " m, O.dt = " + num(scene->dt)
	        + " s. That step was not integrated: the bodies, O.iter and O.time are as at the end of the last good step, and the contact "
	          "is made anew from the materials at the next step. Usual causes: O.dt above the contact's stable step (see "
	          "yade_rolling.models.stable_dt()) or a stiffness or coefficient whose magnitude overflows.";
	RollingInputError::scheduleNonFinite(scene, RollingInputError::loopHolding(scene, this), message);
	return false;
}

void Law2_ScGeom_RollingPhys_Rolling::addEnergy(const Interaction* I, Real value, const char* name, int& index, bool reset)
{
#ifdef YADE_MPI
	// Split over yade.mpy's workers (scene->subdomain > 0), a contact whose bodies two workers own is
	// computed on both: its energy counts on the rank of its first body (on the rank of its second if
	// the first is the master's, a floor say, which only that worker computes), so that the ranks'
	// sums add up to the whole scene's, each contact once (yade_rolling.models.merged_energy).
	if (scene->subdomain > 0) {
		const auto& bodies = scene->bodies->body;
		const int   d1     = bodies[I->getId1()]->subdomain;
		if (d1 != scene->subdomain && !(d1 == 0 && bodies[I->getId2()]->subdomain == scene->subdomain)) return;
	}
#else
	(void)I;
#endif
	// EnergyTracker::add takes the name as a std::string, built at every call; it is needed only to
	// find the index, the first time
	if (index < 0) scene->energy->findId(name, index, reset);
	scene->energy->energies.add(index, value);
}

void Law2_ScGeom_RollingPhys_Rolling::addRollingDissipation(const Interaction* I, Real work)
{
	if (work != 0) addEnergy(I, work, energyKey::rollDissip, rollDissipIx, /*reset*/ false);
}

Real Law2_ScGeom_RollingPhys_Rolling::lastStepWork(const Vector3r& lastTorque, Vector3r& omegaPrev, const Vector3r& omegaNow) const
{
	// leapfrog: last step's torque acted while the spin went from omegaPrev to omegaNow
	const Real w = -lastTorque.dot(omegaPrev + omegaNow) * (0.5 * scene->dt);
	omegaPrev    = omegaNow;
	return w;
}

template <class PhysT>
void Law2_ScGeom_RollingPhys_Rolling::addPairRollingWork(const Interaction* I, PhysT& phys, const Vector3r& lastTorque, const Vector3r& omegaNow, Real alsoDissipated)
{
	addRollingDissipation(I, alsoDissipated + lastStepWork(lastTorque, optionalState(phys).omegaPrev, omegaNow));
}

template <class PhysT>
void Law2_ScGeom_RollingPhys_Rolling::releaseOnOpening(
        PhysT& phys, const ScGeom& geom, const Interaction* I, Real rollingSpringEnergy, const Vector3r& lastDissipativeTorque, const Vector3r* torque2)
{
	Real        work     = rollingSpringEnergy;
	const auto& optional = phys.optional;
	if (optional) {
		// last step's dissipative torque acted up to now: counted as at any other step
		const auto& bodies = scene->bodies->body;
		const auto& w1     = bodies[I->getId1()]->state->angVel;
		const auto& w2     = bodies[I->getId2()]->state->angVel;
		if (torque2) work += lastStepWork(lastDissipativeTorque, optional->omegaPrev, w1) + lastStepWork(*torque2, optional->omega2Prev, w2);
		else
			work += lastStepWork(lastDissipativeTorque, optional->omegaPrev, kr::tangentialPart<Real>(w1 - w2, geom.normal));
		if (phys.ktw > 0) {
			const Real t = optional->twistTorque;
			if (t != 0) addEnergy(I, t * t / (2 * phys.ktw), energyKey::twistDissip, twistDissipIx, /*reset*/ false);
		}
	}
	addRollingDissipation(I, work);
}

// The contact-family slot ---------------------------------------------------------------------------
// contact(): the normal and shear part, filling c (fn, s1, s2); false when the contact is gone.
// finish(): the rolling torque (c.moment1, and c.moment2 when not Pair) and the family's forces
// applied; false (nothing applied) for a non-finite result. rollingStiffness(): type C's k_r now.

// Linear (Law2_ScGeom_FrictPhys_CundallStrack's arithmetic, fused with the rolling torque: one
// force and one torque per particle, handed to the loop slot, which also turns the contact's vectors)
template <class Sink> struct LinearFamily {
	Sink sink; // where the forces go: SceneForces (InteractionLoop) or AccumulatedForces (FusedInteractionLoop)
	template <bool Options, class Law, class PhysT>
	ROLLING_ALWAYS_INLINE bool contact(Law& law, shared_ptr<IGeom>&, shared_ptr<IPhys>&, ScGeom& geom, PhysT& phys, Interaction* I, Law2_ScGeom_RollingPhys_Rolling::Contact& c) const
	{
		return law.template linearContact<Options>(geom, phys, I, c, sink);
	}
	template <bool Options, bool Pair, class Law, class PhysT>
	ROLLING_ALWAYS_INLINE bool finish(Law& law, const Interaction* I, PhysT& phys, const ScGeom& geom, Law2_ScGeom_RollingPhys_Rolling::Contact& c) const
	{
		return law.template finish<Options, Pair>(I, phys, geom, c, sink);
	}
	template <class PhysT> static ROLLING_ALWAYS_INLINE Real rollingStiffness(PhysT& phys) { return phys.kr; }
};

// Hertz-Mindlin. For an overlapping contact without adhesion, energy terms or Mindlin's own moment,
// the family computes Law2_ScGeom_MindlinPhys_Mindlin's normal and shear forces itself, viscous
// damping included, in its order (bit for bit with mu_r = 0, tested), and applies them with the
// rolling torque: one addForce and one addTorque per particle, instead of Mindlin's own go() and two
// more addTorque calls (docs/performance.md). The other cases (adhesion, calcEnergy, includeMoment, a
// contact apart) go to Mindlin's own go(), the one implementation of those options, and only the
// rolling torques are added after it.
void refuseOnHertz(const char* what, const char* instead)
{
	throw std::invalid_argument(std::string("the Hertz-Mindlin laws have no ") + what + ": it " + instead + ".");
}

void adoptCurrentScene(Law2_ScGeom_MindlinPhys_Mindlin* hertz)
{
	if (hertz) adoptScene(*hertz, Omega::instance().getScene().get());
}

template <class Sink> struct MindlinFamily {
	Law2_ScGeom_MindlinPhys_Mindlin* hertz;
	Sink                             sink; // where the family's own forces go (Mindlin's go() applies its own to the container)
	template <bool Options, class Law, class PhysT>
	ROLLING_ALWAYS_INLINE bool contact(Law& law, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, ScGeom& geom, PhysT& phys, Interaction* I, Law2_ScGeom_RollingPhys_Rolling::Contact& c) const
	{
		if (!hertz) {
			RollingInputError::schedule(law.scene, RollingInputError::loopHolding(law.scene, &law), law.getClassName() + ".hertz is None: give it a Law2_ScGeom_MindlinPhys_Mindlin.");
			return false;
		}
		adoptScene(*hertz, law.scene);
		const auto& bodies    = law.scene->bodies->body;
		const bool  ownForces = geom.penetrationDepth >= 0 && !hertz->includeAdhesion && !hertz->calcEnergy && !hertz->includeMoment;
		c.forceApplied        = !ownForces;
		if (!ownForces && !hertz->go(ig, ip, I)) return false;
		const Body& b1 = *bodies[I->getId1()];
		const Body& b2 = *bodies[I->getId2()];
		c.s1           = b1.state.get();
		c.s2           = b2.state.get();
		// the caps' load: the elastic Hertz force, in the arithmetic of the own-forces path (Mindlin's
		// normalForce carries its dashpot and adhesion here)
		if (!ownForces) c.fn = geom.penetrationDepth > 0 ? Vector3r((phys.kno * math::pow(geom.penetrationDepth, 1.5)) * geom.normal).norm() : Real(0);
		else if (phys.betan != 0. || phys.betas != 0. || phys.beta != 0.) // Mindlin's useDamping
			dampedHertzMindlin(law.scene, geom, phys, I, b1, b2, c);
		else
			plainHertzMindlin<false>(law.scene, geom, phys, I, b1, b2, c);
		return true;
	}
	// the damped case out of line: inlined beside the undamped one, its registers would be the
	// undamped contact's cost too (docs/performance.md)
	static __attribute__((noinline)) void dampedHertzMindlin(const Scene* scene, ScGeom& geom, MindlinPhys& phys, const Interaction* I, const Body& b1, const Body& b2, Law2_ScGeom_RollingPhys_Rolling::Contact& c)
	{
		plainHertzMindlin<true>(scene, geom, phys, I, b1, b2, c);
	}
	// Law2_ScGeom_MindlinPhys_Mindlin::go's arithmetic (YADE 2025.2.0) for an overlapping contact without adhesion,
	// energy or moment, in its order; Damped: its viscous damping (betan/betas or beta) on. c.force
	// is the force on particle 1, c.fn the magnitude of the elastic normal force (the caps' load;
	// Mindlin's normalForce keeps its viscous part)
	template <bool Damped>
	static ROLLING_ALWAYS_INLINE void plainHertzMindlin(const Scene* scene, ScGeom& geom, MindlinPhys& phys, const Interaction* I, const Body& b1, const Body& b2, Law2_ScGeom_RollingPhys_Rolling::Contact& c)
	{
		const Real dt     = scene->dt;
		const Real uN     = geom.penetrationDepth;
		const Real rootUn = math::pow(uN, 0.5); // Mindlin takes this power twice (kn, ks): the same value
		phys.normalForce  = (phys.kno * math::pow(uN, 1.5)) * geom.normal;
		phys.kn           = 3. / 2. * phys.kno * rootUn; // tangent stiffnesses, for the time stepper and type C
		phys.ks           = phys.kso * rootUn;
		Real cn = 0, cs = 0;
		if (Damped) {
			const State& s1 = *c.s1;
			const State& s2 = *c.s2;
			// the equivalent mass: the dynamic body's alone against a body that does not move
			const Real mbar = (!b1.isDynamic() && b2.isDynamic()) ? s2.mass
			                                                      : ((!b2.isDynamic() && b1.isDynamic()) ? s1.mass : (s1.mass * s2.mass / (s1.mass + s2.mass)));
			if (phys.betan != 0. || phys.betas != 0.) { // constant restitution (fractions of the critical damping)
				cn = 2. * math::sqrt(mbar * phys.kn) * phys.betan;
				cs = 2. * math::sqrt(mbar * phys.ks) * phys.betas;
			} else { // beta: restitution depending on the impact velocity
				const Real A = 2.0 * phys.beta * math::pow(phys.kno / mbar, -0.4) / 3;
				cn           = A * phys.kn;
				cs           = A * phys.kn;
			}
		}
		// Mindlin's shear displacement increment is (shearIncrement/dt)*dt, rounded as it rounds it
		const Vector3r incidentVs   = geom.shearIncrement() / dt;
		const Vector3r du           = incidentVs * dt;
		Vector3r&      shearElastic = geom.rotate(phys.shearElastic);
		shearElastic                = shearElastic - phys.ks * du;
		if (Damped) {
			c.fn = phys.normalForce.norm(); // the caps' load: elastic, before the dashpot
			// normal dashpot on the approach velocity (across a periodic boundary with the image's shift),
			// never pulling: at most cancelling the elastic force
			const Vector3r shift2     = scene->isPeriodic ? scene->cell->intrShiftPos(I->cellDist) : Vector3r::Zero();
			const Vector3r shiftVel   = scene->isPeriodic ? scene->cell->intrShiftVel(I->cellDist) : Vector3r::Zero();
			const Vector3r incidentV  = geom.getIncidentVel(c.s1, c.s2, dt, shift2, shiftVel, false);
			const Vector3r incidentVn = geom.normal.dot(incidentV) * geom.normal;
			phys.normalViscous        = cn * incidentVn;
			const Vector3r normTemp   = phys.normalForce - phys.normalViscous;
			if (normTemp.dot(geom.normal) < 0.0) {
				phys.normalForce   = Vector3r::Zero();
				phys.normalViscous = phys.normalViscous + normTemp;
			} else
				phys.normalForce -= phys.normalViscous;
		}
		Vector3r& usElastic = geom.rotate(phys.usElastic);
		usElastic -= du;
		geom.rotate(phys.usTotal) -= du; // elastic and plastic, kept as Mindlin keeps it
		phys.isSliding    = false;
		phys.shearViscous = Vector3r::Zero();
		// Mindlin's Coulomb cap is on the normal force with its dashpot
		const Real fnTotal = phys.normalForce.norm();
		if (!Damped) c.fn = fnTotal;
		const Real maxFs = fnTotal * phys.tangensOfFrictionAngle;
		if (shearElastic.squaredNorm() > maxFs * maxFs) {
			phys.isSliding   = true;
			const Real ratio = maxFs / shearElastic.norm();
			shearElastic *= ratio;
			usElastic *= ratio;
			phys.shearForce = shearElastic;
		} else if (Damped) { // the shear dashpot, below the Coulomb cap only
			phys.shearViscous = cs * incidentVs;
			phys.shearForce   = shearElastic - phys.shearViscous;
		} else
			phys.shearForce = shearElastic;
		c.force = -phys.normalForce - phys.shearForce;
	}
	template <bool Options, bool Pair, class Law, class PhysT>
	ROLLING_ALWAYS_INLINE bool finish(Law& law, const Interaction* I, PhysT& phys, const ScGeom& geom, Law2_ScGeom_RollingPhys_Rolling::Contact& c) const
	{
		Vector3r torque1 = c.moment1;
		Vector3r torque2 = Pair ? Vector3r(-c.moment1) : c.moment2;
		if (!c.forceApplied) {
			// the moments of the contact force as Mindlin takes them: about the centres from the contact
			// point, or in a periodic cell (positions not wrapped) from the radii
			if (!law.scene->isPeriodic) {
				torque1 += (geom.contactPoint - c.s1->se3.position).cross(c.force);
				torque2 -= (geom.contactPoint - c.s2->se3.position).cross(c.force);
			} else {
				torque1 += (geom.radius1 - 0.5 * geom.penetrationDepth) * geom.normal.cross(c.force);
				torque2 += (geom.radius2 - 0.5 * geom.penetrationDepth) * geom.normal.cross(c.force);
			}
		}
		// the same one test per contact as the linear family's: a non-finite force or rolling torque
		// leaves the sum non-finite
		// (Mindlin's go() applied its force itself: its normalForce and shearForce are that force)
		const Vector3r force = c.forceApplied ? Vector3r(phys.normalForce + phys.shearForce) : c.force;
		const Real     sum   = force.squaredNorm() + torque1.squaredNorm() + (Pair ? Real(0) : c.moment2.squaredNorm());
		if (nonFiniteSum(sum)) return law.nonFinite(I, phys, geom, c.fn);
		if (c.forceApplied) { // Mindlin's go() has applied the force and its moments: only the rolling torques
			law.scene->forces.addTorque(I->getId1(), torque1);
			law.scene->forces.addTorque(I->getId2(), torque2);
		} else
			sink.apply(I->getId1(), I->getId2(), c.force, Vector3r(-c.force), torque1, torque2);
		return true;
	}
	// the rule's k_r with this step's tangent stiffnesses (Law2_ScGeom_MindlinPhys_Mindlin stores
	// them in kn and ks), and the dashpot with it; 'given' keeps its constant k_r
	template <class PhysT> static ROLLING_ALWAYS_INLINE Real rollingStiffness(PhysT& phys)
	{
		if (phys.krPerKn != 0 || phys.krPerKs != 0) {
			phys.kr                 = phys.krPerKn * phys.kn + phys.krPerKs * phys.ks;
			phys.dampingCoefficient = kr::rollingDampingCoefficient<Real>(phys.rollingDamping, phys.rollingInertia, phys.kr);
		}
		return phys.kr;
	}
};

// Type A ------------------------------------------------------------------------------------------
template <class Family, class PhysT, bool Options>
ROLLING_PER_CONTACT bool Law2_ScGeom_ConstantTorquePhys_ConstantTorque::goImpl(Family family, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	auto&   geom = static_cast<ScGeom&>(*ig);
	auto&   phys = static_cast<PhysT&>(*ip);
	Contact c;
	if (!family.template contact<Options>(*this, ig, ip, geom, phys, I, c)) {
		if (Options && scene->trackEnergy) releaseOnOpening(phys, geom, I, 0, phys.rollingTorque);
		return false;
	}
	splitRelativeRotation(geom, c);
	const Vector3r M = kr::constantTorque<Real>(
	        c.rel.omegaRolling, phys.rollingFriction * phys.rollingRadius * c.fn, omegaThreshold, Options && limitToStep, phys.rollingInertia, scene->dt);
	if (Options && scene->trackEnergy) addPairRollingWork(I, phys, phys.rollingTorque, c.rel.omegaRolling);
	addTorquePair(phys, c, M);
	return family.template finish<Options, true>(*this, I, phys, geom, c);
}

template <class Sink> ROLLING_ALWAYS_INLINE bool Law2_ScGeom_ConstantTorquePhys_ConstantTorque::goWith(const Sink& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using P       = ConstantTorquePhys;
	using F       = LinearFamily<Sink>;
	const F f     = { sink };
	return (limitToStep || optionsOn(static_cast<const RollingPhys&>(*ip))) ? goImpl<F, P, true>(f, ig, ip, I) : goImpl<F, P, false>(f, ig, ip, I);
}

bool Law2_ScGeom_ConstantTorquePhys_ConstantTorque::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return goWith(SceneForces { scene->forces }, ig, ip, I); }
bool Law2_ScGeom_ConstantTorquePhys_ConstantTorque::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return goWith(sink, ig, ip, I);
}

bool Law2_ScGeom_ConstantTorquePhys_ConstantTorqueBare::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using F = LinearFamily<SceneForces>;
	return goImpl<F, ConstantTorquePhys, false>(F { SceneForces { scene->forces } }, ig, ip, I);
}
bool Law2_ScGeom_ConstantTorquePhys_ConstantTorqueBare::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using F = LinearFamily<AccumulatedForces>;
	return goImpl<F, ConstantTorquePhys, false>(F { sink }, ig, ip, I);
}

template <class Sink> bool Law2_ScGeom_ConstantTorqueMindlinPhys_ConstantTorqueMindlin::hertzGo(const Sink& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using P = ConstantTorqueMindlinPhys;
	using F = MindlinFamily<Sink>;
	const F family { hertz.get(), sink };
	return (limitToStep || scene->trackEnergy) ? goImpl<F, P, true>(family, ig, ip, I) : goImpl<F, P, false>(family, ig, ip, I);
}
bool Law2_ScGeom_ConstantTorqueMindlinPhys_ConstantTorqueMindlin::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return hertzGo(SceneForces { scene->forces }, ig, ip, I); }
bool Law2_ScGeom_ConstantTorqueMindlinPhys_ConstantTorqueMindlin::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return hertzGo(sink, ig, ip, I);
}

// Type B ------------------------------------------------------------------------------------------
void Law2_ScGeom_ViscousRollingPhys_ViscousRolling::postLoad(Law2_ScGeom_ViscousRollingPhys_ViscousRolling&)
{
	// (the base's postLoad is called before this one by YADE's callPostLoad)
	kr::RollingSpeed parsed = speedDef;
	acceptOrRestore(std::tie(rollingSpeed), std::tie(acceptedRollingSpeed), [&] { parsed = parseRollingSpeed(rollingSpeed); });
	speedDef = parsed;
}

template <class Family, class PhysT, bool Options, bool Objective>
ROLLING_PER_CONTACT bool Law2_ScGeom_ViscousRollingPhys_ViscousRolling::goImpl(Family family, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	auto&   geom = static_cast<ScGeom&>(*ig);
	auto&   phys = static_cast<PhysT&>(*ip);
	Contact c;
	if (!family.template contact<Options>(*this, ig, ip, geom, phys, I, c)) {
		if (Options && scene->trackEnergy) releaseOnOpening(phys, geom, I, 0, phys.rollingTorque);
		return false;
	}
	splitRelativeRotation(geom, c);
	Vector3r M;
	if (Objective)
		M = kr::viscousTorqueObjective<Real>(c.rel.omegaRolling, phys.viscousRollingFriction, phys.rollingRadius, c.fn, omegaThreshold);
	else {
		const Real speed = kr::rollingSpeed<Real>(
		        speedDef, c.rel.omegaRolling, phys.rollingRadius, c.s1->angVel, phys.radius1, c.s2->angVel, phys.radius2, geom.normal);
		M = kr::viscousTorque<Real>(c.rel.omegaRolling, phys.viscousRollingFriction, phys.rollingRadius, c.fn, speed, omegaThreshold);
	}
	if (Options && scene->trackEnergy) addPairRollingWork(I, phys, phys.rollingTorque, c.rel.omegaRolling);
	addTorquePair(phys, c, M);
	return family.template finish<Options, true>(*this, I, phys, geom, c);
}

template <class Sink> ROLLING_ALWAYS_INLINE bool Law2_ScGeom_ViscousRollingPhys_ViscousRolling::goWith(const Sink& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using P              = ViscousRollingPhys;
	using F              = LinearFamily<Sink>;
	const F    f         = { sink };
	const bool objective = speedDef == kr::RollingSpeed::Objective;
	if (optionsOn(static_cast<const RollingPhys&>(*ip))) return objective ? goImpl<F, P, true, true>(f, ig, ip, I) : goImpl<F, P, true, false>(f, ig, ip, I);
	return objective ? goImpl<F, P, false, true>(f, ig, ip, I) : goImpl<F, P, false, false>(f, ig, ip, I);
}

bool Law2_ScGeom_ViscousRollingPhys_ViscousRolling::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return goWith(SceneForces { scene->forces }, ig, ip, I); }
bool Law2_ScGeom_ViscousRollingPhys_ViscousRolling::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return goWith(sink, ig, ip, I);
}

template <class Sink> bool Law2_ScGeom_ViscousRollingMindlinPhys_ViscousRollingMindlin::hertzGo(const Sink& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using P              = ViscousRollingMindlinPhys;
	using F              = MindlinFamily<Sink>;
	const F    f         = { hertz.get(), sink };
	const bool objective = speedDef == kr::RollingSpeed::Objective;
	if (scene->trackEnergy) return objective ? goImpl<F, P, true, true>(f, ig, ip, I) : goImpl<F, P, true, false>(f, ig, ip, I);
	return objective ? goImpl<F, P, false, true>(f, ig, ip, I) : goImpl<F, P, false, false>(f, ig, ip, I);
}
bool Law2_ScGeom_ViscousRollingMindlinPhys_ViscousRollingMindlin::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return hertzGo(SceneForces { scene->forces }, ig, ip, I); }
bool Law2_ScGeom_ViscousRollingMindlinPhys_ViscousRollingMindlin::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return hertzGo(sink, ig, ip, I);
}

// Type C ------------------------------------------------------------------------------------------
template <class Family, class PhysT, bool Options, bool Dashpot>
ROLLING_PER_CONTACT bool Law2_ScGeom_EpsdPhys_Epsd::goImpl(Family family, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	auto&      geom   = static_cast<ScGeom&>(*ig);
	auto&      phys   = static_cast<PhysT&>(*ip);
	const bool energy = Options && scene->trackEnergy;
	Vector3r   lastDamping; // last step's dashpot torque: what was applied minus its spring part (energy only)
	if (energy) lastDamping = phys.rollingTorque - phys.springTorque;
	Contact c;
	if (!family.template contact<Options>(*this, ig, ip, geom, phys, I, c)) {
		// the spring's energy is released, and the dashpot's last torque did its work
		if (energy) releaseOnOpening(phys, geom, I, kr::springEnergy<Real>(phys.springTorque, phys.kr), lastDamping);
		return false;
	}
	// M^k carried with the contact: onto this step's tangent plane, turned by the pair's mean spin about n
	kr::carryWithContact<Real>(phys.springTorque, geom.normal, (Real(0.5) * scene->dt) * geom.normal.dot(c.s1->angVel + c.s2->angVel));
	splitRelativeRotation(geom, c);
	const Real cap  = phys.rollingFriction * phys.rollingRadius * c.fn;
	const Real kr_  = Family::rollingStiffness(phys);
	const auto step = kr::epsdUpdate<Real, Dashpot>(phys.springTorque, c.rel.omegaRolling, kr_, cap, phys.dampingCoefficient, phys.plasticDamping, scene->dt);
	phys.fullyMobilised = step.fullyMobilised;
	if (energy) {
		addPairRollingWork(I, phys, lastDamping, c.rel.omegaRolling, step.plasticWork);
		addEnergy(I, kr::springEnergy<Real>(phys.springTorque, phys.kr), energyKey::rollElastic, rollElasticIx, /*reset*/ true);
	}
	if (Dashpot) addTorquePair(phys, c, phys.springTorque - step.dashpot * c.rel.omegaRolling);
	else
		addTorquePair(phys, c, phys.springTorque);
	return family.template finish<Options, true>(*this, I, phys, geom, c);
}

template <class Sink> ROLLING_ALWAYS_INLINE bool Law2_ScGeom_EpsdPhys_Epsd::goWith(const Sink& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using P           = EpsdPhys;
	using F           = LinearFamily<Sink>;
	const F     f     = { sink };
	const auto& phys  = static_cast<const P&>(*ip);
	if (optionsOn(phys)) return goImpl<F, P, true, true>(f, ig, ip, I); // the dashpot tested per contact inside
	return notPlusZero(phys.dampingCoefficient) ? goImpl<F, P, false, true>(f, ig, ip, I) : goImpl<F, P, false, false>(f, ig, ip, I);
}

bool Law2_ScGeom_EpsdPhys_Epsd::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return goWith(SceneForces { scene->forces }, ig, ip, I); }
bool Law2_ScGeom_EpsdPhys_Epsd::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return goWith(sink, ig, ip, I);
}

bool Law2_ScGeom_EpsdPhys_EpsdBare::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using F = LinearFamily<SceneForces>;
	return goImpl<F, EpsdPhys, false, false>(F { SceneForces { scene->forces } }, ig, ip, I);
}
bool Law2_ScGeom_EpsdPhys_EpsdBare::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using F = LinearFamily<AccumulatedForces>;
	return goImpl<F, EpsdPhys, false, false>(F { sink }, ig, ip, I);
}

template <class Sink> bool Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin::hertzGo(const Sink& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using P   = EpsdMindlinPhys;
	using F   = MindlinFamily<Sink>;
	const F f = { hertz.get(), sink };
	// (the dashpot coefficient changes with k_r at every step: tested inside)
	return scene->trackEnergy ? goImpl<F, P, true, true>(f, ig, ip, I) : goImpl<F, P, false, true>(f, ig, ip, I);
}
bool Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return hertzGo(SceneForces { scene->forces }, ig, ip, I); }
bool Law2_ScGeom_EpsdMindlinPhys_EpsdMindlin::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return hertzGo(sink, ig, ip, I);
}

// Type D ------------------------------------------------------------------------------------------
template <class Family, class PhysT, bool Options>
ROLLING_PER_CONTACT bool Law2_ScGeom_ParticleTorquePhys_ParticleTorque::goImpl(Family family, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	auto&   geom = static_cast<ScGeom&>(*ig);
	auto&   phys = static_cast<PhysT&>(*ip);
	Contact c;
	if (!family.template contact<Options>(*this, ig, ip, geom, phys, I, c)) {
		if (Options && scene->trackEnergy) releaseOnOpening(phys, geom, I, 0, phys.rollingTorque, &phys.torque2);
		return false;
	}
	// no relative rolling here: each sphere's own spin; the relative twist only if twisting is on
	if (Options) c.rel.twistRate = phys.ktw > 0 ? (c.s1->angVel - c.s2->angVel).dot(geom.normal) : 0;
	// each sphere's torque from its own angular velocity and its own radius; no reaction. A wall or
	// facet has radius 0, hence a zero cap and a zero torque: no test needed.
	const auto M = kr::particleTorques<Real>(c.s1->angVel, c.s2->angVel, geom.normal, phys.rollingFriction, c.fn, phys.radius1, phys.radius2, omegaThreshold);
	if (Options && scene->trackEnergy) {
		auto& state = optionalState(phys);
		addRollingDissipation(I, lastStepWork(phys.rollingTorque, state.omegaPrev, c.s1->angVel) + lastStepWork(phys.torque2, state.omega2Prev, c.s2->angVel));
	}
	phys.rollingTorque = M.onParticle1;
	phys.torque2       = M.onParticle2;
	c.moment1          = M.onParticle1;
	c.moment2          = M.onParticle2;
	return family.template finish<Options, false>(*this, I, phys, geom, c);
}

template <class Sink> ROLLING_ALWAYS_INLINE bool Law2_ScGeom_ParticleTorquePhys_ParticleTorque::goWith(const Sink& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using P   = ParticleTorquePhys;
	using F   = LinearFamily<Sink>;
	const F f = { sink };
	return optionsOn(static_cast<const RollingPhys&>(*ip)) ? goImpl<F, P, true>(f, ig, ip, I) : goImpl<F, P, false>(f, ig, ip, I);
}

bool Law2_ScGeom_ParticleTorquePhys_ParticleTorque::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return goWith(SceneForces { scene->forces }, ig, ip, I); }
bool Law2_ScGeom_ParticleTorquePhys_ParticleTorque::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return goWith(sink, ig, ip, I);
}

template <class Sink> bool Law2_ScGeom_ParticleTorqueMindlinPhys_ParticleTorqueMindlin::hertzGo(const Sink& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	using P   = ParticleTorqueMindlinPhys;
	using F   = MindlinFamily<Sink>;
	const F f = { hertz.get(), sink };
	return scene->trackEnergy ? goImpl<F, P, true>(f, ig, ip, I) : goImpl<F, P, false>(f, ig, ip, I);
}
bool Law2_ScGeom_ParticleTorqueMindlinPhys_ParticleTorqueMindlin::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) { return hertzGo(SceneForces { scene->forces }, ig, ip, I); }
bool Law2_ScGeom_ParticleTorqueMindlinPhys_ParticleTorqueMindlin::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return hertzGo(sink, ig, ip, I);
}

} // namespace yade
