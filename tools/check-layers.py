#!/usr/bin/env python3
"""Check that the library's folders include only folders below them (docs/architecture.md).

Layers, lowest first: the shared headers of include/vdbpack/ (Types.h, Error.h, ...),
shape, container, grid, packing, analysis, io. A file in include/vdbpack/F/ or src/F/ may
include headers of F, of the shared level and of folders below F. tools/ is above all.

The upward includes that exist today are listed in tools/layers-known.txt, one
`file: included header` per line; each is a debt to remove (issue: one-way layers), and
the check fails when a new one appears, and also when a listed one is gone (so that the
list only shrinks: delete the line).

usage: tools/check-layers.py [--root DIR]      exit 0 clean, 1 with the offending lines
"""
import argparse
import re
import sys
from pathlib import Path

LAYERS = ["shared", "shape", "container", "grid", "packing", "analysis", "io"]
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])(vdbpack/)?([a-z]+)/([^>"]+)[>"]')
PRIVATE = " (private header)"


def folder_of(rel):
    parts = rel.parts
    if parts[0] == "include":
        return parts[2] if len(parts) > 3 else "shared"
    return parts[1] if len(parts) > 2 else "shared"


def upward_includes(root):
    found = set()
    files = sorted(list((root / "include" / "vdbpack").rglob("*.h")) +
                   [p for p in (root / "src").rglob("*") if p.suffix in (".h", ".cpp")])
    for path in files:
        rel = path.relative_to(root)
        here = folder_of(rel)
        if here not in LAYERS:
            continue
        for line in path.read_text(errors="replace").splitlines():
            m = INCLUDE.match(line)
            if not m:
                continue
            quoted, folder, name = m.group(1) == '"' and not m.group(2), m.group(3), m.group(4)
            if folder not in LAYERS or folder == here:
                continue
            if LAYERS.index(folder) > LAYERS.index(here):
                found.add(f"{rel.as_posix()}: {folder}/{name}")
            elif quoted and (root / "src" / folder / name).is_file():
                found.add(f"{rel.as_posix()}: {folder}/{name}{PRIVATE}")
    return found


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--root", default=str(Path(__file__).resolve().parent.parent), help="repository root")
    args = p.parse_args()
    root = Path(args.root)
    known_file = root / "tools" / "layers-known.txt"
    try:
        known = {l.strip() for l in known_file.read_text().splitlines() if l.strip() and not l.startswith("#")}
    except OSError as e:
        print(f"check-layers: cannot read {known_file}: {e}", file=sys.stderr)
        return 1
    found = upward_includes(root)
    new, gone = sorted(found - known), sorted(known - found)
    for line in new:
        if line.endswith(PRIVATE):
            print(f"check-layers: {line}: includes another folder's private header (src/F/X.h is for F "
                  f"alone: make it public in include/vdbpack/F/; docs/architecture.md)")
        else:
            print(f"check-layers: {line}: includes a folder above its own (layers, lowest first: "
                  f"{', '.join(LAYERS)}; docs/architecture.md)")
    for line in gone:
        print(f"check-layers: {known_file.name} lists '{line}', which is no longer there: delete the line")
    if not new and not gone:
        print(f"check-layers: no new upward include; {len(found)} known ones left ({known_file.name})")
    return 1 if new or gone else 0


if __name__ == "__main__":
    sys.exit(main())
