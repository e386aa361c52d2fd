#!/usr/bin/env bash
# yade-batch as a process of its own on a two-line table of tiny sandpile jobs: every job exits 0 and
# writes its result. Usage: test_batch.sh YADE_EXE
set -euo pipefail
yade=$1
here=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
# the job script writes into results/sandpile under its working directory (the table's folder's cwd)
"${yade}-batch" --jobs=2 --job-threads=1 --log="$work/@.log" "$here/tests/batch/tiny_sandpile.table" "$here/scripts/sandpile.py" >"$work/batch.out" 2>&1 || {
  cat "$work/batch.out"; for f in "$work"/*.log; do echo "== $f"; tail -20 "$f"; done; exit 1; }
fail=0
for spec in C_mu0.2_n30_t0.2 A_mu0.3_n30_t0.2; do   # (mu_r as given; the flow time, not the default, in the name)
  f="$work/results/sandpile/sandpile_${spec}.json"
  if [ -s "$f" ] && /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['steps']>0 and d['measured']['final_height']>=0" "$f"; then
    echo "ok: $f"
  else
    echo "missing or bad result: $f"; fail=1
  fi
done
grep -E "^ *#[0-9]+ .*(OK|FAILED)|finished|status" "$work/batch.out" | head -5 || true
if grep -q "FAILED" "$work/batch.out"; then echo "a job failed"; cat "$work/batch.out"; fail=1; fi
[ $fail = 0 ] && echo "1 passed, 0 failed" || { echo "0 passed, 1 failed"; exit 1; }
