#!/bin/bash
# Instructions per step of each law on bench_step.py's packing, counted by valgrind's callgrind:
# unlike wall time, the count does not depend on what else the machine is doing, so small
# differences (an optional effect switched off) can be resolved. Instructions are not seconds:
# memory traffic is not in them, so this complements the timed bench, it does not replace it.
#   bash bench/bench_instructions.sh [--n=3000] [--steps=20] [--variants=...] [--out=results/bench_instructions.json]
#   bash bench/bench_instructions.sh --cache --n=10000 ...   simulated cache misses too (results/bench_cache.json)
#   BENCH_CG_DIR=/tmp/cg bash bench/bench_instructions.sh ...   keep the dumps; then callgrind_annotate /tmp/cg/callgrind.out.*.2
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
cd "$here/.."
source "$(bash "$here/../scripts/setup_yade.sh" | tail -1)"
command -v valgrind >/dev/null || apt-get install -y valgrind
n=3000; args=(); out=results/bench_instructions.json; sim=()
# the code measured, named when the run starts (yade_rolling.provenance)
commit=$(PYTHONPATH="$here/../py" /usr/bin/python3 -c 'from yade_rolling import provenance; print(provenance.commit())')
for a in "$@"; do case "$a" in
	--n=*) n="${a#--n=}";;
	--out=*) out="${a#--out=}";;
	# valgrind's cache model as well (about twice as slow): misses that instructions leave out. The
	# sizes are those of one core of this machine's family (AMD EPYC: 32 KiB L1d, 16 MiB L3 slice).
	--cache) sim=(--cache-sim=yes --I1=32768,8,64 --D1=32768,8,64 --LL=16777216,16,64); out=results/bench_cache.json
	         args+=("--cache-model=L1 32 KiB 8-way, last level 16 MiB 16-way, 64 B lines");;
	*) args+=("$a");;
esac; done
# BENCH_CG_DIR=dir keeps the callgrind dumps there (one per variant, in order) for callgrind_annotate
if [ -n "${BENCH_CG_DIR:-}" ]; then cg="$BENCH_CG_DIR"; mkdir -p "$cg"; else cg="$(mktemp -d)"; trap 'rm -rf "$cg"' EXIT; fi
positions="$cg/positions_{n}.json"
# settle natively once (valgrind would take minutes for it), then count under callgrind
OMP_NUM_THREADS=1 "$YADE_EXE" -n -j1 -x "$here/bench_step.py" --n="$n" --positions="$positions" --variants=none --steps=1 --rounds=1 --out="$cg/settle.json" >/dev/null
OMP_NUM_THREADS=1 valgrind --tool=callgrind "${sim[@]}" --collect-atstart=no '--toggle-collect=*moveToNextTimeStep*' \
	--callgrind-out-file="$cg/callgrind.out.%p" \
	"$YADE_EXE" -n -j1 -x "$here/bench_step.py" --n="$n" --positions="$positions" --instructions --cgdir="$cg" \
	--steps=20 "${args[@]}" --out="$out" 2>&1 | grep -v '^=='
# provenance, so that the file can be committed as a measured record (records/README.md)
PYTHONPATH="$here/../py" /usr/bin/python3 - "$out" "bash bench/bench_instructions.sh $*" "$commit" <<'PY'
import json, sys
from yade_rolling import provenance
path, command, commit = sys.argv[1:4]
d = json.load(open(path))
d['_provenance'] = provenance.stamp(command, commit)
json.dump(d, open(path, 'w'), indent=1)
PY
