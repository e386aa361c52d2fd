// Where FusedInteractionLoop's contacts live in memory (FusedInteractionLoop.hpp): the contact arrays
// (contactArrays: the rows taken from the contacts' objects and checked against them, the bodies
// gathered, the objects written when something may read them, and the Python hooks that make them be
// written) and compactContacts (the objects copied into new memory in the loop's order). The row step
// itself (arrayStep) is in FusedInteractionLoop.cpp, inlined into the loop's pass.
#include "FusedInteractionLoop.hpp"
#include "RollingCommon.hpp"
#include "RollingInputError.hpp"
#include "RollingLawEpsd.hpp"

#include <core/Cell.hpp>
#include <core/Omega.hpp>
#include <core/Scene.hpp>
#include <core/State.hpp>
#include <pkg/common/ForceResetter.hpp>
#include <pkg/common/InsertionSortCollider.hpp>
#include <pkg/common/PyRunner.hpp>
#include <pkg/common/Sphere.hpp>
#include <pkg/dem/Ig2_Sphere_Sphere_ScGeom.hpp>
#include <pkg/dem/NewtonIntegrator.hpp>
#include <pkg/dem/ScGeom.hpp>

#include <algorithm>
#include <chrono>
#include <random>
#include <mutex>
#include <set>
#include <thread>
#include <typeinfo>

