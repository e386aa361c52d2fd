// What the contact state's layout costs (issue 17): one step of the linear contact with type C over
// the same packing and the same arithmetic, once with the state in YADE's shape (an interaction, its
// geometry and its phys as three heap objects per contact, each body's state a heap object of its
// own, all reached through pointers and scattered over memory as a long run leaves them) and once in
// arrays of their own (structure of arrays, contacts walked in body order, as LIGGGHTS keeps them).
// The ratio is the gain a fused loop with its own contact storage could reach at most; the law's
// arithmetic is not the subject (it is the same in both).
// Run: build/contact_layout_bench --benchmark_min_time=1
#include "../pkg/rolling/RollingKernels.hpp"
#include <algorithm>
#include <benchmark/benchmark.h>
#include <memory>
#include <random>
#include <vector>

using namespace rolling::kernel;
using V = Vec3<double>;

namespace {
const double dt = 1e-6, radius = 1e-3, kn = 1e5, ks = 3e4, mu = 0.5, mur = 0.1, Cr = 1e-6, kr = 2.25 * kn * mur * mur * 0.25 * radius * radius;

// the contact's state and parameters, whatever holds them
struct State {
	V pos, vel, angVel, force, torque;
};
struct ContactState {
	V      normalPrev = V::Zero(), shearForce = V::Zero(), springTorque = V::Zero();
	double r1 = radius, r2 = radius;
};

// one contact: the geometry, the linear contact with its Coulomb cap, type C, the forces and torques
// on both bodies. false: the bodies are apart (a potential contact the collider keeps)
ROLLING_KERNEL_INLINE bool contactStep(State& b1, State& b2, ContactState& c)
{
	const V      d     = b2.pos - b1.pos;
	const double sum   = c.r1 + c.r2;
	const double dist2 = d.squaredNorm();
	if (dist2 >= sum * sum) return false;
	const double dist = std::sqrt(dist2);
	const V      n    = d / dist;
	const double pen  = sum - dist;
	const V      turnAxis  = c.normalPrev.cross(n);
	const double twistAngle = 0.5 * dt * (b1.angVel + b2.angVel).dot(n);
	// the shear force turned as ScGeom::rotate turns it
	c.shearForce -= c.shearForce.cross(turnAxis);
	c.shearForce -= c.shearForce.cross(twistAngle * n);
	const double a1 = c.r1 - 0.5 * pen, a2 = c.r2 - 0.5 * pen;
	const V      vRel = (b2.vel - a2 * b2.angVel.cross(n)) - (b1.vel + a1 * b1.angVel.cross(n));
	c.shearForce -= (ks * dt) * tangentialPart<double>(vRel, n);
	const double fn  = kn * pen;
	const double cap = mu * fn;
	if (c.shearForce.squaredNorm() > cap * cap) c.shearForce *= cap / c.shearForce.norm();
	const auto split = splitRelativeRotation<double>(V(b1.angVel - b2.angVel), n);
	carryWithContact<double>(c.springTorque, n, twistAngle);
	const auto step = epsdUpdate<double>(c.springTorque, split.omegaRolling, kr, mur * 0.5 * radius * fn, Cr, 1.0, dt);
	const V    M    = c.springTorque - step.dashpot * split.omegaRolling;
	const V    F    = c.shearForce - fn * n; // on body 1
	b1.force += F;
	b2.force -= F;
	b1.torque += a1 * n.cross(F) + M;
	b2.torque += a2 * n.cross(F) - M;
	c.normalPrev = n;
	return true;
}

// a jittered simple cubic lattice, its neighbour pairs (6 per sphere, overlapping by about 0.1 %)
struct Packing {
	std::vector<V>                   pos;
	std::vector<std::pair<int, int>> pairs; // in body order
	explicit Packing(int side)
	{
		std::mt19937                           rng(1);
		std::uniform_real_distribution<double> u(-1, 1);
		const double                           a = 2 * radius * 0.999;
		auto id = [side](int i, int j, int k) { return (i * side + j) * side + k; };
		for (int i = 0; i < side; ++i)
			for (int j = 0; j < side; ++j)
				for (int k = 0; k < side; ++k)
					pos.push_back(V(i * a, j * a, k * a) + 2e-4 * a * V(u(rng), u(rng), u(rng)));
		for (int i = 0; i < side; ++i)
			for (int j = 0; j < side; ++j)
				for (int k = 0; k < side; ++k) {
					if (i + 1 < side) pairs.emplace_back(id(i, j, k), id(i + 1, j, k));
					if (j + 1 < side) pairs.emplace_back(id(i, j, k), id(i, j + 1, k));
					if (k + 1 < side) pairs.emplace_back(id(i, j, k), id(i, j, k + 1));
				}
	}
	void init(State& s, size_t i) const
	{
		s.pos    = pos[i];
		s.vel    = 1e-3 * V(std::sin(1.0 * i), std::cos(2.0 * i), std::sin(3.0 * i));
		s.angVel = V(std::cos(1.5 * i), std::sin(2.5 * i), std::cos(0.5 * i));
		s.force = s.torque = V::Zero();
	}
};

// YADE's shape: per contact an Interaction (ids, pointers to its geometry and phys), an ScGeom and a
// phys, each on the heap and padded to a few hundred bytes, the order of YADE's objects (what the law
// reads sits among members it does not); each body's State on the heap, padded likewise. The
// objects are allocated in a shuffled order, as contacts made and broken over a long run leave them.
struct HeapInteraction {
	int                            id1, id2;
	std::shared_ptr<ContactState>  geom; // normalPrev, shear force: the law's history (ScGeom + phys in YADE)
	std::shared_ptr<char[]>        phys; // the rest of the phys object, touched as YADE's law touches it
	char                           rest[128];
};
constexpr size_t physBytes = 448, geomPadding = 256, statePadding = 320;
struct PaddedContact : ContactState {
	char padding[geomPadding];
};
struct PaddedState : State {
	char padding[statePadding];
};

// scattered: allocated in a shuffled order and visited in another (a long run's state); fresh: allocated
// and visited in body order (a packing just made, the best case of this layout); sorted: allocated
// scattered, visited in body order (what a loop could do by sorting its visit, without reallocating);
// compacted: bodies in body order, contacts in the container's (shuffled) order, allocated in the order
// they are visited (what reallocating them in the loop's order, or O.save then O.load, leaves)
enum class Heap { fresh, scattered, sorted, compacted };
void HeapObjects(benchmark::State& st, Heap heap)
{
	const bool scattered = heap != Heap::fresh;
	const Packing                             p(int(st.range(0)));
	std::mt19937                              rng(2);
	std::vector<size_t>                       order(p.pos.size());
	std::vector<std::unique_ptr<PaddedState>> owner(p.pos.size());
	for (size_t i = 0; i < order.size(); ++i)
		order[i] = i;
	if (scattered && heap != Heap::compacted) std::shuffle(order.begin(), order.end(), rng);
	for (size_t i : order) { // bodies allocated out of order when scattered
		owner[i] = std::make_unique<PaddedState>();
		p.init(*owner[i], i);
	}
	std::vector<size_t> corder(p.pairs.size());
	for (size_t i = 0; i < corder.size(); ++i)
		corder[i] = i;
	if (scattered) std::shuffle(corder.begin(), corder.end(), rng);
	std::vector<std::shared_ptr<HeapInteraction>> interactions(p.pairs.size());
	for (size_t i : corder) {
		auto I  = std::make_shared<HeapInteraction>();
		I->id1  = p.pairs[i].first;
		I->id2  = p.pairs[i].second;
		I->geom = std::make_shared<PaddedContact>();
		I->phys = std::shared_ptr<char[]>(new char[physBytes]());
		interactions[i] = I;
	}
	// the container's order: the collider's, not the bodies' (compacted: the order of allocation)
	if (heap == Heap::compacted) {
		std::vector<std::shared_ptr<HeapInteraction>> inAllocationOrder;
		for (size_t i : corder)
			inAllocationOrder.push_back(interactions[i]);
		interactions.swap(inAllocationOrder);
	} else if (scattered)
		std::shuffle(interactions.begin(), interactions.end(), rng);
	if (heap == Heap::sorted)
		std::sort(interactions.begin(), interactions.end(), [](const auto& a, const auto& b) { return a->id1 < b->id1 || (a->id1 == b->id1 && a->id2 < b->id2); });
	size_t real = 0;
	for (auto _ : st) {
		for (auto& I : interactions) {
			const std::shared_ptr<ContactState> geom = I->geom; // YADE's functors take shared_ptr copies
			State&                              b1   = *owner[I->id1];
			State&                              b2   = *owner[I->id2];
			real += contactStep(b1, b2, *geom);
			I->phys[0] ^= 1; // the law writes its phys (normal and shear force)
		}
		benchmark::ClobberMemory();
	}
	benchmark::DoNotOptimize(real);
	st.counters["contacts"] = double(p.pairs.size());
	st.SetItemsProcessed(st.iterations() * p.pairs.size());
}

void OwnArrays(benchmark::State& st)
{
	const Packing             p(int(st.range(0)));
	std::vector<State>        bodies(p.pos.size());
	std::vector<ContactState> contacts(p.pairs.size());
	std::vector<int>          id1(p.pairs.size()), id2(p.pairs.size());
	for (size_t i = 0; i < bodies.size(); ++i)
		p.init(bodies[i], i);
	for (size_t i = 0; i < p.pairs.size(); ++i) {
		id1[i] = p.pairs[i].first;
		id2[i] = p.pairs[i].second;
	}
	size_t real = 0;
	for (auto _ : st) {
		for (size_t i = 0; i < contacts.size(); ++i)
			real += contactStep(bodies[id1[i]], bodies[id2[i]], contacts[i]);
		benchmark::ClobberMemory();
	}
	benchmark::DoNotOptimize(real);
	st.counters["contacts"] = double(p.pairs.size());
	st.SetItemsProcessed(st.iterations() * p.pairs.size());
}
} // namespace

// 10, 22 and 32 spheres a side: 1,000, 10,648 and 32,768 spheres; 2,700, 30,492 and 95,232 contacts
BENCHMARK_CAPTURE(HeapObjects, fresh, Heap::fresh)->Arg(10)->Arg(22)->Arg(32);
BENCHMARK_CAPTURE(HeapObjects, scattered, Heap::scattered)->Arg(10)->Arg(22)->Arg(32);
BENCHMARK_CAPTURE(HeapObjects, sorted, Heap::sorted)->Arg(10)->Arg(22)->Arg(32);
BENCHMARK_CAPTURE(HeapObjects, compacted, Heap::compacted)->Arg(10)->Arg(22)->Arg(32);
BENCHMARK(OwnArrays)->Arg(10)->Arg(22)->Arg(32);
BENCHMARK_MAIN();
