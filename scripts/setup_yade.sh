#!/usr/bin/env bash
# Set up everything yade-rolling needs on a Debian 12 machine:
#   1. Debian build/run dependencies (apt-get),
#   2. YADE's source from Debian's source package (private apt config, system sources untouched),
#   3. a YADE build with only the features this project uses, installed into a cache outside the
#      checkout and keyed by version + options, so that later runs cost seconds.
# Prints the path of an env file; `source` it to get YADE_SOURCE_DIR, YADE_BUILD_DIR, YADE_PREFIX,
# YADE_EXE, YADE_LIBDIR, YADE_PYTHON.
#
# Environment (all optional):
#   YADE_ROLLING_CACHE   cache root (default /var/cache/yade-rolling)
#   YADE_SOURCE_DIR + YADE_BUILD_DIR + YADE_PREFIX   use an existing YADE (source tree, its build tree,
#                        its install prefix); nothing is built then
#   YADE_ROLLING_JOBS    parallel build jobs (default: nproc)
#   YADE_ROLLING_SKIP_APT=1  do not call apt-get (dependencies already present)
set -euo pipefail

# YADE and boost-python belong to Debian's python; a pyenv shim first on PATH must not win.
PATH=$(printf '%s' "$PATH" | tr ':' '\n' | grep -v pyenv | paste -sd: -)
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:$PATH"
PY=/usr/bin/python3
PY_VER=$($PY -c 'import sys; print("%d.%d" % sys.version_info[:2])')

YADE_VERSION=2025.2.0
YADE_DEB_VERSION=2025.2.0-1
YADE_TARBALL=yade_${YADE_VERSION}.orig.tar.bz2
# From trixie's signed Sources index; apt checks it too, we check again after a partial fetch.
YADE_SHA256=42702372251bf5e8f07a364bdf30533a1318947e4db90435b1f89293dc029156
CACHE=${YADE_ROLLING_CACHE:-/var/cache/yade-rolling}
JOBS=${YADE_ROLLING_JOBS:-$(nproc)}

# Only what the scenarios need: DEM core (spheres, facets, boxes, walls, colliders, Newton,
# GlobalStiffnessTimeStepper, CundallStrack, CohFrict moment law, ViscEl, HertzMindlin) and the python
# modules plot/pack/export/ymport/batch. The unity build is what keeps the cold build under 20 min.
YADE_CMAKE_OPTS=(
  -DCMAKE_BUILD_TYPE=Release
  -DDISABLE_ALL=ON -DENABLE_OPENMP=ON -DENABLE_LOGGER=ON -DENABLE_MULTI_REAL_HP=OFF
  -DDISABLE_SAVE_TEMPS=ON -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=16
  -DNOSUFFIX=ON
  # yade.mpy: one scene across processes (YADE_MPI changes Body/Scene layout; the module follows)
  -DENABLE_MPI=ON
)

APT_BUILD_DEPS=(
  build-essential cmake ccache pkg-config bzip2 libboost-all-dev libeigen3-dev libbz2-dev zlib1g-dev
  python3-dev python3-numpy python3-ipython python3-matplotlib python3-pygraphviz python3-xlib
  python3-sphinx python3-tk python3-mpmath
  libgtest-dev libbenchmark-dev
  libcgal-dev libgmp-dev libmpfr-dev
  # the report: Markdown to HTML by a maintained library, and the HTML checked in a headless browser
  python3-markdown chromium
  # yade.mpy (Open MPI + mpi4py) and the SLURM runner's local test cluster
  openmpi-bin libopenmpi-dev python3-mpi4py
  slurmctld slurmd slurm-client munge
  # the cross-code checks in the test command (LIGGGHTS 3.8.0 rolling models, LAMMPS GRANULAR)
  liggghts lammps
  # the joint calibration's surrogate (Gaussian-process regression)
  python3-sklearn
)

log() { printf '[setup %s] %s\n' "$(date +%H:%M:%S)" "$*" >&2; }
die() { log "ERROR: $*"; exit 1; }