namespace yade {

namespace {
	// a copy of x in new memory if its dynamic type is one of Ts (exactly), else null. Made by
	// assignment, not copy construction: ScGeom's radius1/radius2 are references to its own members,
	// which its defaulted copy constructor would leave pointing into the original
	template <class Base> shared_ptr<Base> copyOf(const Base&) { return nullptr; }
	template <class Base, class T, class... Ts> shared_ptr<Base> copyOf(const Base& x)
	{
		if (typeid(x) != typeid(T)) return copyOf<Base, Ts...>(x);
		shared_ptr<T> copy(new T);
		*copy = static_cast<const T&>(x);
		return copy;
	}
}

long FusedInteractionLoop::compactContacts(long shuffleSeed)
{
	if (Omega::instance().isRunning()) throw std::runtime_error("FusedInteractionLoop.compactContacts: the scene is running; call it between steps (after O.pause() or O.wait()).");
	writeRowsOfEveryLoop(); // (the copies are made of the objects)
	const shared_ptr<Scene>& current = Omega::instance().getScene();
	struct Copy {
		Interaction*      I;
		shared_ptr<IGeom> geom;
		shared_ptr<IPhys> phys;
	};
	std::vector<Interaction*> order;
	for (const auto& I : *current->interactions)
		if (I->isReal()) order.push_back(I.get());
	if (shuffleSeed >= 0) {
		std::mt19937 random(static_cast<std::mt19937::result_type>(shuffleSeed));
		std::shuffle(order.begin(), order.end(), random);
	}
	std::vector<Copy> copies;
	copies.reserve(order.size());
	// every copy made before any is swapped in: the old objects stay alive meanwhile, so the copies
	// take new memory in this order instead of the holes the old ones would leave
	for (Interaction* I : order) {
		auto geom = copyOf<IGeom, ScGeom, ScGeom6D>(*I->geom);
		auto phys = copyOf<IPhys, FrictPhys, MindlinPhys, ConstantTorquePhys, ViscousRollingPhys, EpsdPhys, ParticleTorquePhys, ConstantTorqueMindlinPhys,
		                   ViscousRollingMindlinPhys, EpsdMindlinPhys, ParticleTorqueMindlinPhys>(*I->phys);
		if (geom && phys) copies.push_back({ I, std::move(geom), std::move(phys) });
	}
	for (auto& c : copies) {
		c.I->geom = std::move(c.geom);
		c.I->phys = std::move(c.phys);
	}
	return long(copies.size());
}


const LawFunctor* FusedInteractionLoop::arrayLaw(const Fast& fast) const
{
	// what the law's go() would decide for every contact at once (no option on: the copy compiled
	// without them, goImpl<Options = false>); per contact only the phys's own options remain (takeRow)
	if (!contactArrays || scene->trackEnergy || !fast.sphereSphere || !fast.sphereSphere->avoidGranularRatcheting) return nullptr;
#ifdef YADE_MPI
	if (scene->subD && scene->subD->getClassName() == "Subdomain") return nullptr; // (yade.mpy: the subdomains' tests stay in the fallback path)
#endif
	for (const auto& l : fast.laws)
		if (typeid(*l.law) == typeid(Law2_ScGeom_EpsdPhys_Epsd) && l.turns && !l.law->neverErase && l.law->sphericalBodies && !l.law->traceEnergy) return l.functor;
	return nullptr;
}

void FusedInteractionLoop::gatherBodies()
{
	const auto& bodies = scene->bodies->body;
	bodyRows.resize(bodies.size());
	for (size_t id = 0; id < bodies.size(); id++) {
		const Body* b  = bodies[id].get();
		BodyRow&    r  = bodyRows[id];
		// (exactly a Sphere: a typeid test, not a dynamic_cast, for every body at every step)
		const Shape* shape = b && b->state && !b->isClump() ? b->shape.get() : nullptr;
		r.sphere           = shape && typeid(*shape) == typeid(Sphere);
		if (!r.sphere) continue;
		const auto* sp = static_cast<const Sphere*>(shape);
		r.pos    = b->state->se3.position;
		r.vel    = b->state->vel;
		r.angVel = b->state->angVel;
		r.radius = sp->radius;
	}
}

__attribute__((noinline)) void FusedInteractionLoop::dropRow(long i)
{
	rows[i].potential = false;
	rows[i].behind    = false;
	rowIntr[i].reset();
	RowObjects& obj = rowObjects[i];
	obj.geomOwner.reset();
	obj.physOwner.reset();
}

void FusedInteractionLoop::keepPotential(long i, const shared_ptr<Interaction>& Ip)
{
	ArrayRow& row = rows[i];
	rowIntr[i]    = Ip;
	row.potential = true;
	row.behind    = false;
	row.id1       = Ip->getId1();
	row.id2       = Ip->getId2();
	row.cellDist  = Ip->cellDist;
}

void FusedInteractionLoop::takeRow(long i, const shared_ptr<Interaction>& Ip, const Fast& fast)
{
	ArrayRow&          row = rows[i];
	RowObjects&        obj = rowObjects[i];
	const Interaction* I   = Ip.get();
	dropRow(i);
	if (!fast.arrayLaw || !I->isReal() || I->functorCache.constLaw.get() != fast.arrayLaw || I->functorCache.geom.get() != fast.sphereSphere) return;
	if (typeid(*I->geom) != typeid(ScGeom) || typeid(*I->phys) != typeid(EpsdPhys)) return;
	const Body::id_t id1 = I->getId1(), id2 = I->getId2();
	if (size_t(std::max(id1, id2)) >= bodyRows.size() || !bodyRows[id1].sphere || !bodyRows[id2].sphere) return;
	obj.geom = static_cast<ScGeom*>(I->geom.get());
	obj.phys = static_cast<EpsdPhys*>(I->phys.get());
	if (!loadRow(i)) return;
	rowIntr[i]     = Ip;
	obj.geomOwner  = I->geom;
	obj.physOwner  = I->phys;
	obj.law        = fast.arrayLaw;
	obj.madeReal   = I->iterMadeReal;
	row.id1        = id1;
	row.id2        = id2;
	row.cellDist   = I->cellDist;
	row.behind     = false;
}

bool FusedInteractionLoop::loadRow(long i)
{
	ArrayRow&       row  = rows[i];
	const ScGeom&   geom = *rowObjects[i].geom;
	const EpsdPhys& phys = *rowObjects[i].phys;
	if (phys.ktw > 0) return false; // (twisting: through the law)
	// the law's choice of copy: with an option on (optionsOn: here the normal dashpot), the one with the rolling dashpot
	row.options          = Law2_ScGeom_RollingPhys_Rolling::notPlusZero(phys.normalDampingCoefficient, phys.ktw);
	row.dashpot          = row.options || Law2_ScGeom_RollingPhys_Rolling::notPlusZero(phys.dampingCoefficient);
	row.normalDamping    = phys.normalDampingCoefficient;
	row.fullyMobilised   = phys.fullyMobilised;
	row.normal           = geom.normal;
	row.shearForce       = phys.shearForce;
	row.springTorque     = phys.springTorque;
	row.kn               = phys.kn;
	row.ks               = phys.ks;
	row.tanPhiSquared    = math::pow(phys.tangensOfFrictionAngle, 2);
	row.capPerForce      = phys.rollingFriction * phys.rollingRadius; // (the law's cap is (mu_r R_r) f_n: the same product first)
	row.kr               = phys.kr;
	row.Cr               = phys.dampingCoefficient;
	row.f                = phys.plasticDamping;
	return true;
}

const Cell* FusedInteractionLoop::rowsCell() const { return scene && scene->isPeriodic ? lastCell.get() : nullptr; }

void FusedInteractionLoop::reconcileRows(long size)
{
	// (an erasure moves the container's last interaction into the hole, and the collider appends: a
	// moved contact's row is elsewhere, and written before the pass reads its objects)
	const InteractionContainer& intrs = *scene->interactions;
	for (size_t i = 0; i < rowIntr.size(); i++) {
		if (!rowIntr[i] || (long(i) < size && intrs[i] == rowIntr[i])) continue;
		writeBack(i, bodyRows, rowsDt, rowsCell()); // (before this step's gather: the bodies of the row's last step)
		dropRow(i);
	}
	rows.resize(size);
	rowObjects.resize(size);
	rowIntr.resize(size);
}

void FusedInteractionLoop::writeRows()
{
	rowsRetake = true; // (whoever reads them may write them too)
	if (!rowsBehind) return;
	for (size_t i = 0; i < rows.size(); i++)
		if (rows[i].behind) writeBack(i, bodyRows, rowsDt, rowsCell());
	rowsBehind = false;
}

bool FusedInteractionLoop::readerMayRun() const
{
	const auto& engines = scene->engines;
	const auto  me      = std::find_if(engines.begin(), engines.end(), [this](const shared_ptr<Engine>& e) { return e.get() == this; });
	for (auto e = engines.begin(); e != engines.end(); ++e) {
		if (e == me || (*e)->dead) continue;
		const Engine& x = **e;
		if (typeid(x) == typeid(ForceResetter) || typeid(x) == typeid(InsertionSortCollider) || typeid(x) == typeid(NewtonIntegrator)
		    || typeid(x) == typeid(RollingInputError))
			continue;
		if (typeid(x) != typeid(PyRunner)) return true;
		// PeriodicEngine::isActivated's test (YADE 2025.2.0) for the PyRunner's next call: later in this step,
		// or (before the loop) in the next one; a wall-clock period or a first call may always fire
		const auto& p       = static_cast<const PyRunner&>(x);
		const bool  later   = e > me;
		const long  iterNow = later ? scene->iter : scene->iter + 1;
		const Real  virtNow = later ? scene->time : scene->time + scene->dt;
		if (p.realPeriod > 0 || p.nDone == 0 || iterNow < p.iterLast) return true;
		if ((p.nDo < 0 || p.nDone < p.nDo)
		    && ((p.virtPeriod > 0 && virtNow - p.virtLast >= p.virtPeriod) || (p.iterPeriod > 0 && iterNow - p.iterLast >= p.iterPeriod)))
			return true;
	}
	return false;
}

namespace {
	// the loops whose rows are ahead of their objects, for Python's reads
	// (never destroyed: a loop may be destroyed with its scene after this file's statics, at exit)
	std::mutex&                      behindMutex = *new std::mutex;
	std::set<FusedInteractionLoop*>& behindLoops = *new std::set<FusedInteractionLoop*>;
	std::atomic<bool>               anyBehind { false };
	std::atomic<bool>               hookInstalled { false };
}

FusedInteractionLoop::~FusedInteractionLoop()
{
	const std::lock_guard<std::mutex> lock(behindMutex);
	behindLoops.erase(this);
	anyBehind = !behindLoops.empty();
}

void FusedInteractionLoop::writeRowsOfEveryLoop()
{
	const std::lock_guard<std::mutex> lock(behindMutex);
	for (auto it = behindLoops.begin(); it != behindLoops.end();) {
		FusedInteractionLoop* loop = *it;
		if (!loop->scene || __atomic_load_n(&loop->scene->subStep, __ATOMIC_ACQUIRE) < 0) loop->writeRows();
		it = loop->rowsBehind ? std::next(it) : behindLoops.erase(it);
	}
	anyBehind = !behindLoops.empty();
}

void FusedInteractionLoop::writeRowsAfterTheStep()
{
	if (!anyBehind || Omega::instance().isRunning()) return;
	// paused while a step ran: that step is let end first (Python's lock released meanwhile; the
	// step's own thread never waits here, its loop having written its rows before any Python runs)
	const Scene* scene  = Omega::instance().getScene().get();
	bool         behind = false;
	{
		const std::lock_guard<std::mutex> lock(behindMutex);
		for (const auto* loop : behindLoops)
			behind = behind || loop->scene == scene;
	}
	Py_BEGIN_ALLOW_THREADS;
	for (int k = 0; k < 100000 && behind && scene && __atomic_load_n(&scene->subStep, __ATOMIC_ACQUIRE) >= 0; k++)
		std::this_thread::sleep_for(std::chrono::microseconds(100));
	Py_END_ALLOW_THREADS;
	writeRowsOfEveryLoop();
}

boost::python::object FusedInteractionLoop::pyReadHook(boost::python::object self, boost::python::object name)
{
	writeRowsAfterTheStep();
	PyObject* value = PyObject_GenericGetAttr(self.ptr(), name.ptr());
	if (!value) boost::python::throw_error_already_set();
	return boost::python::object(boost::python::handle<>(value));
}

void FusedInteractionLoop::pyPause(boost::python::object)
{
	// pyOmega::pause (YADE 2025.2.0), then, if the step under way will leave rows behind, that step let
	// end and the objects written: what Python calls next (a C++ utility that reads or writes
	// contacts) finds them current
	Py_BEGIN_ALLOW_THREADS;
	Omega::instance().pause();
	Py_END_ALLOW_THREADS;
	writeRowsAfterTheStep();
}

void FusedInteractionLoop::installPythonReadHook()
{
	// Interaction's attributes (geom, phys) and EpsdPhys's read from Python go through the hook, and
	// O.pause() writes the rows once the step ends (once per process)
	if (hookInstalled || !Py_IsInitialized() || !PyGILState_Check()) return;
	namespace py       = boost::python;
	py::object wrapper = py::import("yade.wrapper");
	const py::object hook = py::make_function(&FusedInteractionLoop::pyReadHook);
	for (const char* cls : { "Interaction", "EpsdPhys" })
		if (PyObject_HasAttrString(wrapper.ptr(), cls)) py::setattr(wrapper.attr(cls), "__getattribute__", hook);
	py::setattr(wrapper.attr("Omega"), "pause", py::make_function(&FusedInteractionLoop::pyPause));
	hookInstalled = true;
}

void FusedInteractionLoop::postLoad(FusedInteractionLoop&)
{
	if (contactArrays) installPythonReadHook();
}

void FusedInteractionLoop::preSave(FusedInteractionLoop&)
{
	// (O.engines is saved before O.interactions)
	writeRows();
}

__attribute__((noinline)) bool FusedInteractionLoop::refreshRow(long i, const Interaction& I, const Fast& fast)
{
	const RowObjects& obj = rowObjects[i];
	return I.iterMadeReal == obj.madeReal && I.geom.get() == obj.geom && I.phys.get() == obj.phys && obj.law == fast.arrayLaw && I.functorCache.constLaw.get() == obj.law
	        && I.functorCache.geom.get() == fast.sphereSphere && I.cellDist == rows[i].cellDist && loadRow(i);
}

void FusedInteractionLoop::leaveRowsBehind()
{
	const std::lock_guard<std::mutex> lock(behindMutex);
	behindLoops.insert(this);
	anyBehind = true;
}

} // namespace yade
