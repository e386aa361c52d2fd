// RollingInputError: an input error met inside a step raised from the step (RollingInputError.hpp).
#include "RollingCommon.hpp"
#include "FusedInteractionLoop.hpp"
#include "RollingInputError.hpp"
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

YADE_PLUGIN((RollingInputError));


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

// a scene's raiser for its next step, and the scene (which may be gone by then)
static std::vector<std::pair<boost::weak_ptr<Scene>, shared_ptr<RollingInputError>>> waitingForNextStep;

// (Omega steps only its current scene)
static boost::weak_ptr<Scene> sceneOwner(const Scene* scene)
{
	const shared_ptr<Scene>& current = Omega::instance().getScene();
	return current.get() == scene ? current : shared_ptr<Scene>();
}

RollingInputError& RollingInputError::pending(Scene* scene, const Engine* loop)
{
	if (!loop)
		for (const auto& e : scene->engines)
			if (dynamic_cast<const InteractionLoop*>(e.get())) {
				loop = e.get();
				break;
			}
	// a FusedInteractionLoop delivers its own at the end of its step
	if (auto* fused = dynamic_cast<FusedInteractionLoop*>(const_cast<Engine*>(loop))) {
		if (!fused->ownPending) fused->ownPending = shared_ptr<RollingInputError>(new RollingInputError);
		return *fused->ownPending;
	}
	auto& engines = scene->engines;
	size_t at     = engines.size();
	for (size_t i = 0; i < engines.size() && at == engines.size(); i++)
		if (engines[i].get() == loop) at = i + 1;
	// already there: this step has an error (or an install) for this loop
	if (at < engines.size())
		if (auto* r = dynamic_cast<RollingInputError*>(engines[at].get())) return *r;
	if (at < engines.size()) {
		// the loop is running: its own element of the vector is not touched, and the vector is not
		// resized, so Scene::moveToNextTimeStep's iteration over it meets the raiser at the next place
		auto raiser       = shared_ptr<RollingInputError>(new RollingInputError);
		raiser->slot      = at;
		raiser->displaced = engines[at];
		engines[at]       = raiser;
		return *raiser;
	}
	// Nothing after the loop in this step. An engine put in the next step's list would be seen by
	// O.engines and kept by O.save between steps, and it would replace an O.engines set in between. The
	// raiser waits here instead, for the scene, until YADE's check before the next step asks the bodies'
	// materials (Scene::moveToNextTimeStep calls Scene::checkStateTypes when
	// runInternalConsistencyChecks is set, YADE 2025.2.0): RollingMat::stateTypeOk calls beforeStep().
	for (auto& [owner, raiser] : waitingForNextStep)
		if (owner.lock().get() == scene) return *raiser;
	auto raiser = shared_ptr<RollingInputError>(new RollingInputError);
	for (const auto& e : engines)
		if (e.get() == loop) raiser->heldLoop = e; // (a loop the user replaces in between still takes its installs)
	if (const auto* plain = dynamic_cast<const InteractionLoop*>(loop)) {
		std::string names;
		for (const auto& f : plain->physDispatcher->functors)
			names += (names.empty() ? "" : ", ") + f->getClassName();
		for (const auto& f : plain->lawDispatcher->functors)
			names += (names.empty() ? "" : ", ") + f->getClassName();
		raiser->refusal = lastEngineRefusal(names);
	}
	waitingForNextStep.emplace_back(sceneOwner(scene), raiser);
	scene->runInternalConsistencyChecks = true;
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

void RollingInputError::abandonStep(Scene* scene, const std::string& message, bool prologueRan)
{
	if (prologueRan && scene->isPeriodic) {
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

std::string RollingInputError::lastEngineRefusal(const std::string& functors)
{
	return "InteractionLoop: the loop with the yade-rolling functors (" + functors
	        + ") is the last engine; put NewtonIntegrator (or any engine) after it, or use FusedInteractionLoop, which raises its errors itself.";
}

void RollingInputError::beforeStep()
{
	const Scene*                  scene = Omega::instance().getScene().get();
	shared_ptr<RollingInputError> raiser;
#pragma omp critical(yade_rolling_input_error)
	for (size_t i = 0; i < waitingForNextStep.size();) {
		const shared_ptr<Scene> owner = waitingForNextStep[i].first.lock();
		if (owner && owner.get() != scene) {
			i++;
			continue;
		}
		if (owner) raiser = waitingForNextStep[i].second;
		waitingForNextStep.erase(waitingForNextStep.begin() + i); // delivered, or its scene is gone
	}
	if (!raiser) return;
	raiser->scene = const_cast<Scene*>(scene);
	raiser->deliver(false); // (the next step's prologue has not run)
}

void RollingInputError::action()
{
	// out of the engines first (kept alive until this returns)
	shared_ptr<Engine> self;
	if (slot < scene->engines.size() && scene->engines[slot].get() == this) {
		self                 = scene->engines[slot];
		scene->engines[slot] = displaced;
	}
	deliver(true);
	// only an install: the step goes on with the engine whose place this was
	if (displaced && !displaced->dead && displaced->isActivated()) {
		displaced->scene = scene;
		displaced->action();
	}
}

void RollingInputError::deliver(bool prologueRan)
{
	for (auto& [loop, cb] : installs) {
		bool present = false;
		for (const auto& c : loop->callbacks)
			present = present || c == cb;
		if (!present) loop->callbacks.push_back(cb);
	}
	installs.clear();
	std::string text = message;
	if (moreContacts > 0) text += " (" + std::to_string(moreContacts) + " more contact(s) of the same step were non-finite too.)";
	// (an engine put after the loop in between answers the refusal)
	if (!refusal.empty() && !scene->engines.empty() && scene->engines.back() == heldLoop) text = text.empty() ? refusal : text + " Also: " + refusal;
	if (text.empty()) return;
	abandonStep(scene, text, prologueRan);
}

} // namespace yade
