#!/usr/bin/env bash
# The step time of one large scene serially (1 and 2 OpenMP threads) and under yade.mpy (master + 2
# workers), at each lattice size n (n^3 spheres): bench/mpy_bench.py per configuration, the BENCH
# lines gathered into records/mpy_bench.json with command, commit and date. A benchmark: run it on a
# quiet machine (about 17 min for 8k to 195k spheres).
#   source the env file of scripts/setup_yade.sh; bash bench/mpy_bench.sh [n ...]   (default 20 28 37 46 58: 8k to 195k)
#   MPY_BENCH_ARGS="--speed=1 --dt=1e-5 --verlet=0.05" MPY_BENCH_OUT=records/mpy_bench_pour.json bash bench/mpy_bench.sh 37 46
#        the same scene flowing (a pour: the collider runs every few steps)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
: "${YADE_EXE:?source the env file printed by scripts/setup_yade.sh}"
sizes=("$@"); [ ${#sizes[@]} -gt 0 ] || sizes=(20 28 37 46 58)
out=$(mktemp)
# the code measured, named when the run starts (yade_rolling.provenance)
commit=$(PYTHONPATH="$here/py" /usr/bin/python3 -c 'from yade_rolling import provenance; print(provenance.commit())')
args=(${MPY_BENCH_ARGS:-}); dst=${MPY_BENCH_OUT:-$here/records/mpy_bench.json}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
for n in "${sizes[@]}"; do
  echo "[mpy-bench] n = $n ($((n * n * n)) spheres): serial, 1 thread" >&2
  OMP_NUM_THREADS=1 "$YADE_EXE" -n -j1 -x "$here/bench/mpy_bench.py" --n="$n" --mode=serial "${args[@]}" | grep '^BENCH' | tee -a "$out" >&2
  echo "[mpy-bench] n = $n: serial, 2 threads" >&2
  OMP_NUM_THREADS=2 "$YADE_EXE" -n -j2 -x "$here/bench/mpy_bench.py" --n="$n" --mode=serial "${args[@]}" | grep '^BENCH' | tee -a "$out" >&2
  echo "[mpy-bench] n = $n: mpy, master + 2 workers (1 thread each, mpi_yield_when_idle)" >&2
  OMP_NUM_THREADS=1 OMPI_MCA_mpi_yield_when_idle=1 mpiexec --oversubscribe -n 3 "$YADE_EXE" -n -x "$here/bench/mpy_bench.py" --n="$n" --mode=mpy "${args[@]}" \
    | grep '^BENCH' | tee -a "$out" >&2
done
PYTHONPATH="$here/py" /usr/bin/python3 - "$out" "$dst" "$commit" "${sizes[*]}" "${MPY_BENCH_ARGS:-}" <<'PY'
import json, sys
from yade_rolling import provenance
src, dst, commit, sizes, extra = sys.argv[1:6]
runs = [json.loads(l[len('BENCH '):]) for l in open(src) if l.startswith('BENCH ')]
json.dump(provenance.stamp(('MPY_BENCH_ARGS="%s" ' % extra if extra else '') + 'bash bench/mpy_bench.sh %s' % sizes, commit,
                          machine='2 cores, Debian 12, Open MPI 4.1.4, YADE 2025.2.0 with MPI', runs=runs), open(dst, 'w'), indent=1)
for r in runs:
    print('%-6s %s %7d spheres: %.1f ms per step' % (r['mode'], r.get('threads', r.get('ranks')), r['spheres'], 1e3 * r['step_s']))
PY
rm -f "$out"
