// Pure arithmetic of the rolling-resistance classes of Ai et al. (2011), Powder Technol. 206:269.
// No YADE types: every function takes plain Eigen vectors and scalars, so the models are unit-tested
// and benchmarked without a scene, and the YADE adapters stay thin.
//
// Conventions (see docs/models.md): omegaRel = omega_1 - omega_2; n is the unit contact normal; torques
// returned here act on particle 1, particle 2 receives the opposite (types A, B, C). The sign of n
// does not matter for any of them.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

// The per-step kernels are inlined into each law's pass over a contact whatever GCC's growth limits
// decide: the laws have one copy per force slot and option set, GCC stops inlining into the larger
// ones, and a call per contact costs more than the kernel (docs/performance.md).
#if defined(__GNUC__)
#define ROLLING_KERNEL_INLINE inline __attribute__((always_inline))
#else
#define ROLLING_KERNEL_INLINE inline
#endif

namespace rolling { namespace kernel {

	template <class S> using Vec3 = Eigen::Matrix<S, 3, 1>;

	// Scalar functions found by argument-dependent lookup, so that a high-precision scalar (YADE's
	// multiprecision Real, boost::multiprecision) uses its own; plain floating types get std's.
	// (YADE's math:: namespace would tie the kernels to YADE's headers.)
	namespace scalar {
		template <class S> inline S sqrt(const S& x)
		{
			using std::sqrt;
			return sqrt(x);
		}
		template <class S> inline S abs(const S& x)
		{
			using std::abs;
			return abs(x);
		}
		template <class S> inline S copysign(const S& m, const S& s) { return s < 0 ? S(-abs(m)) : S(abs(m)); }
		template <class S> inline S min(const S& a, const S& b) { return b < a ? b : a; }
	} // namespace scalar

	// Dot product and norm in one fixed order, (x x' + y y') + z z', whatever Eigen's build options:
	// Eigen sums a 3-vector as x x' + (y y' + z z') when compiled with EIGEN_DONT_VECTORIZE (YADE's
	// flags) and in the other order when vectorised, so the paired SSE2 form of type D and the
	// comparison of D with A could only be bit for bit under one of them.
	template <class S> inline S dot3(const Vec3<S>& a, const Vec3<S>& b) { return a.x() * b.x() + a.y() * b.y() + a.z() * b.z(); }
	template <class S> inline S norm3(const Vec3<S>& a) { return scalar::sqrt(dot3(a, a)); }

	// Relative angular velocity split once per contact: rolling part (in the tangent plane) and
	// twist rate (about n). Every law reads these, none recomputes them.
	template <class S> struct ContactKinematics {
		Vec3<S> omegaRolling; // omega_t = omegaRel - (omegaRel.n) n   [rad/s]
		S       twistRate;    // omegaRel.n                             [rad/s]
	};

	template <class S> ROLLING_KERNEL_INLINE ContactKinematics<S> splitRelativeRotation(const Vec3<S>& omegaRel, const Vec3<S>& n)
	{
		const S twist = dot3(omegaRel, n);
		return ContactKinematics<S> { omegaRel - twist * n, twist };
	}

	template <class S> inline Vec3<S> tangentialPart(const Vec3<S>& v, const Vec3<S>& n) { return v - dot3(v, n) * n; }

	// ---------------------------------------------------------------------------------------------
	// Contact geometry and inertia
	// Rolling radius: r1 r2 / (r1 + r2) between particles; against a wall the particle's own radius.
	template <class S> inline S rollingRadius(S r1, S r2) { return r1 * r2 / (r1 + r2); }

	// Inertia of one particle about its contact point, I + m r^2 (parallel axes).
	template <class S> inline S inertiaAboutContact(S I, S m, S r) { return I + m * r * r; }

	// Series combination of the two particles' inertias about the contact point (Ai eq. for I_r).
	template <class S> inline S rollingInertia(S I1c, S I2c) { return 1 / (1 / I1c + 1 / I2c); }

	// ---------------------------------------------------------------------------------------------
	// Type C stiffness rules (reference "Type C"), k_r in N m/rad.
	enum class StiffnessRule { Ai2D = 0, Aigner3D = 1, ShearStiffness = 2, Factor = 3, Given = 4 };

	// The factor c of the rules k_r = c k_n mu_r^2 R_r^2 that have a fixed one (Ai2D, Aigner3D); NaN otherwise.
	template <class S> inline S stiffnessRuleFactor(StiffnessRule rule)
	{
		return rule == StiffnessRule::Ai2D ? S(3) : rule == StiffnessRule::Aigner3D ? S(2.25) : std::numeric_limits<S>::quiet_NaN();
	}

