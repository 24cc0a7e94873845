#!/usr/bin/env bash
# Scale benchmark (issue 13): does the cost per pellet stay flat as a bed grows, and does
# the memory grow with the bed rather than with the column? Packs
# tools/bench/scale-5000.toml (5.3 mm cylinders around three tubes in an 80 mm column,
# 240 mm tall) with 500 and with 5,000 pellets, and the 500-pellet bed again in a column
# ten times taller (2,400 mm), and prints wall time, CPU time, peak memory (GNU time's
# maximum resident set, and run.json's occupancy), wall time per pellet and the two
# ratios the issue asks for: time per pellet 5,000 / 500 (target <= 1.3) and peak memory
# of the tall column / the short one (target <= 2). Figures, not pass/fail.
#
# usage: tools/bench/scale-bench.sh [--voxel MM] [--repeats N] [--threads T] [--build DIR] [--out DIR]
#   --voxel    voxel size in mm (default: the bed file's 0.4, 15 voxels per d_pv)
#   --repeats  runs of each bed, seeds 1..N; medians are printed (default 1)
#   --threads  worker threads (default 2)
#   --build    the build folder holding bin/vdbpack (default build/)
#   --out      the results folder (default a new folder under $TMPDIR)
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build="$here/build"
bed_file="$here/tools/bench/scale-5000.toml"
voxel=""
repeats=1
threads=2
out=""
die() { echo "scale-bench: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --voxel) voxel="${2:-}"; shift 2 ;;
    --repeats) repeats="${2:-}"; shift 2 ;;
    --threads) threads="${2:-}"; shift 2 ;;
    --build) build="${2:-}"; shift 2 ;;
    --out) out="${2:-}"; shift 2 ;;
    -h|--help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[[ -z "$voxel" || "$voxel" =~ ^[0-9]*\.?[0-9]+$ ]] || die "--voxel '$voxel': a length in mm, e.g. 0.4"
[[ "$repeats" =~ ^[1-9][0-9]*$ ]] || die "--repeats '$repeats': a whole number >= 1"
[[ "$threads" =~ ^[1-9][0-9]*$ ]] || die "--threads '$threads': a whole number >= 1"
[ -x /usr/bin/time ] || die "/usr/bin/time not found; install Debian's time package (apt-get install time)"
bin="$build/bin/vdbpack"
[ -x "$bin" ] || die "$bin not found; run tools/setup.sh first"
[ -n "$out" ] || out=$(mktemp -d "${TMPDIR:-/tmp}/vdbpack-scale.XXXXXX")
mkdir -p "$out" || die "--out '$out': cannot create the folder"
echo "scale-bench: results in $out" >&2

run() { # name bed overrides...
  local name=$1 bed=$2; shift 2
  for r in $(seq 1 "$repeats"); do
    local d="$out/$name-r$r"
    mkdir -p "$d"
    echo "scale-bench: $name seed $r ($threads threads)" >&2
    # shellcheck disable=SC2086
    /usr/bin/time -f "%e %U %S %M" -o "$d/time.txt" "$bin" pack "$bed" -o "$d" -q --seed "$r" \
      --threads "$threads" --no-analysis ${voxel:+grid.voxel_size=$voxel} "$@" >"$d/stdout.txt"
  done
}
# The container is not overridable on the command line: the tall column is a copy of the
# bed file with its height ten times as large.
tall="$out/scale-tall.toml"
sed 's/^height = 240\.0 /height = 2400.0/' "$bed_file" >"$tall"
grep -q '^height = 2400.0' "$tall" || die "$bed_file: no 'height = 240.0' line to make the tall column from"
run n500 "$bed_file" feed.count=500
run n5000 "$bed_file" feed.count=5000
run n500-tall "$tall" feed.count=500

/usr/bin/python3 - "$out" <<'PY'
import json, os, statistics, sys
root = sys.argv[1]
rows = {}
for name in ("n500", "n5000", "n500-tall"):
    runs = []
    for d in sorted(os.listdir(root)):
        if d.rsplit("-r", 1)[0] != name:
            continue
        wall, user, sys_, rss = open(os.path.join(root, d, "time.txt")).read().split()[-4:]
        run = json.load(open(os.path.join(root, d, "run.json")))
        runs.append(dict(wall=float(wall), cpu=float(user) + float(sys_), rss=float(rss) / 1024,
                         occ=run["occupancy_memory_mb"], fed=run["pellets_fed"], steps=run["steps"],
                         top=run["bed_top_mm"], stopped=run["stopped"],
                         per=1000 * float(wall) / run["pellets_fed"]))
    rows[name] = runs
med = lambda rs, k: statistics.median(r[k] for r in rs)
print("| bed | runs | pellets | steps | bed top mm | wall s | cpu s | peak MB | occupancy MB | wall ms per pellet | stopped |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for name, rs in rows.items():
    print(f"| {name} | {len(rs)} | {med(rs, 'fed'):.0f} | {med(rs, 'steps'):.0f} | {med(rs, 'top'):.1f} | "
          f"{med(rs, 'wall'):.1f} | {med(rs, 'cpu'):.1f} | {med(rs, 'rss'):.0f} | {med(rs, 'occ'):.2f} | {med(rs, 'per'):.1f} | "
          f"{','.join(sorted(set(r['stopped'] for r in rs)))} |")
print(f"\nwall time per pellet, 5,000 / 500: {med(rows['n5000'], 'per') / med(rows['n500'], 'per'):.2f} (target <= 1.3)")
print(f"peak memory, 2,400 mm column / 240 mm column (500 pellets): "
      f"{med(rows['n500-tall'], 'rss') / med(rows['n500'], 'rss'):.2f} (target <= 2); "
      f"occupancy {med(rows['n500-tall'], 'occ') / med(rows['n500'], 'occ'):.2f}")
PY
