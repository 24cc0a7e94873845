#!/usr/bin/env bash
# tools/setup.sh: make a machine ready to build and run vdbpack, then build it.
#
#   tools/setup.sh              install the missing Debian packages, configure build/ (once), build
#   tools/setup.sh --deps-only  install the missing Debian packages only
#
# Idempotent: packages already installed are not touched (`apt-get update` runs only when
# something is missing), build/ is configured only when it has no build.ninja yet, and a
# second build is a no-op for Ninja. Runs from any folder; works as root, or through sudo.
# Environment: VDBPACK_JOBS (default 2) build jobs.
set -euo pipefail

# Everything the build, the tests and the analysis report need, from Debian 12's archive.
# libboost-iostreams-dev: Debian's OpenVDB CMake module needs it, libopenvdb-dev does not
# pull it in. chromium: the analysis report test renders its page headless. libjs-three:
# three.js r111, which the report's 3-D view inlines (npm's current release is not
# reachable offline; r111 is what Debian 12 ships). clang-14 and libclang-rt-14-dev (only
# recommended by clang, so named): the sanitizer builds and the libFuzzer harnesses of
# tools/sanitize.sh and tools/fuzz.sh. dpkg-dev and xz-utils: tools/tsan-tbb.sh unpacks
# Debian's oneTBB source package to build it with ThreadSanitizer.
PACKAGES=(
  cmake ninja-build g++ ccache pkg-config
  libopenvdb-dev libboost-iostreams-dev libtbb-dev libeigen3-dev libassimp-dev
  libgtest-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libpng-dev
  librandom123-dev libbenchmark-dev
  libopenvdb-tools python3-openvdb python3-numpy
  chromium libjs-three
  clang-14 libclang-rt-14-dev dpkg-dev xz-utils
)

say() { echo "setup: $*" >&2; }
die() { echo "setup: error: $*" >&2; exit 1; }

usage() {
  sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'
}

depsOnly=0
for arg in "$@"; do
  case "$arg" in
    --deps-only) depsOnly=1 ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown argument '$arg'" ;;
  esac
done

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${VDBPACK_JOBS:-2}"

# 1. Packages: install only what dpkg does not list as installed.
command -v dpkg-query >/dev/null || die "dpkg-query not found: this script needs Debian (12, bookworm) or a derivative"
# One dpkg-query for all (it prints nothing for a package it has never heard of).
installed=" $(dpkg-query -W -f='${Package}:${db:Status-Status} ' "${PACKAGES[@]}" 2>/dev/null || true) "
missing=()
for p in "${PACKAGES[@]}"; do
  [[ "$installed" == *" $p:installed "* ]] || missing+=("$p")
done

if ((${#missing[@]})); then
  if [[ "$(id -u)" -eq 0 ]]; then
    asRoot=()
  elif command -v sudo >/dev/null; then
    asRoot=(sudo)
  else
    die "missing packages: ${missing[*]}; run this script as root, or install them (apt-get install ${missing[*]})"
  fi
  say "installing ${#missing[@]} missing package(s): ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${asRoot[@]}" apt-get update -q >&2 || die "apt-get update failed"
  "${asRoot[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}" >&2 \
    || die "apt-get install failed for: ${missing[*]}"
else
  say "all ${#PACKAGES[@]} packages are installed"
fi

((depsOnly)) && exit 0

# 2. Configure once (a half-configured folder, without build.ninja, is configured again).
cd "$root"
if [[ -f build/build.ninja ]]; then
  say "build/ is configured"
else
  say "configuring build/ (Ninja, Release)"
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >&2 || die "cmake configure failed (see above)"
fi

# 3. Build (a no-op when nothing changed).
say "building in build/ with $jobs jobs"
cmake --build build -j"$jobs" >&2 || die "build failed (see above)"
say "done: build/bin/vdbpack"