	template <class S> inline S rollingStiffness(StiffnessRule rule, S kn, S ks, S mur, S Rr, S factor, S given)
	{
		switch (rule) {
			case StiffnessRule::Ai2D:
			case StiffnessRule::Aigner3D: return stiffnessRuleFactor<S>(rule) * kn * mur * mur * Rr * Rr;
			case StiffnessRule::ShearStiffness: return ks * Rr * Rr;
			case StiffnessRule::Factor: return factor * kn * mur * mur * Rr * Rr;
			case StiffnessRule::Given: return given;
		}
		return std::numeric_limits<S>::quiet_NaN();
	}

	// Dashpot coefficient C_r = eta_r 2 sqrt(I_r k_r) [N m s/rad].
	template <class S> inline S rollingDampingCoefficient(S etaR, S Ir, S kr) { return etaR * 2 * scalar::sqrt(Ir * kr); }

	// Explicit (central-difference) stability limit of a damped oscillator with natural frequency
	// omega and damping ratio eta: dt < (2/omega)(sqrt(1+eta^2) - eta); the one formula of the stable
	// step (the time-step check and Python's stable_dt use it).
	template <class S> inline S stableTimeStepAt(S omega, S eta) { return 2 / omega * (scalar::sqrt(1 + eta * eta) - eta); }
	// The same for omega = sqrt(k/I). Infinite if k = 0.
	template <class S> inline S stableTimeStep(S k, S I, S eta)
	{
		if (!(k > 0)) return std::numeric_limits<S>::infinity();
		return stableTimeStepAt(scalar::sqrt(k / I), eta);
	}


	// ---------------------------------------------------------------------------------------------
	// Type A: directional constant torque M = -M^m omega_t/|omega_t|.
	// |omega_t| <= omegaThreshold gives zero torque (the direction is undefined at rest).
	// limitToStep: never let this torque alone reverse omega_t within one step, i.e.
	// |M| <= I_r |omega_t| / dt (off by default: it is not Ai's model).
	template <class S>
	ROLLING_KERNEL_INLINE Vec3<S> constantTorque(const Vec3<S>& omegaT, S capTorque, S omegaThreshold, bool limitToStep = false, S Ir = 0, S dt = 0)
	{
		const S w = norm3(omegaT);
		if (!(w > omegaThreshold)) return Vec3<S>::Zero();
		S m = capTorque;
		if (limitToStep) m = scalar::min(m, Ir * w / dt);
		return (-m / w) * omegaT;
	}

	// ---------------------------------------------------------------------------------------------
	// Type B: viscous M = -mu_rv R_r f_n |V| omega_t/|omega_t|, mu_rv in s/m, |V| a rolling speed in m/s.
	// Which speed is a choice (reference "Type B"); all reduce to r|omega| against a wall.
	enum class RollingSpeed { Objective = 0, RadiusWeighted = 1, SlidingRotational = 2 };

	template <class S>
	ROLLING_KERNEL_INLINE S rollingSpeed(RollingSpeed def, const Vec3<S>& omegaT, S Rr, const Vec3<S>& omega1, S r1, const Vec3<S>& omega2, S r2, const Vec3<S>& n)
	{
		switch (def) {
			case RollingSpeed::Objective: return Rr * omegaT.norm();
			case RollingSpeed::RadiusWeighted: return tangentialPart<S>(r1 * omega1 - r2 * omega2, n).norm();
			case RollingSpeed::SlidingRotational: return (r1 * omega1 + r2 * omega2).cross(n).norm();
		}
		return std::numeric_limits<S>::quiet_NaN();
	}

	template <class S> ROLLING_KERNEL_INLINE Vec3<S> viscousTorque(const Vec3<S>& omegaT, S murv, S Rr, S fn, S speed, S omegaThreshold)
	{
		const S w = omegaT.norm();
		if (!(w > omegaThreshold)) return Vec3<S>::Zero();
		return (-murv * Rr * fn * speed / w) * omegaT;
	}

	// The same with the objective speed R_r|omega_t|, whose |omega_t| cancels: M = -mu_rv R_r^2 f_n omega_t,
	// no square root. The guard compares squares (equal to |omega_t| > threshold unless |omega_t|^2 underflows).
	template <class S> ROLLING_KERNEL_INLINE Vec3<S> viscousTorqueObjective(const Vec3<S>& omegaT, S murv, S Rr, S fn, S omegaThreshold)
	{
		if (!(omegaT.squaredNorm() > omegaThreshold * omegaThreshold)) return Vec3<S>::Zero();
		return (-murv * Rr * Rr * fn) * omegaT;
	}

