#!/usr/bin/env bash
# Every class on both contact families, each under InteractionLoop and FusedInteractionLoop, under yade.mpy on 3 processes (master + 2 workers; two of them also on 4: master + 3 workers) against the serial run
# of the same scene (tests/mpi/mpy_pour.py): kinetic energy, floor force and the contacts' rolling
# torques to 1e-10 relative; and type C's contact history carried by migration (mpy_migrate.py). Usage: test_mpy.sh YADE_EXE
set -euo pipefail
yade=$1
here=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_mpi_yield_when_idle=1
pass=0 fail=0
# run_case NAME RANKS SUMMARY SCRIPT ARGS...: SCRIPT on RANKS processes, its JSON result in $work/NAME.json;
# ok with SUMMARY (a Python expression over the result r and its time t) or FAIL with its result line
run_case() {
  local name=$1 ranks=$2 summary=$3 script=$4; shift 4
  local t0=$SECONDS
  if timeout 120 mpiexec --oversubscribe -n "$ranks" "$yade" -n -x "$here/tests/mpi/$script" "$@" --out="$work/$name.json" >"$work/$name.log" 2>&1; then
    /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); t=int(sys.argv[2]); print('ok   ' + ($summary))" "$work/$name.json" $((SECONDS - t0))
    pass=$((pass + 1))
  else
    echo "FAIL $name"; grep -a "MPY_RESULT" "$work/$name.log" || tail -30 "$work/$name.log"
    fail=$((fail + 1))
  fi
}
# (each class on both families; each class and each family under both loops; master + 2 workers, the
# last two master + 3 workers)
pour="'%s %s %s, %d ranks: %d spheres, %d contacts, relative differences %s (%d s)' % (r['model'], r['family'], r['loop'], r['ranks'], r['spheres'], r['serial']['contacts'], ', '.join('%s %.1e' % kv for kv in sorted(r['relative'].items())), t)"
for cfg in A:linear:plain:3 A:hertz:fused:3 B:linear:fused:3 B:hertz:plain:3 C:linear:plain:3 C:hertz:fused:3 D:linear:fused:3 D:hertz:plain:3 \
           C:linear:fused:4 A:hertz:plain:4; do
  IFS=: read -r model family loop ranks <<<"$cfg"
  run_case "$model-$family-$loop-$ranks" "$ranks" "$pour" mpy_pour.py --model="$model" --family="$family" --loop="$loop"
done
# contact history carried by migration: type C at rest below its critical slope, the spheres either side
# of the boundary moved to the other worker midway (tests/mpi/mpy_migrate.py), on both families
migration="'migration C %s: bodies %s moved to workers %s; spring torques against serial %.1e, positions %.1e m; held within %.1e m (%d s)' % (r['family'], r['moved'], r['owners_after'], r['spring_torque_rel'], r['position_diff_m'], r['drift_from_start_m'], t)"
for family in linear hertz; do
  run_case "migrate-$family" 3 "$migration" mpy_migrate.py --family="$family"
done
# bad input met on one rank only: every rank ends at once, with the message (tests/mpi/mpy_error.py);
# without it the other ranks waited for that one until mpy's timeout
t0=$SECONDS
rc=0; timeout 120 mpiexec --oversubscribe -n 3 "$yade" -n -x "$here/tests/mpi/mpy_error.py" >"$work/error.log" 2>&1 || rc=$?
took=$((SECONDS - t0))
if [ "$rc" != 0 ] && [ "$rc" != 124 ] && [ "$took" -lt 60 ] && grep -aq "yade-rolling, rank 1 of 3: contact #.*not finite" "$work/error.log" \
     && grep -aq "BAD_CONTACT" "$work/error.log" && ! grep -aq "NOT_ENDED" "$work/error.log"; then
  echo "ok   an error on one rank ended all 3 ranks in $took s (exit code $rc): $(grep -ao 'yade-rolling, rank 1 of 3: contact #[0-9+#]*' "$work/error.log" | head -1)"
  pass=$((pass + 1))
else
  echo "FAIL error on one rank: exit code $rc after $took s"; tail -30 "$work/error.log"
  fail=$((fail + 1))
fi
echo "$pass passed, $fail failed"
[ $fail = 0 ]
