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
# (each class on both families; each class and each family under both loops)
# (master + 2 workers; the last two: master + 3 workers)
for cfg in A:linear:plain:3 A:hertz:fused:3 B:linear:fused:3 B:hertz:plain:3 C:linear:plain:3 C:hertz:fused:3 D:linear:fused:3 D:hertz:plain:3 \
           C:linear:fused:4 A:hertz:plain:4; do
  IFS=: read -r model family loop ranks <<<"$cfg"
  t0=$SECONDS
  if timeout 120 mpiexec --oversubscribe -n "$ranks" "$yade" -n -x "$here/tests/mpi/mpy_pour.py" --model="$model" --family="$family" --loop="$loop" \
       --out="$work/$model-$family-$loop.json" >"$work/$model-$family-$loop.log" 2>&1; then
    /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print('ok   %s %s %s, %d ranks: %d spheres, %d contacts, relative differences %s (%d s)' % (r['model'], r['family'], r['loop'], r['ranks'], r['spheres'], r['serial']['contacts'], ', '.join('%s %.1e' % kv for kv in sorted(r['relative'].items())), int(sys.argv[2])))" \
      "$work/$model-$family-$loop.json" $((SECONDS - t0))
    pass=$((pass + 1))
  else
    echo "FAIL $cfg"; grep -a "MPY_RESULT" "$work/$model-$family-$loop.log" || tail -30 "$work/$model-$family-$loop.log"
    fail=$((fail + 1))
  fi
done
# contact history carried by migration: type C at rest below its critical slope, the spheres either side
# of the boundary moved to the other worker midway (tests/mpi/mpy_migrate.py), on both families
for family in linear hertz; do
  t0=$SECONDS
  if timeout 120 mpiexec --oversubscribe -n 3 "$yade" -n -x "$here/tests/mpi/mpy_migrate.py" --family="$family" \
       --out="$work/migrate-$family.json" >"$work/migrate-$family.log" 2>&1; then
    /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print('ok   migration C %s: bodies %s moved to workers %s; spring torques against serial %.1e, positions %.1e m; held within %.1e m (%d s)' % (r['family'], r['moved'], r['owners_after'], r['spring_torque_rel'], r['position_diff_m'], r['drift_from_start_m'], int(sys.argv[2])))" \
      "$work/migrate-$family.json" $((SECONDS - t0))
    pass=$((pass + 1))
  else
    echo "FAIL migration $family"; grep -a "MPY_RESULT" "$work/migrate-$family.log" || tail -30 "$work/migrate-$family.log"
    fail=$((fail + 1))
  fi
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