	// ---------------------------------------------------------------------------------------------
	// Type C: elastic-plastic spring-dashpot. springTorque (M^k) is the per-contact history.
	template <class S> struct EpsdStep {
		S       dashpot;         // M^d = -dashpot * omega_t: C_r below the cap, f C_r at it [N m s/rad]
		bool    fullyMobilised;  // |M^k| reached the cap this step
		S       plasticWork;     // energy dissipated by the radial return this step [J]
	};

	// Type C's M^k must be objective: carried with the contact at every step before its increment.
	// Onto the new tangent plane (the normal's tilt, to first order: v - (v.n)n), turned about n by the
	// pair's mean spin (v + a n x v with a = dt/2 (omega_1 + omega_2).n, first order, as YADE turns
	// the shear force), then given back the magnitude it had (the first-order turns change it by
	// O(angle^2) per step, which would accumulate). It needs no previous normal and no call into
	// ScGeom::rotate: the tilt is read off the new normal.
	template <class S> ROLLING_KERNEL_INLINE void carryWithContact(Vec3<S>& v, const Vec3<S>& n, S twistAngle)
	{
		const S mag2 = v.squaredNorm();
		v -= v.dot(n) * n;
		v += twistAngle * n.cross(v);
		const S newMag2 = v.squaredNorm(); // 0: v stays 0, no test needed
		if (newMag2 > 0) v *= scalar::sqrt(mag2 / newMag2);
	}

	// One step of the spring-dashpot on a springTorque already carried with the contact.
	// Dashpot = false compiles the dashpot out (the law runs that copy for contacts with C_r = 0).
	// plasticWork closes the step's energy balance: the work the particles do against the torque
	// applied, -M_new.omega_t dt = M_new.(M_trial - M_old)/k_r, minus the change of the stored energy,
	// (|M_new|^2 - |M_old|^2)/(2 k_r). Rolling on at the cap this is M^m (|M_trial| - M^m)/k_r (the
	// torque times the plastic rotation); with the cap falling at rest (f_n falls) it is the stored
	// energy released, (|M_old|^2 - M^m^2)/(2 k_r).
	template <class S, bool Dashpot = true>
	ROLLING_KERNEL_INLINE EpsdStep<S> epsdUpdate(Vec3<S>& springTorque, const Vec3<S>& omegaT, S kr, S capTorque, S Cr, S f, S dt)
	{
		const Vec3<S> before = springTorque;
		springTorque -= (kr * dt) * omegaT;
		// the dashpot is a coefficient, not a torque vector: the caller subtracts dashpot * omega_t
		// straight from the spring torque
		EpsdStep<S> out { Dashpot ? Cr : S(0), false, 0 };
		const S     m2 = springTorque.squaredNorm();
		if (m2 >= capTorque * capTorque) {
			out.fullyMobilised = true;
			if (Dashpot) out.dashpot = f * Cr;
			const S m          = scalar::sqrt(m2);
			if (m > 0) {
				springTorque *= capTorque / m;
				if (kr > 0) out.plasticWork = (capTorque * m - springTorque.dot(before)) / kr + (before.squaredNorm() - capTorque * capTorque) / (2 * kr);
			}
		}
		return out;
	}

	// Elastic energy stored in the rolling spring [J].
	template <class S> inline S springEnergy(const Vec3<S>& springTorque, S kr) { return kr > 0 ? springTorque.squaredNorm() / (2 * kr) : S(0); }

	// ---------------------------------------------------------------------------------------------
	// Type D (reconstructed): particle-based torque from the particle's own angular velocity,
	// -mu_r R_i f_n omega_i,t/|omega_i,t|, with no reaction on the partner. Only the tangential part
	// of omega_i is used so that rolling stays separate from twisting (documented choice).
	template <class S> ROLLING_KERNEL_INLINE Vec3<S> particleTorque(const Vec3<S>& omegaParticle, const Vec3<S>& n, S capTorque, S omegaThreshold)
	{
		return constantTorque<S>(tangentialPart<S>(omegaParticle, n), capTorque, omegaThreshold);
	}

	// Both particles' type D torques of one contact, particle i's capped at (mu_r r_i) f_n (r_i its
	// radius [m], f_n [N]; in type A's order of the product, so that D against a wall is A bit for
	// bit): particleTorque for each, the same operations in the same order, so the same values bit
	// for bit (tested). With SSE2 and double the two particles share each instruction
	// (one lane each): the two torques are independent and of equal shape, so D's arithmetic costs
	// about what type A's single torque does.
	template <class S> struct TorquePair {
		Vec3<S> onParticle1, onParticle2;
	};

