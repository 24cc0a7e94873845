#!/usr/bin/env python3
"""Tests of tools/check-paths.py on small made-up checkouts (run by ctest: check_paths_py):
the paths of one machine it must find, with their file and line; the system paths, the
placeholders and the relative paths it must pass; binary files, files outside its scope,
files git does not list, and the ALLOWED entries it must leave alone."""
import os
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

TOOL = Path(__file__).resolve().parent / "check-paths.py"


def checkout(files, git=None):
    """A checkout in a new temporary folder holding @a files {relative path: text or bytes};
    with @a git a list of the files to commit, it is a git checkout with only those."""
    root = Path(tempfile.mkdtemp(prefix="check-paths-"))
    for rel, content in files.items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
    if git is not None:
        subprocess.run(["git", "init", "-q", str(root)], check=True)
        subprocess.run(["git", "-C", str(root), "add", *git], check=True)
    return root


def check(root, env=None):
    proc = subprocess.run([sys.executable, str(TOOL), "--root", str(root)], capture_output=True, text=True,
                          env={**os.environ, **(env or {})})
    hits = [line.split(": an absolute path")[0] for line in proc.stdout.splitlines() if "an absolute path" in line]
    return proc.returncode, hits, proc.stdout + proc.stderr


class MachinePaths(unittest.TestCase):
    def test_paths_into_machine_folders_are_found_with_file_and_line(self):
        root = checkout({
            "docs/run.md": "# Run\n\nBuild with /work/scratch/i33/build/bin/vdbpack first.\n",
            "README.md": "line one\n`/home/alice/beds/hc1.toml` is the bed\nthen /root/.cache/x and /var/tmp/job-7\n",
            "data/beds/note.toml": "# see /tmp/vdbpack-bed-file-tables.md\nmesh = \"/Users/bob/pellet.stl\"\n",
            "tools/gen.py": "OUT = '/tmp/report.md'\n",
        })
        rc, hits, out = check(root)
        self.assertEqual(rc, 1, out)
        self.assertEqual(sorted(hits), sorted([
            "docs/run.md:3: /work/scratch/i33/build/bin/vdbpack",
            "README.md:2: /home/alice/beds/hc1.toml",
            "README.md:3: /root/.cache/x",
            "README.md:3: /var/tmp/job-7",
            "data/beds/note.toml:1: /tmp/vdbpack-bed-file-tables.md",
            "data/beds/note.toml:2: /Users/bob/pellet.stl",
            "tools/gen.py:1: /tmp/report.md",
        ]), out)
        self.assertIn("write it relative to the repository", out)

    def test_this_machines_own_folders_are_found_wherever_they_are(self):
        # A home and a temporary folder outside the fixed folders: found alone and with a
        # path below them; a neighbour of the same prefix is not.
        root = checkout({"docs/a.md": "cache in /srv/ci-home-7/cache\nscratch /data/ci-tmp-3\n"
                                      "elsewhere /srv/ci-home-70/x and /srv/other\n"})
        rc, hits, out = check(root, {"HOME": "/srv/ci-home-7", "TMPDIR": "/data/ci-tmp-3"})
        self.assertEqual(rc, 1, out)
        self.assertEqual(hits, ["docs/a.md:1: /srv/ci-home-7/cache", "docs/a.md:2: /data/ci-tmp-3"], out)

    def test_the_checkouts_own_root_is_found(self):
        root = checkout({})
        (root / "docs").mkdir()
        (root / "docs" / "b.md").write_text(f"the report of {root}/build/validation\n")
        rc, hits, out = check(root)
        self.assertEqual(rc, 1, out)
        self.assertEqual(hits, [f"docs/b.md:1: {root}/build/validation"], out)


class LegitimatePaths(unittest.TestCase):
    def test_system_paths_placeholders_and_relative_paths_pass(self):
        root = checkout({
            "docs/ok.md": "\n".join([
                "Run it with /usr/bin/python3 (Debian's, with pyopenvdb); time it with /usr/bin/time -v.",
                "CMake finds OpenVDB through /usr/share/cmake-3.25/Modules/FindOpenVDB.cmake.",
                "#!/usr/bin/env bash and > /dev/null",
                "Beds go in ~/beds/hc1/ or OUT/seed-1; the binary is build/bin/vdbpack.",
                "A run folder build/work/x, a rate in mm/s, a URL https://example.org/home/page.",
                "The temporary folder alone, /tmp, and the home folders, /home, name no machine.",
                "A folder /tmpfs/x or /homework/y is not /tmp or /home.",
            ]) + "\n",
            "tools/bench/x.sh": 'out=$(mktemp -d "${TMPDIR:-/tmp}/vdbpack-x.XXXXXX")\nfoam() { (cd /tmp && simpleFoam -help); }\n',
        })
        rc, hits, out = check(root, {"HOME": "/srv/nobody-home"})
        self.assertEqual((rc, hits), (0, []), out)
        self.assertIn("no machine path in 2 text files", out)

    def test_binary_files_other_folders_and_allowed_files_are_left_alone(self):
        root = checkout({
            "data/meshes/part.stl": b"solid\0/work/a/b\0",
            "src/io/X.cpp": "// written to /tmp/vdbpack-x.md\n",
            "tools/test_check_paths.py": "FIXTURE = '/home/alice/x'\n",
            "docs/clean.md": "nothing here\n",
        })
        rc, hits, out = check(root)
        self.assertEqual((rc, hits), (0, []), out)
        self.assertIn("no machine path in 2 text files", out)

    def test_a_git_checkout_is_checked_by_its_listed_files(self):
        root = checkout({"docs/listed.md": "see /home/alice/x\n", "docs/untracked.md": "see /home/bob/y\n"},
                        git=["docs/listed.md"])
        rc, hits, out = check(root)
        self.assertEqual((rc, hits), (1, ["docs/listed.md:1: /home/alice/x"]), out)


if __name__ == "__main__":
    unittest.main()
