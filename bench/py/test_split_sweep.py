"""split_sweep.py targets: each cell is the BD-rate of sspc's rows against
the named peer, over the settings the cell names."""
import contextlib
import csv
import io
import os
import tempfile
import types
import unittest

import split_sweep

POINTS = 1000
PEER_FIELDS = ["cloud", "codec", "setting", "bpp", "d1_psnr", "d2_psnr"]


def sspc_row(setting, bpp, d2, d1):
    return {"half": "tuning", "cloud": "c", "setting": setting, "points_in": POINTS, "points_out": POINTS,
            "bytes": bpp * POINTS / 8, "d1_psnr": d1, "d2_psnr": d2, "error": 0, "radius": 0,
            "direct_error": 0, "seeds": 0, "direct_points": 0}


def write(path, fields, rows):
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fields)
        w.writeheader()
        w.writerows(rows)


class TargetsTest(unittest.TestCase):
    def run_targets(self, ours, peers):
        with tempfile.TemporaryDirectory() as d:
            write(os.path.join(d, "rows.csv"), split_sweep.FIELDS, ours)
            write(os.path.join(d, "peers.csv"), PEER_FIELDS, peers)
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                split_sweep.targets(types.SimpleNamespace(rows=[os.path.join(d, "rows.csv")],
                                                          peers=os.path.join(d, "peers.csv")))
        line = [l for l in out.getvalue().splitlines() if l.startswith("| c |")]
        self.assertEqual(len(line), 1)
        return [cell.strip() for cell in line[0].strip("|").split("|")][1:]

    def test_half_the_bits_of_every_peer_is_minus_fifty_percent_each(self):
        # sspc takes half the peer's bits at every PSNR, on D2 and on D1.
        curve = [(1.0, 60.0), (2.0, 66.0), (4.0, 72.0), (8.0, 78.0)]
        ours = [sspc_row(s, bpp / 2, psnr, psnr - 4) for s, (bpp, psnr) in
                zip(["default", "error 4x", "error 8x", "max-error 0.25x"], curve)]
        peers = [{"cloud": "c", "codec": codec, "setting": str(i), "bpp": bpp, "d2_psnr": psnr, "d1_psnr": psnr - 4}
                 for codec in ("gpcc_octree", "gpcc_trisoup", "draco") for i, (bpp, psnr) in enumerate(curve)]
        cells = self.run_targets(ours, peers)
        self.assertEqual(cells, ["-50.0 %"] * 5)

    def test_near_floor_uses_only_the_near_floor_settings(self):
        # Near the floor sspc matches the octree; its top row is far cheaper.
        curve = [(1.0, 60.0), (2.0, 66.0), (4.0, 72.0), (8.0, 78.0)]
        ours = [sspc_row("default", 1.0, 60.0, 56.0), sspc_row("error 4x", 2.0, 66.0, 62.0),
                sspc_row("error 8x", 4.0, 72.0, 68.0), sspc_row("max-error 0.25x", 2.0, 78.0, 74.0)]
        peers = [{"cloud": "c", "codec": "gpcc_octree", "setting": str(i), "bpp": bpp, "d2_psnr": psnr,
                  "d1_psnr": psnr - 4} for i, (bpp, psnr) in enumerate(curve)]
        cells = self.run_targets(ours, peers)
        self.assertEqual(cells[0], "+0.0 %")
        self.assertLess(float(cells[1].split()[0]), -10)
        self.assertEqual(cells[2:4], ["no rows", "no rows"])


if __name__ == "__main__":
    unittest.main()
