#!/usr/bin/env bash
# The project's entry point.
#   scripts/run.sh report [args]   set up, then run the benchmark comparison (main job) -> results/
#   scripts/run.sh test            set up, then run the whole test suite (ctest)
#   scripts/run.sh bench           set up, then run every benchmark into results/ (about 25 min; then `report` tables them)
#   scripts/run.sh sandpile-full   set up, then the full-size sandpile jobs (yade-batch, checkpointed, hours; resumable)
#   scripts/run.sh sweep           set up, then the reduced sandpile over mu_r for C and A (yade-batch) -> records/sandpile_mu_r.json
#   scripts/run.sh triaxial        set up, then the periodic triaxial tests over classes and mu_r (yade-batch, checkpointed, hours;
#                                  resumable) -> records/triaxial.json (the finished jobs so far); --table=scripts/triaxial_seeds.table
#                                  (first argument) runs further seeds into the same record
#   scripts/run.sh peers           set up, then Cases 1, 2 and the holds in LIGGGHTS and LAMMPS beside ours -> results/peers.json
#   scripts/run.sh cluster ARGS... set up, then a table on SLURM: submit TABLE SCRIPT --runs=DIR [--partition= --account=
#                                  --time= --cpus= --lines=] | status DIR | gather DIR (scripts/cluster.py; docs/setup.md)
#   scripts/run.sh repose          set up, then the lifted-cylinder angle-of-repose tests over classes, families and mu_r
#                                  (yade-batch, checkpointed, hours; resumable) -> records/repose.json (the finished jobs so far)
#   scripts/run.sh calibrate ARGS  set up, then calibrate mu_r of a class to a target angle of repose or phi_cs/phi_peak (scripts/calibrate.py)
#   scripts/run.sh setup           set up only: YADE (cached), then build and install this module
#   scripts/run.sh yade ARGS...    set up, then run yade with ARGS (e.g. yade -n -x scripts/case1.py)
# Build tree of the module: $YADE_ROLLING_BUILD (default ./build).
# The whole script is one compound command, read entirely before it runs: editing this file while a
# long command (sandpile-full, triaxial) is running must not change what that bash executes next.
{
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cmd=${1:-test}; shift || true

envfile=$(bash "$here/scripts/setup_yade.sh" | tail -1)
# shellcheck disable=SC1090
source "$envfile"
export PATH="/usr/bin:/bin:$PATH"

build=${YADE_ROLLING_BUILD:-$here/build}
# Debian's ccache (installed by setup_yade.sh) keeps the module's objects beside the YADE cache: a
# fresh clone of code already compiled on this machine (CI's) does not compile it again, about 3
# minutes of the test command. base_dir takes the checkout's own path out of the objects' key.
launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=) # (none: a build tree configured with it forgets it)
if command -v ccache >/dev/null; then
  export CCACHE_DIR=${CCACHE_DIR:-${YADE_ROLLING_CACHE:-/var/cache/yade-rolling}/ccache} CCACHE_BASEDIR="$here"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
t0=$SECONDS
# the benchmark-only Law2 references (bench/RollingBareLaws.cpp) for the benchmarks and their test only
bench_laws=OFF
case "$cmd" in test|bench) bench_laws=ON ;; esac
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DYADE_BUILD_DIR="$YADE_BUILD_DIR" "${launcher[@]}" \
      -DYADE_LIBDIR="$YADE_LIBDIR" -DYADE_EXE="$YADE_EXE" -DYADE_ROLLING_BENCH_LAWS="$bench_laws" >"$build.configure.log" 2>&1 \
  || { mkdir -p "$build"; tail -30 "$build.configure.log"; exit 1; }
