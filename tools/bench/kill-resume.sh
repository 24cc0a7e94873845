#!/usr/bin/env bash
# Kill and resume: packs small beds (several bed files, seeds, thread counts and both
# motion models) once uninterrupted (the twin), then again with SIGKILL at random moments
# (one or two kills per attempt, the second one in the resumed run), resumes each with
# `vdbpack pack --resume` (on the other thread count), and compares the finished bed with
# the twin's: pellets.csv byte for byte, and bed.vdb byte for byte after its header's
# UUID (57 bytes, new in every OpenVDB file). Prints one line per attempt and the count
# identical / tried.
#
# usage: tools/bench/kill-resume.sh [--vdbpack BIN] [--kills N] [--rng-seed N] [--out DIR] [--keep]
#   --vdbpack   the binary (default: build/bin/vdbpack of this checkout)
#   --kills     SIGKILLs to send in all, at least (default 24)
#   --rng-seed  seed of the kill moments (bash's RANDOM; default 1)
#   --out       folder for the runs (default: a new temporary folder)
#   --keep      keep the runs' folders when every bed is identical (kept anyway otherwise)
# A kill lands at a random moment between 5 % and 90 % of the twin's wall time, so also
# during a checkpoint's write or before the first checkpoint (then the run starts again
# from scratch, as a job script does). Checkpoints every 150 steps (--checkpoint-steps)
# and every second (--checkpoint-every 1), so that most kills find one.
# The "resumed from" column gives, per kill, the step of the checkpoint the run went on
# from ("start": none yet, packed again from the start; "ended": the run had finished).
# Exits 0 when every resumed bed is identical to its twin, 1 otherwise, 2 on bad arguments.
set -uo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
bin="$here/build/bin/vdbpack"
kills=24
rng=1
out=""
keep=0
die() { echo "kill-resume: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --vdbpack) bin="${2:-}"; shift 2 ;;
    --kills) kills="${2:-}"; shift 2 ;;
    --rng-seed) rng="${2:-}"; shift 2 ;;
    --out) out="${2:-}"; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[ -x "$bin" ] || die "--vdbpack '$bin' is not an executable file (run tools/setup.sh to build build/bin/vdbpack)"
[[ "$kills" =~ ^[0-9]+$ ]] && [ "$kills" -ge 1 ] || die "--kills '$kills': expected a whole number >= 1"
[[ "$rng" =~ ^[0-9]+$ ]] || die "--rng-seed '$rng': expected a whole number"
RANDOM=$rng
made_out=0
if [ -z "$out" ]; then
  out=$(mktemp -d "${TMPDIR:-/tmp}/vdbpack-kill-resume.XXXXXX") || die "cannot make a temporary folder"
  made_out=1
fi
mkdir -p "$out" || die "--out '$out': cannot create the folder"
beds="$here/data/beds"

# name | bed file | seed | threads | overrides
cases=(
  "demo-s1-t1|demo.toml|1|1|feed.count=24"
  "demo-s2-t2|demo.toml|2|2|feed.count=24"
  "demo-walk-s3-t2|demo.toml|3|2|feed.count=20 packing.mode=walk"
  "spheres-fill-s1-t1|spheres-dd5.toml|1|1|grid.voxel_size=0.5 feed.fill_height=25"
  "tubes-fill-s4-t2|ta1.toml|4|2|grid.voxel_size=0.5 feed.fill_height=10"
  "demo-sleep-s5-t1|demo.toml|5|1|feed.count=24 packing.sleep=on"
)

now() { date +%s.%N; }
tried=0
identical=0
killed=0
printf '%-22s %-6s %-16s %s\n' attempt kills "resumed from" result
while [ "$killed" -lt "$kills" ]; do
  for c in "${cases[@]}"; do
    [ "$killed" -lt "$kills" ] || break
    IFS='|' read -r name bed seed threads ovr <<< "$c"
    read -r -a overrides <<< "$ovr"
    base=(pack "$beds/$bed" --seed "$seed" --no-analysis -q "${overrides[@]}")
    twin="$out/$name/twin"
    if [ ! -f "$twin/pellets.csv" ]; then
      t0=$(now)
      "$bin" "${base[@]}" -o "$twin" --threads "$threads" > "$out/$name.twin.log" 2>&1 \
        || { echo "kill-resume: the twin $name failed (see $out/$name.twin.log)" >&2; exit 1; }
      awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.3f\n", b - a }' > "$out/$name/twin.seconds"
    fi
    wall=$(cat "$out/$name/twin.seconds")
    tried=$((tried + 1))
    run="$out/$name/try-$tried"
    rm -rf "$run"
    other=$((3 - threads))
    cmd=("$bin" "${base[@]}" -o "$run" --threads "$threads" --checkpoint-steps 150 --checkpoint-every 1)
    # One kill, or two (the second in the resumed run).
    n=$((1 + RANDOM % 2))
    froms=""
    finished=0
    kk=0
    for ((k = 0; k < n; ++k)); do
      delay=$(awk -v w="$wall" -v r="$RANDOM" 'BEGIN { printf "%.3f\n", w * (0.05 + 0.85 * r / 32767) }')
      "${cmd[@]}" > "$run.log" 2>&1 &
      pid=$!
      sleep "$delay"
      if ! kill -KILL "$pid" 2> /dev/null; then
        # It ended before the kill (a resumed run is shorter than the twin).
        wait "$pid" && finished=1
        froms+="${froms:+,}ended"
        break
      fi
      killed=$((killed + 1))
      kk=$((kk + 1))
      wait "$pid" 2> /dev/null
      if [ -f "$run/checkpoint.vdbpack" ]; then
        step=$(head -c 65536 "$run/checkpoint.vdbpack" | grep -ao '"step":[0-9]*' | head -n 1 | cut -d: -f2)
        froms+="${froms:+,}${step:-?}"
        cmd=("$bin" pack --resume "$run" -q --threads "$other" --checkpoint-steps 150 --checkpoint-every 1)
        other=$((3 - other))
      else
        froms+="${froms:+,}start"
        cmd=("$bin" "${base[@]}" -o "$run" --threads "$threads" --checkpoint-steps 150 --checkpoint-every 1)
      fi
    done
    # To the end.
    if [ "$finished" -eq 0 ] && ! "${cmd[@]}" > "$run.log" 2>&1; then
      printf '%-22s %-6s %-16s %s\n' "$name/$tried" "$kk" "$froms" "FAILED (see $run.log)"
      continue
    fi
    if [ -e "$run/checkpoint.vdbpack" ]; then
      result="DIFFERENT: a finished run left its checkpoint"
    elif ! cmp -s "$run/pellets.csv" "$twin/pellets.csv"; then
      result="DIFFERENT pellets.csv"
    elif ! cmp -s -i 57 "$run/bed.vdb" "$twin/bed.vdb"; then
      result="DIFFERENT bed.vdb"
    else
      result="identical"
      identical=$((identical + 1))
    fi
    printf '%-22s %-6s %-16s %s\n' "$name/$tried" "$kk" "$froms" "$result"
  done
done
echo "kills sent: $killed; resumed beds identical to their twin: $identical / $tried"
if [ "$identical" -eq "$tried" ]; then
  if [ "$made_out" -eq 1 ] && [ "$keep" -eq 0 ]; then rm -rf "$out"; else echo "runs kept in $out"; fi
  exit 0
fi
echo "runs kept in $out"
exit 1
