// Unit tests of the pure rolling-resistance kernels (no YADE).
#include "../../pkg/rolling/RollingKernels.hpp"
#include <gtest/gtest.h>
#include <array>
#include <cstdlib>
#include <cstring>
#include <vector>

using namespace rolling::kernel;
using V = Vec3<double>;

namespace {
const V    ez(0, 0, 1);
const double dt = 1e-5;
} // namespace

TEST(Kinematics, SplitsRollingAndTwist)
{
	const auto k = splitRelativeRotation<double>(V(1, 2, 3), ez);
	EXPECT_DOUBLE_EQ(k.twistRate, 3);
	EXPECT_DOUBLE_EQ(k.omegaRolling.z(), 0);
	EXPECT_DOUBLE_EQ(k.omegaRolling.x(), 1);
	EXPECT_DOUBLE_EQ(k.omegaRolling.y(), 2);
	// independent of the normal's sign
	const auto k2 = splitRelativeRotation<double>(V(1, 2, 3), -ez);
	EXPECT_TRUE(k2.omegaRolling.isApprox(k.omegaRolling));
}

TEST(Geometry, RollingRadiusAndInertia)
{
	EXPECT_DOUBLE_EQ(rollingRadius(2.0, 2.0), 1.0);
	EXPECT_DOUBLE_EQ(rollingRadius(1.0, 3.0), 0.75);
	const double m = 2, r = 0.5, I = 0.4 * m * r * r; // sphere
	EXPECT_DOUBLE_EQ(inertiaAboutContact(I, m, r), 1.4 * m * r * r);
	// equal particles in series: half of one
	EXPECT_DOUBLE_EQ(rollingInertia(3.0, 3.0), 1.5);
	EXPECT_NEAR(rollingInertia(1.0, 1e12), 1.0, 1e-11);
}

TEST(Stiffness, EveryRule)
{
	// k_n = 1e5 N/m, k_s = 3e4 N/m, mu_r = 0.2, R_r = 2 mm: k_n mu_r^2 R_r^2 = 1e5 * 0.04 * 4e-6 = 0.016 N m/rad
	const double kn = 1e5, ks = 3e4, mur = 0.2, Rr = 2e-3;
	EXPECT_NEAR(rollingStiffness(StiffnessRule::Ai2D, kn, ks, mur, Rr, 0.0, 0.0), 0.048, 1e-15);
	EXPECT_NEAR(rollingStiffness(StiffnessRule::Aigner3D, kn, ks, mur, Rr, 0.0, 0.0), 0.036, 1e-15);
	EXPECT_NEAR(rollingStiffness(StiffnessRule::ShearStiffness, kn, ks, mur, Rr, 0.0, 0.0), 0.12, 1e-15);
	EXPECT_NEAR(rollingStiffness(StiffnessRule::Factor, kn, ks, mur, Rr, 1.7, 0.0), 0.0272, 1e-15);
	EXPECT_EQ(rollingStiffness(StiffnessRule::Given, kn, ks, mur, Rr, 0.0, 42.0), 42.0);
	// Ai's 2D rule puts the rolling oscillator of a disc on a wall at omega_r/omega_n = sqrt(2) mu_r
	// (reference, "Time step"): disc m = 1, r = 1, I = 1/2, about the contact I_r = 3/2, R_r = r
	const double k_r = rollingStiffness(StiffnessRule::Ai2D, kn, ks, mur, 1.0, 0.0, 0.0);
	EXPECT_NEAR(std::sqrt(k_r / 1.5) / std::sqrt(kn / 1.0), std::sqrt(2.0) * mur, 1e-14);
}