cmake --build "$build" -j"$(nproc)" >"$build.build.log" 2>&1 || { tail -40 "$build.build.log"; echo "full log: $build.build.log"; exit 1; }
# installed from a staging tree: refused while a table runs on the installed module (install_module.sh)
commit=$(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo unknown)
git -C "$here" diff --quiet HEAD -- 2>/dev/null || commit="$commit-dirty"
stage=$(mktemp -d)
DESTDIR=$stage cmake --install "$build" >/dev/null
bash "$here/scripts/install_module.sh" "$stage$YADE_LIBDIR" "$YADE_LIBDIR" "$commit" || { rm -rf "$stage"; exit 3; }
rm -rf "$stage"
echo "[run] module built and installed into $YADE_LIBDIR in $((SECONDS - t0)) s" >&2
# a table holds this shared lock while it runs (install_module.sh waits for none of them: it refuses)
hold_installed_module() { exec {tables_fd}>>"$YADE_LIBDIR/.yade_rolling.tables.lock"; flock -s "$tables_fd"; }
export YADE_EXE

# checkpointed_table NAME [--table=FILE] [yade-batch options]: the jobs of scripts/NAME.table (or FILE)
# with scripts/NAME.py by yade-batch over both cores, checkpointed in the runs directory outside the
# checkout (resumable: run again); then scripts/gather.py NAME gathers the finished ones into records/NAME.json
checkpointed_table() {
  local name=$1; shift
  local table=scripts/$name.table
  if [[ ${1:-} == --table=* ]]; then table=${1#--table=}; shift; fi
  # (a YADE_ROLLING_RUNS exported for another table is that table's: each gather takes its own
  # test's records only, jobs.finished)
  local runs=${YADE_ROLLING_RUNS:-${YADE_ROLLING_CACHE:-/var/cache/yade-rolling}/runs/$name}
  mkdir -p "$runs"
  hold_installed_module
  export YADE_ROLLING_RUNS=$runs
  YADE_ROLLING_COMMIT=$(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo unknown); export YADE_ROLLING_COMMIT
  echo "[$name] jobs of $table; checkpoints and logs in $runs" >&2
  (cd "$here" && "${YADE_EXE}-batch" --jobs=2 --job-threads=1 --log="$runs/$name.@.log" "$@" "$table" "scripts/$name.py") \
    || echo "[$name] some jobs did not finish (see the logs); run again to resume" >&2
  /usr/bin/python3 "$here/scripts/gather.py" "$name" "$runs" "$here/records/$name.json" "$YADE_ROLLING_COMMIT"
}

case "$cmd" in
  setup) ;;
  calibrate)
    # mu_r of one class to a target friction angle (scripts/calibrate.py --help)
    hold_installed_module
    cd "$here" && /usr/bin/python3 scripts/calibrate.py --yade="$YADE_EXE" "$@" ;;
  cluster)
    # a table as a SLURM array job: submit TABLE SCRIPT --runs=DIR [options] | status DIR | gather DIR
    cd "$here" && /usr/bin/python3 scripts/cluster.py "$@" ;;
  test)
    cd "$build" && ctest --output-on-failure -j"$(nproc)" "$@" ;;
  report)
    cd "$here" && "$YADE_EXE" -n -x scripts/report.py "$@" ;;
  bench)
    # benchmarks, not tests: run them on a quiet machine; the commands are those of README "Performance"
    cd "$here" && mkdir -p results
    echo "[bench] kernels" >&2
    "$build/kernel_bench" --benchmark_min_time=0.3 --benchmark_out=results/kernel_bench.json --benchmark_out_format=json
    echo "[bench] the contact state's layout: YADE-shaped heap objects against arrays (issue 17)" >&2
    "$build/contact_layout_bench" --benchmark_min_time=1 --benchmark_out=results/contact_layout_bench.json --benchmark_out_format=json
    echo "[bench] whole steps, 1 thread, 2 threads, growth with size" >&2
    OMP_NUM_THREADS=1 "$YADE_EXE" -n -j1 -x bench/bench_step.py --n=10000 --out=results/bench_step.json
    "$YADE_EXE" -n -j2 -x bench/bench_step.py --n=10000 --out=results/bench_step_2threads.json
    OMP_NUM_THREADS=1 "$YADE_EXE" -n -j1 -x bench/bench_step.py --scaling --out=results/bench_scaling.json
    echo "[bench] instructions and simulated cache misses (valgrind)" >&2
    bash bench/bench_instructions.sh --n=3000
    bash bench/bench_instructions.sh --cache --n=10000 --steps=10 --variants=none,A-bare,A,B,C-bare,C-nodashpot,C,D ;;
  sandpile-full)
    # long jobs, checkpointed outside the checkout (a later session on this machine resumes them);
    # finished records are copied into records/sandpile_full/ for the report (commit them)
    runs=${YADE_ROLLING_RUNS:-${YADE_ROLLING_CACHE:-/var/cache/yade-rolling}/runs/sandpile-full}
    mkdir -p "$runs" "$here/records/sandpile_full"
    export YADE_ROLLING_RUNS=$runs
    YADE_ROLLING_COMMIT=$(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo unknown); export YADE_ROLLING_COMMIT
    echo "[sandpile-full] jobs of scripts/sandpile_full.table; checkpoints and logs in $runs" >&2
    hold_installed_module
    cd "$here" && "${YADE_EXE}-batch" --jobs=2 --job-threads=1 --log="$runs/sandpile_full.@.log" "$@" \
        scripts/sandpile_full.table scripts/sandpile_full.py || echo "[sandpile-full] some jobs did not finish (see the logs); run again to resume" >&2
    /usr/bin/python3 "$here/scripts/gather.py" sandpile_full "$runs" "$here/records/sandpile_full" ;;
  sweep)
    # the reduced pile over mu_r for C and A, one yade-batch job per line, gathered into records/ for the report
    work=${YADE_ROLLING_RUNS:-${YADE_ROLLING_CACHE:-/var/cache/yade-rolling}/runs}/sweep
    rm -rf "$work"; mkdir -p "$work"
    (cd "$work" && "${YADE_EXE}-batch" --jobs=2 --job-threads=1 --log="$work/@.log" "$here/scripts/sandpile_mu_r.table" "$here/scripts/sandpile.py")
    /usr/bin/python3 "$here/scripts/gather.py" sweep "$work/results/sandpile" "$here/records/sandpile_mu_r.json" \
        "$(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo unknown)" ;;
  triaxial)
    # --table=FILE (first argument): another table of jobs into the same record, e.g. scripts/triaxial_seeds.table
    checkpointed_table triaxial "$@" ;;
  repose)
    # the lifted-cylinder angle-of-repose table: every class on both families over mu_r
    checkpointed_table repose "$@" ;;
  peers)
    # the other codes (Debian's liggghts and lammps) come with the setup
    cd "$here" && mkdir -p results && "$YADE_EXE" -n -x bench/peers.py --out=results/peers.json "$@"
    # the Hertz-Mindlin family beside LIGGGHTS's model hertz -> records/peers_hertz.json (commit it)
    "$YADE_EXE" -n -x bench/peers_hertz.py --out=records/peers_hertz.json
    # the whole-step cost: bench_step.py's settled packing timed in YADE (our laws), then in both codes
    pos=$(mktemp -d)/positions_{n}.json
    OMP_NUM_THREADS=1 "$YADE_EXE" -n -j1 -x bench/bench_step.py --n=3000 --positions="$pos" --variants=none,A,C --rounds=12 \
        --out=results/peers_yade_step.json
    dt=$(/usr/bin/python3 -c "import json; print(json.load(open('results/peers_yade_step.json'))['3000']['dt'])")
    kr_factor=$(/usr/bin/python3 -c "import json; print(json.load(open('results/peers_yade_step.json'))['3000']['kr_stiffness_rule_factor'])")
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 /usr/bin/python3 bench/peers_cost.py "${pos/\{n\}/3000}" "$dt" \
        --kr-factor="$kr_factor" --rounds=5 --steps=500 --out=results/peers_cost.json ;;
  yade)
    cd "$here" && "$YADE_EXE" "$@" ;;
  *) echo "usage: scripts/run.sh {report|test|bench|sandpile-full|sweep|triaxial|peers|setup|yade ARGS}" >&2; exit 2 ;;
esac
exit
}
