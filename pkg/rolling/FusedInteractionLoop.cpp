// FusedInteractionLoop: see FusedInteractionLoop.hpp. Each step follows InteractionLoop::action's (YADE 2025.2.0)
// sequence per interaction (the same tests, in the same order, the same functor caches), so that
// anything it does not take a fast path for behaves exactly as there. The contact arrays' rows
// (taken, checked, written) and compactContacts: FusedInteractionLoopArrays.cpp; the rows' step
// (arrayStep) is here, in the pass.
#include "FusedInteractionLoop.hpp"
#include "RollingCommon.hpp"
#include "RollingInputError.hpp"
#include "RollingIp2.hpp"
#include "RollingLaws.hpp"

#include <core/Cell.hpp>
#include <core/Omega.hpp>
#include <core/Scene.hpp>
#include <core/State.hpp>
#include <pkg/common/Sphere.hpp>
#include <pkg/common/Wall.hpp>
#include <pkg/dem/Ig2_Facet_Sphere_ScGeom.hpp>
#include <pkg/dem/Ig2_Sphere_Sphere_ScGeom.hpp>
#include <pkg/dem/ScGeom.hpp>

#include <typeinfo>

#ifdef YADE_OPENMP
#include <omp.h>
#endif

namespace yade {

YADE_PLUGIN((FusedInteractionLoop));
CREATE_LOGGER(FusedInteractionLoop);

FusedInteractionLoop::Fast FusedInteractionLoop::findFast() const
{
	Fast fast;
	for (const auto& f : geomDispatcher->functors)
		if (f && typeid(*f) == typeid(Ig2_Sphere_Sphere_ScGeom)) fast.sphereSphere = static_cast<const Ig2_Sphere_Sphere_ScGeom*>(f.get());
		else if (f && typeid(*f) == typeid(Ig2_Wall_Sphere_ScGeom) && !static_cast<const Ig2_Wall_Sphere_ScGeom&>(*f).hertzian)
			fast.wallSphere = static_cast<const Ig2_Wall_Sphere_ScGeom*>(f.get()); // (`hertzian`'s factor is private to the functor)
	for (const auto& f : lawDispatcher->functors)
		if (auto* law = dynamic_cast<Law2_ScGeom_RollingPhys_Rolling*>(f.get())) fast.laws.push_back({ f.get(), law, law->turnsWithTheLoop() });
	for (const auto& f : physDispatcher->functors)
		if (dynamic_cast<const Ip2_RollingMat_RollingMat_RollingPhys*>(f.get())) fast.ip2s.push_back(f.get());
	return fast;
}

// (always inlined into both geometries: a call with nine arguments per contact costs more than the
// copy; docs/performance.md)
ROLLING_KERNEL_INLINE bool FusedInteractionLoop::precomputeOrTurn(
        ScGeom& geom, const State& s1, const State& s2, const Vector3r& shift2, const shared_ptr<Interaction>& I, const Vector3r& normal, bool isNew, bool avoidGranularRatcheting, Vector3r* turn) const
{
	if (isNew || !turn || !avoidGranularRatcheting) {
		// the rotation of the tangent plane and the shear increment: YADE's own function
		geom.precompute(s1, s2, scene, I, normal, isNew, shift2, avoidGranularRatcheting);
		return false;
	}
	// ScGeom::precompute's arithmetic (YADE 2025.2.0), in its order, for a law that turns its vectors by `turn`
	// instead of ScGeom::rotate (whose own axes, private to ScGeom, are then not updated: no one
	// reads them before the next precompute)
	turn[0]          = geom.normal.cross(normal);
	const Real angle = scene->dt * 0.5 * geom.normal.dot(s1.angVel + s2.angVel);
	turn[1]          = angle * geom.normal;
	geom.normal      = normal;
	// ScGeom::getIncidentVel with avoidGranularRatcheting, then its tangential part
	const Real     alpha    = (geom.radius1 + geom.radius2) / (geom.radius1 + geom.radius2 - geom.penetrationDepth);
	const Vector3r shiftVel = scene->isPeriodic ? scene->cell->intrShiftVel(I->cellDist) : Vector3r::Zero();
	Vector3r       relativeVelocity = (s2.vel - s1.vel) * alpha + s2.angVel.cross(-geom.radius2 * geom.normal) - s1.angVel.cross(geom.radius1 * geom.normal);
	relativeVelocity += alpha * shiftVel;
	relativeVelocity = relativeVelocity - geom.normal.dot(relativeVelocity) * geom.normal;
	geom.shearInc    = relativeVelocity * scene->dt;
	return true;
}

bool FusedInteractionLoop::sphereSphere(
        const Ig2_Sphere_Sphere_ScGeom& ig2, const Body& b1, const Body& b2, const Vector3r& shift2, const shared_ptr<Interaction>& I, Vector3r* turn) const
{
	// Ig2_Sphere_Sphere_ScGeom::go's arithmetic (YADE 2025.2.0) after its distance test (done by the caller), in its
	// order (the results are the same bits), without its virtual call through shared pointers and its
	// copy of the geometry's shared pointer
	const State& s1     = *b1.state;
	const State& s2     = *b2.state;
	const Real   r1     = static_cast<const Sphere&>(*b1.shape).radius;
	const Real   r2     = static_cast<const Sphere&>(*b2.shape).radius;
	Vector3r     normal = (s2.se3.position + shift2) - s1.se3.position;
	const bool   isNew  = !I->geom;
	if (isNew) I->geom = shared_ptr<ScGeom>(new ScGeom());
	ScGeom&    geom = static_cast<ScGeom&>(*I->geom);
	const Real norm = normal.norm();
	normal /= norm;
	const Real penetrationDepth = r1 + r2 - norm;
	geom.contactPoint           = s1.se3.position + (r1 - 0.5 * penetrationDepth) * normal;
	geom.penetrationDepth       = penetrationDepth;
	geom.radius1                = r1;
	geom.radius2                = r2;
	return precomputeOrTurn(geom, s1, s2, shift2, I, normal, isNew, ig2.avoidGranularRatcheting, turn);
}

bool FusedInteractionLoop::wallSphere(
        const Ig2_Wall_Sphere_ScGeom& ig2, const Body& b1, const Body& b2, const Vector3r& shift2, const shared_ptr<Interaction>& I, Vector3r* turn) const
{
	// Ig2_Wall_Sphere_ScGeom::go's arithmetic (YADE 2025.2.0) after its distance test (done by the caller), in its order
	const State& s1     = *b1.state;
	const State& s2     = *b2.state;
	const Wall&  wall   = static_cast<const Wall&>(*b1.shape);
	const Real   radius = static_cast<const Sphere&>(*b2.shape).radius;
	const int    ax     = wall.axis;
	const Real   dist   = s2.se3.position[ax] + shift2[ax] - s1.se3.position[ax];
	Vector3r     contactPoint = s2.se3.position + shift2;
	contactPoint[ax]          = s1.se3.position[ax];
	Vector3r normal(0., 0., 0.);
	if (wall.sense == 0) normal[ax] = dist > 0 ? 1. : -1.;
	else
		normal[ax] = wall.sense == 1 ? 1. : -1;
	const bool isNew = !I->geom;
	if (isNew) I->geom = shared_ptr<ScGeom>(new ScGeom());
	ScGeom& geom          = static_cast<ScGeom&>(*I->geom);
	geom.radius1          = radius; // the wall's equivalent radius (not `hertzian`: that one goes through the functor)
	geom.radius2          = radius;
	geom.contactPoint     = contactPoint;
	geom.penetrationDepth = -(math::abs(dist) - radius);
	return precomputeOrTurn(geom, s1, s2, shift2, I, normal, isNew, ig2.noRatch, turn);
}

template <bool Periodic>
inline void FusedInteractionLoop::contact(
        const shared_ptr<Interaction>& Ip, const Fast& fast, const AccumulatedForces& sink, const Matrix3r& cellHsize, bool removeUnseen, long (&counts)[4])
{
	Interaction* I = Ip.get();
	// (InteractionLoop queues these for an erasure it never carries out; only colliders that set
	// iterColliderLastRun make any, and none of YADE 2025.2's does)
	if (removeUnseen && !I->isReal() && I->iterLastSeen < scene->iter) return;
	const auto& bodies = scene->bodies->body;
	Body*       b1_    = bodies[I->getId1()].get();
	Body*       b2_    = bodies[I->getId2()].get();
	if (!b1_ || !b2_) {
		scene->interactions->requestErase(I);
		return;
	}
#ifdef YADE_MPI
	// as InteractionLoop under yade.mpy: a pair of two bodies of other subdomains is not this rank's,
	// and is reset so that no stale state stays
	if (scene->subdomain != b1_->subdomain && scene->subdomain != b2_->subdomain) {
		scene->interactions->requestErase(I->getId1(), I->getId2());
		return;
	}
#endif
	if (b1_->isClump() || b2_->isClump()) return;
	if (!I->functorCache.geomExists) return;
	if (!b1_->shape || !b2_->shape) return;
	bool swap = false;
	if (!I->functorCache.geom) {
		I->functorCache.geom = geomDispatcher->getFunctor2D(b1_->shape, b2_->shape, swap);
		if (!I->functorCache.geom) {
			I->functorCache.geomExists = false;
			return;
		}
	}
	if (swap) I->swapOrder();
	// the contact's law, if it is known already (after its first step), and whether it is one of ours
	LawFunctor*             law     = I->functorCache.constLaw.get();
	const Fast::RollingLaw* rolling = fast.rollingLaw(law);
	Body&          b1      = swap ? *b2_ : *b1_;
	Body&          b2      = swap ? *b1_ : *b2_;
	const bool     wasReal = I->isReal();
	const Vector3r shift2  = Periodic ? Vector3r(cellHsize * I->cellDist.cast<Real>()) : Vector3r::Zero();
	bool           geomCreated = true, turned = false;
	Vector3r       turn[2];
	const IGeomFunctor* ig2 = I->functorCache.geom.get();
	if (ig2 == fast.sphereSphere || ig2 == fast.wallSphere) {
		const bool sphere = ig2 == fast.sphereSphere;
		// a potential contact: the functor's distance test first (for a wall, on either side), and no
		// turn from a previous step
		if (!wasReal && sphere) {
			const Real d = fast.sphereSphere->interactionDetectionFactor
			        * (static_cast<const Sphere&>(*b1.shape).radius + static_cast<const Sphere&>(*b2.shape).radius);
			geomCreated = !(math::pow(d, 2) - ((b2.state->se3.position + shift2) - b1.state->se3.position).squaredNorm() < 0);
		} else if (!wasReal) {
			const int ax = static_cast<const Wall&>(*b1.shape).axis;
			geomCreated  = !(math::abs(b2.state->se3.position[ax] + shift2[ax] - b1.state->se3.position[ax]) > static_cast<const Sphere&>(*b2.shape).radius);
		}
		Vector3r* const turnHere = rolling && rolling->turns && wasReal ? turn : nullptr;
		if (geomCreated)
			turned = sphere ? sphereSphere(*fast.sphereSphere, b1, b2, shift2, Ip, turnHere) : wallSphere(*fast.wallSphere, b1, b2, shift2, Ip, turnHere);
		++counts[0];
		counts[2] += turned;
	} else {
		geomCreated = I->functorCache.geom->go(b1.shape, b2.shape, *b1.state, *b2.state, shift2, /*force*/ false, Ip);
		++counts[1];
	}
	if (!geomCreated) {
		if (wasReal) scene->interactions->requestErase(I);
		return;
	}
	// phys: made once; an existing contact's yade-rolling Ip2 only tests that it exists, so it is not called
	if (!I->functorCache.phys) I->functorCache.phys = physDispatcher->getFunctor2D(b1.material, b2.material, swap);
	if (!I->functorCache.phys) {
		RollingInputError::schedule(scene, this, "FusedInteractionLoop: no Ip2 functor for materials " + b1.material->getClassName() + " and " + b2.material->getClassName() + ".");
		return;
	}
	const IPhysFunctor* ip2 = I->functorCache.phys.get();
	if (!I->phys || std::find(fast.ip2s.begin(), fast.ip2s.end(), ip2) == fast.ip2s.end()) I->functorCache.phys->go(b1.material, b2.material, Ip);
	if (!I->phys) return;
	if (!wasReal) I->iterMadeReal = scene->iter;
	if (!I->functorCache.constLaw) {
		I->functorCache.constLaw = lawDispatcher->getFunctor2D(I->geom, I->phys, swap);
		if (!I->functorCache.constLaw) {
			RollingInputError::schedule(
			        scene, this,
			        "FusedInteractionLoop: none of the Law2 functors handles interaction #" + std::to_string(I->getId1()) + "+#" + std::to_string(I->getId2())
			                + " (geom " + I->geom->getClassName() + ", phys " + I->phys->getClassName() + ").");
			return;
		}
	}
	if (!law) {
		law     = I->functorCache.constLaw.get();
		rolling = fast.rollingLaw(law);
	}
	bool keep;
	if (rolling) {
		const AccumulatedForces slot { sink.force, sink.torque, turned ? turn : nullptr };
		keep = rolling->law->goAccumulated(slot, I->geom, I->phys, I);
	} else
		keep = law->go(I->geom, I->phys, I);
	if (!keep) scene->interactions->requestErase(I);
	if (!I->isReal()) return;
	// callbacks as in InteractionLoop (their functions for this step are in callbackPtrs)
	for (size_t j = 0; j < callbacks.size(); j++)
		if (callbackPtrs[j]) (*callbackPtrs[j])(callbacks[j].get(), I);
}

template <bool Periodic, bool Arrays>
void FusedInteractionLoop::share(
        InteractionContainer& intrs, long size, const Fast& fast, const AccumulatedForces& sink, const Matrix3r& cellHsize, bool removeUnseen, long (&counts)[4])
{
	// (called inside the parallel region: the threads share the interactions as InteractionLoop's do)
#ifdef YADE_OPENMP
#pragma omp for schedule(guided)
#endif
	for (long i = 0; i < size; i++) {
		if (Arrays) {
			if (i + 8 < size && (!stepTrusted || !rowIntr[i + 8])) __builtin_prefetch(intrs[i + 8].get()); // (an interaction whose object is read)
			// (a row that is not used is dropped: the interaction then has none below)
			if (rowIntr[i] && !rows[i].potential) {
				if (arrayStep<Periodic>(i, intrs[i], fast, sink, cellHsize)) {
					++counts[0];
					++counts[2];
					++counts[3];
					continue;
				}
			} else if (rowIntr[i]) {
				const ArrayRow& row = rows[i];
				if (stepTrusted && outOfReach<Periodic>(row.id1, row.id2, row.cellDist, fast, cellHsize)) {
					++counts[0];
					continue;
				}
				dropRow(i);
			}
			if (!removeUnseen && outOfReach<Periodic>(*intrs[i], fast, cellHsize)) {
				++counts[0];
				keepPotential(i, intrs[i]);
				continue;
			}
		}
		contact<Periodic>(intrs[i], fast, sink, cellHsize, removeUnseen, counts);
		if (Arrays) takeRow(i, intrs[i], fast);
	}
}

namespace {
	// a row's geometry: Ig2_Sphere_Sphere_ScGeom::go's arithmetic (YADE 2025.2.0), then ScGeom::precompute's shear
	// increment as precomputeOrTurn computes it, in their order (the zero shifts too: the same bits,
	// signed zeros included); one function for the step and for the objects written after it
	struct RowGeometry {
		Vector3r normal, shearInc;
		Real     penetrationDepth;
	};
	template <class BodyRow>
	ROLLING_ALWAYS_INLINE RowGeometry rowGeometry(const BodyRow& b1, const BodyRow& b2, const Vector3r& shift2, const Vector3r& shiftVel, Real dt)
	{
		const Real r1 = b1.radius, r2 = b2.radius;
		RowGeometry out;
		out.normal       = (b2.pos + shift2) - b1.pos;
		const Real norm  = out.normal.norm();
		out.normal /= norm;
		out.penetrationDepth = r1 + r2 - norm;
		const Real alpha     = (r1 + r2) / (r1 + r2 - out.penetrationDepth);
		Vector3r   relativeVelocity = (b2.vel - b1.vel) * alpha + b2.angVel.cross(-r2 * out.normal) - b1.angVel.cross(r1 * out.normal);
		relativeVelocity += alpha * shiftVel;
		relativeVelocity = relativeVelocity - out.normal.dot(relativeVelocity) * out.normal;
		out.shearInc     = relativeVelocity * dt;
		return out;
	}
	template <class BodyRow> void writeGeometry(ScGeom& g, const BodyRow& b1, const BodyRow& b2, const RowGeometry& x)
	{
		g.contactPoint     = b1.pos + (b1.radius - 0.5 * x.penetrationDepth) * x.normal;
		g.penetrationDepth = x.penetrationDepth;
		g.radius1          = b1.radius;
		g.radius2          = b2.radius;
		g.normal           = x.normal;
		g.shearInc         = x.shearInc;
	}
}

__attribute__((noinline)) void FusedInteractionLoop::writeBack(long i, const std::vector<BodyRow>& bodies, Real dt, const Cell* cell)
{
	ArrayRow& row = rows[i];
	// what the row's last step left in the objects: its state, and what that step computed from the
	// bodies as they were then (`bodies`), by arrayStep's arithmetic in its order (the same bits)
	if (!row.behind) return;
	const BodyRow& b1     = bodies[row.id1];
	const BodyRow& b2     = bodies[row.id2];
	ScGeom&        g      = *rowObjects[i].geom;
	EpsdPhys&      p      = *rowObjects[i].phys;
	// (a periodic cell: the image's shift and velocity as the row's last step took them, from that step's cell)
	const Vector3r    shift2   = cell ? Vector3r(cell->hSize * row.cellDist.cast<Real>()) : Vector3r(Vector3r::Zero());
	const Vector3r    shiftVel = cell ? cell->intrShiftVel(row.cellDist) : Vector3r(Vector3r::Zero());
	const RowGeometry x        = rowGeometry(b1, b2, shift2, shiftVel, dt); // (its normal: the row's, the same bits)
	writeGeometry(g, b1, b2, x);
	const Vector3r&   normal           = row.normal;
	const Real        penetrationDepth = x.penetrationDepth;
	p.normalForce    = (row.kn * math::max(penetrationDepth, Real(0))) * normal;
	p.shearForce     = row.shearForce;
	p.springTorque   = row.springTorque;
	p.fullyMobilised = row.fullyMobilised;
	if (row.dashpot) { // (epsdUpdate's dashpot: f C_r at full mobilisation, C_r below)
		const auto rel  = kr::splitRelativeRotation<Real>(b1.angVel - b2.angVel, normal);
		const Real Cr   = row.fullyMobilised ? row.f * row.Cr : row.Cr;
		p.rollingTorque = row.springTorque - Cr * rel.omegaRolling;
	} else
		p.rollingTorque = row.springTorque;
	row.behind = false;
}

template <bool Periodic> bool FusedInteractionLoop::outOfReach(const Interaction& I, const Fast& fast, const Matrix3r& cellHsize) const
{
	// contact()'s tests in its order for such an interaction (no clump, both bodies there, the functor
	// known, not real), then the distance test
	if (I.isReal() || !I.functorCache.geomExists || I.functorCache.geom.get() != fast.sphereSphere) return false;
	return outOfReach<Periodic>(I.getId1(), I.getId2(), I.cellDist, fast, cellHsize);
}

template <bool Periodic>
bool FusedInteractionLoop::outOfReach(Body::id_t id1, Body::id_t id2, const Vector3i& cellDist, const Fast& fast, const Matrix3r& cellHsize) const
{
	// Ig2_Sphere_Sphere_ScGeom's distance test on the gathered positions
	if (size_t(std::max(id1, id2)) >= bodyRows.size()) return false;
	const BodyRow& b1 = bodyRows[id1];
	const BodyRow& b2 = bodyRows[id2];
	if (!b1.sphere || !b2.sphere) return false;
	const Vector3r shift2 = Periodic ? Vector3r(cellHsize * cellDist.cast<Real>()) : Vector3r::Zero();
	const Real     d      = fast.sphereSphere->interactionDetectionFactor * (b1.radius + b2.radius);
	return math::pow(d, 2) - ((b2.pos + shift2) - b1.pos).squaredNorm() < 0;
}

// (flattened: Eigen's 3-vector assignments were out-of-line calls in it)
template <bool Periodic>
ROLLING_PER_CONTACT __attribute__((flatten)) bool FusedInteractionLoop::arrayStep(long i, const shared_ptr<Interaction>& Ip, const Fast& fast, const AccumulatedForces& sink, const Matrix3r& cellHsize)
{
	ArrayRow&          row = rows[i];
	const Interaction* I   = Ip.get();
	// (the caller found the row's interaction at its index) its bodies spheres and, in a refresh
	// step, the contact's own objects and law still the row's (a reset, a phys set from Python,
	// another law) and their values taken again: else back to the functors, its objects written first
	if (!bodyRows[row.id1].sphere || !bodyRows[row.id2].sphere
	    || (!stepTrusted && !refreshRow(i, *I, fast))) {
		writeBack(i, lastBodyRows, rowsDt, rowsCell());
		dropRow(i);
		return false;
	}
	const BodyRow& b1 = bodyRows[row.id1];
	const BodyRow& b2 = bodyRows[row.id2];
	const Real     dt = scene->dt;

	// the geometry (rowGeometry), and ScGeom::precompute's turn of the tangent plane as precomputeOrTurn computes it
	const Vector3r    shift2   = Periodic ? Vector3r(cellHsize * row.cellDist.cast<Real>()) : Vector3r::Zero();
	const Vector3r    shiftVel = Periodic ? scene->cell->intrShiftVel(row.cellDist) : Vector3r::Zero();
	const RowGeometry x        = rowGeometry(b1, b2, shift2, shiftVel, dt);
	const Vector3r&   normal   = x.normal;
	const Real        penetrationDepth = x.penetrationDepth;
	const Real        r1 = b1.radius, r2 = b2.radius;
	Vector3r          turn[2];
	turn[0]          = row.normal.cross(normal);
	const Real angle = dt * 0.5 * row.normal.dot(b1.angVel + b2.angVel);
	turn[1]          = angle * row.normal;
	if (penetrationDepth < 0) {
		// the law's opening (neverErase is off for a row's law): the phys as the last step left it,
		// the geometry this step's, as a Python reference to them would have them
		writeBack(i, lastBodyRows, rowsDt, rowsCell());
		writeGeometry(*rowObjects[i].geom, b1, b2, x);
		dropRow(i);
		scene->interactions->requestErase(Ip);
		return true;
	}
	row.behind = true;
	row.normal = normal;

	// the normal and shear forces: LinearFamily::contact's (RollingLawSteps.hpp; no energy)
	Vector3r& shearForce = row.shearForce;
	shearForce -= shearForce.cross(turn[0]); // ScGeom::rotate's arithmetic, as AccumulatedForces::rotate
	shearForce -= shearForce.cross(turn[1]);
	const Real     un          = math::max(penetrationDepth, Real(0));
	const Real     fn          = row.kn * un;
	const Vector3r normalForce = fn * normal;
	shearForce -= row.ks * x.shearInc;
	const Real maxFs = normalForce.squaredNorm() * row.tanPhiSquared;
	if (shearForce.squaredNorm() > maxFs) {
		const Real ratio = math::sqrt(maxFs) / shearForce.norm();
		shearForce *= ratio;
	}
	const Vector3r force              = -normalForce - shearForce;
	Real           normalDampingForce = 0;
	if (row.options && row.normalDamping > 0) {
		Vector3r relVel = b2.vel - b1.vel;
		if (Periodic) relVel += scene->cell->intrShiftVel(row.cellDist); // (LinearFamily::contact's: across the boundary the image moves with the cell)
		const Real vn = relVel.dot(normal);
		normalDampingForce    = math::max(-row.normalDamping * vn, -fn);
	}

	// type C: Law2_ScGeom_EpsdPhys_Epsd::goImpl's (no energy)
	kr::carryWithContact<Real>(row.springTorque, normal, (Real(0.5) * dt) * normal.dot(b1.angVel + b2.angVel));
	const auto rel    = kr::splitRelativeRotation<Real>(b1.angVel - b2.angVel, normal);
	const Real cap    = row.capPerForce * fn;
	Vector3r   moment1;
	bool       fullyMobilised;
	if (row.dashpot) {
		const auto step = kr::epsdUpdate<Real, true>(row.springTorque, rel.omegaRolling, row.kr, cap, row.Cr, row.f, dt);
		fullyMobilised  = step.fullyMobilised;
		moment1         = row.springTorque - step.dashpot * rel.omegaRolling;
	} else {
		const auto step = kr::epsdUpdate<Real, false>(row.springTorque, rel.omegaRolling, row.kr, cap, row.Cr, row.f, dt);
		fullyMobilised  = step.fullyMobilised;
		moment1         = row.springTorque;
	}
	row.fullyMobilised = fullyMobilised;

	// the moments and the one test per contact: Law2_ScGeom_RollingPhys_Rolling::finish's (sphericalBodies, no twisting)
	const Vector3r torque1 = (r1 - 0.5 * penetrationDepth) * normal.cross(force) + moment1;
	Vector3r       torque2 = (r2 - 0.5 * penetrationDepth) * normal.cross(force);
	torque2 -= moment1;
	const Vector3r force1 = row.options ? Vector3r(force - normalDampingForce * normal) : force, force2 = -force1;
	const Real     sum    = force1.squaredNorm() + torque1.squaredNorm();
	if (nonFiniteSum(sum)) {
		writeBack(i, bodyRows, dt, Periodic ? scene->cell.get() : nullptr);
		const RowObjects& obj = rowObjects[i];
		const auto*       law = static_cast<const Law2_ScGeom_RollingPhys_Rolling*>(obj.law);
		law->nonFinite(I, *obj.phys, *obj.geom, fn);
		dropRow(i);
		scene->interactions->requestErase(Ip);
		return true;
	}
	sink.apply(row.id1, row.id2, force1, force2, torque1, torque2);
	for (size_t j = 0; j < callbacks.size(); j++)
		if (callbackPtrs[j]) (*callbackPtrs[j])(callbacks[j].get(), const_cast<Interaction*>(I));
	return true;
}

void FusedInteractionLoop::flush(int threads)
{
	// (one thread: YADE's parallel ForceContainer writes a per-thread maximum id and a shared flag at
	// every addForce, adjacent words that threads adding at once would contend for)
	const long n = long(threadForce[0].size());
	for (long id = 0; id < n; id++) {
		Vector3r f = threadForce[0][id], t = threadTorque[0][id];
		for (int k = 1; k < threads; k++) {
			f += threadForce[k][id];
			t += threadTorque[k][id];
		}
		// a body that no yade-rolling contact touched keeps its container entry as it is
		if (f != Vector3r::Zero()) scene->forces.addForce(Body::id_t(id), f);
		if (t != Vector3r::Zero()) scene->forces.addTorque(Body::id_t(id), t);
		for (int k = 0; k < threads; k++)
			threadForce[k][id] = threadTorque[k][id] = Vector3r::Zero();
	}
}

void FusedInteractionLoop::action()
{
	ownPending.reset(); // (only an exception out of a step of YADE's can have left one)
	loopStep();
	if (ownPending) {
		if (!ownPending->message.empty()) writeRows(); // (the step raises: Python may read what it did)
		const shared_ptr<RollingInputError> pending = std::move(ownPending);
		pending->scene                              = scene;
		pending->action(); // the callbacks added, then the error raised if there is one
	}
}

void FusedInteractionLoop::loopStep()
{
	// the sorted order (a debugging aid for parallel runs, slow by design) is InteractionLoop's own
	if (loopOnSortedInteractions) {
		writeRows();
		rows.clear();
		rowObjects.clear();
		rowIntr.clear();
		InteractionLoop::action();
		return;
	}
	// as InteractionLoop::action (YADE 2025.2.0): the dispatchers' and functors' scene, then the callbacks' functions
	lawDispatcher->scene  = scene;
	physDispatcher->scene = scene;
	geomDispatcher->scene = scene;
	geomDispatcher->updateScenePtr();
	physDispatcher->updateScenePtr();
	lawDispatcher->updateScenePtr();
	callbackPtrs.clear();
	for (const auto& cb : callbacks) {
		cb->scene = scene;
		callbackPtrs.push_back(cb->stepInit());
	}
	const Matrix3r cellHsize    = scene->isPeriodic ? Matrix3r(scene->cell->hSize) : Matrix3r(Matrix3r::Zero());
	const bool     removeUnseen = scene->interactions->iterColliderLastRun >= 0 && scene->interactions->iterColliderLastRun == scene->iter;
	const long     size         = scene->interactions->size();
	InteractionContainer& intrs = *scene->interactions;

#ifdef YADE_OPENMP
	const int threads = ompThreads > 0 ? std::min(ompThreads, omp_get_max_threads()) : omp_get_max_threads();
#else
	const int threads = 1;
#endif
	const size_t nBodies = scene->bodies->body.size();
	if (int(threadForce.size()) != threads) {
		threadForce.assign(threads, {});
		threadTorque.assign(threads, {});
	}
	for (int k = 0; k < threads; k++)
		if (threadForce[k].size() != nBodies) {
			// (entries are zero between steps: flush zeroes what it adds)
			threadForce[k].resize(nBodies, Vector3r::Zero());
			threadTorque[k].resize(nBodies, Vector3r::Zero());
		}
	// a step that ended by an exception between the loop and the flush (a functor of YADE's, or a
	// build without OpenMP) left per-thread sums: dropped, as that step's forces are
	if (sumsPending)
		for (int k = 0; k < threads; k++) {
			std::fill(threadForce[k].begin(), threadForce[k].end(), Vector3r::Zero());
			std::fill(threadTorque[k].begin(), threadTorque[k].end(), Vector3r::Zero());
		}
	sumsPending = true;
	Fast fast   = findFast();
	fast.arrayLaw = arrayLaw(fast);
	if (fast.arrayLaw) {
		// a refresh step after anything may have touched the objects (their values read again), else
		// the rows trusted: only this loop and the collider have touched the interactions since
		const long writes  = rollingPythonWrites;
		const bool refresh = rowsRetake || writes != rowsWrites || rowsSphereSphere != fast.sphereSphere || rowsLaw != fast.arrayLaw || removeUnseen;
		reconcileRows(size);
		if (refresh) writeRows();
		rowsRetake       = false;
		rowsWrites       = writes;
		rowsSphereSphere = fast.sphereSphere;
		rowsLaw          = fast.arrayLaw;
		stepTrusted      = !refresh;
		std::swap(bodyRows, lastBodyRows); // (the last step's bodies, for rows written during this one)
		gatherBodies();
	} else if (!rows.empty()) {
		writeRows();
		rows.clear();
		rowObjects.clear();
		rowIntr.clear();
	}
	long fused = 0, functor = 0, turnedHere = 0, inArrays = 0;
#ifdef YADE_OPENMP
#pragma omp parallel num_threads(threads) reduction(+ : fused, functor, turnedHere, inArrays)
#endif
	{
#ifdef YADE_OPENMP
		const int thread = omp_get_thread_num();
#else
		const int thread = 0;
#endif
		const AccumulatedForces sink { threadForce[thread].data(), threadTorque[thread].data() };
		long                    counts[4] = { 0, 0, 0, 0 };
		if (fast.arrayLaw) {
			if (scene->isPeriodic) share<true, true>(intrs, size, fast, sink, cellHsize, removeUnseen, counts);
			else
				share<false, true>(intrs, size, fast, sink, cellHsize, removeUnseen, counts);
		} else if (scene->isPeriodic)
			share<true, false>(intrs, size, fast, sink, cellHsize, removeUnseen, counts);
		else
			share<false, false>(intrs, size, fast, sink, cellHsize, removeUnseen, counts);
		fused += counts[0];
		functor += counts[1];
		turnedHere += counts[2];
		inArrays += counts[3];
	}
	flush(threads);
	sumsPending     = false;
	fusedContacts   = fused;
	functorContacts = functor;
	turnedContacts  = turnedHere;
	arrayContacts   = inArrays;
	rowsDt = scene->dt;
	if (scene->isPeriodic && fast.arrayLaw) {
		if (!lastCell) lastCell = shared_ptr<Cell>(new Cell);
		*lastCell = *scene->cell; // (what a row written after this step needs of the cell: its hSize and shift velocity)
	}
	if (inArrays > 0) rowsBehind = true;
	if (fast.arrayLaw) {
		// the objects written now if anything may read or write them before this loop's next step: an
		// engine, or Python once this step ends the run (the last step of O.run(n), O.step(), O.pause()
		// already asked); then the next step refreshes the rows
		const bool lastStep = !Omega::instance().isRunning() || (scene->stopAtIter > 0 && scene->iter + 1 >= scene->stopAtIter)
		        || (scene->stopAtTime > 0 && scene->time + scene->dt >= scene->stopAtTime);
		if (lastStep || readerMayRun()) writeRows();
		else if (rowsBehind)
			leaveRowsBehind();
	}
}

} // namespace yade