// The kernels compile and compute with another scalar type (a high-precision YADE build): long
// double, checked against the double results.
TEST(Scalar, KernelsInLongDouble)
{
	using L  = long double;
	using VL = Vec3<L>;
	const VL n(0, 0, 1), w(0.3L, -0.2L, 0.1L);
	const auto k = splitRelativeRotation<L>(w, n);
	EXPECT_NEAR(static_cast<double>(k.twistRate), 0.1, 1e-18);
	const VL A = constantTorque<L>(k.omegaRolling, 2.0L, 1e-12L, true, 1.0L, 1e-3L);
	EXPECT_NEAR(static_cast<double>(A.norm()), 2.0, 1e-15);
	VL         Mk(0.5L, 0, 0);
	carryWithContact<L>(Mk, n, 1e-3L);
	const auto step = epsdUpdate<L>(Mk, k.omegaRolling, 10.0L, 0.4L, 0.1L, 0.0L, 1e-3L);
	EXPECT_TRUE(step.fullyMobilised);
	EXPECT_NEAR(static_cast<double>(Mk.norm()), 0.4, 1e-15);
	L          Mt = 0;
	const auto tw = twistUpdate<L>(Mt, 100.0L, 1e3L, 0.5L, 0.1L, 1e-2L);
	EXPECT_NEAR(static_cast<double>(Mt), -0.5, 1e-15);
	EXPECT_GT(static_cast<double>(tw.plasticWork), 0);
	const auto D = particleTorques<L>(w, -w, n, 0.2L, 3.0L, 1.0L, 2.0L, 1e-12L);
	EXPECT_NEAR(static_cast<double>(D.onParticle2.norm()), 1.2, 1e-15);
	EXPECT_NEAR(static_cast<double>(stableTimeStep<L>(4.0L, 1.0L, 0.0L)), 1.0, 1e-18);
}

TEST(Stability, DampedOscillatorLimit)
{
	// undamped: 2/omega; with eta: (2/omega)(sqrt(1+eta^2)-eta)
	EXPECT_DOUBLE_EQ(stableTimeStep(4.0, 1.0, 0.0), 1.0);
	EXPECT_NEAR(stableTimeStep(4.0, 1.0, 0.3), std::sqrt(1.09) - 0.3, 1e-15);
	EXPECT_TRUE(std::isinf(stableTimeStep(0.0, 1.0, 0.3)));
	EXPECT_DOUBLE_EQ(rollingDampingCoefficient(0.5, 2.0, 8.0), 4.0);
}

TEST(TypeA, OpposesRollingWithCapMagnitude)
{
	const V w(3, -4, 0);
	const V M = constantTorque<double>(w, 2.0, 1e-12);
	EXPECT_NEAR(M.norm(), 2.0, 1e-15);
	EXPECT_NEAR(M.dot(w) / w.norm(), -2.0, 1e-15); // exactly opposite
}

TEST(TypeA, ZeroVelocityGuard)
{
	EXPECT_EQ(constantTorque<double>(V::Zero(), 2.0, 0.0), V::Zero());
	EXPECT_EQ(constantTorque<double>(V(1e-13, 0, 0), 2.0, 1e-12), V::Zero());
	EXPECT_NE(constantTorque<double>(V(1e-11, 0, 0), 2.0, 1e-12), V::Zero());
}

TEST(TypeA, LimiterNeverReversesWithinAStep)
{
	const double Ir = 1e-8, w = 1e-3;
	const V      M = constantTorque<double>(V(w, 0, 0), 1.0, 0.0, true, Ir, dt);
	// the limited torque brings omega exactly to zero, not past it
	EXPECT_NEAR(w + M.x() / Ir * dt, 0.0, 1e-15);
	// a fast rotation is not limited
	EXPECT_NEAR(constantTorque<double>(V(1e6, 0, 0), 1.0, 0.0, true, Ir, dt).norm(), 1.0, 1e-15);
	// off by default: chatter-size reversal allowed
	EXPECT_NEAR(constantTorque<double>(V(w, 0, 0), 1.0, 0.0).norm(), 1.0, 1e-15);
}

TEST(TypeB, LinearInOmegaAndSmoothThroughZero)
{
	const double murv = 0.3, Rr = 0.005, fn = 0.01;
	const V      w(2, 0, 0);
	const double s = rollingSpeed<double>(RollingSpeed::Objective, w, Rr, V::Zero(), 0, V::Zero(), 0, ez);
	EXPECT_DOUBLE_EQ(s, Rr * 2);
	const V M1 = viscousTorque<double>(w, murv, Rr, fn, s, 0.0);
	EXPECT_NEAR(M1.x(), -murv * Rr * Rr * fn * 2, 1e-20);
	const V    w2 = 0.5 * w;
	const V    M2 = viscousTorque<double>(w2, murv, Rr, fn, rollingSpeed<double>(RollingSpeed::Objective, w2, Rr, V::Zero(), 0, V::Zero(), 0, ez), 0.0);
	EXPECT_NEAR(M2.x(), 0.5 * M1.x(), 1e-20);
}

