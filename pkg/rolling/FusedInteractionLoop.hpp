// An opt-in replacement for YADE's InteractionLoop in scenes that use the yade-rolling laws: the same
// dispatchers, functors, callbacks and interactions, one pass per contact, but with the common cases
// taken without YADE's per-contact machinery (docs/performance.md, "Fused contact loop").
#pragma once

#include <core/InteractionLoop.hpp>


#include <algorithm>
#include <utility>
#include <vector>

namespace yade {

class Ig2_Sphere_Sphere_ScGeom;
class Law2_ScGeom_RollingPhys_Rolling;
class EpsdPhys;
class RollingInputError;
struct AccumulatedForces;
class Ig2_Wall_Sphere_ScGeom;
class ScGeom;
class Cell;

// clang-format off
class FusedInteractionLoop : public InteractionLoop {
	// this step's per-thread sums of the forces and torques of the yade-rolling laws, by body id
	// (zero between steps): added to the scene's ForceContainer once per body after the loop
	std::vector<std::vector<Vector3r>> threadForce, threadTorque;
	bool                               sumsPending = false; // between the loop's start and the flush
	std::vector<IntrCallback::FuncPtr> callbackPtrs; // this step's functions of the callbacks (null: inactive)
	// this step's errors and callback installs from the functors of this loop: delivered when its own
	// step ends (RollingInputError::action), never put in O.engines, with or without an engine after it
	shared_ptr<RollingInputError> ownPending;
	friend class RollingInputError;
	// the loop's step (action() is it, then the delivery of ownPending)
	void loopStep();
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
		const LawFunctor*                                                arrayLaw = nullptr;    // arrayLaw(): the law of this step's rows
		// the entry of laws for a contact's law functor, null if it is not one of ours
		const RollingLaw* rollingLaw(const LawFunctor* f) const
		{
			for (const auto& l : laws)
				if (l.functor == f) return &l;
			return nullptr;
		}
	};
	Fast findFast() const;

