#!/usr/bin/env bash
# Same beds, bit for bit: packs a set of beds with two vdbpack binaries, one after the
# other, and compares their pellets.csv byte for byte (`cmp`). A pure speed change must
# pass it (issue 13); it also prints both wall times, so a speed change's gain and its
# sameness come from one run.
#
# usage: tools/bench/same-beds.sh --base BIN [--new BIN] [--set quick|full|reference]
#          [--beds NAME,NAME,...] [--out DIR] [--keep]
#   --base   the binary to compare against (for example a copy of build/bin/vdbpack
#            made before the change)
#   --new    the binary under test (default: build/bin/vdbpack of this checkout)
#   --set    quick:     small beds, about half a minute for both binaries: the demo
#                       (seeds 1 and 2, 1 and 2 threads) and, made from it, beds of
#                       rings, trilobes, quadrilobes, spheres and mesh cylinders
#                       (data/meshes/cylinder-5x5.stl) (default);
#            full:      quick, then HC1 (seeds 1-2, 1 and 2 threads), HC4 (seeds 1-2),
#                       HC5 and TA1 at 0.5 mm voxels, about 10 minutes on 2 cores;
#            reference: full, then the paper's reference run (135 rings at 0.2 mm,
#                       about 3 minutes more per binary)
#   --beds   only the named runs of the set (names as in the table, e.g. demo-s1-t2)
#   --out    folder for the runs (default: a new temporary folder)
#   --keep   keep the runs' folders when every bed is the same (they are kept anyway
#            when one differs)
# Every run is `vdbpack pack BED -o DIR --no-analysis -q --seed S --threads T [KEY=VALUE]`.
# Prints a table (run, base s, new s, same or DIFFERENT) and exits 0 when every bed is
# the same, 1 when one differs or a run fails, 2 on bad arguments.
set -uo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
base=""
new="$here/build/bin/vdbpack"
set_sel=quick
only=""
out=""
keep=0
die() { echo "same-beds: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --base) base="${2:-}"; shift 2 ;;
    --new) new="${2:-}"; shift 2 ;;
    --set) set_sel="${2:-}"; shift 2 ;;
    --beds) only="${2:-}"; shift 2 ;;
    --out) out="${2:-}"; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[ -n "$base" ] || die "--base BIN is required: the binary to compare against"
[ -x "$base" ] || die "--base '$base' is not an executable file"
[ -x "$new" ] || die "--new '$new' is not an executable file (run tools/setup.sh to build build/bin/vdbpack)"
case "$set_sel" in quick|full|reference) ;; *) die "--set '$set_sel': expected quick, full or reference" ;; esac
[ -x /usr/bin/time ] || die "/usr/bin/time not found; install Debian's time package (apt-get install time)"
made_out=0
if [ -z "$out" ]; then
  out=$(mktemp -d "${TMPDIR:-/tmp}/vdbpack-same-beds.XXXXXX") || die "cannot make a temporary folder"
  made_out=1
fi
mkdir -p "$out" || die "--out '$out': cannot create the folder"
beds="$here/data/beds"

