#!/usr/bin/env bash
# Side by side with a rigid-body solver: packs the same bed with vdbpack and with a
# rigid-body harness, one after the other on this machine, and prints wall time,
# CPU time, peak memory and bulk voidage of each (medians over the repeats), the time
# ratio and each bed's error against the measured bulk voidage. Timed: vdbpack's packing
# (`pack --no-analysis`, writing the bed included) and the harness's whole run. Both beds are
# measured with vdbpack's own analysis (the rigid-body bed through its pose table), the same bands.
# Figures, not pass/fail: the machines are shared and noisy (docs/engine.md, "Measured cost").
#
# usage: tools/bench/side-by-side.sh --harness HARNESS [--case reference|table1|both]
#          [--repeats N] [--threads T] [--blender BIN] [--build DIR] [--out DIR]
#   --harness  the rigid-body harness: Blender's (a .py, for example
#              ../shared/peers/blender/pack_bed.py, run by --blender) or the Bullet pour
#              with clean contacts (tools/reference/bullet-pour/pour, built by its build.sh)
#   --case     reference: the paper's run, 135 HC4 rings, vdbpack at 0.2 mm
#                         (data/beds/hc4-reference.toml), the harness with 135 rings;
#              table1:    the Table 1 HC4 bed filled to 60 mm, vdbpack at 0.5 mm
#                         (data/beds/hc4.toml, the validated coarse voxel size),
#                         the harness with 205 rings (filled to about 57-65 mm);
#              both (default)
#   --repeats  runs of each (default 3); vdbpack takes seeds 1..N, the harness seeds 1..N
#   --threads  vdbpack worker threads (default 2); both harnesses' solvers run on one core
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build="$here/build"
harness=""
blender=blender
case_sel=both
repeats=3
threads=2
out=""
die() { echo "side-by-side: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --harness) harness="${2:-}"; shift 2 ;;
    --case) case_sel="${2:-}"; shift 2 ;;
    --repeats) repeats="${2:-}"; shift 2 ;;
    --threads) threads="${2:-}"; shift 2 ;;
    --blender) blender="${2:-}"; shift 2 ;;
    --build) build="${2:-}"; shift 2 ;;
    --out) out="${2:-}"; shift 2 ;;
    -h|--help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[ -n "$harness" ] || die "--harness is required: the Blender harness (e.g. ../shared/peers/blender/pack_bed.py) or tools/reference/bullet-pour/pour"
[ -f "$harness" ] || die "--harness '$harness': no such file"
case "$harness" in
  *.py) rigid=blender ;;
  *) [ -x "$harness" ] || die "--harness '$harness': neither a Blender .py nor an executable (build the Bullet pour with tools/reference/bullet-pour/build.sh)"
     rigid=bullet ;;
esac
case "$case_sel" in reference|table1|both) ;; *) die "--case '$case_sel': use reference, table1 or both" ;; esac
[[ "$repeats" =~ ^[1-9][0-9]*$ ]] || die "--repeats '$repeats': a whole number >= 1"
[[ "$threads" =~ ^[1-9][0-9]*$ ]] || die "--threads '$threads': a whole number >= 1"
[ "$rigid" = bullet ] || command -v "$blender" >/dev/null || die "--blender '$blender' not found; install Debian's blender (apt-get install blender)"
[ -x /usr/bin/time ] || die "/usr/bin/time not found; install Debian's time package (apt-get install time)"
bin="$build/bin/vdbpack"
[ -x "$bin" ] || die "$bin not found; run tools/setup.sh first"
harness=$(cd "$(dirname "$harness")" && pwd)/$(basename "$harness")
[ -n "$out" ] || out=$(mktemp -d "${TMPDIR:-/tmp}/vdbpack-side-by-side.XXXXXX")
mkdir -p "$out" || die "--out '$out': cannot create the folder"
echo "side-by-side: results in $out" >&2

timed() { # LOG CMD...: run CMD with GNU time's wall, user+sys and max RSS in LOG
  local log=$1; shift
  /usr/bin/time -f "%e %U %S %M" -o "$log" "$@"
}

