#!/usr/bin/env bash
# The build refuses a YADE other than the one the mirrored routines were checked against (CMakeLists.txt,
# YADE_ROLLING_MIRRORED_YADE), naming both versions, and builds against it only when told to.
# Usage: test_yade_version.sh CMAKE
set -euo pipefail
cmake=$1
here=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fake=$work/yade-build
mkdir -p "$fake/CMakeFiles/pkg_dem.dir"
echo "version='2026.1.0'" > "$fake/config.py"
echo "CXX_FLAGS = -O2" > "$fake/CMakeFiles/pkg_dem.dir/flags.make"
if "$cmake" -S "$here" -B "$work/b1" -DYADE_BUILD_DIR="$fake" -DYADE_LIBDIR="$work" >"$work/out1.txt" 2>&1; then
  echo "configured against YADE 2026.1.0 without a word"; echo "0 passed, 1 failed"; exit 1
fi
grep -q "is YADE '2026.1.0'" "$work/out1.txt" && grep -q "checked against YADE 2025.2.0" "$work/out1.txt" \
  || { cat "$work/out1.txt"; echo "the refusal does not name both versions"; echo "0 passed, 1 failed"; exit 1; }
# told to: the check is passed (the configure goes on to the next thing the fake build lacks)
"$cmake" -S "$here" -B "$work/b2" -DYADE_BUILD_DIR="$fake" -DYADE_LIBDIR="$work" -DYADE_ROLLING_ALLOW_UNCHECKED_YADE=ON >"$work/out2.txt" 2>&1 || true
if grep -q "checked against YADE 2025.2.0" "$work/out2.txt"; then cat "$work/out2.txt"; echo "0 passed, 1 failed"; exit 1; fi
echo "1 passed, 0 failed"
