#!/usr/bin/env bash
# Mesh pellets against the analytic sphere (issue 30): the same bed of 60 spheres of
# 10 mm in a 50 mm column at 0.4 mm (cgp defaults, seed 1, 1 thread, --no-analysis),
# packed with `shape = "sphere"` and with UV-sphere STL meshes of about 2k, 20k, 200k
# (and with --million 1M) triangles written to a temporary folder; the row `scan` is a
# made-up scan of the same sphere, 500k triangles whose vertices are moved off the
# sphere by a smooth random relief and a fine jitter (rms 0.5 % of r, seed 1), as a CT
# or photogrammetry pellet comes. Prints, per row, the
# packing's wall time (run.json `wall_seconds`, median over the repeats) and its ratio to
# the analytic sphere of the same binary, the whole command's wall time (reading and
# resampling the mesh too), and the bulk voidage of `vdbpack analyze` on the bed (the
# analysis is not timed). With --base, every run of the new binary is followed by the
# same run of the base binary (alternated, so both see the same machine load).
#
# usage: tools/bench/mesh-bench.sh [--repeats N] [--build DIR] [--base BIN] [--million]
#          [--rows LIST] [--out DIR]
#   --repeats  runs per row and binary (default 3)
#   --build    the build whose bin/vdbpack is under test (default: build/ of this checkout)
#   --base     a second binary to time the same way (for example a copy of
#              build/bin/vdbpack made before the change)
#   --million  add the mesh of 1M triangles
#   --rows     comma-separated rows to run, of sphere,2k,20k,200k,1m,scan (default
#              sphere,2k,20k,200k)
#   --out      folder for the meshes, beds and runs (default: a new temporary folder)
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build="$here/build"
base=""
repeats=3
rows="sphere,2k,20k,200k"
out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --repeats) repeats="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --base) base="$2"; shift 2 ;;
    --million) rows="$rows,1m"; shift ;;
    --rows) rows="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) echo "mesh-bench: unknown option '$1'" >&2; exit 2 ;;
  esac
done
bin="$build/bin/vdbpack"
[ -x "$bin" ] || { echo "mesh-bench: $bin not found; run tools/setup.sh first" >&2; exit 1; }
[ -z "$base" ] || [ -x "$base" ] || { echo "mesh-bench: --base '$base' is not an executable" >&2; exit 1; }
[ -n "$out" ] || out=$(mktemp -d "${TMPDIR:-/tmp}/vdbpack-mesh-bench.XXXXXX")
mkdir -p "$out"
echo "mesh-bench: results in $out" >&2