one_case() { # name bed_file voxel_mm rings
  local name=$1 bed=$2 voxel=$3 rings=$4
  for r in $(seq 1 "$repeats"); do
    local vd="$out/$name/vdbpack-s$r" bd="$out/$name/$rigid-s$r"
    mkdir -p "$vd" "$bd"
    echo "side-by-side: $name vdbpack seed $r ($threads threads, $voxel mm)" >&2
    timed "$vd/time.txt" "$bin" pack "$bed" -o "$vd" -q --seed "$r" --threads "$threads" --no-analysis \
      "grid.voxel_size=$voxel" >"$vd/stdout.txt"
    "$bin" analyze "$vd/bed.vdb" --no-report -q
    echo "side-by-side: $name $rigid seed $r ($rings rings)" >&2
    if [ "$rigid" = blender ]; then
      timed "$bd/time.txt" "$blender" -b --factory-startup --python "$harness" -- --seed "$r" --out "$bd" --bed HC4 --n "$rings" \
        >"$bd/stdout.txt" 2>"$bd/stderr.txt" || { tail -5 "$bd/stderr.txt" >&2; die "blender failed (log: $bd/stderr.txt)"; }
    else
      timed "$bd/time.txt" "$harness" --hole 6 --n "$rings" --seed "$r" --out "$bd" \
        >"$bd/stdout.txt" 2>"$bd/stderr.txt" || { tail -5 "$bd/stderr.txt" >&2; die "the Bullet pour failed (log: $bd/stderr.txt)"; }
    fi
    [ -s "$bd/poses.csv" ] || die "$rigid wrote no poses.csv in $bd"
    # The rigid-body bed measured like ours: its poses voxelised on the same lattice with
    # our shapes and container, the same analysis and bands.
    "$bin" analyze --poses "$bd/poses.csv" --bed "$bed" --voxel-size "$voxel" -o "$bd" --no-report -q
  done
}

[ "$case_sel" = table1 ] || one_case reference "$here/data/beds/hc4-reference.toml" 0.2 135
[ "$case_sel" = reference ] || one_case table1 "$here/data/beds/hc4.toml" 0.5 205

/usr/bin/python3 - "$out" "$here/data/reference/caulkin2009-table1.csv" "$rigid" <<'PY'
import csv, json, os, statistics, sys
root, table, rigid = sys.argv[1], sys.argv[2], sys.argv[3]
measured = {r["bed"]: float(r["measured_bulk_voidage"]) for r in csv.DictReader(open(table))}["HC4"]
def runs(case, tool):
    d = os.path.join(root, case)
    out = []
    for name in sorted(os.listdir(d)):
        if not name.startswith(tool + "-"):
            continue
        wall, user, sys_, rss = open(os.path.join(d, name, "time.txt")).read().split()[-4:]
        summary = json.load(open(os.path.join(d, name, "summary.json")))
        out.append(dict(wall=float(wall), cpu=float(user) + float(sys_), rss=float(rss) / 1024, bulk=summary["bulk_voidage"]))
    return out
med = lambda rs, k: statistics.median(r[k] for r in rs)
print("| case | tool | runs | wall s | cpu s | peak MB | bulk voidage | error vs measured %.3f |" % measured)
print("|---|---|---|---|---|---|---|---|")
for case in ("reference", "table1"):
    if not os.path.isdir(os.path.join(root, case)):
        continue
    rows = {t: runs(case, t) for t in ("vdbpack", rigid)}
    for t, rs in rows.items():
        b = med(rs, "bulk")
        print(f"| {case} | {t} | {len(rs)} | {med(rs, 'wall'):.1f} | {med(rs, 'cpu'):.1f} | {med(rs, 'rss'):.0f} | "
              f"{b:.4f} | {100 * (b - measured) / measured:+.1f} % |")
    ratio = med(rows[rigid], "wall") / med(rows["vdbpack"], "wall")
    print(f"| {case} | {rigid} / vdbpack wall time | | {ratio:.1f}x | | | | |")
PY
