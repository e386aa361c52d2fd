// Which Ip2 goes with which Law2 and loop (Ip2_RollingMat_RollingMat_RollingPhys, RollingIp2.hpp): the
// check of a scene's engines (checkEngines, models.check_engines) and of each new contact's law. Apart
// from RollingIp2.cpp, so that the Ip2s do not depend on the laws' header.
#include "FusedInteractionLoop.hpp"
#include "RollingCommon.hpp"
#include "RollingInputError.hpp"
#include "RollingIp2.hpp"
#include "RollingLaws.hpp"

#include <core/InteractionLoop.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <vector>

namespace yade {

void Ip2_RollingMat_RollingMat_RollingPhys::pyCheckEngines(const std::vector<shared_ptr<Engine>>& engines)
{
	auto joined = [](const std::vector<std::string>& names) {
		std::string out;
		for (const auto& n : names)
			out += (out.empty() ? "" : ", ") + n;
		return out.empty() ? std::string("none") : out;
	};
	for (size_t at = 0; at < engines.size(); at++) {
		const auto* loop = dynamic_cast<const InteractionLoop*>(engines[at].get());
		if (!loop) continue;
		std::vector<std::string> laws, ours;
		for (const auto& f : loop->lawDispatcher->functors) {
			laws.push_back(f->getClassName());
			if (typeid(*f) == typeid(Law2_ScGeom_RollingPhys_Rolling))
				throw std::invalid_argument("InteractionLoop: Law2_ScGeom_RollingPhys_Rolling is a base class; use the Law2 of one of the classes A-D.");
			if (dynamic_cast<const Law2_ScGeom_RollingPhys_Rolling*>(f.get())) ours.push_back(f->getClassName());
		}
		for (const auto& f : loop->physDispatcher->functors) {
			const auto* ip2 = dynamic_cast<const Ip2_RollingMat_RollingMat_RollingPhys*>(f.get());
			if (!ip2) continue;
			if (typeid(*f) == typeid(Ip2_RollingMat_RollingMat_RollingPhys))
				throw std::invalid_argument("InteractionLoop: Ip2_RollingMat_RollingMat_RollingPhys is a base class; use the Ip2 of one of the classes A-D.");
			ours.push_back(f->getClassName());
			if (std::find(laws.begin(), laws.end(), ip2->lawName()) == laws.end())
				throw std::invalid_argument(
				        "InteractionLoop: " + f->getClassName() + " makes phys that only " + ip2->lawName() + " handles, and the loop's Law2 functors are "
				        + joined(laws) + ". Pair each Ip2 with its own Law2 (its lawClass).");
		}
		if (ours.empty()) continue;
		if (at + 1 == engines.size() && !dynamic_cast<const FusedInteractionLoop*>(loop))
			throw std::invalid_argument(RollingInputError::lastEngineRefusal(joined(ours)));
		const std::vector<std::string> allowed = acceptedGeometryFunctors();
		std::vector<std::string>       bad;
		for (const auto& f : loop->geomDispatcher->functors)
			if (std::find(allowed.begin(), allowed.end(), f->getClassName()) == allowed.end()) bad.push_back(f->getClassName());
		if (!bad.empty())
			throw std::invalid_argument("InteractionLoop: the yade-rolling functors (" + joined(ours) + ") cannot use the geometry of " + joined(bad)
			                            + "; allowed Ig2 functors: " + joined(allowed));
	}
}

std::string Ip2_RollingMat_RollingMat_RollingPhys::checkLawFor(const shared_ptr<IPhys>& phys, Interaction& I) const
{
	// the InteractionLoop this functor runs in (none: called from elsewhere, nothing to check)
	if (const InteractionLoop* loop = ownLoop()) {
		shared_ptr<IGeom> geom = I.geom;
		shared_ptr<IPhys> ph   = phys;
		bool              swap = false;
		const auto        law  = loop->lawDispatcher->getFunctor2D(geom, ph, swap);
		if (law && dynamic_cast<const Law2_ScGeom_RollingPhys_Rolling*>(law.get())) return std::string();
		// (the message only when it is needed: this runs for every new contact)
		const std::string pair = getClassName() + " makes " + phys->getClassName() + ", which only " + lawName() + " handles";
		if (!law) return pair + ": no Law2 functor of the InteractionLoop accepts it (add " + lawName() + ").";
		return pair + "; the InteractionLoop would give it to " + law->getClassName() + ", which applies no rolling resistance (use " + lawName()
		        + ").";
	}
	return std::string();
}

} // namespace yade
