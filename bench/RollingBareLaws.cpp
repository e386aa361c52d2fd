// Benchmark references, a plugin of their own built for the benchmarks only (CMake option
// YADE_ROLLING_BENCH_LAWS, which scripts/run.sh turns on for `test` and `bench`): types A and C with
// every optional effect compiled out rather than switched off. They give the same trajectory as the
// laws with the effects off (tests/yade/test_api.py); timing the two shows what the switches cost
// (bench/bench_step.py, variants A-bare and C-bare).
#include "RollingLawConstantTorque.hpp"
#include "RollingLawEpsd.hpp"

namespace yade {

// clang-format off
class Law2_ScGeom_ConstantTorquePhys_ConstantTorqueBare : public Law2_ScGeom_ConstantTorquePhys_ConstantTorque {
public:
	bool go(shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	bool goAccumulated(const AccumulatedForces&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	FUNCTOR2D(ScGeom,ConstantTorquePhys);
	YADE_CLASS_BASE_DOC_ATTRS(Law2_ScGeom_ConstantTorquePhys_ConstantTorqueBare,Law2_ScGeom_ConstantTorquePhys_ConstantTorque,"Benchmark reference, not part of the user API: :yref:`Law2_ScGeom_ConstantTorquePhys_ConstantTorque` with the optional effects (limiter, twisting, normal dashpot, energy tracing) compiled out rather than switched off. Gives the same trajectory as that law with them off.",
	);
};
REGISTER_SERIALIZABLE(Law2_ScGeom_ConstantTorquePhys_ConstantTorqueBare);

class Law2_ScGeom_EpsdPhys_EpsdBare : public Law2_ScGeom_EpsdPhys_Epsd {
public:
	bool go(shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	bool goAccumulated(const AccumulatedForces&, shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	FUNCTOR2D(ScGeom,EpsdPhys);
	YADE_CLASS_BASE_DOC_ATTRS(Law2_ScGeom_EpsdPhys_EpsdBare,Law2_ScGeom_EpsdPhys_Epsd,"Benchmark reference, not part of the user API: :yref:`Law2_ScGeom_EpsdPhys_Epsd` with the optional effects (rolling dashpot, twisting, normal dashpot, energy tracing) compiled out rather than switched off. Gives the same trajectory as that law with them off.",
	);
};
REGISTER_SERIALIZABLE(Law2_ScGeom_EpsdPhys_EpsdBare);
// clang-format on

YADE_PLUGIN((Law2_ScGeom_ConstantTorquePhys_ConstantTorqueBare)(Law2_ScGeom_EpsdPhys_EpsdBare));

// (the module's copy without options; a call into its library, which the laws' own go() does not make)
bool Law2_ScGeom_ConstantTorquePhys_ConstantTorqueBare::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return goWithoutOptions(SceneForces { scene->forces }, ig, ip, I);
}
bool Law2_ScGeom_ConstantTorquePhys_ConstantTorqueBare::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return goWithoutOptions(sink, ig, ip, I);
}

bool Law2_ScGeom_EpsdPhys_EpsdBare::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return goWithoutOptions(SceneForces { scene->forces }, ig, ip, I);
}
bool Law2_ScGeom_EpsdPhys_EpsdBare::goAccumulated(const AccumulatedForces& sink, shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	return goWithoutOptions(sink, ig, ip, I);
}

} // namespace yade
