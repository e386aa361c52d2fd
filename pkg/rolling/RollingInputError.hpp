// RollingInputError: how a mistake found inside a loop's OpenMP region reaches Python (as an
// exception at the end of the loop's step, before anything acts on its forces).
#pragma once

#include <core/Callbacks.hpp>
#include <core/Dispatching.hpp>
#include <core/GlobalEngine.hpp>

#include <string>

namespace yade {

class InteractionLoop;

// clang-format off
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
	long               moreContacts = 0; // non-finite contacts of the same step beyond the one named
	bool               nonFinite    = false;
	std::string        refusal;              // lastEngineRefusal, raised after the error if there is one
	// callbacks to add to an InteractionLoop (which cannot change while it runs): done first, then
	// the error raised if there is one
	std::vector<std::pair<InteractionLoop*, shared_ptr<IntrCallback>>> installs;
	shared_ptr<Engine>                                                 heldLoop; // the loop of installs made at the next step
	// the raiser of this step for `loop` (null: the first InteractionLoop), made if there is none;
	// call inside the critical section
	static RollingInputError& pending(Scene* scene, const Engine* loop);
	// the installs, then the error if there is one
	void deliver(bool prologueRan);

public:
	// Called from inside the loop (any thread): schedule the error once for this step (the first one is named).
	static void schedule(Scene* scene, const Engine* loop, const std::string& message);
	// The same for a contact whose force or torque is not finite (the others of the step are counted).
	static void scheduleNonFinite(Scene* scene, const Engine* loop, const std::string& message);
	// Add cb to loop's callbacks once the loop has run (no error raised for it).
	static void scheduleInstall(Scene* scene, InteractionLoop* loop, const shared_ptr<IntrCallback>& cb);
	// Undo what this step has done to the scene's state before its engines (the periodic cell's
	// update, when prologueRan), so that an exception leaves the scene at the end of the last good
	// step; then raise.
	[[noreturn]] static void abandonStep(Scene* scene, const std::string& message, bool prologueRan = true);
	// What a plain InteractionLoop with no engine after it left for the current scene's next step,
	// delivered before that step begins (called by RollingMat::stateTypeOk, see pending()).
	static void beforeStep();
	// The rule for a plain InteractionLoop holding yade-rolling functors with no engine after it: an
	// error of its step could be raised only after the step has returned, so the order is refused
	// (by Ip2_RollingMat_RollingMat_RollingPhys.checkEngines before a run, at the step after its first
	// contact during one). The message, naming the functors.
	static std::string lastEngineRefusal(const std::string& functors);
	// the InteractionLoop (or FusedInteractionLoop) whose dispatchers hold functor, null if none
	static InteractionLoop* loopHolding(const Scene* scene, const Functor* functor);
	void                    action() override;
	YADE_CLASS_BASE_DOC_ATTRS(RollingInputError,GlobalEngine,"Raises an input error found by a yade-rolling functor inside :yref:`InteractionLoop` (for instance a rolling law given a contact geometry it cannot use, or a contact whose force came out infinite or NaN) as a Python ``ValueError`` from the ``O.step()`` that met it (``RuntimeError`` with the same message from ``O.run(..., wait=True)``/``O.wait()``, which is how YADE reports errors of a running simulation). Never needed in a script, and not seen in ``O.engines`` between steps while an engine follows the loop: the functor puts it in the place of the engine that follows the loop for the rest of the step; when the step reaches that place it puts the engine back and raises, so that no engine after the loop (:yref:`NewtonIntegrator`) runs in that step and ``O.iter``, ``O.time``, the bodies and a periodic cell stay as at the end of the last good step. A functor called from Python between steps (the Ip2 by ``utils.createInteraction``) raises at once instead. A :yref:`FusedInteractionLoop` raises its functors' errors itself at the end of its own step, and never puts this engine in ``O.engines``. (YADE's :yref:`InteractionLoop` with no engine after it: nothing runs after the loop in its step, so the error is raised at the start of the next step, before anything of it runs, by YADE's check of the bodies before a step, and nothing is added to ``O.engines`` for it. That order is refused, at the step after the loop's first contact, with the same message as ``Ip2_RollingMat_RollingMat_RollingPhys.checkEngines``.)",
		((string,message,"",(Attr::readonly|Attr::noSave),"The error to raise."))
	);
};
REGISTER_SERIALIZABLE(RollingInputError);

// clang-format on

} // namespace yade