TEST(TypeB, ObjectiveShortcutEqualsTheGeneralForm)
{
	// the law uses the square-root-free form for the default speed; it must be the same torque
	const double murv = 0.3, Rr = 0.005, fn = 0.01, thr = 1e-12;
	for (const V& w : { V(2, 0, 0), V(-1e-3, 4e-4, 0), V(3e2, -7e1, 0) }) {
		const V general  = viscousTorque<double>(w, murv, Rr, fn, rollingSpeed<double>(RollingSpeed::Objective, w, Rr, V::Zero(), 0, V::Zero(), 0, ez), thr);
		const V shortcut = viscousTorqueObjective<double>(w, murv, Rr, fn, thr);
		EXPECT_LE((shortcut - general).norm(), 4e-16 * general.norm());
	}
	// the zero-velocity guard at the same place: just above it a torque, at it none
	EXPECT_GT(viscousTorqueObjective<double>(V(1.01e-12, 0, 0), murv, Rr, fn, thr).norm(), 0.0);
	EXPECT_EQ(viscousTorqueObjective<double>(V(1e-12, 0, 0), murv, Rr, fn, thr).norm(), 0.0);
	EXPECT_EQ(viscousTorque<double>(V(1e-12, 0, 0), murv, Rr, fn, Rr * 1e-12, thr).norm(), 0.0);
}

TEST(TypeB, SpeedDefinitionsAgreeAgainstAWall)
{
	const double r = 0.005;
	const V      w1(0, 7, 0), n(0, 0, 1);
	const V      wt = splitRelativeRotation<double>(w1, n).omegaRolling;
	const double a  = rollingSpeed<double>(RollingSpeed::Objective, wt, r, w1, r, V::Zero(), 0, n);
	const double b  = rollingSpeed<double>(RollingSpeed::RadiusWeighted, wt, r, w1, r, V::Zero(), 0, n);
	const double c  = rollingSpeed<double>(RollingSpeed::SlidingRotational, wt, r, w1, r, V::Zero(), 0, n);
	EXPECT_DOUBLE_EQ(a, r * 7);
	EXPECT_DOUBLE_EQ(b, r * 7);
	EXPECT_DOUBLE_EQ(c, r * 7);
}

TEST(TypeC, ElasticIncrementAndDashpotBelowCap)
{
	V            Mk   = V::Zero();
	const double kr   = 10, Cr = 0.2, cap = 1.0;
	const V      w(1, 0, 0);
	const auto   step = epsdUpdate<double>(Mk, w, kr, cap, Cr, 0.0, dt);
	EXPECT_NEAR(Mk.x(), -1e-4, 1e-18); // 10 N m/rad x 1 rad/s x 1e-5 s
	EXPECT_FALSE(step.fullyMobilised);
	EXPECT_NEAR((-step.dashpot * w).x(), -0.2, 1e-18); // C_r x 1 rad/s, below the cap
	EXPECT_EQ(step.plasticWork, 0.0);
}

TEST(TypeC, CapAndRadialReturnWithPlasticWork)
{
	V            Mk = V(0.9, 0, 0);
	const double kr = 1e4, cap = 1.0;
	const V      w(0, -1, 0); // pushes M^k along +y
	const auto   step = epsdUpdate<double>(Mk, w, kr, cap, 0.0, 0.0, 0.1);
	// trial (0.9, 1000): radial return keeps direction, magnitude = cap
	EXPECT_NEAR(Mk.norm(), cap, 1e-14);
	const V trial(0.9, 1000, 0);
	EXPECT_TRUE(Mk.normalized().isApprox(trial.normalized(), 1e-14));
	EXPECT_TRUE(step.fullyMobilised);
	// energy balance of the step: the work done against the torque applied, -M.omega dt = 0.1 M_y
	// [J], minus the rise of the stored energy, (1 - 0.81)/(2 1e4) = 9.5e-6 J
	EXPECT_NEAR(step.plasticWork, 0.1 * Mk.y() - 9.5e-6, 1e-15);
	EXPECT_NEAR(step.plasticWork, 0.0999905, 1e-7);
}

TEST(TypeC, FSwitchAtFullMobilisation)
{
	const double kr = 1e4, cap = 1e-3, Cr = 2.0;
	const V      w(5, 0, 0);
	for (double f : { 0.0, 0.5, 1.0 }) {
		V          Mk   = V(-cap, 0, 0);
		const auto step = epsdUpdate<double>(Mk, w, kr, cap, Cr, f, dt);
		EXPECT_TRUE(step.fullyMobilised);
		EXPECT_NEAR((-step.dashpot * w).x(), -f * Cr * 5, 1e-14) << "f=" << f;
	}
}

