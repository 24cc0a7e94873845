#!/usr/bin/env bash
# tools/tsan-tbb.sh DIR: build oneTBB with ThreadSanitizer into DIR, from the Debian source
# package of the very version installed (libtbb12), and print the folder of its libtbb.so.12.
#
#   tools/tsan-tbb.sh build-tsan/tbb      (tools/sanitize.sh --thread calls it)
#
# Why: Debian's libtbb.so.12 is not instrumented, and TBB hands every task from the thread
# that spawns it to the thread that runs it, and joins them, through atomics inside that
# library. ThreadSanitizer would see the accesses on both sides (our code, and TBB's task
# templates compiled into it) but not the synchronisation between them, and report races
# that are none. With an instrumented libtbb.so.12 first on the library path, our code and
# OpenVDB's (which links the same soname) use a TBB whose synchronisation ThreadSanitizer
# sees, so no report needs a suppression. The headers stay Debian's: the build must be of
# the same version, which this script checks.
#
# The source comes from Debian's archive (`apt-get source`, the deb-src twin of the
# machine's own apt sources, with apt lists kept in DIR/apt: the system's apt
# configuration is not touched). A second run finds DIR/lib/libtbb.so.12 built from that
# version and returns at once. Needs clang-14, cmake, ninja, dpkg-source (dpkg-dev), all
# installed by tools/setup.sh. Environment: VDBPACK_JOBS (default 2) build jobs.
set -euo pipefail

say() { echo "tsan-tbb: $*" >&2; }
die() { echo "tsan-tbb: error: $*" >&2; exit 1; }

(($# == 1)) || die "usage: tools/tsan-tbb.sh DIR (the folder to build oneTBB into)"
[[ "$1" == -h || "$1" == --help ]] && { sed -n '2,4p' "$0" | sed 's/^# \{0,1\}//'; exit 0; }
mkdir -p "$1" || die "cannot make the folder '$1'"
dir="$(cd "$1" && pwd)"
jobs="${VDBPACK_JOBS:-2}"

version="$(dpkg-query -W -f='${Version}' libtbb12 2>/dev/null)" \
  || die "libtbb12 is not installed (tools/setup.sh installs libtbb-dev)"
stamp="$dir/lib/built-from"
if [[ -f "$dir/lib/libtbb.so.12" && -f "$stamp" && "$(cat "$stamp")" == "onetbb $version" ]]; then
  say "$dir/lib/libtbb.so.12 is built (onetbb $version, ThreadSanitizer)"
  echo "$dir/lib"
  exit 0
fi
for tool in clang++-14 clang-14 cmake ninja dpkg-source apt-get; do
  command -v "$tool" >/dev/null || die "$tool not found (tools/setup.sh installs it)"
done

# 1. The source package, through apt lists of our own.
apt=(-o "Dir::Etc::sourcelist=/dev/null" -o "Dir::Etc::sourceparts=$dir/apt/sources.list.d"
     -o "Dir::State::Lists=$dir/apt/lists" -o "Dir::Cache=$dir/apt/cache"
     -o "APT::Sandbox::User=root" -q)
rm -rf "$dir/apt" "$dir/source" "$dir/download"
mkdir -p "$dir/apt/sources.list.d" "$dir/apt/lists/partial" "$dir/apt/cache/archives/partial" "$dir/download"
found=0
for f in /etc/apt/sources.list.d/*.sources; do
  [[ -f "$f" ]] || continue
  grep -q '^Types:.*\bdeb\b' "$f" || continue
  sed 's/^Types:.*/Types: deb-src/' "$f" >"$dir/apt/sources.list.d/$(basename "$f")"
  found=1
done
if [[ -f /etc/apt/sources.list ]] && grep -q '^deb ' /etc/apt/sources.list; then
  sed -n 's/^deb /deb-src /p' /etc/apt/sources.list >"$dir/apt/sources.list.d/sources.list"
  found=1
fi
((found)) || die "no Debian archive in /etc/apt/sources.list or /etc/apt/sources.list.d/*.sources to take the source of onetbb from"
say "fetching the source of onetbb $version from Debian's archive"
apt-get "${apt[@]}" update >"$dir/apt/update.log" 2>&1 \
  || die "apt-get update of the source lists failed (log: $dir/apt/update.log)"
(cd "$dir/download" && apt-get "${apt[@]}" source --download-only "onetbb=$version" >"$dir/apt/source.log" 2>&1) \
  || die "apt-get source onetbb=$version failed (log: $dir/apt/source.log)"
dpkg-source -x "$dir/download"/onetbb_*.dsc "$dir/source" >"$dir/apt/unpack.log" 2>&1 \
  || die "dpkg-source could not unpack onetbb (log: $dir/apt/unpack.log)"

# The headers we compile against are Debian's (/usr/include/oneapi/tbb): the library must
# be the same version.
header=/usr/include/oneapi/tbb/version.h
[[ -f "$header" ]] || die "$header not found (libtbb-dev)"
for part in MAJOR MINOR; do
  ours="$(sed -n "s/^#define TBB_VERSION_$part \([0-9]*\).*/\1/p" "$header")"
  theirs="$(sed -n "s/^#define TBB_VERSION_$part \([0-9]*\).*/\1/p" "$dir/source/include/oneapi/tbb/version.h")"
  [[ -n "$ours" && "$ours" == "$theirs" ]] \
    || die "the source's TBB_VERSION_$part is '$theirs', the installed headers' '$ours'"
done

# 2. libtbb alone (no tbbmalloc: Debian's OpenVDB and our code do not link it), with TBB's
# own ThreadSanitizer option, by the compiler of our sanitizer builds.
say "building libtbb.so.12 with ThreadSanitizer in $dir/build"
cmake -S "$dir/source" -B "$dir/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 -DTBB_SANITIZE=thread \
  -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBB_STRICT=OFF -DTBBMALLOC_BUILD=OFF \
  -DCMAKE_INSTALL_PREFIX="$dir" -DCMAKE_INSTALL_LIBDIR=lib >"$dir/apt/configure.log" 2>&1 \
  || die "configuring oneTBB failed (log: $dir/apt/configure.log)"
cmake --build "$dir/build" -j"$jobs" --target tbb >"$dir/apt/build.log" 2>&1 \
  || die "building oneTBB failed (log: $dir/apt/build.log)"
mkdir -p "$dir/lib"
built="$(find "$dir/build" -name 'libtbb.so.12*' -type f | head -1)"
[[ -n "$built" ]] || die "the oneTBB build made no libtbb.so.12 (log: $dir/apt/build.log)"
cp "$built" "$dir/lib/libtbb.so.12.tmp" && mv "$dir/lib/libtbb.so.12.tmp" "$dir/lib/libtbb.so.12"
symbols="$(nm -D "$dir/lib/libtbb.so.12")" || die "nm could not read $dir/lib/libtbb.so.12"
[[ "$symbols" == *__tsan_* ]] \
  || die "$dir/lib/libtbb.so.12 has no ThreadSanitizer calls: TBB_SANITIZE=thread did not take"
echo "onetbb $version" >"$stamp"
say "built $dir/lib/libtbb.so.12 (onetbb $version, ThreadSanitizer)"
echo "$dir/lib"
