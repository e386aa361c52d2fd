// ns per contact update of each rolling kernel, with and without its optional effects.
// Run: build/kernel_bench --benchmark_min_time=0.3
#include "../pkg/rolling/RollingKernels.hpp"
#include <benchmark/benchmark.h>
#include <vector>

using namespace rolling::kernel;
using V = Vec3<double>;

namespace {
struct Contacts {
	std::vector<V> n, w, w1, w2, Mk;
	std::vector<double> Mt;
	explicit Contacts(size_t N) : n(N), w(N), w1(N), w2(N), Mk(N, V::Zero()), Mt(N, 0)
	{
		for (size_t i = 0; i < N; ++i) {
			n[i]  = V(std::sin(0.1 * i), std::cos(0.1 * i), 0.3).normalized();
			w1[i] = V(0.3 * std::cos(0.7 * i), 0.2, -0.1 * std::sin(0.3 * i));
			w2[i] = V(-0.1, 0.05 * std::cos(0.2 * i), 0.2);
			w[i]  = w1[i] - w2[i];
		}
	}
};
constexpr size_t N = 4096;
const double     dt = 1e-5, cap = 1e-4, kr = 1e-2, Cr = 1e-5, Ir = 1e-9, thr = 1e-12;

void A(benchmark::State& st, bool limiter)
{
	Contacts c(N);
	for (auto _ : st)
		for (size_t i = 0; i < N; ++i) {
			auto k = splitRelativeRotation<double>(c.w[i], c.n[i]);
			benchmark::DoNotOptimize(constantTorque<double>(k.omegaRolling, cap, thr, limiter, Ir, dt));
		}
	st.SetItemsProcessed(st.iterations() * N);
}
void B(benchmark::State& st, RollingSpeed def)
{
	Contacts c(N);
	for (auto _ : st)
		for (size_t i = 0; i < N; ++i) {
			auto k = splitRelativeRotation<double>(c.w[i], c.n[i]);
			if (def == RollingSpeed::Objective) // as the law does: |omega_t| cancels
				benchmark::DoNotOptimize(viscousTorqueObjective<double>(k.omegaRolling, 0.3, 0.0025, 0.01, thr));
			else {
				const double s = rollingSpeed<double>(def, k.omegaRolling, 0.0025, c.w1[i], 0.005, c.w2[i], 0.005, c.n[i]);
				benchmark::DoNotOptimize(viscousTorque<double>(k.omegaRolling, 0.3, 0.0025, 0.01, s, thr));
			}
		}
	st.SetItemsProcessed(st.iterations() * N);
}
void C(benchmark::State& st, double damping, bool twist)
{
	Contacts c(N);
	for (auto _ : st)
		for (size_t i = 0; i < N; ++i) {
			auto k    = splitRelativeRotation<double>(c.w[i], c.n[i]);
			carryWithContact<double>(c.Mk[i], c.n[i], 1e-5);
			auto step = epsdUpdate<double>(c.Mk[i], k.omegaRolling, kr, cap, damping, 0.0, dt);
			benchmark::DoNotOptimize(step);
			if (damping != 0) benchmark::DoNotOptimize(Eigen::Vector3d(c.Mk[i] - step.dashpot * k.omegaRolling)); // the applied torque, as the law
			if (twist) benchmark::DoNotOptimize(twistUpdate<double>(c.Mt[i], k.twistRate, kr, cap, damping, dt));
		}
	st.SetItemsProcessed(st.iterations() * N);
}
void D(benchmark::State& st)
{
	Contacts c(N);
	for (auto _ : st)
		for (size_t i = 0; i < N; ++i) {
			benchmark::DoNotOptimize(particleTorque<double>(c.w1[i], c.n[i], cap, thr));
			benchmark::DoNotOptimize(particleTorque<double>(c.w2[i], c.n[i], cap, thr));
		}
	st.SetItemsProcessed(st.iterations() * N);
}
// what the law calls: both torques at once (SSE2 lanes)
void Dpair(benchmark::State& st)
{
	Contacts c(N);
	for (auto _ : st)
		for (size_t i = 0; i < N; ++i)
			benchmark::DoNotOptimize(particleTorques<double>(c.w1[i], c.w2[i], c.n[i], 0.2, cap, 1.0, 1.0, thr));
	st.SetItemsProcessed(st.iterations() * N);
}
} // namespace

BENCHMARK_CAPTURE(A, plain, false);
BENCHMARK_CAPTURE(A, limiter, true);
BENCHMARK_CAPTURE(B, objective, RollingSpeed::Objective);
BENCHMARK_CAPTURE(B, radiusWeighted, RollingSpeed::RadiusWeighted);
BENCHMARK_CAPTURE(C, spring_only, 0.0, false);
BENCHMARK_CAPTURE(C, with_dashpot, Cr, false);
BENCHMARK_CAPTURE(C, with_dashpot_twisting, Cr, true);
BENCHMARK(D);
BENCHMARK(Dpair);
BENCHMARK_MAIN();
