"""Unit tests of tools/validate.py's profile and resolution rules (run by ctest: python3 tools/test_validate.py)."""
import importlib.util
import unittest
from pathlib import Path

_spec = importlib.util.spec_from_file_location("validate", Path(__file__).with_name("validate.py"))
validate = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(validate)


def rings(step, values):
    """A profile with rings every @a step d_pv from the wall."""
    return [step * (i + 0.5) for i in range(len(values))], list(values)


class FirstExtrema(unittest.TestCase):
    def test_cylinder_profile(self):
        x, y = rings(0.1, [0.9, 0.6, 0.4, 0.3, 0.32, 0.5, 0.6, 0.65, 0.6, 0.5, 0.45, 0.44, 0.46])
        lo, hi = validate.first_extrema(x, y)
        self.assertEqual((lo, hi), (3, 7))

    def test_ring_bed_hole_dip_is_passed_over(self):
        # A dip of 0.59 at 0.25 d_pv, then the real minimum of 0.41 at 0.85 d_pv and the
        # peak of 0.63 at 1.05 d_pv (HC4 in cgp looks like this).
        x, y = rings(0.1, [0.9, 0.75, 0.59, 0.61, 0.6, 0.57, 0.52, 0.43, 0.41, 0.44, 0.63, 0.61, 0.58])
        self.assertEqual(validate.first_extrema(x, y), (8, 10))

    def test_minimum_only_within_one_dpv(self):
        # Rings at 1.05 and 1.15 d_pv are lower, but outside the window: the lowest ring
        # inside it (0.95 d_pv) counts.
        x, y = rings(0.1, [0.9, 0.8, 0.7, 0.6, 0.55, 0.5, 0.48, 0.47, 0.46, 0.45, 0.44, 0.3, 0.5])
        lo, _ = validate.first_extrema(x, y)
        self.assertEqual(lo, 9)

    def test_peak_only_within_one_dpv_after_the_minimum(self):
        x, y = rings(0.25, [0.9, 0.4, 0.5, 0.55, 0.6, 0.52, 0.95])
        self.assertEqual(validate.first_extrema(x, y), (1, 4))

    def test_no_minimum_below_the_wall_ring(self):
        x, y = rings(0.1, [0.3, 0.5, 0.6, 0.7])
        self.assertEqual(validate.first_extrema(x, y), (None, None))

    def test_no_peak_when_the_profile_only_falls(self):
        x, y = rings(0.1, [0.9, 0.8, 0.7, 0.6, 0.5])
        self.assertEqual(validate.first_extrema(x, y), (4, None))


def runs(res, *voidages):
    return [{"res": res, "summary": {"bulk_voidage": v}} for v in voidages]


class StudyOffsets(unittest.TestCase):
    def test_offset_of_the_shell_voxel_size_against_the_finest(self):
        main = {"ta1": {"cgp": runs(0.45, 0.40, 0.41)}, "ca3": {"cgp": runs(0.45, 0.33)}}
        study = {"ta1": {0.2: runs(0.2, 0.43, 0.44), 0.3: runs(0.3, 0.42), 0.45: runs(0.45, 0.41, 0.42, 0.40)}}
        lines = validate.study_offsets(main, study)
        self.assertEqual(len(lines), 2)
        self.assertIn("TA1 at 0.45 mm packs -0.025 against its value at 0.2 mm (3 and 2 seeds)", lines[0])
        self.assertEqual(lines[1], "")

    def test_nothing_without_the_size_or_a_finer_one(self):
        main = {"ta1": {"cgp": runs(0.45, 0.40)}}
        self.assertEqual(validate.study_offsets(main, {"ta1": {0.2: runs(0.2, 0.43)}}), [])
        self.assertEqual(validate.study_offsets(main, {"ta1": {0.45: runs(0.45, 0.43)}}), [])
        self.assertEqual(validate.study_offsets(main, {}), [])



class AgainstPhysics(unittest.TestCase):
    @staticmethod
    def run_of(values, step=0.1):
        return {"radial": [{"wall_distance_dpv": step * (i + 0.5), "voidage": v} for i, v in enumerate(values)]}

    def test_radial_rms_over_the_compared_range(self):
        # Rings at 0.05, 0.15, ... 3.95 d_pv: the first (the wall ring) and those beyond 3 d_pv
        # are left out; in between ours is 0.03 above the rigid body's mean everywhere.
        rigid = [self.run_of([0.9] + [0.40] * 29 + [0.9] * 10), self.run_of([0.9] + [0.44] * 29 + [0.9] * 10)]
        ours = [self.run_of([0.1] + [0.45] * 29 + [0.1] * 10)]
        self.assertAlmostEqual(validate.radial_rms(ours, rigid), 0.03, places=12)
        self.assertAlmostEqual(validate.radial_rms(rigid, rigid), 0.0, places=12)


if __name__ == "__main__":
    unittest.main()