TEST(TypeC, StoredTorqueReprojectedWhenNormalTurns)
{
	V            Mk = V(0.5, 0, 0);
	const double a  = 0.3; // normal turns by 0.3 rad in the x-z plane
	const V      n(std::sin(a), 0, std::cos(a));
	carryWithContact<double>(Mk, n, 0.0);
	epsdUpdate<double>(Mk, V::Zero(), 1.0, 10.0, 0.0, 0.0, dt);
	EXPECT_NEAR(Mk.dot(n), 0.0, 1e-15);  // in the new tangent plane
	EXPECT_NEAR(Mk.norm(), 0.5, 1e-15);  // magnitude kept
	EXPECT_GT(Mk.x(), 0);                // still pointing the same way
}

TEST(TypeC, ReprojectionKeepsZeroAndSmallTilts)
{
	const V n = V(0.1, -0.2, 1).normalized();
	V       zero = V::Zero();
	carryWithContact<double>(zero, n, 1e-3);
	EXPECT_EQ(zero, V::Zero()); // a spring at rest stays exactly at rest (no test on |v| = 0 inside)
	// a tilt of 1e-5 rad per step, the usual size: the magnitude is restored to round-off and the
	// direction is the tangential one
	const double a = 1e-5;
	const V      t = (V(1, 0, 0) - n.x() * n).normalized();
	V            v = 0.7 * (std::cos(a) * t + std::sin(a) * n);
	carryWithContact<double>(v, n, 0.0);
	EXPECT_NEAR(v.dot(n), 0.0, 1e-16);
	EXPECT_NEAR((v - 0.7 * t).norm(), 0.0, 4e-16);
}

TEST(TypeC, ZeroNormalForceReleasesSpring)
{
	// the cap falls to zero: the spring is emptied, and all it stored, (0.25 + 0.01)/(2 x 1) = 0.13 J,
	// is dissipated (before the review's fix it vanished from the books)
	V          Mk   = V(0.5, 0.1, 0);
	const auto step = epsdUpdate<double>(Mk, V::Zero(), 1.0, 0.0, 0.0, 0.0, dt);
	EXPECT_EQ(Mk.norm(), 0.0);
	EXPECT_NEAR(step.plasticWork, 0.13, 1e-15);
}

// Objectivity (review): a loaded contact turning rigidly carries M^k with it.
TEST(TypeC, StoredTorqueTurnsWithTheTwistOfThePair)
{
	// the pair spins together about n = z at 50 rad/s for 0.2 s, no relative rolling: M^k must turn
	// by 10 rad about z, magnitude kept
	const double w = 50, h = 1e-5;
	const int    steps = 20000;
	V            Mk(0.3, 0, 0);
	for (int i = 0; i < steps; ++i) {
		carryWithContact<double>(Mk, ez, 0.5 * h * (w + w));
		epsdUpdate<double>(Mk, V::Zero(), 1.0, 10.0, 0.0, 0.0, h);
	}
	// the first-order rotation (YADE's form) turns by atan(w h) per step, not w h: (w h)^3/3 = 4e-11
	// rad less per step, 8e-7 rad over the run; the direction is that to round-off, the angle 10 rad
	// to 1e-6, the magnitude to round-off
	const double turned = steps * std::atan(w * h), angle = w * h * steps;
	EXPECT_NEAR((Mk - 0.3 * V(std::cos(turned), std::sin(turned), 0)).norm(), 0.0, 1e-12);
	EXPECT_NEAR((Mk - 0.3 * V(std::cos(angle), std::sin(angle), 0)).norm(), 0.0, 1e-6 * 0.3);
	EXPECT_NEAR(Mk.norm(), 0.3, 1e-11 * 0.3);
}

TEST(TypeC, StoredTorqueTurnsWithTheNormal)
{
	// the contact turns about y (an axis in the tangent plane) by 1 rad in 1e5 steps: n goes from z
	// towards x, and M^k = (0.2, 0, 0) must end at 0.2 (cos 1, 0, -sin 1)
	const int    steps = 100000;
	const double da    = 1.0 / steps;
	V            Mk(0.2, 0, 0), n = ez;
	for (int i = 1; i <= steps; ++i) {
		const V nNew(std::sin(i * da), 0, std::cos(i * da));
		carryWithContact<double>(Mk, nNew, 0.0);
		epsdUpdate<double>(Mk, V::Zero(), 1.0, 10.0, 0.0, 0.0, dt);
		n = nNew;
	}
	EXPECT_NEAR((Mk - 0.2 * V(std::cos(1.0), 0, -std::sin(1.0))).norm(), 0.0, 1e-10);
	EXPECT_NEAR(Mk.norm(), 0.2, 1e-11 * 0.2); // round-off of 1e5 rescalings
}

