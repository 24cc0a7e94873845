#!/usr/bin/env bash
# tools/sanitize.sh: build vdbpack and its tests with sanitizers and run them.
#
#   tools/sanitize.sh                 AddressSanitizer + UndefinedBehaviorSanitizer: the whole suite
#                                     and the fuzz corpus replays, in build-sanitize/
#   tools/sanitize.sh --thread        ThreadSanitizer: the tests of the parallel code, in build-tsan/
#   tools/sanitize.sh --configure     configure only (tools/fuzz.sh builds its harnesses itself)
#   tools/sanitize.sh -R CliTest      other arguments go to ctest
#
# Both builds use Debian's clang 14 at -O1 -g (RelWithDebInfo). ASan + UBSan: the library,
# the program, the tests and the libFuzzer harnesses of tests/fuzz (-DVDBPACK_SANITIZE=ON
# -DVDBPACK_FUZZ=ON), one build for the suite and the fuzzing. LeakSanitizer stays on
# (ASan's default on Linux): the suite gets no leak report, from our code or from the
# libraries. The tests that are too slow there are named, with the reason, in
# tests/sanitize-skip.txt, and are the only ones left out.
# Why clang and not GCC: at -O1 and -O2, GCC 12's -fsanitize=object-size (part of
# -fsanitize=undefined) reports a false "load of address ... with insufficient space for
# an object of type 'double'" in the insertion sort of src/shape/AnalyticShapes.cpp
# (sortByStart: std::swap(*(j - 1), *j) within a std::array; a standalone copy of the
# loop reproduces it at -O1 and -O2, not at -O0 or -Og), so a GCC build had to be a slow
# -Og Debug build. Clang 14 has no such report at -O1, and it has libFuzzer.
# ThreadSanitizer (-DVDBPACK_TSAN=ON): the library and vdbpack_tsan_tests (the engine's
# parallel step, resumes on 1 to 8 threads, turns and occupancy, parallel mesh queries,
# voxelisation and grid build; tests/CMakeLists.txt), no program. The tests load a
# libtbb.so.12 built with ThreadSanitizer from Debian's source of the installed version
# (tools/tsan-tbb.sh, in build-tsan/tbb/), so that ThreadSanitizer sees TBB's task
# hand-overs and joins; OpenVDB and assimp stay Debian's (src/OpenVdbTool.h). tools/
# tsan.supp would hold suppressions of reports proven to be false, each with its reason;
# it holds none.
# Environment: VDBPACK_JOBS (default 2) build and test jobs; VDBPACK_SANITIZE_DIR (default
# build-sanitize) and VDBPACK_TSAN_DIR (default build-tsan) the build folders.
set -euo pipefail

say() { echo "sanitize: $*" >&2; }
die() { echo "sanitize: error: $*" >&2; exit 1; }

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${VDBPACK_JOBS:-2}"
thread=0
configureOnly=0
ctestArgs=()
for arg in "$@"; do
  case "$arg" in
    --thread) thread=1 ;;
    --configure) configureOnly=1 ;;
    -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) ctestArgs+=("$arg") ;;
  esac
done

# The sanitizer options hold for the build too: gtest_discover_tests runs the instrumented
# test binary at build time to list its tests.
export ASAN_OPTIONS="${ASAN_OPTIONS:-strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/tools/lsan.supp}"
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:suppressions=$root/tools/tsan.supp}"

"$root/tools/setup.sh" --deps-only || die "installing the packages failed"
command -v clang++-14 >/dev/null || die "clang++-14 not found (tools/setup.sh installs clang-14)"

cd "$root"
common=(-G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DVDBPACK_BUILD_BENCHMARKS=OFF)
if ((thread)); then
  dir="${VDBPACK_TSAN_DIR:-$root/build-tsan}"
  what="ThreadSanitizer"
  options=(-DVDBPACK_TSAN=ON -DVDBPACK_BUILD_TOOLS=OFF)
  targets=(vdbpack_tsan_tests)
else
  dir="${VDBPACK_SANITIZE_DIR:-$root/build-sanitize}"
  what="AddressSanitizer + UndefinedBehaviorSanitizer, fuzz harnesses"
  options=(-DVDBPACK_SANITIZE=ON -DVDBPACK_FUZZ=ON)
  targets=(all)
fi

if [[ -f "$dir/build.ninja" ]]; then
  say "$dir is configured"
else
  say "configuring $dir ($what; clang 14, -O1 -g)"
  cmake -S "$root" -B "$dir" "${common[@]}" "${options[@]}" >&2 || die "cmake configure failed (see above)"
fi

((configureOnly)) && exit 0

if ((thread)); then
  # TBB's task hand-overs and joins happen inside libtbb.so.12: the tests load one built
  # with ThreadSanitizer (tools/tsan-tbb.sh says why), so that ThreadSanitizer sees them.
  tbbLib="$("$root/tools/tsan-tbb.sh" "$dir/tbb")" || die "building oneTBB with ThreadSanitizer failed (see above)"
  if [[ "$(sed -n 's/^VDBPACK_TSAN_TBB_LIB:PATH=//p' "$dir/CMakeCache.txt")" != "$tbbLib" ]]; then
    cmake -B "$dir" -DVDBPACK_TSAN_TBB_LIB="$tbbLib" >/dev/null || die "cmake could not set VDBPACK_TSAN_TBB_LIB"
  fi
fi

say "building in $dir with $jobs jobs"
cmake --build "$dir" -j"$jobs" --target "${targets[@]}" >&2 || die "build failed (see above)"

if ((thread)); then
  loaded="$(LD_LIBRARY_PATH="$tbbLib" ldd "$dir/tests/vdbpack_tsan_tests" | sed -n 's/^[[:space:]]*libtbb\.so\.12 => \([^ ]*\).*/\1/p')"
  [[ "$loaded" == "$tbbLib/libtbb.so.12" ]] \
    || die "vdbpack_tsan_tests would load libtbb.so.12 from '$loaded', not the instrumented $tbbLib/libtbb.so.12"
  say "running the parallel tests under ThreadSanitizer, with $loaded (TSAN_OPTIONS=$TSAN_OPTIONS)"
  ctest --test-dir "$dir" -j"$jobs" --output-on-failure "${ctestArgs[@]}"
else
  # tests/sanitize-skip.txt: one ctest name a line, then "#" and the reason.
  skip="$(sed -e 's/#.*//' -e 's/[[:space:]]*$//' -e '/^$/d' "$root/tests/sanitize-skip.txt" | sed 's/[][().*+?^$|\\]/\\&/g' | paste -sd'|')"
  say "running the suite (ASAN_OPTIONS=$ASAN_OPTIONS); left out, tests/sanitize-skip.txt: ${skip:-none}"
  ctest --test-dir "$dir" -j"$jobs" --output-on-failure ${skip:+-E "^($skip)\$"} "${ctestArgs[@]}"
fi
