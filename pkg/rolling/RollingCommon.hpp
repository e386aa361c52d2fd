// The module's internal helpers, shared by its translation units (not installed, not for users):
// the kernels' namespace, the inlining attributes of the per-contact code, the parameter checks and
// small geometric helpers.
#pragma once
#include "RollingKernels.hpp"
#include <core/Scene.hpp>
#include <pkg/common/Sphere.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace yade {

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
	inline void requireRange(const char* cls, const char* name, Real v, Real lo, Real hi, bool loOpen = false)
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

	inline kr::StiffnessRule parseStiffnessRule(const std::string& s, bool twoD)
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

	inline kr::RollingSpeed parseRollingSpeed(const std::string& s)
	{
		if (s == "objective") return kr::RollingSpeed::Objective;
		if (s == "radiusWeighted") return kr::RollingSpeed::RadiusWeighted;
		if (s == "slidingRotational") return kr::RollingSpeed::SlidingRotational;
		throw std::invalid_argument(
		        "Law2_ScGeom_ViscousRollingPhys_ViscousRolling.rollingSpeed = '" + s
		        + "' is not one of 'objective', 'radiusWeighted', 'slidingRotational'.");
	}

	// Two inertias in series, where an infinite one (wall, fixed body) drops out; inf if both are.
	inline Real inSeries(Real a, Real b)
	{
		if (std::isinf(static_cast<double>(a))) return b;
		if (std::isinf(static_cast<double>(b))) return a;
		return kr::rollingInertia(a, b);
	}

	// Radius of a body if it is a sphere, 0 otherwise (facet, box, wall).
	inline Real sphereRadius(const Body& b)
	{
		const Sphere* s = dynamic_cast<const Sphere*>(b.shape.get());
		return s ? s->radius : 0;
	}
} // namespace

} // namespace yade
