#!/usr/bin/env bash
# A reduced calibration end to end (scripts/calibrate.py over yade-batch), one seed, three batch points
# at most: it stops, brackets the target between the ends, reports every point; called again it reuses
# every run (none made) and gives the same answer. Two observables:
#   triaxial  type C's phi_cs to a target inside its range on tiny triaxial runs (150 spheres to 5 % strain)
#   repose    type C's angle of repose on tiny lifted-cylinder heaps (200 spheres)
# Usage: test_calibrate.sh YADE_EXE [triaxial|repose]
set -euo pipefail
yade=$1
case=${2:-triaxial}
here=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
common=(--model=C --seeds=1 --max-points=3 --runs="$work/runs" --records=/nonexistent --yade="$yade")
case "$case" in
  # (200-sphere heaps of C, seed 1: 17.6 deg at mu_r = 0, 35.1 deg at 0.5; 26 s for three points)
  repose) args=("${common[@]}" --observable=repose --target=22 --sigma=1.0 --scatter=1.0 --spheres=200) ;;
  *) args=("${common[@]}" --observable=phi_cs --target=19 --sigma=0.5 --scatter=1.0 --spheres=150 --strain=0.05) ;;
esac
t0=$SECONDS
/usr/bin/python3 "$here/scripts/calibrate.py" "${args[@]}" --out="$work/first.json"
t1=$SECONDS
/usr/bin/python3 "$here/scripts/calibrate.py" "${args[@]}" --out="$work/again.json"
/usr/bin/python3 - "$work/first.json" "$work/again.json" $((t1 - t0)) "$work/runs/jobs" <<'PY'
import glob, json, os, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
# the record and the runs it made name the commit the search started from (the runs named 'unknown' before)
made = [json.load(open(f))['provenance']['commit'] for f in glob.glob(os.path.join(sys.argv[4], '*', 'record.json'))]
assert made and set(made) == {a['commit']} and a['commit'] != 'unknown', (made, a['commit'])
pts = a['points']
assert a['status'] in ('calibrated', 'not-converged'), a['status']
assert 2 <= len(pts) <= 3, len(pts)
ends = sorted(pts[:2], key=lambda p: p['mu_r'])
assert (ends[0]['mu_r'], ends[1]['mu_r']) == (0.0, 0.5), ends
assert ends[0]['mean'] < a['target'] < ends[1]['mean'], (ends, a['target'])   # bracketed
assert all(0.0 < p['mu_r'] < 0.5 for p in pts[2:])
assert a['mu_r'] is not None and 0.0 <= a['interval'][0] <= a['mu_r'] <= a['interval'][1] <= 0.5, (a['mu_r'], a['interval'])
assert len(a['runs_made']) == len(pts), a['runs_made']
assert b['runs_made'] == [] and b['points'] == a['points'] and b['mu_r'] == a['mu_r'], 'the second call reused every run'
print('calibrated C %s to %.1f deg: %s, mu_r = %.4f in [%.4f, %.4f], points %s, %d runs in %s s; again: 0 runs'
      % (a['observable'], a['target'], a['status'], a['mu_r'], a['interval'][0], a['interval'][1],
         ', '.join('%.4g: %.2f' % (p['mu_r'], p['mean']) for p in pts), len(a['runs_made']), sys.argv[3]))
PY
echo "1 passed, 0 failed"
