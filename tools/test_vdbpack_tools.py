#!/usr/bin/env python3
"""Tests of tools/vdbpack_tools, the Python tools' shared package (run by ctest:
vdbpack_tools_py). Paths as reports show them; the reference data read and checked
against itself (every listed rigid-body run has its pose table, and its meta.json names
the bed it is listed under); output folders read, judged current or not; coarse beds
adapted; packs run in parallel by a stand-in binary that records its calls (exit codes
kept or fatal, reuse); and `vdbpack analyze --poses` through the real binary when
VDBPACK_BINARY names it."""
import json
import os
import stat
import sys
import tempfile
import time
import tomllib
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from vdbpack_tools import reference  # noqa: E402
from vdbpack_tools.paths import REPO, shown_command, shown_path  # noqa: E402
from vdbpack_tools.reference import DataError  # noqa: E402
from vdbpack_tools.run import (VdbpackError, analyze_poses, is_current, prepare_bed, read_output,  # noqa: E402
                               read_poses, run_packs)


def folder(files):
    """A new temporary folder holding @a files {name: text, or a dict written as JSON}."""
    root = Path(tempfile.mkdtemp(prefix="vdbpack-tools-"))
    for name, content in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(content) if isinstance(content, dict) else content)
    return root


class Paths(unittest.TestCase):
    def test_a_path_inside_the_repository_is_shown_relative_and_one_outside_by_its_name(self):
        self.assertEqual(shown_path(REPO / "build" / "validation" / "index.json"), "build/validation/index.json")
        self.assertEqual(shown_path("/elsewhere/runs/index.json"), "OUTSIDE/index.json")
        self.assertEqual(shown_path(REPO), ".")

    def test_a_command_names_no_path_of_one_machine(self):
        inside = str(REPO / "build" / "bin" / "vdbpack")
        self.assertEqual(shown_command(f"tools/validate.py --vdbpack {inside} --work=/scratch/w --jobs 2"),
                         "tools/validate.py --vdbpack build/bin/vdbpack --work=OUTSIDE/w --jobs 2")
        self.assertEqual(shown_command("tools/validate.py --vdbpack /elsewhere/vp-main --set 'a.b=c d'"),
                         "tools/validate.py --vdbpack OUTSIDE/vp-main --set 'a.b=c d'")


class Reference(unittest.TestCase):
    def test_table1_holds_the_papers_measured_beds(self):
        t = reference.table1()
        self.assertEqual(sorted(t), ["hc1", "hc2", "hc3", "hc4", "hc5"])
        # Caulkin et al. (2009), Table 1: measured bulk voidage of HC1 and HC4.
        self.assertEqual((t["hc1"]["measured_bulk_voidage"], t["hc4"]["measured_bulk_voidage"]), (0.380, 0.479))

    def test_a_table_without_its_columns_names_the_file(self):
        bad = folder({"t.csv": "name,value\nHC1,0.38\n"}) / "t.csv"
        with self.assertRaisesRegex(DataError, str(bad)):
            reference.table1(bad)

    def test_bed_files(self):
        self.assertEqual(reference.bed_file("hc1"), REPO / "data" / "beds" / "hc1.toml")
        with self.assertRaisesRegex(DataError, "data/beds/nope.toml not found"):
            reference.bed_file("nope")

    def test_every_listed_run_has_its_pose_table_and_is_a_run_of_its_bed(self):
        for bed, runs in reference.BULLET_RUNS.items():
            for run in runs:
                self.assertTrue(reference.pose_table("bullet", run).is_file(), run)
                self.assertEqual(reference.bed_of_run(reference.REFERENCE / "bullet" / run)[0], bed, run)
        for run, bed, _ in reference.BLENDER_RUNS:
            self.assertTrue(reference.pose_table("blender", run).is_file(), run)

    def test_the_bed_of_a_run_follows_from_its_meta(self):
        def meta(**m):
            return folder({"meta.json": m})
        sphere = {"shape": "sphere", "diameter_mm": 10}
        self.assertEqual(reference.bed_of_run(meta(pellet=sphere, column_inner_diameter_mm=50))[0], "spheres-dd5")
        self.assertEqual(reference.bed_of_run(meta(pellet={"hole_mm": 0}, tubes=[{"d": 8}]))[0], "ta1")
        self.assertEqual(reference.bed_of_run(meta(pellet={"hole_mm": 6}))[0], "hc4")
        with self.assertRaisesRegex(DataError, "hole_mm 3 is none of"):
            reference.bed_of_run(meta(pellet={"hole_mm": 3}))
        with self.assertRaisesRegex(DataError, "no bed file data/beds/spheres-dd7.toml"):
            reference.bed_of_run(meta(pellet=sphere, column_inner_diameter_mm=70))
        with self.assertRaisesRegex(DataError, "meta.json"):
            reference.bed_of_run(folder({}))


