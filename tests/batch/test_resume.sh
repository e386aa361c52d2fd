#!/usr/bin/env bash
# The checkpointed sandpile job killed mid-run resumes from its newest checkpoint and ends with the
# record of an uninterrupted run; a corrupted newest checkpoint is detected and the one before used.
# Usage: test_resume.sh YADE_EXE
set -euo pipefail
yade=$1
here=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=(--model=C --seed=3 --discs=40 --time=1.0 --checkpoint=0.05)
job=C-seed3-n40-t1
run() { YADE_ROLLING_RUNS="$work/$1" "$yade" -n -x "$here/scripts/sandpile_full.py" "${args[@]}" >"$work/$1.log" 2>&1; }
run straight
# interrupted: killed once two checkpoints exist, started again
( YADE_ROLLING_RUNS="$work/killed" "$yade" -n -x "$here/scripts/sandpile_full.py" "${args[@]}" >"$work/killed1.log" 2>&1 ) &
pid=$!
for _ in $(seq 600); do
  [ "$(ls "$work/killed/$job"/ckpt-*.json 2>/dev/null | wc -l)" -ge 2 ] && break
  sleep 0.1
done
pkill -9 -P $pid 2>/dev/null || true; kill -9 $pid 2>/dev/null || true; wait $pid 2>/dev/null || true
[ ! -f "$work/killed/$job/record.json" ] || { echo "the job ended before it could be killed"; exit 1; }
# corrupt the newest checkpoint as a kill during O.save would leave it
newest=$(ls -t "$work/killed/$job"/ckpt-*.yade.gz | head -1)
head -c 1000 "$newest" > "$newest.part" && mv "$newest.part" "$newest"
YADE_ROLLING_RUNS="$work/killed" "$yade" -n -x "$here/scripts/sandpile_full.py" "${args[@]}" >"$work/killed2.log" 2>&1
grep -q "unusable" "$work/killed2.log" || { echo "the corrupted checkpoint was not detected"; cat "$work/killed2.log"; exit 1; }
grep -q "resumed from" "$work/killed2.log" || { echo "did not resume"; cat "$work/killed2.log"; exit 1; }
/usr/bin/python3 - "$work/straight/$job/record.json" "$work/killed/$job/record.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert len(a['t']) == len(b['t']) and len(a['t']) > 0, (len(a['t']), len(b['t']))
assert max(abs(x - y) for x, y in zip(a['t'], b['t'])) < 1e-12
# the same trajectory: the same heights and kinetic energies
dh = max(abs(x - y) for x, y in zip(a['height'], b['height']))
dk = max(abs(x - y) / max(abs(x), 1e-30) for x, y in zip(a['kinetic'], b['kinetic']))
print('resumed run against the uninterrupted one: max height difference %.3g m, kinetic energy %.3g relative' % (dh, dk))
assert dh < 1e-9 and dk < 1e-6, (dh, dk)
assert len(b['sessions']) == 2, b['sessions']
PY
echo "1 passed, 0 failed"
