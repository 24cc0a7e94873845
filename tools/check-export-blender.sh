#!/bin/sh
# Open a mesh written by `vdbpack export` in Debian's Blender, headless, and check that
# Blender reads it: the objects it makes, their vertices and faces, and (with the
# export's --report JSON) that the triangle count is the one vdbpack wrote.
#
#   tools/check-export-blender.sh MESH.stl|.obj|.ply [REPORT.json]
#
# Blender comes from Debian's `blender` package (apt-get install -y blender); it is not
# needed to build or test vdbpack, so this is a script to run, not a CI job.
# Exit status: 0 when Blender imported the file (and the counts agree), 1 otherwise,
# 2 for a usage error or a missing Blender.
set -eu

if [ $# -lt 1 ] || [ ! -f "$1" ]; then
    echo "usage: $0 MESH.stl|.obj|.ply [REPORT.json]" >&2
    exit 2
fi
mesh=$(realpath "$1")
report=${2:-}
[ -n "$report" ] && report=$(realpath "$report")
blender=$(command -v blender || true)
if [ -z "$blender" ]; then
    echo "$0: blender not found (Debian: apt-get install -y blender)" >&2
    exit 2
fi

script=$(mktemp --suffix=.py)
log=$(mktemp)
trap 'rm -f "$script" "$log"' EXIT
cat >"$script" <<'EOF'
import bpy, json, sys
args = sys.argv[sys.argv.index("--") + 1:]
path = args[0]
report = args[1] if len(args) > 1 else ""
bpy.ops.wm.read_factory_settings(use_empty=True)
ext = path.lower().rsplit(".", 1)[-1]
if ext == "stl":
    bpy.ops.import_mesh.stl(filepath=path)
elif ext == "obj":
    bpy.ops.import_scene.obj(filepath=path)
elif ext == "ply":
    bpy.ops.import_mesh.ply(filepath=path)
else:
    print("check-export-blender: unknown extension", ext)
    sys.exit(1)
objects = [o for o in bpy.data.objects if o.type == "MESH"]
faces = 0
for o in objects:
    m = o.data
    tris = sum(len(p.vertices) - 2 for p in m.polygons)
    faces += tris
    print("check-export-blender: object %s: %d vertices, %d faces (%d triangles)" % (o.name, len(m.vertices), len(m.polygons), tris))
ok = len(objects) > 0 and faces > 0
if report:
    expected = json.load(open(report))["triangles"]
    print("check-export-blender: %d triangles read, %d written by vdbpack" % (faces, expected))
    ok = ok and faces == expected
print("check-export-blender: %s" % ("OK" if ok else "FAILED"))
sys.exit(0 if ok else 1)
EOF
status=0
"$blender" -b --factory-startup --python-exit-code 1 --python "$script" -- "$mesh" "$report" >"$log" 2>&1 || status=$?
grep -E "^check-export-blender:|Error" "$log" || tail -20 "$log"
exit $status