	// contactArrays: each type C contact of the linear family between two spheres kept in a row of
	// the loop's own, at its index in the interaction container, and stepped from it. Its ScGeom and
	// EpsdPhys are written from the row (writeBack) only when something may read them: before an
	// engine other than ForceResetter, the collider, NewtonIntegrator runs (a PyRunner: when it will
	// fire), at the last step of a run or an O.step(), before O.save (preSave), when Python reads an
	// interaction or a yade-rolling phys, and before the contact goes back to the functors. A row is
	// used only while its interaction, geometry, phys and law are the ones it was taken from and no
	// yade-rolling object has been written from Python since. Once its objects have been written
	// (anything may then have changed them), each row is checked against its interaction again and
	// its state read again from the objects at the next step (a refresh step); between such steps
	// only this loop and the collider touch the interactions, and the collider only moves them in
	// the container (a row holds its interaction, so that an address is not reused while it has a row).
	// A potential sphere-sphere interaction out of reach keeps a row too (potential: its pair only).
	// (a row in two parts: what each step reads and writes, and apart what only a refresh step and
	// the writing of the objects read)
	struct ArrayRow {
		// the state the next step reads (the rest of what the objects hold after a step is computed
		// again from the bodies of that step when they are written)
		Vector3r normal, shearForce, springTorque;
		// the phys constants (capPerForce: mu_r R_r, tanPhiSquared: tan(phi)^2, as the law takes them)
		Real       kn, ks, tanPhiSquared, capPerForce, kr, Cr, f, normalDamping;
		Body::id_t id1, id2;
		Vector3i   cellDist;          // (a periodic cell: the image of body 2)
		bool       potential = false; // a potential interaction's row: id1, id2, cellDist only
		bool       behind    = false; // its objects not written since its last step
		bool       options;           // the law's optionsOn (the normal dashpot: twisting is not in a row)
		bool       dashpot;           // the law's copy with the rolling dashpot
		bool       fullyMobilised;
	};
	struct RowObjects {
		shared_ptr<IGeom> geomOwner; // (held: a row never writes to freed memory)
		shared_ptr<IPhys> physOwner;
		ScGeom*           geom = nullptr;
		EpsdPhys*         phys = nullptr;
		const LawFunctor* law  = nullptr;
		long              madeReal = 0; // the interaction's iterMadeReal (another one at the same address has another)
	};
	struct BodyRow {
		Vector3r pos, vel, angVel;
		Real     radius;
		bool     sphere; // a sphere that is not a clump, with a state: a row may use it
	};
	std::vector<ArrayRow>           rows;
	std::vector<RowObjects>         rowObjects;
	std::vector<shared_ptr<Interaction>> rowIntr; // row i's interaction, held (null: no row), apart: the check of every row before the pass reads only these
	std::vector<BodyRow>            bodyRows;     // this step's (between steps: the last step's)
	std::vector<BodyRow>            lastBodyRows; // during a step, the last step's
	Real                            rowsDt = 0;   // O.dt of the rows' last step
	bool                  rowsBehind = false; // some row's objects not written
	bool                  rowsRetake = true;  // the objects written since the rows' last step: the next step refreshes them
	long                  rowsWrites = -1;    // rollingPythonWrites at the rows' last step
	const Ig2_Sphere_Sphere_ScGeom* rowsSphereSphere = nullptr; // the sphere-sphere Ig2 at the rows' last step
	const LawFunctor*               rowsLaw          = nullptr; // the rows' law at their last step
	bool                  stepTrusted = false;  // this step is not a refresh step (read by the threads)
	// the law whose contacts take rows this step (one Law2_ScGeom_EpsdPhys_Epsd with no option on), or null
	const LawFunctor* arrayLaw(const Fast& fast) const;
	void              gatherBodies();
	// row i's step, if it has a usable row (true), as the fallback path would compute it
	template <bool Periodic> bool arrayStep(long i, const shared_ptr<Interaction>& I, const Fast& fast, const AccumulatedForces& sink, const Matrix3r& cellHsize);
	// a potential sphere-sphere interaction whose spheres are out of reach, as contact() finds it (true: nothing to do)
	template <bool Periodic> bool outOfReach(const Interaction& I, const Fast& fast, const Matrix3r& cellHsize) const;
	// its distance test alone, for the pair (also a potential row's, outside a refresh step: its interaction unchanged since)
	template <bool Periodic> bool outOfReach(Body::id_t id1, Body::id_t id2, const Vector3i& cellDist, const Fast& fast, const Matrix3r& cellHsize) const;
	void keepPotential(long i, const shared_ptr<Interaction>& I);
	void dropRow(long i);
	// the row's state and constants read from its objects (false: it no longer qualifies)
	bool loadRow(long i);
	// a refresh step's check of row i against its interaction, then loadRow (false: it no longer qualifies)
	bool refreshRow(long i, const Interaction& I, const Fast& fast);
	// after the fallback path: row i taken from the contact's objects if it qualifies, else cleared
	void takeRow(long i, const shared_ptr<Interaction>& I, const Fast& fast);
	// the row's state into its objects, with `bodies` and `dt` of the row's last step
	void writeBack(long i, const std::vector<BodyRow>& bodies, Real dt, const Cell* cell);
	shared_ptr<Cell> lastCell; // a periodic scene's cell as at the rows' last step
	const Cell*      rowsCell() const;
	// rows whose interaction is no longer at their index (erased, or moved by an erasure) written and
	// dropped; the rows resized to the container
	void reconcileRows(long size);
	// whether an engine other than those known not to read contacts may run before this loop's next step
	bool readerMayRun() const;
	// the moment at which the objects must hold the rows' state: every row written
	void writeRows();
	// (rows behind their objects after this step: listed for Python's reads)
	void leaveRowsBehind();
	// (the scenes' loops with rows behind: Python's reads write them first)
	static void writeRowsOfEveryLoop();
	static void installPythonReadHook();
	static boost::python::object pyReadHook(boost::python::object self, boost::python::object name);
	static void                  pyPause(boost::python::object omega);
	// (from Python, not running: the rows of a step that a pause interrupted written once it ends)
	static void writeRowsAfterTheStep();
public:
	virtual ~FusedInteractionLoop();
	void preSave(FusedInteractionLoop&);
	void postLoad(FusedInteractionLoop&);
private:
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
	// functors, counts[2]: those of [0] whose turn the loop computed, counts[3]: those of [0] from rows
	template <bool Periodic>
	void contact(const shared_ptr<Interaction>& I, const Fast& fast, const AccumulatedForces& sink, const Matrix3r& cellHsize, bool removeUnseen, long (&counts)[4]);
	// this thread's share of the interactions (an OpenMP worksharing loop, inside the parallel region)
	template <bool Periodic, bool Arrays>
	void share(InteractionContainer& intrs, long size, const Fast& fast, const AccumulatedForces& sink, const Matrix3r& cellHsize, bool removeUnseen, long (&counts)[4]);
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
		((bool,contactArrays,false,Attr::triggerPostLoad,"Keep the state of every type C contact of the linear family between two spheres (:yref:`Law2_ScGeom_EpsdPhys_Epsd` with no twisting or energy tracing) in arrays of the loop's own and step it from them; the contact's ``I.geom`` and ``I.phys`` are written whenever something may read them (Python once a run ends or pauses, ``O.save``, a :yref:`PyRunner` that fires, any engine other than :yref:`ForceResetter`, :yref:`InsertionSortCollider` and :yref:`NewtonIntegrator`), so that they hold the same values as without. Values set on them between steps, from Python or by YADE's functions (e.g. ``utils.setContactFriction``), are taken: after the objects have been written, every row is read again from them at the next step. The same trajectory bit for bit. Off: the loop as without this mode."))
		((long,arrayContacts,0,(Attr::readonly|Attr::noSave),"Contacts stepped from the loop's arrays at the last step (:yref:`contactArrays<FusedInteractionLoop.contactArrays>`)."))
		((long,turnedContacts,0,(Attr::readonly|Attr::noSave),"Contacts among :yref:`fusedContacts<FusedInteractionLoop.fusedContacts>` whose turn (the rotation of the tangent plane, ScGeom::precompute's) the loop computed itself at the last step, for a yade-rolling law of the linear family; the others (new contacts, other laws, the Hertz-Mindlin family) use ScGeom::precompute."))
		,/*ctor*/
		,/*py*/ .def("compactContacts",&FusedInteractionLoop::compactContacts,(boost::python::arg("shuffleSeed")=-1),"Reallocate the geometry and phys of every real contact of the current scene, copies made in the order of :yref:`O.interactions<Omega.interactions>` (the order the loops visit) before any is swapped in, so that they lie in memory in that order, as after ``O.save`` then ``O.load``. Contacts made and broken over a long run leave these objects scattered over the heap and the step waits on memory (docs/performance.md). Known types only (ScGeom, ScGeom6D, FrictPhys, MindlinPhys and the yade-rolling phys classes); others stay where they are. The trajectory does not change (tested). A Python reference to an old ``I.geom`` or ``I.phys`` held across the call keeps the old object, which no longer follows the contact. Call it between steps (RuntimeError while the scene runs). Returns the number of contacts moved; works whichever loop the scene uses. With ``shuffleSeed`` >= 0 the copies are made in a shuffled order instead (a scattered heap, to measure what scatter costs).")
	);
	// clang-format on
	DECLARE_LOGGER;
};
REGISTER_SERIALIZABLE(FusedInteractionLoop);

} // namespace yade
