#!/usr/bin/env python3
"""No committed doc or example names an absolute path of one machine.

    tools/check-paths.py [--root DIR] [FILE ...]

Reads the text files of docs/, data/, tools/ and README.md (those git lists under DIR,
the repository by default; every file under them when DIR is not a git checkout), or the
FILEs given, and fails (exit 1, one line per hit: file, line, the path, why) on

  - a path into a folder at the top of the file system that holds one machine's or one
    user's files (MACHINE_FOLDERS: work, tmp, var/tmp, root, home, Users), such as a
    checkout, a scratch folder or a home folder;
  - the checkout's own root, the temporary folder and the home folder of the machine
    that runs the check (wherever those are), alone or with a path below them.

The top folder alone ("files go to /tmp") names no machine and passes. A user's clone is
elsewhere: docs and examples write paths relative to the repository (build/bin/vdbpack,
data/beds/hc1.toml) or as placeholders (~/beds/..., OUT). System locations that a doc
must name (/usr/bin/python3, /usr/share/cmake-3.25/Modules, ...) lie outside those
folders and pass; ALLOWED lists the few places where a path into one of them is right,
each with its reason. Runs as the ctest check_paths; tools/test_check_paths.py tests it.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCOPE = ["docs", "data", "tools", "README.md"]
# Top folders that hold one machine's or one user's files (written without their leading
# slash, so that this list is not a hit of its own check).
MACHINE_FOLDERS = ["work", "tmp", "var/tmp", "root", "home", "Users"]
# (file or "*", pattern of the allowed text, why it is right there). Scripts that make a
# scratch folder at run time write ${TMPDIR:-/tmp}/NAME or cd /tmp: no path into /tmp, so
# they need no entry.
ALLOWED = [
    ("tools/test_check_paths.py", r".*",
     "the tests of this check: they must hold the paths it has to find"),
]


def machine_prefixes(root=ROOT):
    """(fixed, own): the top folders whose insides belong to one machine, and this
    machine's own folders (the checkout's root, the temporary folder, the home folder,
    each also with its links resolved), hits alone as well."""
    fixed = ["/" + f for f in MACHINE_FOLDERS]
    own = set()
    for p in (str(root), tempfile.gettempdir(), os.environ.get("TMPDIR"), os.environ.get("HOME")):
        for q in (p, p and os.path.realpath(p)):
            if q and len(q.rstrip("/")) > 1 and q.rstrip("/") not in fixed:
                own.add(q.rstrip("/"))
    return fixed, sorted(own, key=len, reverse=True)


# Where a path may not start: after a path character (so "build/work/x", "~/tmp/x",
# "mm/s" and "https://host/home/x" are not paths of this machine).
NOT_AFTER = r"(?<![\w.~$}/-])"
# The rest of a path: up to the next blank, quote, bracket or separator.
REST = r"[^\s`'\"()<>\[\]{},;|]*"


def pattern(fixed, own):
    """The regex of a hit: a path into a fixed folder ("/" + at least one name character
    after it), or one of this machine's own folders, alone or with a path below."""
    into = "|".join(re.escape(p) for p in fixed)
    alone = "|".join(re.escape(p) for p in own) or "(?!)"
    return re.compile(rf"{NOT_AFTER}(?:(?:{into})/[\w.~-]{REST}|(?:{alone})(?![\w.-])(?:/{REST})?)")


def allowed_spans(rel, text):
    spans = []
    for where, allowed, _ in ALLOWED:
        if where in ("*", rel):
            spans += [m.span() for m in re.finditer(allowed, text, re.S if allowed == r".*" else 0)]
    return spans


def hits(rel, text, regex, prefixes):
    """(line, path, folder) of every machine path in @a text that no ALLOWED entry covers."""
    spans = allowed_spans(rel, text)
    out = []
    for m in regex.finditer(text):
        if any(a <= m.start() and m.end() <= b for a, b in spans):
            continue
        line = text.count("\n", 0, m.start()) + 1
        path = m.group(0).rstrip(".:")
        fixed, own = prefixes
        folder = next(p for p in own + fixed if path == p or path.startswith(p + "/"))
        out.append((line, path, folder))
    return out


def scope_files(root):
    """Repository-relative paths of the files to check under @a root."""
    try:
        listed = subprocess.run(["git", "-C", str(root), "ls-files", "-z", "--", *SCOPE],
                                capture_output=True, check=True).stdout.decode().split("\0")
        return [f for f in listed if f]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for top in SCOPE:
            base = root / top
            if base.is_file():
                files.append(top)
            for dirpath, dirnames, names in os.walk(base):
                dirnames[:] = [d for d in dirnames if not d.startswith(".") and d != "__pycache__"]
                files += [str(Path(dirpath, n).relative_to(root)) for n in names]
        return files


def read_text(path):
    """The file's text, or None for a binary file (a NUL byte in its first 8 kB)."""
    data = path.read_bytes()
    if b"\0" in data[:8192]:
        return None
    return data.decode("utf-8", errors="replace")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--root", default=str(ROOT), help="the checkout to check (default: this one)")
    ap.add_argument("files", nargs="*", help="files to check instead of the checkout's docs and examples")
    a = ap.parse_args()
    root = Path(a.root).resolve()
    files = [(f, Path(f)) for f in a.files] if a.files else [(f, root / f) for f in scope_files(root)]
    prefixes = machine_prefixes(root)
    regex = pattern(*prefixes)
    found, checked = [], 0
    for rel, path in files:
        try:
            text = read_text(path)
        except OSError as e:
            print(f"check-paths: error: {rel}: {e.strerror}", file=sys.stderr)
            return 2
        if text is None:
            continue
        checked += 1
        found += [(rel, *h) for h in hits(rel, text, regex, prefixes)]
    for rel, line, path, folder in found:
        print(f"{rel}:{line}: {path}: an absolute path of one machine (under {folder}); write it relative to "
              "the repository (build/bin/vdbpack) or as a placeholder (~/beds/...)")
    if found:
        print(f"check-paths: {len(found)} machine path(s) in {checked} text files", file=sys.stderr)
        return 1
    print(f"check-paths: no machine path in {checked} text files")
    return 0


if __name__ == "__main__":
    sys.exit(main())