# The meshes: UV spheres of radius 5 mm, vertices on the sphere, nu segments around z
# and nv bands (fans at the poles), 2 nu (nv - 1) triangles.
/usr/bin/env python3 - "$out" "$rows" <<'PY'
import math, os, random, struct, sys
out, rows = sys.argv[1], sys.argv[2].split(",")
sizes = {"2k": (32, 31), "20k": (125, 80), "200k": (400, 250), "1m": (1000, 501), "scan": (707, 354)}
for name, (nu, nv) in sizes.items():
    if name not in rows:
        continue
    path = os.path.join(out, f"uv-sphere-{name}.stl")
    if os.path.exists(path):
        continue
    r = 5.0
    # The scan: a relief of 12 random plane waves on the sphere (wavelengths 2-5 mm)
    # plus a per-vertex jitter, scaled to an rms of 0.5 % of r in all.
    rng = random.Random(1)
    waves = []
    for _ in range(12):
        d = [rng.gauss(0, 1) for _ in range(3)]
        n = math.sqrt(sum(c * c for c in d))
        waves.append(([c / n for c in d], 2 * math.pi / rng.uniform(2.0, 5.0), rng.uniform(0, 2 * math.pi)))
    def radius(p):
        if name != "scan":
            return r
        relief = sum(math.sin(k * (u[0] * p[0] + u[1] * p[1] + u[2] * p[2]) + f) for u, k, f in waves) / math.sqrt(6)
        return r * (1 + 0.005 * (0.9 * relief + 0.3 * rng.gauss(0, 1)))
    def point(th, ph):
        unit = (math.sin(th) * math.cos(ph), math.sin(th) * math.sin(ph), -math.cos(th))
        rr = radius(tuple(r * c for c in unit))
        return tuple(rr * c for c in unit)
    pts = [point(0.0, 0.0)]
    for j in range(1, nv):
        th = math.pi * j / nv
        for i in range(nu):
            pts.append(point(th, 2 * math.pi * i / nu))
    pts.append(point(math.pi, 0.0))
    top = len(pts) - 1
    idx = lambda j, i: 1 + (j - 1) * nu + i % nu
    tris = [(0, idx(1, i + 1), idx(1, i)) for i in range(nu)]
    for j in range(1, nv - 1):
        for i in range(nu):
            tris += [(idx(j, i), idx(j, i + 1), idx(j + 1, i + 1)), (idx(j, i), idx(j + 1, i + 1), idx(j + 1, i))]
    tris += [(top, idx(nv - 1, i), idx(nv - 1, i + 1)) for i in range(nu)]
    with open(path, "wb") as f:
        f.write(b"uv sphere".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<3f", 0.0, 0.0, 0.0))
            for k in t:
                f.write(struct.pack("<3f", *pts[k]))
            f.write(b"\0\0")
    print(f"mesh-bench: {path}: {len(tris)} triangles", file=sys.stderr)
PY

bed() { # row: the bed file of the row
  local row=$1 f="$out/bed-$1.toml" shape
  if [ "$row" = sphere ]; then
    shape='shape = "sphere"
diameter = 10.0'
  else
    shape="shape = \"mesh\"
file = \"uv-sphere-$row.stl\""
  fi
  cat >"$f" <<TOML
[grid]
voxel_size = 0.4

[container]
type = "column"
inner_diameter = 50.0
height = 100.0
wall_thickness = 0.8
base_thickness = 0.8

[[pellets]]
name = "sphere"
$shape

[feed]
count = 60

[packing]
mode = "cgp"
TOML
  echo "$f"
}

one() { # binary tag row repeat
  local b=$1 tag=$2 row=$3 r=$4
  local d="$out/runs/$tag-$row-r$r"
  mkdir -p "$d"
  echo "mesh-bench: $tag $row repeat $r" >&2
  local t0 t1
  t0=$(date +%s.%N)
  "$b" pack "$(bed "$row")" -o "$d" -q --seed 1 --threads 1 --no-analysis >"$d/stdout.txt"
  t1=$(date +%s.%N)
  echo "$t0 $t1" | awk '{ printf "%.3f\n", $2 - $1 }' >"$d/command_seconds.txt"
  "$b" analyze "$d/bed.vdb" --no-report -q >/dev/null
}

IFS=, read -r -a list <<<"$rows"
for r in $(seq 1 "$repeats"); do
  for row in "${list[@]}"; do
    one "$bin" new "$row" "$r"
    [ -z "$base" ] || one "$base" base "$row" "$r"
  done
done

/usr/bin/env python3 - "$out/runs" <<'PY'
import collections, json, os, statistics, sys
root = sys.argv[1]
groups = collections.OrderedDict()
for d in sorted(os.listdir(root), key=lambda d: (d.split("-")[0], d)):
    tag, row = d.split("-")[0], d.split("-")[1]
    run = json.load(open(os.path.join(root, d, "run.json")))
    summary = json.load(open(os.path.join(root, d, "summary.json")))
    command = float(open(os.path.join(root, d, "command_seconds.txt")).read())
    groups.setdefault((tag, row), []).append((run["wall_seconds"], summary["bulk_voidage"], run["pellets_fed"], command))
order = ["sphere", "2k", "20k", "200k", "1m", "scan"]
print("| binary | pellet | runs | packing wall s | x analytic | command wall s | x analytic | bulk voidage | pellets |")
print("|---|---|---|---|---|---|---|---|---|")
for tag in ("new", "base"):
    ref = groups.get((tag, "sphere"))
    refWall = statistics.median(r[0] for r in ref) if ref else None
    refCommand = statistics.median(r[3] for r in ref) if ref else None
    for row in order:
        runs = groups.get((tag, row))
        if not runs:
            continue
        wall = statistics.median(r[0] for r in runs)
        bulk = statistics.median(r[1] for r in runs)
        command = statistics.median(r[3] for r in runs)
        ratio = f"{wall / refWall:.2f}" if refWall else "-"
        ratioCommand = f"{command / refCommand:.2f}" if refCommand else "-"
        name = {"sphere": "analytic sphere", "scan": "made-up scan 500k"}.get(row, f"UV-sphere mesh {row}")
        print(f"| {tag} | {name} | {len(runs)} | {wall:.1f} | {ratio} | {command:.1f} | {ratioCommand} | {bulk:.4f} | {runs[0][2]} |")
PY
