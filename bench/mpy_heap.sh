#!/usr/bin/env bash
# The long-run check of yade.mpy: the heap of bench/mpy_heap.py (n^3 type C spheres slumping on a
# box floor, t seconds) serially over several seeds, and under yade.mpy (master + 2 workers) for some
# of them; the height and angle of each run into records/mpy_heap.json with command, commit and date,
# and whether the mpy runs lie within the serial runs' seed scatter. A benchmark-length run (about 10
# min at the defaults), not a test; the test command has the short mpy checks (tests/mpi/test_mpy.sh).
#   source the env file of scripts/setup_yade.sh; bash bench/mpy_heap.sh [n] [time] [serial seeds] [mpy seeds]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
: "${YADE_EXE:?source the env file printed by scripts/setup_yade.sh}"
n=${1:-16}; t=${2:-1.0}; serial_seeds=${3:-1,2,3}; mpy_seeds=${4:-1,2}
out=$(mktemp)
# the code measured, named when the run starts (yade_rolling.provenance)
commit=$(PYTHONPATH="$here/py" /usr/bin/python3 -c 'from yade_rolling import provenance; print(provenance.commit())')
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_mpi_yield_when_idle=1
for s in ${serial_seeds//,/ }; do
  echo "[mpy-heap] serial, seed $s" >&2
  OMP_NUM_THREADS=1 "$YADE_EXE" -n -j1 -x "$here/bench/mpy_heap.py" --n="$n" --time="$t" --seed="$s" | grep -a '^HEAP' | tee -a "$out" >&2
done
for s in ${mpy_seeds//,/ }; do
  echo "[mpy-heap] mpy (master + 2 workers), seed $s" >&2
  OMP_NUM_THREADS=1 mpiexec --oversubscribe -n 3 "$YADE_EXE" -n -x "$here/bench/mpy_heap.py" --n="$n" --time="$t" --seed="$s" --mode=mpy \
    | grep -a '^HEAP' | tee -a "$out" >&2
done
PYTHONPATH="$here/py" /usr/bin/python3 - "$out" "$here/records/mpy_heap.json" "$commit" "$n $t $serial_seeds $mpy_seeds" <<'PY'
import json, sys
from yade_rolling import provenance
src, dst, commit, args = sys.argv[1:5]
runs = [json.loads(l[len('HEAP '):]) for l in open(src) if l.startswith('HEAP ')]
serial = [r for r in runs if r['mode'] == 'serial']
summary = {}
for key in ('height_m', 'angle_deg'):
    lo, hi = min(r[key] for r in serial), max(r[key] for r in serial)
    summary[key] = dict(serial_min=lo, serial_max=hi, mpy=[r[key] for r in runs if r['mode'] == 'mpy'],
                        mpy_within_seed_scatter=all(lo <= r[key] <= hi for r in runs if r['mode'] == 'mpy'))
json.dump(provenance.stamp('bash bench/mpy_heap.sh %s' % args, commit,
                          machine='2 cores, Debian 12, Open MPI 4.1.4, YADE 2025.2.0 with MPI', runs=runs, summary=summary), open(dst, 'w'), indent=1)
for k, v in summary.items():
    print('%s: serial %.4g to %.4g, mpy %s, within the seed scatter: %s' % (k, v['serial_min'], v['serial_max'], ', '.join('%.4g' % x for x in v['mpy']), v['mpy_within_seed_scatter']))
PY