class Outputs(unittest.TestCase):
    def test_an_output_folder_is_read_and_judged_current_by_its_command_and_bed(self):
        d = folder({"run.json": {"command_line": "vdbpack pack a.toml -o x", "wall_seconds": 2.5},
                    "summary.json": {"bulk_voidage": 0.41}, "bed.toml": "[feed]\ncount = 3\n",
                    "radial.csv": "wall_distance_dpv,voidage\n0.05,0.9\n0.15,0.6\n"})
        out = read_output(d)
        self.assertEqual((out["run"]["wall_seconds"], out["summary"]["bulk_voidage"]), (2.5, 0.41))
        self.assertEqual(out["radial"], [{"wall_distance_dpv": 0.05, "voidage": 0.9},
                                         {"wall_distance_dpv": 0.15, "voidage": 0.6}])
        self.assertTrue(is_current(d, "vdbpack pack a.toml -o x"))
        self.assertTrue(is_current(d, "vdbpack pack a.toml -o x", "[feed]\ncount = 3\n"))
        self.assertFalse(is_current(d, "vdbpack pack a.toml -o y"))
        self.assertFalse(is_current(d, "vdbpack pack a.toml -o x", "[feed]\ncount = 4\n"))
        (d / "summary.json").unlink()
        self.assertFalse(is_current(d, "vdbpack pack a.toml -o x"))
        with self.assertRaisesRegex(VdbpackError, "summary.json"):
            read_output(d)

    def test_a_pose_table_without_its_columns_names_them(self):
        d = folder({"p.csv": "id,x_mm,y_mm,z_mm,qw\n0,1,2,3,1\n"})
        with self.assertRaisesRegex(VdbpackError, "no column qx, qy, qz"):
            read_poses(d / "p.csv")
        self.assertEqual(len(read_poses(reference.pose_table("bullet", "HC1_n180_s1"))), 180)


class CoarseBeds(unittest.TestCase):
    def test_a_bed_at_its_own_scale_is_packed_as_it_is(self):
        work = folder({})
        path, extra, notes = prepare_bed("hc1", 0.5, work, [])
        self.assertEqual((path, extra, notes), (reference.bed_file("hc1"), ["grid.voxel_size=0.5"], []))

    def test_walls_thinner_than_a_voxel_are_thickened_in_a_copy_and_rings_widened(self):
        work = folder({})
        path, extra, notes = prepare_bed("hc1", 1.25, work, [])
        self.assertEqual(path, work / "1.25" / "hc1" / "bed.toml")
        box = tomllib.loads(path.read_text())["container"]
        self.assertEqual((box["wall_thickness"], box["base_thickness"]), (1.25, 1.25))
        # HC1's column is 103 mm wide: 50 rings of 1.03 mm are narrower than 1.25 mm voxels,
        # so floor(51.5 / 1.25) = 41 rings.
        self.assertEqual(extra, ["grid.voxel_size=1.25", "analysis.rings=41"])
        self.assertEqual(len(notes), 2)
        self.assertEqual(prepare_bed("hc1", 1.25, work, ["analysis.rings=10"])[1], ["grid.voxel_size=1.25"])


STAND_IN = """#!{python}
# A stand-in for vdbpack pack: writes the run's files into -o, records its call, exits with
# the code given by the last argument (exit=N).
import json, sys
from pathlib import Path
out = Path(sys.argv[sys.argv.index("-o") + 1])
out.mkdir(parents=True, exist_ok=True)
with open(Path(__file__).with_name("calls"), "a") as f:
    f.write(out.name + "\\n")
code = int(sys.argv[-1].split("=")[1])
(out / "run.json").write_text(json.dumps({{"command_line": " ".join(sys.argv[1:-1]) + " " + sys.argv[-1]}}))
(out / "summary.json").write_text("{{}}")
print("stand-in failed" if code not in (0, 3, 4) else "", file=sys.stderr)
sys.exit(code)
"""