# Beds of other shapes made from the demo: its container and packing, another pellet.
derive() { # name pellet-lines...
  local name=$1; shift
  awk -v block="$(printf '%s\n' "$@")" '
    /^\[\[pellets\]\]/ { skip = 1; print "[[pellets]]"; print block; next }
    /^\[/ { skip = 0 }
    !skip { print }' "$beds/demo.toml" >"$out/$name.toml"
}
derive rings 'name = "ring"' 'shape = "ring"' 'diameter = 6.0' 'height = 6.0' 'hole_diameter = 2.5' 'count = 30' ''
derive trilobes 'name = "trilobe"' 'shape = "trilobe"' 'lobe_diameter = 2.5' 'length = 7.0' 'count = 60' ''
derive quadrilobes 'name = "quadrilobe"' 'shape = "quadrilobe"' 'lobe_diameter = 2.5' 'length = 7.0' 'centre_radius = 1.5' 'count = 60' ''
derive spheres 'name = "sphere"' 'shape = "sphere"' 'diameter = 6.0' 'count = 40' ''
derive meshes 'name = "mesh cylinder"' 'shape = "mesh"' "file = \"$here/data/meshes/cylinder-5x5.stl\"" 'count = 40' ''

# The runs: name bed seed threads [KEY=VALUE ...]
runs=(
  "demo-s1-t1 $beds/demo.toml 1 1"
  "demo-s2-t2 $beds/demo.toml 2 2"
  "rings-s1-t2 $out/rings.toml 1 2"
  "trilobes-s1-t2 $out/trilobes.toml 1 2"
  "quadrilobes-s2-t1 $out/quadrilobes.toml 2 1"
  "spheres-s1-t2 $out/spheres.toml 1 2"
  "meshes-s1-t2 $out/meshes.toml 1 2"
)
if [ "$set_sel" != quick ]; then
  runs+=(
    "hc1-s1-t2 $beds/hc1.toml 1 2 grid.voxel_size=0.5"
    "hc1-s1-t1 $beds/hc1.toml 1 1 grid.voxel_size=0.5"
    "hc1-s2-t2 $beds/hc1.toml 2 2 grid.voxel_size=0.5"
    "hc4-s1-t2 $beds/hc4.toml 1 2 grid.voxel_size=0.5"
    "hc4-s2-t2 $beds/hc4.toml 2 2 grid.voxel_size=0.5"
    "hc5-s1-t2 $beds/hc5.toml 1 2 grid.voxel_size=0.5"
    "ta1-s1-t2 $beds/ta1.toml 1 2 grid.voxel_size=0.5"
  )
fi
[ "$set_sel" = reference ] && runs+=("reference-s1-t2 $beds/hc4-reference.toml 1 2")

selected() { # name
  [ -z "$only" ] && return 0
  case ",$only," in *",$1,"*) return 0 ;; esac
  return 1
}
if [ -n "$only" ]; then
  IFS=, read -r -a wanted <<<"$only"
  for w in "${wanted[@]}"; do
    found=0
    for r in "${runs[@]}"; do [ "${r%% *}" = "$w" ] && found=1; done
    [ "$found" = 1 ] || die "--beds: no run '$w' in the $set_sel set"
  done
fi

echo "same-beds: results in $out" >&2
echo "| run | base s | new s | pellets.csv |"
echo "|---|---|---|---|"
differ=0
for r in "${runs[@]}"; do
  read -r name bed seed threads overrides <<<"$r"
  selected "$name" || continue
  times=()
  for which in base new; do
    bin=$base; [ "$which" = new ] && bin=$new
    d="$out/$name-$which"
    rm -rf "$d"
    # shellcheck disable=SC2086
    if ! /usr/bin/time -f "%e" -o "$out/$name-$which.time" "$bin" pack "$bed" -o "$d" --no-analysis -q \
         --seed "$seed" --threads "$threads" $overrides >"$out/$name-$which.log" 2>&1; then
      echo "same-beds: $name: the $which binary ($bin) failed; its output: $out/$name-$which.log" >&2
      times+=("failed")
      continue
    fi
    times+=("$(tail -1 "$out/$name-$which.time")")
  done
  verdict=same
  if [ "${times[0]}" = failed ] || [ "${times[1]}" = failed ]; then
    verdict="run failed"
    differ=1
  elif ! cmp -s "$out/$name-base/pellets.csv" "$out/$name-new/pellets.csv"; then
    verdict=DIFFERENT
    differ=1
  fi
  echo "| $name | ${times[0]} | ${times[1]} | $verdict |"
done
if [ "$differ" = 0 ] && [ "$keep" = 0 ] && [ "$made_out" = 1 ]; then
  rm -rf "$out"
elif [ "$differ" != 0 ]; then
  echo "same-beds: not the same beds; the runs are in $out" >&2
fi
exit "$differ"
