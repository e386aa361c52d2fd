# yade-rolling: rolling-resistance contact laws for YADE (Ai et al. 2011, types A-D).
#
# Builds
#  - the pure-kernel unit tests (GoogleTest) and benchmarks (Google Benchmark), which need no YADE;
#  - the YADE module libyade_rolling.so, when YADE_BUILD_DIR names a configured YADE build tree
#    (scripts/setup_yade.sh provides one). Compile definitions, include paths and flags are read
#    from that build, so they cannot drift from what YADE itself was compiled with.
cmake_minimum_required(VERSION 3.18)
project(yade_rolling LANGUAGES CXX)

set(YADE_BUILD_DIR "$ENV{YADE_BUILD_DIR}" CACHE PATH "Configured YADE build tree")
set(YADE_LIBDIR "$ENV{YADE_LIBDIR}" CACHE PATH "YADE's plugin directory (where libpkg_dem.so is installed)")
set(YADE_EXE "$ENV{YADE_EXE}" CACHE FILEPATH "The yade executable")

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)
enable_testing()
include(GoogleTest)

# ---- the module's compile line ------------------------------------------------------------------
# With a YADE build, the kernels' tests and benchmark are compiled with exactly the module's flags,
# so that "bit for bit" and "ns per contact" hold for the code users run.
set(ROLLING_MODULE_OPTIONS "")
# The YADE whose routines this module mirrors (their arithmetic copied where a call would cost a
# virtual dispatch per contact; each copy's comment names the routine and this version), checked
# against the build it compiles with: another YADE may have changed one of them.
set(YADE_ROLLING_MIRRORED_YADE 2025.2.0)
option(YADE_ROLLING_ALLOW_UNCHECKED_YADE "build against a YADE other than the one the mirrored routines were checked against" OFF)
if(YADE_BUILD_DIR)
  set(_yade_config "${YADE_BUILD_DIR}/config.py")
  set(_yade_version "")
  if(EXISTS "${_yade_config}")
    file(STRINGS "${_yade_config}" _yade_version_line REGEX "^version='")
    string(REGEX REPLACE "^version='([^']*)'.*" "\\1" _yade_version "${_yade_version_line}")
  endif()
  if(NOT _yade_version STREQUAL YADE_ROLLING_MIRRORED_YADE AND NOT YADE_ROLLING_ALLOW_UNCHECKED_YADE)
    message(FATAL_ERROR "YADE_BUILD_DIR=${YADE_BUILD_DIR} is YADE '${_yade_version}' (its config.py), but the routines this module "
                        "mirrors (Ig2_Sphere_Sphere_ScGeom::go, Ig2_Wall_Sphere_ScGeom::go, ScGeom::precompute and rotate, "
                        "InteractionLoop::action, Law2_ScGeom_FrictPhys_CundallStrack::go, Law2_ScGeom_MindlinPhys_Mindlin::go, "
                        "Ip2_FrictMat_FrictMat_FrictPhys::go, Scene::moveToNextTimeStep) were checked against YADE ${YADE_ROLLING_MIRRORED_YADE}. "
                        "Compare them with that YADE's, run the bit-for-bit tests, then raise YADE_ROLLING_MIRRORED_YADE in CMakeLists.txt "
                        "(or configure with -DYADE_ROLLING_ALLOW_UNCHECKED_YADE=ON to build anyway).")
  endif()
  # pkg_dem is the YADE target our classes derive from: take its exact compile line.
  set(_flags_make "${YADE_BUILD_DIR}/CMakeFiles/pkg_dem.dir/flags.make")
  if(NOT EXISTS "${_flags_make}")
    message(FATAL_ERROR "YADE_BUILD_DIR=${YADE_BUILD_DIR} has no ${_flags_make}: not a configured YADE build tree")
  endif()
  file(STRINGS "${_flags_make}" _yade_lines REGEX "^CXX_(DEFINES|INCLUDES|FLAGS) = ")
  foreach(_line IN LISTS _yade_lines)
    string(REGEX REPLACE "^CXX_[A-Z]+ = " "" _args "${_line}")
    separate_arguments(_args UNIX_COMMAND "${_args}")
    list(APPEND ROLLING_MODULE_OPTIONS ${_args})
  endforeach()
  # drop pkg_dem's own export macro
  list(FILTER ROLLING_MODULE_OPTIONS EXCLUDE REGEX "^-Dpkg_dem_EXPORTS$")
  # YADE compiles with -fPIC, under which GCC keeps every non-inline member function callable through
  # the PLT (semantic interposition) and will not inline the per-contact helpers of our Law2 into go();
  # nothing interposes them, so let it (measured: callgrind instruction counts, bench/bench_instructions.sh)
  list(APPEND ROLLING_MODULE_OPTIONS -fno-semantic-interposition --param=large-function-growth=400 --param=inline-unit-growth=100)
  # Nothing here reads errno (a square root is one instruction); GCC's SLP vectoriser costs more
  # shuffles than it saves on 3-vectors (docs/performance.md). Neither changes a value.
  list(APPEND ROLLING_MODULE_OPTIONS -fno-math-errno -fno-tree-slp-vectorize)
