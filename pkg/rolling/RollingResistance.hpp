// YADE adapters for the rolling-resistance classes of Ai et al. (2011): one material, one IPhys,
// Ip2 and Law2 per class. The arithmetic lives in RollingKernels.hpp; these classes gather the
// contact's data, call a kernel and apply the result. Normal and tangential forces are those of
// Law2_ScGeom_FrictPhys_CundallStrack (the same arithmetic, bit for bit, in the base Law2), so the
// only difference between the classes, and against YADE's own linear law, is the rolling resistance.
#pragma once

// Every class of the module, by concern: RollingPhys.hpp (material, contact state), RollingIp2.hpp,
// RollingLaws.hpp (the Law2 base) and RollingLaw<Class>.hpp (one per class), RollingInputError.hpp,
// RollingTimeStepCheck.hpp; the kernels in RollingKernels.hpp.
#include "RollingInputError.hpp"
#include "RollingIp2.hpp"
#include "RollingLawConstantTorque.hpp"
#include "RollingLawEpsd.hpp"
#include "RollingLawParticleTorque.hpp"
#include "RollingLawViscous.hpp"
#include "RollingLaws.hpp"
#include "RollingPhys.hpp"
#include "RollingTimeStepCheck.hpp"