	template <class S>
	ROLLING_KERNEL_INLINE TorquePair<S> particleTorques(const Vec3<S>& omega1, const Vec3<S>& omega2, const Vec3<S>& n, S mu, S fn, S r1, S r2, S omegaThreshold)
	{
		return TorquePair<S> { particleTorque<S>(omega1, n, mu * r1 * fn, omegaThreshold), particleTorque<S>(omega2, n, mu * r2 * fn, omegaThreshold) };
	}

#if defined(__SSE2__)
	template <>
	ROLLING_KERNEL_INLINE TorquePair<double> particleTorques<double>(
	        const Vec3<double>& omega1, const Vec3<double>& omega2, const Vec3<double>& n, double mu, double fn, double r1, double r2, double omegaThreshold)
	{
		// lane 0: particle 1, lane 1: particle 2
		const __m128d x = _mm_set_pd(omega2.x(), omega1.x()), y = _mm_set_pd(omega2.y(), omega1.y()), z = _mm_set_pd(omega2.z(), omega1.z());
		const __m128d nx = _mm_set1_pd(n.x()), ny = _mm_set1_pd(n.y()), nz = _mm_set1_pd(n.z());
		// tangential part omega - (omega.n) n, the dot summed as dot3 sums it: (x nx + y ny) + z nz
		const __m128d d  = _mm_add_pd(_mm_add_pd(_mm_mul_pd(x, nx), _mm_mul_pd(y, ny)), _mm_mul_pd(z, nz));
		const __m128d tx = _mm_sub_pd(x, _mm_mul_pd(d, nx)), ty = _mm_sub_pd(y, _mm_mul_pd(d, ny)), tz = _mm_sub_pd(z, _mm_mul_pd(d, nz));
		const __m128d w  = _mm_sqrt_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(tx, tx), _mm_mul_pd(ty, ty)), _mm_mul_pd(tz, tz)));
		// (-cap / w) t where w > threshold, else exactly +0. (mu r_i)(-f_n) is -((mu r_i) f_n) exactly. The
		// mask is applied last: a 0/0 or x/0 of a particle at rest is masked away, and a masked lane
		// is +0 as in constantTorque.
		const __m128d scale = _mm_div_pd(_mm_mul_pd(_mm_mul_pd(_mm_set1_pd(mu), _mm_set_pd(r2, r1)), _mm_set1_pd(-fn)), w);
		const __m128d moves = _mm_cmpgt_pd(w, _mm_set1_pd(omegaThreshold));
		const __m128d mx = _mm_and_pd(moves, _mm_mul_pd(scale, tx)), my = _mm_and_pd(moves, _mm_mul_pd(scale, ty)),
		              mz = _mm_and_pd(moves, _mm_mul_pd(scale, tz));
		TorquePair<double> out;
		out.onParticle1 = Vec3<double>(_mm_cvtsd_f64(mx), _mm_cvtsd_f64(my), _mm_cvtsd_f64(mz));
		out.onParticle2 = Vec3<double>(_mm_cvtsd_f64(_mm_unpackhi_pd(mx, mx)), _mm_cvtsd_f64(_mm_unpackhi_pd(my, my)), _mm_cvtsd_f64(_mm_unpackhi_pd(mz, mz)));
		return out;
	}
#endif

	// ---------------------------------------------------------------------------------------------
	// Twisting (3D, not in Ai): elastic-plastic spring about n, scalar torque stored per contact,
	// optional dashpot. Returns the dissipated plastic work; twistTorque is updated in place.
	template <class S> struct TwistStep {
		S dampingTorque;
		S plasticWork;
	};

	template <class S> ROLLING_KERNEL_INLINE TwistStep<S> twistUpdate(S& twistTorque, S twistRate, S ktw, S capTorque, S Ctw, S dt)
	{
		const S before = twistTorque;
		twistTorque -= ktw * twistRate * dt;
		TwistStep<S> out { -Ctw * twistRate, 0 };
		const S      m = scalar::abs(twistTorque);
		if (m > capTorque) {
			// the balance of the step, as in epsdUpdate: work against the torque applied minus the change of stored energy
			const S applied = scalar::copysign(capTorque, twistTorque);
			if (ktw > 0) out.plasticWork = (capTorque * m - applied * before) / ktw + (before * before - capTorque * capTorque) / (2 * ktw);
			twistTorque = applied;
			out.dampingTorque = 0; // like the rolling dashpot with f = 0 at full mobilisation
		}
		return out;
	}

}} // namespace rolling::kernel
