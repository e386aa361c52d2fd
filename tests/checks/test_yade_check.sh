#!/usr/bin/env bash
# `yade --check`, as a YADE user's CI runs it after an upgrade: YADE's own checks and, installed beside
# them by this module, its own (checkYadeRolling*.py), each run by YADE's runner and passed.
# Usage: test_yade_check.sh YADE_EXE
set -euo pipefail
yade=$1
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rc=0
(cd "$work" && "$yade" --check) >"$work/out.txt" 2>&1 || rc=$?
fail=0
for f in "$here"/checkYadeRolling*.py; do
  name=$(basename "$f")
  # the runner's block for this script: from "running:  NAME" to the next "####", holding its status
  status=$(awk -v n="running:  $name" '$0 == n {on = 1; next} on && /^####/ {exit} on && /Status:|failure/' "$work/out.txt")
  if ! grep -q "success" <<<"$status"; then
    echo "$name: not run, or not passed, by yade --check"; fail=1
  fi
done
[ $rc = 0 ] || { echo "yade --check exited with $rc"; fail=1; }
if [ $fail = 1 ]; then tail -40 "$work/out.txt"; echo "0 passed, 1 failed"; exit 1; fi
echo "yade --check: $(grep -c 'running:' "$work/out.txt") checks run, ours among them: $(ls "$here"/checkYadeRolling*.py | wc -l)"
echo "1 passed, 0 failed"
