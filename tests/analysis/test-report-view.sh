#!/usr/bin/env bash
# ctest report_view: the 3-D view of report.html in headless chromium (SwiftShader WebGL),
# through tools/check-report-view.py: a pose table of 205 HC4 rings (the quick start's
# Blender bed) is measured and its report must draw pellets, change with the cut, fill
# the cut faces, answer a click and log no error; so must a bed of every analytic shape;
# without WebGL it must say so and keep the pictures; and a report without poses (no
# view) must fail the check.
#   tests/analysis/test-report-view.sh VDBPACK SOURCE_DIR PYTHON
set -euo pipefail
vdbpack=$1 src=$2 python=$3
tmp=$(mktemp -d "${TMPDIR:-/tmp}/vdbpack-report-view.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

"$vdbpack" analyze --poses "$src/data/reference/blender/HC4_n205_s1/poses.csv" --bed "$src/data/beds/hc4.toml" \
  --voxel-size 0.5 -o "$tmp/hc4" --write-bed -q
"$python" "$src/tools/check-report-view.py" "$tmp/hc4/report.html" --shots "$tmp/shots"
"$python" "$src/tools/check-report-view.py" "$tmp/hc4/report.html" --no-webgl

# Every analytic shape (trilobe, quadrilobe with lobes apart and overlapping, multi-hole
# cylinder, sphere) at the same poses, the kinds in turn: the page checks each
# tessellation's volume against the shape's and fails on a wrong one.
cat >"$tmp/mix.toml" <<'TOML'
[grid]
voxel_size = 0.5
[container]
type = "column"
inner_diameter = 103.0
height = 100.0
[[pellets]]
name = "TL"
shape = "trilobe"
lobe_diameter = 4.0
length = 10.0
fraction = 0.2
[[pellets]]
name = "QLapart"
shape = "quadrilobe"
lobe_diameter = 3.0
length = 8.0
centre_radius = 3.0
fraction = 0.2
[[pellets]]
name = "QLover"
shape = "quadrilobe"
lobe_diameter = 4.0
length = 8.0
centre_radius = 2.0
fraction = 0.2
[[pellets]]
name = "MH"
shape = "multihole"
diameter = 12.7
height = 12.7
hole_count = 4
hole_diameter = 2.0
pitch_radius = 3.2
fraction = 0.2
[[pellets]]
name = "SP"
shape = "sphere"
diameter = 8.0
fraction = 0.2
[feed]
count = 205
TOML
awk -F, 'NR == 1 { print "id,kind,x_mm,y_mm,z_mm,qw,qx,qy,qz"; for (i = 1; i <= NF; ++i) c[$i] = i; next }
         { split("TL QLapart QLover MH SP", k, " ");
           print NR - 1 "," k[(NR - 2) % 5 + 1] "," $c["x_mm"] "," $c["y_mm"] "," $c["z_mm"] "," $c["qw"] "," $c["qx"] "," $c["qy"] "," $c["qz"] }' \
  "$src/data/reference/blender/HC4_n205_s1/poses.csv" >"$tmp/mix.csv"
"$vdbpack" analyze --poses "$tmp/mix.csv" --bed "$tmp/mix.toml" -o "$tmp/mix" -q
"$python" "$src/tools/check-report-view.py" "$tmp/mix/report.html"

# The same bed as a bare .vdb (no pellets.csv beside it): no poses, so no view to draw.
mkdir "$tmp/bare"
cp "$tmp/hc4/bed.vdb" "$tmp/bare/bed.vdb"
"$vdbpack" analyze "$tmp/bare/bed.vdb" -q
grep -q "No interactive view" "$tmp/bare/report.html"
if "$python" "$src/tools/check-report-view.py" "$tmp/bare/report.html" --timeout 10 >"$tmp/bare.log" 2>&1; then
  echo "FAIL: the check passed a report that has no 3-D view"
  cat "$tmp/bare.log"
  exit 1
fi
echo "a report without the view fails the check, as it must:"
tail -2 "$tmp/bare.log"
