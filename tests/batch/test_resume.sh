#!/usr/bin/env bash
# The checkpointed sandpile job killed mid-run resumes from its newest usable checkpoint (a corrupted
# newest one is detected and the one before used) and ends with a complete record that is the
# uninterrupted run's up to the checkpoint and the same trajectory to round-off just after it; the same
# job started beside a running one is refused.
# Usage: test_resume.sh YADE_EXE
set -euo pipefail
yade=$1
here=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=(--model=C --seed=3 --discs=40 --time=3.0 --checkpoint=0.05 --sample=0.005)
job=C-seed3-n40-t3-s0.005   # (the sample period in the name: it is not the default)
run() { YADE_ROLLING_RUNS="$work/$1" "$yade" -n -x "$here/scripts/sandpile_full.py" "${args[@]}" >"$work/$1.log" 2>&1; }
run straight
# interrupted: killed once two checkpoints exist, started again
YADE_ROLLING_RUNS="$work/killed" "$yade" -n -x "$here/scripts/sandpile_full.py" "${args[@]}" >"$work/killed1.log" 2>&1 &
pid=$!   # (yade itself: the script's interpreter, no shell between)
# a failing check below must not leave the job running
trap 'kill -9 $pid 2>/dev/null || true; rm -rf "$work"' EXIT
for _ in $(seq 600); do
  [ "$(ls "$work/killed/$job"/ckpt-*.json 2>/dev/null | wc -l)" -ge 2 ] && break
  sleep 0.1
done
# the same job started beside the running one is refused (its directory is locked), touching nothing
if YADE_ROLLING_RUNS="$work/killed" "$yade" -n -x "$here/scripts/sandpile_full.py" "${args[@]}" >"$work/twin.log" 2>&1; then
  echo "a second process ran the same job beside the first"; exit 1
fi
grep -q "in use by another running job" "$work/twin.log" || { echo "the second process did not say why it stopped"; cat "$work/twin.log"; exit 1; }
kill -9 $pid 2>/dev/null || true; wait $pid 2>/dev/null || true
[ ! -f "$work/killed/$job/record.json" ] || { echo "the job ended before it could be killed"; exit 1; }
# corrupt the newest checkpoint as a kill during O.save would leave it: the newest by step number, as
# the resume orders them (not by mtime: two checkpoints can share a second, and a partial
# ckpt-N.tmp.yade.gz left by the kill matches the glob too)
newest_json=$(ls "$work/killed/$job"/ckpt-*.json | sed 's/.*ckpt-\([0-9]*\)\.json$/\1 &/' | sort -n | tail -1 | cut -d' ' -f2)
newest="${newest_json%.json}.yade.gz"
head -c 1000 "$newest" > "$newest.part" && mv "$newest.part" "$newest"
YADE_ROLLING_RUNS="$work/killed" "$yade" -n -x "$here/scripts/sandpile_full.py" "${args[@]}" >"$work/killed2.log" 2>&1
grep -q "unusable" "$work/killed2.log" || { echo "the corrupted checkpoint was not detected"; cat "$work/killed2.log"; exit 1; }
grep -q "resumed from" "$work/killed2.log" || { echo "did not resume"; cat "$work/killed2.log"; exit 1; }
/usr/bin/python3 - "$work/straight/$job/record.json" "$work/killed/$job/record.json" "$work/killed2.log" <<'PY'
import json, re, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
t_resume = float(re.search(r'resumed from .* \(t = ([0-9.]+) s\)', open(sys.argv[3]).read()).group(1))
# the same samples at the same times, to the end of the run
assert len(a['t']) == len(b['t']) and len(a['t']) > 5, (len(a['t']), len(b['t']))
assert max(abs(x - y) for x, y in zip(a['t'], b['t'])) < 1e-9
before = [i for i, t in enumerate(a["t"]) if t <= t_resume + 1e-6]
after = [i for i, t in enumerate(a["t"]) if t > t_resume + 1e-6]
assert before and after, (t_resume, a['t'])
# up to the checkpoint the record is the uninterrupted run's, bit for bit
assert [a['kinetic'][i] for i in before] == [b['kinetic'][i] for i in before]
assert [a['height'][i] for i in before] == [b['height'][i] for i in before]
# just after it the resumed run is the same trajectory to round-off; later, as for any perturbation
# of a granular flow, the difference grows (the collider rebuilds its state on load: measured 1e-14
# after 5000 steps, 1e-6 after 6000), so only the first sample after the resume (~240 steps) is compared
k = after[0]
rel = abs(a['kinetic'][k] - b['kinetic'][k]) / abs(a['kinetic'][k])
print('resumed at t = %.3f s; first sample after it (t = %.3f s): kinetic energy %.3g relative' % (t_resume, a['t'][k], rel))
assert rel < 1e-9, rel
assert len(b['sessions']) == 2 and len(a['sessions']) == 1, (a['sessions'], b['sessions'])
PY
echo "1 passed, 0 failed"
