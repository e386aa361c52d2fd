// An opt-in replacement for YADE's InteractionLoop in scenes that use the yade-rolling laws: the same
// dispatchers, functors, callbacks and interactions, one pass per contact, but with the common cases
// taken without YADE's per-contact machinery (docs/performance.md, "Fused contact loop").
#pragma once

#include <core/InteractionLoop.hpp>

#include "RollingResistance.hpp"

#include <algorithm>
#include <utility>
#include <vector>

namespace yade {

class Ig2_Sphere_Sphere_ScGeom;
class Ig2_Wall_Sphere_ScGeom;
class ScGeom;

// clang-format off
class FusedInteractionLoop : public InteractionLoop {
	// this step's per-thread sums of the forces and torques of the yade-rolling laws, by body id
	// (zero between steps): added to the scene's ForceContainer once per body after the loop
	std::vector<std::vector<Vector3r>> threadForce, threadTorque;
	bool                               sumsPending = false; // between the loop's start and the flush
	std::vector<IntrCallback::FuncPtr> callbackPtrs; // this step's functions of the callbacks (null: inactive)
	// this step's functors of the fast paths, found once per step in the dispatchers
	struct Fast {
		const Ig2_Sphere_Sphere_ScGeom*                                  sphereSphere = nullptr; // exactly that class (not ScGeom6D's)
		const Ig2_Wall_Sphere_ScGeom*                                    wallSphere   = nullptr; // exactly that class
		struct RollingLaw {
			const LawFunctor*                functor;
			Law2_ScGeom_RollingPhys_Rolling* law;
			bool                             turns; // it turns its vectors by the loop's turn (law->turnsWithTheLoop())
		};
		std::vector<RollingLaw>                                          laws;                  // the loop's rolling laws
		std::vector<const IPhysFunctor*>                                 ip2s;                  // the loop's yade-rolling Ip2s
		// the entry of laws for a contact's law functor, null if it is not one of ours
		const RollingLaw* rollingLaw(const LawFunctor* f) const
		{
			for (const auto& l : laws)
				if (l.functor == f) return &l;
			return nullptr;
		}
	};
	Fast findFast() const;
	// the geometry of a sphere-sphere contact within reach (the distance test done), as
	// Ig2_Sphere_Sphere_ScGeom::go computes it; with `turn` (an existing contact whose law turns with
	// the loop) the turn of ScGeom::precompute into turn[0], turn[1] instead of the geometry: true if so
	bool sphereSphere(const Ig2_Sphere_Sphere_ScGeom& ig2, const Body& b1, const Body& b2, const Vector3r& shift2, const shared_ptr<Interaction>& I, Vector3r* turn) const;
	// the same for a wall (b1) and a sphere, as Ig2_Wall_Sphere_ScGeom::go computes it
	bool wallSphere(const Ig2_Wall_Sphere_ScGeom& ig2, const Body& b1, const Body& b2, const Vector3r& shift2, const shared_ptr<Interaction>& I, Vector3r* turn) const;
	// the shared end of both: ScGeom::precompute, or (turn given, avoidGranularRatcheting) its
	// arithmetic with the turn handed to the law; true if turned
	bool precomputeOrTurn(ScGeom& geom, const State& s1, const State& s2, const Vector3r& shift2, const shared_ptr<Interaction>& I, const Vector3r& normal, bool isNew,
	                      bool avoidGranularRatcheting, Vector3r* turn) const;
	// one interaction of the loop; counts[0] and [1]: contacts on the fast path and through YADE's
	// functors, counts[2]: those of [0] whose turn the loop computed
	template <bool Periodic>
	void contact(const shared_ptr<Interaction>& I, const Fast& fast, const AccumulatedForces& sink, const Matrix3r& cellHsize, bool removeUnseen, long (&counts)[3]);
	// this thread's share of the interactions (an OpenMP worksharing loop, inside the parallel region)
	template <bool Periodic>
	void share(InteractionContainer& intrs, long size, const Fast& fast, const AccumulatedForces& sink, const Matrix3r& cellHsize, bool removeUnseen, long (&counts)[3]);
	// the per-thread sums added to the ForceContainer and zeroed
	void flush(int threads);

public:
	void action() override;
	// the current scene's contacts' geometry and phys reallocated in the container's order (or, with
	// shuffleSeed >= 0, in a shuffled one: a scattered heap, to measure what scatter costs)
	long compactContacts(long shuffleSeed);
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(FusedInteractionLoop,InteractionLoop,"Opt-in replacement of :yref:`InteractionLoop` for scenes with the yade-rolling laws, constructed and configured exactly as it (the three functor lists, :yref:`callbacks<InteractionLoop.callbacks>`, ``ompThreads``) and a subclass of it, so that :yref:`O.interactions<Omega.interactions>`, ``I.geom``/``I.phys``, ``O.save``/``O.load``, ``O.trackEnergy``, periodic cells and the collider work as with it. Per contact it computes the :yref:`Ig2_Sphere_Sphere_ScGeom` and :yref:`Ig2_Wall_Sphere_ScGeom` geometries itself (the functors' arithmetic, the same results), does not call an existing contact's yade-rolling Ip2 (which would only test that the phys exists), and sums the linear family's forces and torques per thread, adding them to the ForceContainer once per body. Every other contact (facets, boxes, other functors, the Hertz-Mindlin family) goes through YADE's functors as in :yref:`InteractionLoop`; with :yref:`loopOnSortedInteractions<InteractionLoop.loopOnSortedInteractions>` it runs :yref:`InteractionLoop`'s own loop. The trajectory is :yref:`InteractionLoop`'s bit for bit with one thread when no engine before the loop adds forces, and to round-off otherwise (the sums are taken in another order).",
		((long,fusedContacts,0,(Attr::readonly|Attr::noSave),"Interactions (real or potential) whose geometry was computed in the loop at the last step (sphere-sphere through :yref:`Ig2_Sphere_Sphere_ScGeom`, wall-sphere through :yref:`Ig2_Wall_Sphere_ScGeom`)."))
		((long,functorContacts,0,(Attr::readonly|Attr::noSave),"Interactions (real or potential) whose geometry went through an Ig2 functor at the last step (facet, box, ...)."))
		((long,turnedContacts,0,(Attr::readonly|Attr::noSave),"Contacts among :yref:`fusedContacts<FusedInteractionLoop.fusedContacts>` whose turn (the rotation of the tangent plane, ScGeom::precompute's) the loop computed itself at the last step, for a yade-rolling law of the linear family; the others (new contacts, other laws, the Hertz-Mindlin family) use ScGeom::precompute."))
		,/*ctor*/
		,/*py*/ .def("compactContacts",&FusedInteractionLoop::compactContacts,(boost::python::arg("shuffleSeed")=-1),"Reallocate the geometry and phys of every real contact of the current scene, copies made in the order of :yref:`O.interactions<Omega.interactions>` (the order the loops visit) before any is swapped in, so that they lie in memory in that order, as after ``O.save`` then ``O.load``. Contacts made and broken over a long run leave these objects scattered over the heap and the step waits on memory (measured in docs/performance.md: 1.6-1.9 x at 10,000 spheres on a loaded machine). Known types only (ScGeom, ScGeom6D, FrictPhys, MindlinPhys and the yade-rolling phys classes); others stay where they are. The trajectory does not change (tested). A Python reference to an old ``I.geom`` or ``I.phys`` held across the call keeps the old object, which no longer follows the contact. Call it between steps (RuntimeError while the scene runs). Returns the number of contacts moved; works whichever loop the scene uses. With ``shuffleSeed`` >= 0 the copies are made in a shuffled order instead (a scattered heap, to measure what scatter costs).")
	);
	// clang-format on
	DECLARE_LOGGER;
};
REGISTER_SERIALIZABLE(FusedInteractionLoop);

} // namespace yade
