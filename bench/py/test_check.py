"""The plausibility check flags each kind of bad number and passes a good row."""
import math
import unittest

from check import coverage_problems, row_problems

GOOD = {
    "cloud": "c", "codec": "sspc", "setting": "default", "points_in": 1000, "points_out": 990,
    "bytes": 100, "bpp": 0.8, "encode_s": 0.1, "decode_s": 0.05, "encode_points_per_s": 1e4,
    "decode_points_per_s": 2e4, "encode_peak_rss_mib": 10.0, "decode_peak_rss_mib": 9.0,
    "d1_rmse": 2e-4, "d2_rmse": 1e-4, "d1_psnr": 60.0, "d2_psnr": 66.0, "hausdorff": 1e-2,
    "hausdorff_trimmed": 1e-3, "spacing": 5e-4, "share_d1_above_spacing": 0.05,
    "share_d2_above_spacing": 0.01,
}


def with_value(**changes):
    row = dict(GOOD)
    row.update(changes)
    return row


class RowCheckTest(unittest.TestCase):
    def test_good_row_passes(self):
        self.assertEqual(row_problems(GOOD), [])

    def test_each_bad_value_is_named(self):
        cases = {
            "bytes": with_value(bytes=0, bpp=0.0),
            "points_out": with_value(points_out=0),
            "d2_psnr": with_value(d2_psnr=math.nan),
            "d1_psnr": with_value(d1_psnr=250.0),
            "share_d1_above_spacing": with_value(share_d1_above_spacing=1.5),
            "encode_s": with_value(encode_s=math.inf),
            "hausdorff": with_value(hausdorff=-1.0),
            "disagrees": with_value(bpp=0.5),
            "D2 RMSE": with_value(d2_rmse=3e-4),
        }
        for needle, row in cases.items():
            problems = row_problems(row)
            self.assertTrue(any(needle in p for p in problems), f"{needle}: {problems}")

    def test_missing_codec_on_a_cloud_is_reported(self):
        rows = [GOOD, with_value(setting="other"), with_value(codec="draco")]
        problems = coverage_problems(rows, ["sspc", "draco"], 2)
        self.assertEqual(len(problems), 1)
        self.assertIn("draco has 1 setting", problems[0])


if __name__ == "__main__":
    unittest.main()
