#!/usr/bin/env bash
# Install the built module (staged by `DESTDIR=STAGE cmake --install`) into YADE's libDir, refusing
# while a table runs on the installed one, and stamp what was installed with its commit.
#   bash scripts/install_module.sh STAGED_LIBDIR YADE_LIBDIR COMMIT
# A table (scripts/run.sh triaxial, repose, sandpile-full, calibrate) holds a shared lock on
# YADE_LIBDIR/.yade_rolling.tables.lock for as long as it runs: its later jobs start new YADE processes,
# which would load whatever is installed then, under the commit the table started with. So a changed
# module is installed only under the exclusive lock (exit 3 when a table holds it); an unchanged one
# needs no lock. Each file is replaced by a rename (a running YADE keeps the copy it mapped), and
# py/yade_rolling/installed.json names the commit, which each job's record names per segment
# (yade_rolling.checkpoint.start_segment).
set -euo pipefail
src=${1:?staged libdir}; dst=${2:?YADE libdir}; commit=${3:?commit}
lock="$dst/.yade_rolling.tables.lock"
stamp="$dst/py/yade_rolling/installed.json"

changed=()
while IFS= read -r -d '' f; do
  rel=${f#"$src"/}
  cmp -s "$f" "$dst/$rel" || changed+=("$rel")
done < <(find "$src" -type f -print0)
# what the build no longer has is removed: the benchmark-only plugin, built by `test` and `bench` only
# (built against an older module, YADE would load it at start-up all the same)
stale=()
bench_plugin=libyade_rolling_bench.so
[ -e "$src/$bench_plugin" ] || [ ! -e "$dst/$bench_plugin" ] || stale+=("$bench_plugin")
# and a module of the Python package that it no longer has (moved or removed: it would still be imported)
while IFS= read -r -d '' f; do
  rel=${f#"$dst"/}
  [ -e "$src/$rel" ] || stale+=("$rel")
done < <(find "$dst/py/yade_rolling" -type f -name '*.py' -print0 2>/dev/null)

write_stamp() {
  mkdir -p "$(dirname "$stamp")"
  printf '{"commit": "%s", "date": "%s"}\n' "$commit" "$(date -u +%FT%TZ)" > "$stamp.tmp.$$"
  mv -f "$stamp.tmp.$$" "$stamp"
}

if [ ${#changed[@]} = 0 ] && [ ${#stale[@]} = 0 ]; then
  write_stamp
  echo "[install] the installed module is this build already (${commit})" >&2
  exit 0
fi
exec {fd}>>"$lock"
if ! flock -x -n "$fd"; then
  echo "[install] NOT installed: a table is running on the installed module (it holds $lock), and its later jobs would load" \
       "this build under the commit it started with. Wait for it to end, or build into another YADE (YADE_ROLLING_CACHE)." \
       "Changed: ${changed[*]}" >&2
  exit 3
fi
for rel in "${changed[@]}"; do
  mkdir -p "$(dirname "$dst/$rel")"
  cp -p "$src/$rel" "$dst/$rel.new.$$"
  mv -f "$dst/$rel.new.$$" "$dst/$rel"
done
for rel in ${stale[@]+"${stale[@]}"}; do rm -f "$dst/$rel"; done
write_stamp
echo "[install] ${#changed[@]} file(s) installed into $dst, ${#stale[@]} removed (${commit})" >&2
