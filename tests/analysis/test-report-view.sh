#!/usr/bin/env bash
# ctest report_view: the 3-D view of report.html in headless chromium (SwiftShader WebGL),
# through tools/check-report-view.py: a pose table of 205 HC4 rings (the quick start's
# Blender bed) is measured and its report must draw pellets, change with the cut, fill
# the cut faces, answer a click and log no error; without WebGL it must say so and keep
# the pictures; and a report without poses (no view) must fail the check.
#   tests/analysis/test-report-view.sh VDBPACK SOURCE_DIR PYTHON
set -euo pipefail
vdbpack=$1 src=$2 python=$3
tmp=$(mktemp -d "${TMPDIR:-/tmp}/vdbpack-report-view.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

"$vdbpack" analyze --poses "$src/data/reference/blender/HC4_n205_s1/poses.csv" --bed "$src/data/beds/hc4.toml" \
  --voxel-size 0.5 -o "$tmp/hc4" --write-bed -q
"$python" "$src/tools/check-report-view.py" "$tmp/hc4/report.html" --shots "$tmp/shots"
"$python" "$src/tools/check-report-view.py" "$tmp/hc4/report.html" --no-webgl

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
