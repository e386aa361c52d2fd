#!/bin/bash
# Instructions per step of each law on bench_step.py's packing, counted by valgrind's callgrind:
# unlike wall time, the count does not depend on what else the machine is doing, so small
# differences (an optional effect switched off) can be resolved. Instructions are not seconds:
# memory traffic is not in them, so this complements the timed bench, it does not replace it.
#   bash scripts/bench_instructions.sh [--n=3000] [--steps=20] [--variants=...] [--out=results/bench_instructions.json]
#   BENCH_CG_DIR=/tmp/cg bash scripts/bench_instructions.sh ...   keep the dumps; then callgrind_annotate /tmp/cg/callgrind.out.*.2
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
cd "$here/.."
source "$(bash "$here/setup_yade.sh" | tail -1)"
command -v valgrind >/dev/null || apt-get install -y valgrind
n=3000; args=()
for a in "$@"; do case "$a" in --n=*) n="${a#--n=}";; *) args+=("$a");; esac; done
# BENCH_CG_DIR=dir keeps the callgrind dumps there (one per variant, in order) for callgrind_annotate
if [ -n "${BENCH_CG_DIR:-}" ]; then cg="$BENCH_CG_DIR"; mkdir -p "$cg"; else cg="$(mktemp -d)"; trap 'rm -rf "$cg"' EXIT; fi
positions="$cg/positions_{n}.json"
# settle natively once (valgrind would take minutes for it), then count under callgrind
OMP_NUM_THREADS=1 "$YADE_EXE" -n -j1 -x "$here/bench_step.py" --n="$n" --positions="$positions" --variants=none --steps=1 --rounds=1 --out="$cg/settle.json" >/dev/null
OMP_NUM_THREADS=1 valgrind --tool=callgrind --collect-atstart=no '--toggle-collect=*moveToNextTimeStep*' \
	--callgrind-out-file="$cg/callgrind.out.%p" \
	"$YADE_EXE" -n -j1 -x "$here/bench_step.py" --n="$n" --positions="$positions" --instructions --cgdir="$cg" \
	--steps=20 --out=results/bench_instructions.json "${args[@]}" 2>&1 | grep -v '^=='
