// The material and the contact state (RollingPhys.hpp): their registration, the checked assignment of a
// contact's state from Python, and the material's rule Python reads. The deferred-error engine:
// RollingInputError.cpp; the time-step check: RollingTimeStepCheck.cpp; the Ip2s: RollingIp2.cpp; the
// laws: RollingLaws.cpp (the base) and RollingLaw<Class>.cpp.
#include "RollingCommon.hpp"
#include "RollingPhys.hpp"
#include <core/Cell.hpp>
#include <core/InteractionLoop.hpp>
#include <core/Omega.hpp>
#include <core/Scene.hpp>
#include <core/State.hpp>
#include <pkg/dem/NewtonIntegrator.hpp>
#include <pkg/common/Box.hpp>
#include <pkg/common/Facet.hpp>
#include <pkg/common/Sphere.hpp>
#include <pkg/common/Wall.hpp>

#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <type_traits>
namespace yade {

YADE_PLUGIN((RollingMat)(OptionalContactState)(RollingPhys)(ConstantTorquePhys)(ViscousRollingPhys)(EpsdPhys)(ParticleTorquePhys)(ConstantTorqueMindlinPhys)(ViscousRollingMindlinPhys)(EpsdMindlinPhys)(ParticleTorqueMindlinPhys));


// ------------------------------------------------------------------------------------------------
namespace {
	// The range of each writable attribute of a contact's state that this module declares, by name
	// (one name, one meaning, in every phys class): those of the material and functor attributes the
	// value is mixed or derived from. infOk: an infinite value is meaningful (an inertia against a
	// wall). YADE's own (kn, ks, kr, ktw, the forces) stay YADE's: a bad value there makes a
	// non-finite force, which the laws' test per contact raises at the step.
	struct AttrRange {
		const char* name;
		Real        lo, hi;
		bool        infOk;
	};
	const AttrRange* attrRange(const std::string& name)
	{
		static const AttrRange ranges[] = {
			{ "rollingRadius", 0, inf, false },
			{ "rollingFriction", 0, maxFrictionCoefficient, false },
			{ "viscousRollingFriction", 0, inf, false },
			{ "normalDampingCoefficient", 0, inf, false },
			{ "dampingCoefficient", 0, inf, false },
			{ "plasticDamping", 0, 1, false },
			{ "rollingDamping", 0, inf, false },
			{ "rollingInertia", 0, inf, true },
			{ "krPerKn", 0, inf, false },
			{ "krPerKs", 0, inf, false },
			{ "twistingFriction", 0, maxFrictionCoefficient, false },
			{ "twistDampingCoefficient", 0, inf, false },
			{ "twistTorque", -inf, inf, false },
		};
		for (const auto& r : ranges)
			if (name == r.name) return &r;
		return nullptr;
	}
	// the vectors of a contact's state a law integrates: any direction, finite
	const char* const finiteVectors[] = { "springTorque" };
} // namespace

std::atomic<long> rollingPythonWrites { 0 };

void rollingCheckedSetattr(boost::python::object self, const std::string& name, const boost::python::object& value)
{
	++rollingPythonWrites;
	namespace py = boost::python;
	const std::string cls = py::extract<std::string>(self.attr("__class__").attr("__name__"));
	if (const AttrRange* r = attrRange(name)) {
		py::extract<Real> x(value);
		if (x.check()) {
			const Real v = x();
			const bool ok = (std::isfinite(static_cast<double>(v)) || (r->infOk && std::isinf(static_cast<double>(v)) && v > 0)) && v >= r->lo
			        && v <= r->hi;
			if (!ok) {
				std::string range = std::isinf(static_cast<double>(r->lo)) ? "(-inf, " : "[" + std::to_string(static_cast<double>(r->lo)) + ", ";
				range += std::isinf(static_cast<double>(r->hi)) ? std::string(r->infOk ? "inf]" : "inf)") : std::to_string(static_cast<double>(r->hi)) + "]";
				throw std::invalid_argument(
				        cls + "." + name + " = " + std::to_string(static_cast<double>(v)) + " is outside its allowed range " + range
				        + (r->infOk ? "" : " (finite values only)") + "; the contact is left as it was.");
			}
		}
	} else
		for (const char* vec : finiteVectors)
			if (name == vec) {
				py::extract<Vector3r> x(value);
				if (x.check() && !x().allFinite())
					throw std::invalid_argument(cls + "." + name + " must be finite in every component; the contact is left as it was.");
			}
	// (a value of the wrong type: the attribute's own setter raises YADE's TypeError)
	py::str pyName(name);
	if (PyObject_GenericSetAttr(self.ptr(), pyName.ptr(), value.ptr()) != 0) py::throw_error_already_set();
}


// ------------------------------------------------------------------------------------------------
// The rule Python reads from here (one definition)
boost::python::tuple RollingMat::pyFrictionCoefficientRange() { return boost::python::make_tuple(Real(0), maxFrictionCoefficient); }

} // namespace yade