endif()

# ---- pure kernels -------------------------------------------------------------------------------
add_library(rolling_kernels INTERFACE)
target_include_directories(rolling_kernels INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/pkg/rolling)
target_link_libraries(rolling_kernels INTERFACE Eigen3::Eigen)

add_executable(kernel_tests tests/kernels/test_kernels.cpp)
target_link_libraries(kernel_tests PRIVATE rolling_kernels GTest::gtest_main)
target_compile_options(kernel_tests PRIVATE ${ROLLING_MODULE_OPTIONS} -Wall -Wextra)
gtest_discover_tests(kernel_tests TEST_PREFIX "kernel." PROPERTIES LABELS kernel)

# pile geometry (CGAL, header-only): its unit tests, and the C entry points Python loads with ctypes
find_package(CGAL QUIET)
if(CGAL_FOUND)
  add_executable(geometry_tests tests/geometry/test_pile_geometry.cpp)
  target_link_libraries(geometry_tests PRIVATE CGAL::CGAL GTest::gtest_main)
  gtest_discover_tests(geometry_tests TEST_PREFIX "geometry." PROPERTIES LABELS kernel)
  add_library(pile_geometry MODULE lib/pile_geometry/PileGeometryC.cpp)
  target_link_libraries(pile_geometry PRIVATE CGAL::CGAL)
  # not lib*.so: YADE's plugin scan of its libDir would try to load it as a plugin
  set_target_properties(pile_geometry PROPERTIES PREFIX "" OUTPUT_NAME "_pile_geometry")
  add_test(NAME python.test_pile_geometry COMMAND /usr/bin/python3 -m unittest -v test_pile_geometry
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests/python)
  set_tests_properties(python.test_pile_geometry PROPERTIES LABELS python ENVIRONMENT "YADE_ROLLING_PILE_GEOMETRY=$<TARGET_FILE:pile_geometry>")
else()
  message(WARNING "CGAL not found (Debian: libcgal-dev): the pile geometry (alpha shape, power cells) is not built")
endif()

# plain Debian python, no YADE: the analytic answers, the triaxial record's derived angles, the mu_r
# calibration's search (synthetic curves and the committed record), the joint calibration on synthetic materials, the 3D heap's angle on synthetic cones, the gathering of finished jobs into records; the study tooling under faults (a fake SLURM: resubmissions, races, kills, bad files)
foreach(_t analytic strength calibrate joint heap_geometry gather faults installed)
  add_test(NAME python.test_${_t} COMMAND /usr/bin/python3 -m unittest -v test_${_t}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests/python)
  set_tests_properties(python.test_${_t} PROPERTIES LABELS python)
endforeach()