install_apt_deps() {
  [ "${YADE_ROLLING_SKIP_APT:-0}" = 1 ] && return 0
  local missing=()
  for p in "${APT_BUILD_DEPS[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && { log "apt dependencies present"; return 0; }
  log "installing ${#missing[@]} Debian packages: ${missing[*]}"
  local sudo=""; [ "$(id -u)" -ne 0 ] && sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

fetch_yade_source() {
  local dl="$CACHE/download"
  mkdir -p "$dl"
  if [ -f "$dl/$YADE_TARBALL" ] && echo "$YADE_SHA256  $dl/$YADE_TARBALL" | sha256sum -c --quiet - 2>/dev/null; then
    return 0
  fi
  log "fetching YADE $YADE_DEB_VERSION with apt-get source (private apt config for trixie deb-src)"
  local aptdir="$CACHE/apt"
  mkdir -p "$aptdir/lists/partial" "$aptdir/cache/archives/partial"
  echo "deb-src [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] http://deb.debian.org/debian trixie main" \
    > "$aptdir/sources.list"
  local opts=(-o "Dir::Etc::SourceList=$aptdir/sources.list" -o "Dir::Etc::SourceParts=/nonexistent"
              -o "Dir::State::Lists=$aptdir/lists" -o "Dir::Cache=$aptdir/cache")
  apt-get "${opts[@]}" update -qq
  # The .dsc/.asc/.debian.tar.xz parts answer 404 on this mirror, so apt-get exits non-zero even
  # though it fetched and hash-checked the upstream tarball; keep the tarball, re-check it ourselves.
  (cd "$dl" && apt-get "${opts[@]}" source --download-only "yade=$YADE_DEB_VERSION" >"$dl/apt-source.log" 2>&1) || true
  [ -f "$dl/$YADE_TARBALL" ] || { tail -20 "$dl/apt-source.log" >&2; die "apt-get source did not deliver $YADE_TARBALL"; }
  echo "$YADE_SHA256  $dl/$YADE_TARBALL" | sha256sum -c --quiet - || die "SHA256 mismatch for $YADE_TARBALL"
}

# Follow a background build: one line every 30 s with step, percent and elapsed time.
run_with_progress() {
  local what=$1 logf=$2; shift 2
  local t0=$SECONDS
  "$@" >"$logf" 2>&1 &
  local pid=$!
  while kill -0 $pid 2>/dev/null; do
    sleep 30 &
    wait $! || true
    kill -0 $pid 2>/dev/null || break
    local pct; pct=$(grep -o '^\[ *[0-9]*%\]' "$logf" | tail -1 | tr -d '[ ]' || true)
    log "$what: ${pct:-starting} after $(( (SECONDS - t0) / 60 )) min $(( (SECONDS - t0) % 60 )) s"
  done
  if ! wait $pid; then
    log "$what FAILED after $((SECONDS - t0)) s; last lines of $logf:"
    tail -40 "$logf" >&2
    die "$what failed, full log: $logf"
  fi
  log "$what done in $((SECONDS - t0)) s"
}

build_yade() {
  local key; key=$( (echo "$YADE_VERSION"; printf '%s\n' "${YADE_CMAKE_OPTS[@]}"; g++ -dumpfullversion; $PY -c 'import sys; print(sys.version)') | sha256sum | cut -c1-12)
  local root="$CACHE/yade-$YADE_VERSION-$key"
  YADE_SOURCE_DIR="$root/src/trunk-$YADE_VERSION"
  YADE_BUILD_DIR="$root/build"
  YADE_PREFIX="$root/install"
  if [ -f "$root/INSTALLED" ]; then
    log "YADE $YADE_VERSION cached in $root"
    return 0
  fi
  fetch_yade_source
  local t0=$SECONDS
  rm -rf "$root"; mkdir -p "$root/src" "$YADE_BUILD_DIR"
  tar -C "$root/src" -xjf "$CACHE/download/$YADE_TARBALL"
  log "configuring YADE in $YADE_BUILD_DIR"
  (cd "$YADE_BUILD_DIR" && cmake "$YADE_SOURCE_DIR" "${YADE_CMAKE_OPTS[@]}" \
      -DCMAKE_INSTALL_PREFIX="$YADE_PREFIX" -DPYTHON_EXECUTABLE=$PY -DPYTHON_VERSION=$PY_VER \
      >"$root/configure.log" 2>&1) || { tail -40 "$root/configure.log" >&2; die "YADE configure failed, full log: $root/configure.log"; }
  run_with_progress "building YADE (-j$JOBS)" "$root/build.log" make -C "$YADE_BUILD_DIR" -j"$JOBS"
  run_with_progress "installing YADE" "$root/install.log" make -C "$YADE_BUILD_DIR" install
  echo "cold build: $((SECONDS - t0)) s, $(date -u +%FT%TZ), jobs=$JOBS" > "$root/INSTALLED"
  log "YADE built and installed in $((SECONDS - t0)) s"
}

main() {
  install_apt_deps
  if [ -n "${YADE_SOURCE_DIR:-}" ] || [ -n "${YADE_BUILD_DIR:-}" ] || [ -n "${YADE_PREFIX:-}" ]; then
    [ -d "${YADE_SOURCE_DIR:-/nonexistent}/core" ] || die "YADE_SOURCE_DIR must name a YADE source tree (got '${YADE_SOURCE_DIR:-}')"
    [ -f "${YADE_BUILD_DIR:-/nonexistent}/CMakeCache.txt" ] || die "YADE_BUILD_DIR must name a configured YADE build tree (got '${YADE_BUILD_DIR:-}')"
    [ -d "${YADE_PREFIX:-/nonexistent}/bin" ] || die "YADE_PREFIX must name a YADE install prefix (got '${YADE_PREFIX:-}')"
    log "using existing YADE: $YADE_PREFIX"
    ENVFILE="$CACHE/external-yade-env.sh"
  else
    build_yade
    ENVFILE="$(dirname "$YADE_BUILD_DIR")/yade-env.sh"
  fi
  local exe; exe=$(ls "$YADE_PREFIX"/bin/yade* 2>/dev/null | grep -v -- '-batch\|-oar\|\.py$' | head -1)
  [ -x "$exe" ] || die "no yade executable under $YADE_PREFIX/bin"
  local lib libdir
  lib=$(find "$YADE_PREFIX" -name 'libpkg_dem.so' -print -quit 2>/dev/null || true)
  # (not dirname of nothing: that is '.', a directory, and the env file would point at the caller's cwd)
  [ -n "$lib" ] && [ -f "$lib" ] || die "no libpkg_dem.so under $YADE_PREFIX: the YADE install is incomplete (remove it to rebuild)"
  libdir=$(dirname "$lib")
  mkdir -p "$(dirname "$ENVFILE")"
  cat >"$ENVFILE" <<EOT
export YADE_SOURCE_DIR='$YADE_SOURCE_DIR'
export YADE_BUILD_DIR='$YADE_BUILD_DIR'
export YADE_PREFIX='$YADE_PREFIX'
export YADE_EXE='$exe'
export YADE_LIBDIR='$libdir'
export YADE_PYTHON='$PY'
EOT
  echo "$ENVFILE"
}
main "$@"; exit $?   # (one line: bash has read it whole, so an edit of this file while main runs changes nothing)