class Packs(unittest.TestCase):
    def setUp(self):
        self.bin = folder({"vdbpack": STAND_IN.format(python=sys.executable)})
        exe = self.bin / "vdbpack"
        exe.chmod(exe.stat().st_mode | stat.S_IEXEC)
        self.work = folder({})

    def run_of(self, name, code):
        argv = [str(self.bin / "vdbpack"), "pack", "-o", str(self.work / name), f"exit={code}"]
        return {"dir": name, "argv": argv, "command": " ".join(argv[1:])}

    def calls(self):
        f = self.bin / "calls"
        return sorted(f.read_text().split()) if f.is_file() else []

    def test_every_run_is_packed_and_exits_3_and_4_are_kept(self):
        seen = []
        runs = [self.run_of("a", 0), self.run_of("b", 3), self.run_of("c", 4)]
        self.assertEqual(run_packs(runs, self.work, 2, done=lambda r, how: seen.append((r["dir"], how))), (3, 0))
        self.assertEqual(self.calls(), ["a", "b", "c"])
        self.assertEqual(sorted(seen), [("a", ""), ("b", ""), ("c", "")])

    def test_finished_runs_are_reused(self):
        runs = [self.run_of("a", 0), self.run_of("b", 0)]
        run_packs(runs[:1], self.work, 1)
        seen = []
        self.assertEqual(run_packs(runs, self.work, 1, reuse=True, done=lambda r, how: seen.append((r["dir"], how))),
                         (1, 1))
        self.assertEqual(self.calls(), ["a", "b"])
        self.assertEqual(sorted(seen), [("a", "reused"), ("b", "")])

    def test_a_failed_pack_stops_the_runs_and_names_its_command(self):
        runs = [self.run_of("a", 1)]
        with self.assertRaises(VdbpackError) as e:
            run_packs(runs, self.work, 1)
        self.assertIn("pack failed with exit code 1", str(e.exception))
        self.assertIn(runs[0]["command"], str(e.exception))
        self.assertIn("stand-in failed", str(e.exception))


@unittest.skipUnless(os.environ.get("VDBPACK_BINARY"), "VDBPACK_BINARY (the vdbpack program) not given")
class AnalyzePoses(unittest.TestCase):
    def test_a_rigid_body_pose_table_is_measured_and_its_analysis_reused(self):
        vdbpack, work = os.environ["VDBPACK_BINARY"], folder({})
        poses = reference.pose_table("bullet", "HC1_n180_s1")
        a = analyze_poses(vdbpack, poses, "hc1", 0.5, work / "hc1")
        self.assertEqual(a["summary"]["pose_table"]["pellets"], 180)
        self.assertTrue(0.3 < a["summary"]["bulk_voidage"] < 0.45, a["summary"]["bulk_voidage"])
        self.assertEqual(a["radial"][0].keys() >= {"wall_distance_dpv", "voidage"}, True)
        made = (work / "hc1" / "summary.json").stat().st_mtime_ns
        time.sleep(0.05)
        self.assertEqual(analyze_poses(vdbpack, poses, "hc1", 0.5, work / "hc1", reuse=True), a)
        self.assertEqual((work / "hc1" / "summary.json").stat().st_mtime_ns, made)
        analyze_poses(vdbpack, poses, "hc1", 0.5, work / "hc1")
        self.assertGreater((work / "hc1" / "summary.json").stat().st_mtime_ns, made)

    def test_a_failed_analysis_names_its_command_and_vdbpacks_message(self):
        vdbpack, work = os.environ["VDBPACK_BINARY"], folder({"bad.csv": "id,x_mm\n0,oops\n"})
        with self.assertRaisesRegex(VdbpackError, r"analysis of .*bad.csv failed \(\d+\):\n  .*analyze --poses"):
            analyze_poses(vdbpack, work / "bad.csv", "hc1", 0.5, work / "out")


if __name__ == "__main__":
    unittest.main()
