#!/usr/bin/env bash
# Report view benchmark (issue 32): the size, load time and frame rate of report.html's
# interactive 3-D view for a 5,000-pellet bed. Makes a pose table of 5,000 cylinders of
# tools/bench/scale-5000.toml (5.3 mm cylinders around three tubes in an 80 mm column) on
# a staggered 5.5 mm lattice with random orientations (a synthetic bed: neighbours
# overlap a little, which `analyze --poses` counts and allows), measures it with
# `vdbpack analyze --poses`, and prints the report's size, the view's share of it, and
# what tools/check-report-view.py measures in headless chromium on SwiftShader (the
# floor: software WebGL on the CPU): the time from the navigation to the first frame and
# the frames per second of one turn. Figures, not pass/fail.
#
# usage: tools/bench/view-bench.sh [--pellets N] [--frames F] [--build DIR] [--out DIR]
#   --pellets  pellets of the table (default 5000)
#   --frames   frames of the timed turn (default 90)
#   --build    the build folder holding bin/vdbpack (default build/)
#   --out      the results folder (default a new folder under $TMPDIR)
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build="$here/build"
pellets=5000
frames=90
out=""
die() { echo "view-bench: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --pellets) pellets="${2:-}"; shift 2 ;;
    --frames) frames="${2:-}"; shift 2 ;;
    --build) build="${2:-}"; shift 2 ;;
    --out) out="${2:-}"; shift 2 ;;
    *) die "unknown argument '$1' (see the head of $0)" ;;
  esac
done
vdbpack="$build/bin/vdbpack"
[ -x "$vdbpack" ] || die "no $vdbpack: build first (tools/setup.sh)"
[ -n "$out" ] || out=$(mktemp -d "${TMPDIR:-/tmp}/vdbpack-view-bench.XXXXXX")
mkdir -p "$out"

# The table: layers of a staggered 5.5 mm lattice inside r < 36.25 mm and clear of the
# tubes, from the base up, uniform random orientations (seed 1).
python3 - "$out/poses.csv" "$pellets" <<'PY'
import math, random, sys
path, n = sys.argv[1], int(sys.argv[2])
random.seed(1)
tubes = [(0.0, 9.2376), (-8.0, -4.6188), (8.0, -4.6188)]
a, reach = 5.5, 3.75
rows, z, layer = [], reach, 0
while len(rows) < n:
    off = 0.5 * a * (layer % 2)
    for i in range(-8, 9):
        for j in range(-8, 9):
            x, y = i * a + off, j * a + off
            if math.hypot(x, y) > 40 - reach or any(math.hypot(x - tx, y - ty) < 4 + reach for tx, ty in tubes):
                continue
            u1, u2, u3 = random.random(), random.random(), random.random()
            q = (math.sqrt(1 - u1) * math.sin(2 * math.pi * u2), math.sqrt(1 - u1) * math.cos(2 * math.pi * u2),
                 math.sqrt(u1) * math.sin(2 * math.pi * u3), math.sqrt(u1) * math.cos(2 * math.pi * u3))
            rows.append((x, y, z) + q)
            if len(rows) == n:
                break
        if len(rows) == n:
            break
    z += a
    layer += 1
with open(path, "w") as f:
    f.write("id,x_mm,y_mm,z_mm,qw,qx,qy,qz\n")
    for k, r in enumerate(rows, 1):
        f.write("%d,%.4f,%.4f,%.4f,%.6f,%.6f,%.6f,%.6f\n" % ((k,) + r))
PY

start=$(date +%s.%N)
"$vdbpack" analyze --poses "$out/poses.csv" --bed "$here/tools/bench/scale-5000.toml" -o "$out" -q
end=$(date +%s.%N)
report="$out/report.html"
size=$(stat -c %s "$report")
view=$(python3 -c '
import sys
t = open(sys.argv[1], "rb").read()
a, b = t.find(b"<!-- 3-D view -->"), t.find(b"<!-- end of the 3-D view -->")
print(b - a if a >= 0 and b > a else 0)' "$report")
echo "bed: $pellets pellets ($out/poses.csv), analysed in $(echo "$end - $start" | bc) s"
echo "report.html: $size bytes, of which the 3-D view $view bytes; without it $((size - view)) bytes"
python3 "$here/tools/check-report-view.py" "$report" --fps "$frames" --shots "$out/shots"