# the build's own check of the YADE it compiles against (no YADE needed)
add_test(NAME build.yade_version COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/cmake/test_yade_version.sh" "${CMAKE_COMMAND}")
set_tests_properties(build.yade_version PROPERTIES LABELS kernel)

if(benchmark_FOUND)
  add_executable(kernel_bench bench/kernel_bench.cpp)
  target_link_libraries(kernel_bench PRIVATE rolling_kernels benchmark::benchmark)
  target_compile_options(kernel_bench PRIVATE ${ROLLING_MODULE_OPTIONS})
  # the contact state's layout: YADE's heap objects against arrays of their own (issue 17)
  add_executable(contact_layout_bench bench/contact_layout_bench.cpp)
  target_link_libraries(contact_layout_bench PRIVATE rolling_kernels benchmark::benchmark)
  target_compile_options(contact_layout_bench PRIVATE ${ROLLING_MODULE_OPTIONS})
endif()

# ---- YADE module --------------------------------------------------------------------------------
if(YADE_BUILD_DIR)
  message(STATUS "yade-rolling: compiling against YADE build ${YADE_BUILD_DIR}")

  # (the longest compiles first, so that two cores share the build evenly)
  add_library(yade_rolling SHARED pkg/rolling/FusedInteractionLoop.cpp pkg/rolling/RollingLawEpsd.cpp
              pkg/rolling/RollingLawConstantTorque.cpp pkg/rolling/RollingLawViscous.cpp pkg/rolling/RollingLawParticleTorque.cpp
              pkg/rolling/FusedInteractionLoopArrays.cpp pkg/rolling/RollingIp2.cpp pkg/rolling/RollingPhys.cpp
              pkg/rolling/RollingLaws.cpp pkg/rolling/RollingInputError.cpp pkg/rolling/RollingTimeStepCheck.cpp
              pkg/rolling/RollingPairing.cpp)
  target_compile_options(yade_rolling PRIVATE ${ROLLING_MODULE_OPTIONS})
  # YADE's start-up scan dlopens every lib*.so in its libDir; depending on the libraries that hold
  # our base classes makes the load order irrelevant.
  if(NOT YADE_LIBDIR)
    message(FATAL_ERROR "YADE_LIBDIR is not set (source the env file printed by scripts/setup_yade.sh)")
  endif()
  target_link_libraries(yade_rolling PRIVATE "${YADE_LIBDIR}/libpkg_dem.so" "${YADE_LIBDIR}/libpkg_common.so")
  set_target_properties(yade_rolling PROPERTIES INSTALL_RPATH "${YADE_LIBDIR}" BUILD_WITH_INSTALL_RPATH ON)
  install(TARGETS yade_rolling LIBRARY DESTINATION "${YADE_LIBDIR}")
  # the benchmark references (bench/RollingBareLaws.cpp), a plugin of their own, for the benchmarks and
  # their test only (scripts/run.sh test and bench turn it on)
  option(YADE_ROLLING_BENCH_LAWS "build and install the benchmark-only Law2 references (the *Bare laws)" OFF)
  if(YADE_ROLLING_BENCH_LAWS)
    add_library(yade_rolling_bench SHARED bench/RollingBareLaws.cpp)
    target_compile_options(yade_rolling_bench PRIVATE ${ROLLING_MODULE_OPTIONS})
    target_include_directories(yade_rolling_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/pkg/rolling)
    target_link_libraries(yade_rolling_bench PRIVATE yade_rolling "${YADE_LIBDIR}/libpkg_dem.so" "${YADE_LIBDIR}/libpkg_common.so")
    set_target_properties(yade_rolling_bench PROPERTIES INSTALL_RPATH "${YADE_LIBDIR}" BUILD_WITH_INSTALL_RPATH ON)
    install(TARGETS yade_rolling_bench LIBRARY DESTINATION "${YADE_LIBDIR}")
  endif()
  # our Python package beside YADE's own (libDir/py is on YADE's sys.path)
  install(DIRECTORY py/yade_rolling DESTINATION "${YADE_LIBDIR}/py" PATTERN "__pycache__" EXCLUDE)
  if(CGAL_FOUND)
    install(TARGETS pile_geometry LIBRARY DESTINATION "${YADE_LIBDIR}/py/yade_rolling")
  endif()

  # our checks beside YADE's own, run by `yade --check` (YADE's checkList.py runs every script there)
  file(GLOB _yade_checks "${CMAKE_CURRENT_SOURCE_DIR}/tests/checks/checkYadeRolling*.py")
  install(FILES ${_yade_checks} DESTINATION "${YADE_LIBDIR}/py/yade/tests/checks")
  add_test(NAME yade.check COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/checks/test_yade_check.sh" "${YADE_EXE}")
  set_tests_properties(yade.check PROPERTIES LABELS yade TIMEOUT 600 ENVIRONMENT "OMP_NUM_THREADS=1")

  # YADE-level tests: each module is a unittest suite run by `yade -n -x`.
  file(GLOB _yade_tests RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}/tests/yade" "${CMAKE_CURRENT_SOURCE_DIR}/tests/yade/test_*.py")
  foreach(_t IN LISTS _yade_tests)
    string(REGEX REPLACE "\\.py$" "" _name "${_t}")
    add_test(NAME "yade.${_name}"
             COMMAND "${YADE_EXE}" -n -x "${CMAKE_CURRENT_SOURCE_DIR}/tests/yade/run_unittest.py" "${CMAKE_CURRENT_SOURCE_DIR}/tests/yade" "${_name}"
             WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/tests/yade")
    set_tests_properties("yade.${_name}" PROPERTIES LABELS yade TIMEOUT 900 ENVIRONMENT "OMP_NUM_THREADS=1;YADE_EXE=${YADE_EXE}")
  endforeach()
  # yade-batch and the checkpointed long runs, each YADE a process of its own
  foreach(_t batch resume calibrate)
    add_test(NAME "batch.${_t}" COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/batch/test_${_t}.sh" "${YADE_EXE}")
    set_tests_properties("batch.${_t}" PROPERTIES LABELS yade TIMEOUT 600 ENVIRONMENT "OMP_NUM_THREADS=1")
  endforeach()
  add_test(NAME batch.calibrate_repose COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/batch/test_calibrate.sh" "${YADE_EXE}" repose)
  set_tests_properties(batch.calibrate_repose PROPERTIES LABELS yade TIMEOUT 600 ENVIRONMENT "OMP_NUM_THREADS=1")
  # a table through a real (local, single-node) SLURM: submit, kill, requeue, resume, gather
  add_test(NAME slurm.table COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/slurm/test_slurm.sh" "${YADE_EXE}")
  set_tests_properties(slurm.table PROPERTIES LABELS yade TIMEOUT 600 ENVIRONMENT "OMP_NUM_THREADS=1")
  # one scene across processes: yade.mpy on 3 ranks against the serial run
  add_test(NAME mpi.mpy_pour COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/mpi/test_mpy.sh" "${YADE_EXE}")
  set_tests_properties(mpi.mpy_pour PROPERTIES LABELS yade TIMEOUT 300 ENVIRONMENT "OMP_NUM_THREADS=1")
endif()