TEST(TypeC, FallingCapCountsTheReleasedEnergy)
{
	// f_n halves at rest (no rotation): the spring energy above the new cap is dissipated, all of it
	V          Mk(0.8, 0, 0);
	const auto step = epsdUpdate<double>(Mk, V::Zero(), 2.0, 0.4, 0.0, 0.0, dt);
	EXPECT_NEAR(Mk.norm(), 0.4, 1e-15);
	EXPECT_NEAR(step.plasticWork, (0.64 - 0.16) / 4, 1e-15); // = E_before - E_after
}

TEST(TypeC, SpringEnergy)
{
	EXPECT_DOUBLE_EQ(springEnergy<double>(V(3, 4, 0), 5.0), 2.5);
	EXPECT_EQ(springEnergy<double>(V(3, 4, 0), 0.0), 0.0);
}

TEST(TypeD, OwnAngularVelocityTangentialPartOnly)
{
	// spin about the normal gives no torque (rolling kept separate from twisting)
	EXPECT_EQ(particleTorque<double>(V(0, 0, 3), ez, 1.0, 1e-12), V::Zero());
	const V M = particleTorque<double>(V(2, 0, 3), ez, 1.0, 1e-12);
	EXPECT_NEAR(M.x(), -1.0, 1e-15);
	EXPECT_NEAR(M.z(), 0.0, 1e-15);
}

// The paired (SSE2) form must be the scalar one, bit for bit: the law uses the pair, the docs and
// the other tests describe the scalar. Covers spins at rest, below and at the threshold, about the
// normal only, a zero radius (a wall) and random spins on random normals.
TEST(TypeD, PairIsTheScalarBitForBit)
{
	const double thr = 1e-12;
	std::vector<std::array<V, 3>> cases = { { V::Zero(), V(2, 0, 3), ez }, { V(0, 0, 5), V(1e-13, 0, 0), ez },
		                                    { V(thr, 0, 0), V(-4, 1, 0), ez }, { V(1, -2, 3), V(-3, 2, 1), V(1, 1, 1).normalized() } };
	std::srand(7);
	auto uniform = [] { return 2.0 * std::rand() / RAND_MAX - 1; };
	for (int i = 0; i < 1000; ++i)
		cases.push_back({ V(uniform(), uniform(), uniform()) * std::pow(10.0, 6 * uniform()), V(uniform(), uniform(), uniform()),
		                  V(uniform(), uniform(), uniform()).normalized() });
	for (const auto& k : cases)
		for (double r2 : { 0.0, 0.7 }) {
			const double mu = 0.3, fn = 1.7, r1 = 1.3;
			const auto   pair = particleTorques<double>(k[0], k[1], k[2], mu, fn, r1, r2, thr);
			const V      one = particleTorque<double>(k[0], k[2], mu * r1 * fn, thr), two = particleTorque<double>(k[1], k[2], mu * r2 * fn, thr);
			EXPECT_EQ(std::memcmp(pair.onParticle1.data(), one.data(), sizeof(V)), 0) << k[0].transpose() << " | " << k[2].transpose();
			EXPECT_EQ(std::memcmp(pair.onParticle2.data(), two.data(), sizeof(V)), 0) << k[1].transpose() << " | " << k[2].transpose();
		}
}

TEST(Twisting, SpringCapAndDashpot)
{
	double     Mt   = 0;
	auto       step = twistUpdate<double>(Mt, 2.0, 100.0, 1.0, 0.5, dt);
	EXPECT_NEAR(Mt, -100 * 2 * dt, 1e-15);
	EXPECT_NEAR(step.dampingTorque, -1.0, 1e-15);
	Mt   = -0.99;
	step = twistUpdate<double>(Mt, 100.0, 100.0, 1.0, 0.5, 1e-2);
	EXPECT_DOUBLE_EQ(Mt, -1.0);
	// balance: work against the torque applied, -(-1) x 100 rad/s x 1e-2 s = 1 J, minus the rise of
	// the stored energy, (1 - 0.99^2)/(2 100) = 9.95e-5 J
	EXPECT_NEAR(step.plasticWork, 1.0 - 9.95e-5, 1e-12);
	EXPECT_EQ(step.dampingTorque, 0.0);
}
