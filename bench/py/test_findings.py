"""The generated sentences follow the numbers they are given."""
import unittest

from bdrate import bd_rate
from findings import CloudFindings


def row(codec, setting, bpp, psnr, encode_rate=1e6, decode_rate=2e6, rss=50.0, far=0.05):
    return {"codec": codec, "setting": setting, "bpp": bpp, "d2_psnr": psnr, "d1_psnr": psnr - 5,
            "encode_points_per_s": encode_rate, "decode_points_per_s": decode_rate,
            "encode_peak_rss_mib": rss, "decode_peak_rss_mib": rss, "share_d1_above_spacing": far}


def findings_for(sspc, peer):
    bd = {"draco": {m: bd_rate([(r["bpp"], r[f"{m}_psnr"]) for r in sspc],
                               [(r["bpp"], r[f"{m}_psnr"]) for r in peer]) for m in ("d2", "d1")}}
    return CloudFindings(sspc, {"draco": peer}, {}, bd).generate()


SSPC = [row("sspc", "e (default)", 0.5, 66.0), row("sspc", "e2", 1.0, 68.0)]


class FindingsTest(unittest.TestCase):
    def test_cheaper_sspc_is_a_win_and_a_higher_peer_ceiling_a_loss(self):
        peer = [row("draco", "qp8", 2.0, 63.0), row("draco", "qp9", 4.0, 70.0), row("draco", "qp12", 12.0, 88.0)]
        found = findings_for(SSPC, peer)
        self.assertTrue(any("fewer bits than draco for the same D2 PSNR" in s for s in found.wins))
        self.assertTrue(any("peers go higher: draco 88.0 dB" in s for s in found.losses))

    def test_dearer_sspc_is_a_loss(self):
        peer = [row("draco", "qp8", 0.1, 63.0), row("draco", "qp9", 0.2, 68.5)]
        found = findings_for(SSPC, peer)
        self.assertTrue(any("more bits than draco for the same D2 PSNR" in s for s in found.losses))
        self.assertFalse(any("peers go higher" in s for s in found.losses))

    def test_faster_smaller_peer_is_named_where_sspc_loses(self):
        peer = [row("draco", "qp8", 2.0, 63.0, encode_rate=3e6, rss=10.0),
                row("draco", "qp9", 4.0, 70.0, encode_rate=3e6, rss=10.0)]
        found = findings_for(SSPC, peer)
        self.assertTrue(any(s.startswith("draco encodes 3.0x faster") for s in found.losses))
        self.assertTrue(any("sspc's encoder peaks at 50 MiB" in s for s in found.losses))
        self.assertFalse(any("decodes" in s for s in found.losses + found.wins))

    def test_disjoint_ranges_become_a_note(self):
        peer = [row("draco", "qp12", 12.0, 88.0), row("draco", "qp14", 18.0, 100.0)]
        found = findings_for(SSPC, peer)
        self.assertTrue(any(s.startswith("No BD-rate on D2 against draco") for s in found.notes))


if __name__ == "__main__":
    unittest.main()
