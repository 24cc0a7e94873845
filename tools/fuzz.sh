#!/usr/bin/env bash
# tools/fuzz.sh: run the libFuzzer harnesses of tests/fuzz for as long as asked.
#
#   tools/fuzz.sh                       every harness for 60 s, one after another
#   tools/fuzz.sh -t 600 -j 2 mesh vdb_header
#                                       those two for 600 s each, two at once
#   tools/fuzz.sh --seed 1 --runs bed_file=100000,mesh=500
#                                       a fixed number of inputs from a fixed seed: the
#                                       same inputs on every run of the same build (CI)
#   tools/fuzz.sh --list                the harnesses
#
# Harnesses: bed_file (bed-file text to a Bed), overrides (section.key=value), pose_table
# (pellets.csv, analyze --poses, pack --from), mesh (STL, OBJ, PLY through assimp, repair
# and closedness checks), vdb_header (a .vdb's header and metadata). They are built with
# ASan + UBSan in build-sanitize/ (VDBPACK_SANITIZE_DIR; configured by tools/sanitize.sh).
# Each starts from its seed corpus tests/fuzz/corpus/NAME/ and keeps what it learns in
# DIR/fuzz-work/NAME/ (the repository's corpus is not touched); a finding (crash, hang over
# 10 s, sanitizer report, allocation over 2 GB, an exception that is not a vdbpack::Error)
# is written to DIR/fuzz-findings/ and makes the script fail. A finding becomes a
# regression input by copying it into tests/fuzz/corpus/NAME/ with the fix.
# Prints per harness the executions, the coverage (cov: edges, ft: features) and the
# corpus size libFuzzer reports at the end; the full logs are in DIR/fuzz-work/NAME.log.
set -euo pipefail

say() { echo "fuzz: $*" >&2; }
die() { echo "fuzz: error: $*" >&2; exit 1; }

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dir="${VDBPACK_SANITIZE_DIR:-$root/build-sanitize}"
all=(bed_file overrides pose_table mesh vdb_header)
seconds=60
parallel=1
seed=""
declare -A runsOf
names=()
while (($#)); do
  case "$1" in
    -t|--time) seconds="${2:?}"; shift ;;
    -j|--jobs) parallel="${2:?}"; shift ;;
    --seed) seed="${2:?}"; [[ "$seed" =~ ^[0-9]+$ && "$seed" -gt 0 ]] || die "--seed takes a whole number > 0, not '$seed'"; shift ;;
    --runs)
      IFS=, read -r -a pairs <<<"${2:?}"
      for pair in "${pairs[@]}"; do
        [[ "$pair" =~ ^([a-z_]+)=([0-9]+)$ && " ${all[*]} " == *" ${BASH_REMATCH[1]} "* ]] \
          || die "--runs takes NAME=COUNT,... of the harnesses (${all[*]}), not '$pair'"
        runsOf[${BASH_REMATCH[1]}]=${BASH_REMATCH[2]}
      done
      shift ;;
    --list) printf '%s\n' "${all[@]}"; exit 0 ;;
    -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option '$1' (tools/fuzz.sh --help)" ;;
    *) [[ " ${all[*]} " == *" $1 "* ]] || die "no harness '$1' (harnesses: ${all[*]})"; names+=("$1") ;;
  esac
  shift
done
((${#names[@]})) || names=("${all[@]}")
[[ "$seconds" =~ ^[0-9]+$ && "$seconds" -gt 0 ]] || die "--time takes whole seconds > 0, not '$seconds'"
[[ "$parallel" =~ ^[0-9]+$ && "$parallel" -gt 0 ]] || die "--jobs takes a count > 0, not '$parallel'"

"$root/tools/sanitize.sh" --configure || die "configuring $dir failed"
targets=()
for name in "${names[@]}"; do targets+=("fuzz_$name"); done
say "building ${targets[*]} in $dir"
cmake --build "$dir" -j"${VDBPACK_JOBS:-2}" --target "${targets[@]}" >&2 || die "building the harnesses failed"

work="$dir/fuzz-work"
findings="$dir/fuzz-findings"
mkdir -p "$work" "$findings"

# One harness: libFuzzer on a working corpus seeded from the repository's.
runOne() {
  local name="$1" bin="$dir/fuzz/fuzz_$1" log="$work/$1.log"
  local dict="$root/tests/fuzz/$1.dict"
  mkdir -p "$work/$name"
  local args=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048
              -print_final_stats=1 -artifact_prefix="$findings/$name-")
  [[ -f "$dict" ]] && args+=(-dict="$dict")
  [[ -n "$seed" ]] && args+=(-seed="$seed")
  [[ -n "${runsOf[$name]:-}" ]] && args+=(-runs="${runsOf[$name]}")
  # ASan's options for fuzzing: libFuzzer's leak check per input stays on.
  ASAN_OPTIONS="${ASAN_OPTIONS:-strict_string_checks=1:detect_stack_use_after_return=1}" \
  UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}" \
  LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/tools/lsan.supp}" \
    "$bin" "${args[@]}" "$work/$name" "$root/tests/fuzz/corpus/$name" >"$log" 2>&1
}

# Summary of one log: executions, coverage, corpus, and the finding if any.
summary() {
  local name="$1" log="$work/$1.log" code="$2"
  local last runs
  last="$(grep -E '^#[0-9]+' "$log" | tail -1 || true)"
  runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  printf '%-11s executions %s; %s\n' "$name" "${runs:-?}" \
    "$(sed -E 's/^#[0-9]+[[:space:]]+[A-Z]+[[:space:]]+//; s/ exec\/s.*//' <<<"$last")"
  if ((code)); then
    echo "  FINDING (exit $code): $(grep -m1 -E 'ERROR: |ALARM: |fuzz: |runtime error: |terminate called' "$log" || echo "see $log")"
    grep -E 'Test unit written' "$log" | sed 's/^/  /' || true
  fi
}

say "running ${names[*]} for $seconds s each, $parallel at once (logs in $work)"
failed=0
declare -A codes
for ((i = 0; i < ${#names[@]}; i += parallel)); do
  batch=("${names[@]:i:parallel}")
  pids=()
  for name in "${batch[@]}"; do runOne "$name" & pids+=($!); done
  for ((k = 0; k < ${#batch[@]}; ++k)); do
    code=0
    wait "${pids[k]}" || code=$?
    codes[${batch[k]}]=$code
    ((code)) && failed=1
  done
done
for name in "${names[@]}"; do summary "$name" "${codes[$name]}"; done
((failed)) && die "findings above: each becomes a regression input in tests/fuzz/corpus/NAME/ and a fix"
say "no findings"
