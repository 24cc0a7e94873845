#!/usr/bin/env python3
"""Tests of tools/check-layers.py on small made-up trees: a downward include passes, a new
upward one fails and is named, a listed one passes, a listed one that is gone fails, and
another folder's private header (src/F/X.h) fails even when F is below."""
import subprocess
import sys
import tempfile
from pathlib import Path

TOOL = Path(__file__).resolve().parent / "check-layers.py"
FAILS = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        FAILS.append(what)


def tree(root, files, known=""):
    for rel, text in files.items():
        p = Path(root) / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
    (Path(root) / "tools").mkdir(exist_ok=True)
    (Path(root) / "tools" / "layers-known.txt").write_text("# header\n" + known)


def run(root):
    r = subprocess.run([sys.executable, str(TOOL), "--root", str(root)], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


with tempfile.TemporaryDirectory() as d:
    down = {"include/vdbpack/packing/P.h": "#include <vdbpack/shape/S.h>\n#include <vdbpack/Types.h>\n",
            "src/packing/P.cpp": '#include "packing/Q.h"\n#include <vdbpack/grid/G.h>\n'}
    tree(d + "/a", down)
    rc, out = run(d + "/a")
    check(rc == 0, f"downward includes pass: {rc} {out.strip()}")

    up = dict(down, **{"src/grid/G.cpp": "#include <vdbpack/analysis/A.h>\n"})
    tree(d + "/b", up)
    rc, out = run(d + "/b")
    check(rc == 1 and "src/grid/G.cpp: analysis/A.h" in out, f"an upward include fails and is named: {rc} {out.strip()}")

    tree(d + "/c", up, known="src/grid/G.cpp: analysis/A.h\n")
    rc, out = run(d + "/c")
    check(rc == 0 and "1 known" in out, f"a listed upward include passes: {rc} {out.strip()}")

    tree(d + "/d", down, known="src/grid/G.cpp: analysis/A.h\n")
    rc, out = run(d + "/d")
    check(rc == 1 and "no longer there" in out, f"a listed include that is gone fails: {rc} {out.strip()}")

    private = dict(down, **{"src/shape/M.cpp": '#include "container/C.h"\n'})
    tree(d + "/e", private)
    rc, out = run(d + "/e")
    check(rc == 1 and "src/shape/M.cpp: container/C.h" in out, f"a private header include counts too: {rc} {out.strip()}")

    lower = dict(down, **{"src/shape/L.h": "// private to shape\n",
                          "src/container/V.cpp": '#include "shape/L.h"\n#include <vdbpack/shape/S.h>\n'})
    tree(d + "/f", lower)
    rc, out = run(d + "/f")
    check(rc == 1 and "src/container/V.cpp: shape/L.h (private header)" in out and "S.h" not in out,
          f"another folder's private header fails, even from above: {rc} {out.strip()}")

sys.exit(1 if FAILS else 0)
