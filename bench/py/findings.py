"""Sentences about one cloud generated from its numbers: where sspc loses to
a peer, where it wins, and what cannot be compared. Nothing here is written
by hand about a particular cloud; every clause is a comparison of measured
values with the threshold stated next to it."""
import re
import statistics

SPEED_MARGIN = 1.10    # a peer counts as faster only beyond 10 %
MEMORY_MARGIN = 1.10   # and at least MEMORY_FLOOR_MIB apart: a few MiB is
MEMORY_FLOOR_MIB = 16  # the size of the executable, not of the method
CEILING_MARGIN_DB = 1.0


def label(codec):
    return {"gpcc_octree": "G-PCC octree (peers.csv)", "gpcc_trisoup": "G-PCC trisoup (peers.csv)"}.get(codec, codec)


def psnr_range(rows, metric):
    values = [r[f"{metric}_psnr"] for r in rows]
    return min(values), max(values)


def best_quality(rows):
    return max(rows, key=lambda r: r["d2_psnr"])


def cheapest_at_least(rows, psnr):
    """The lowest-rate row with D2 PSNR >= psnr, else the best one there is."""
    good = [r for r in rows if r["d2_psnr"] >= psnr]
    return min(good, key=lambda r: r["bpp"]) if good else best_quality(rows)


def qp_of(setting):
    """The grid exponent of a Draco or PCL setting: "qp10 cl10", "depth10"."""
    found = re.match(r"(?:qp|depth)(\d+)(?![\d.])", setting)
    return int(found.group(1)) if found else None


class CloudFindings:
    def __init__(self, sspc_rows, peer_rows, reference_rows, bd_rates):
        """peer_rows: codec -> rows measured in this run; reference_rows:
        codec -> rows of peers.csv; bd_rates: codec -> {"d2", "d1"} -> BdRate
        of sspc against it."""
        self.sspc = sspc_rows
        self.peers, self.references, self.bd = peer_rows, reference_rows, bd_rates
        self.losses, self.wins, self.notes = [], [], []

    def generate(self):
        for codec, by_metric in self.bd.items():
            for metric, result in by_metric.items():
                self._rate(codec, metric, result)
        self._ceiling()
        for codec, rows in self.peers.items():
            self._speed(codec, rows, "encode", "encodes")
            self._speed(codec, rows, "decode", "decodes")
            self._memory(codec, rows)
            self._far_points(codec, rows)
        return self

    def _rate(self, codec, metric, result):
        name, psnr = label(codec), f"{metric.upper()} PSNR"
        if result.percent is None:
            lo, hi = psnr_range(self.sspc, metric)
            olo, ohi = psnr_range(self.peers.get(codec) or self.references.get(codec), metric)
            self.notes.append(f"No BD-rate on {metric.upper()} against {name}: {result.reason} (sspc "
                              f"{lo:.1f}–{hi:.1f} dB, {name} {olo:.1f}–{ohi:.1f} dB {psnr}).")
            return
        span = f"{result.lo:.1f}–{result.hi:.1f} dB {psnr}, the range both cover"
        if result.percent > 0:
            self.losses.append(f"sspc needs {result.percent:.0f} % more bits than {name} for the same "
                               f"{psnr} ({span}).")
        else:
            self.wins.append(f"sspc needs {-result.percent:.0f} % fewer bits than {name} for the same "
                             f"{psnr} ({span}).")

    def _ceiling(self):
        top = best_quality(self.sspc)
        higher = []
        for codec, rows in list(self.peers.items()) + list(self.references.items()):
            best = best_quality(rows)
            if best["d2_psnr"] > top["d2_psnr"] + CEILING_MARGIN_DB:
                higher.append(f"{label(codec)} {best['d2_psnr']:.1f} dB at {best['bpp']:.2f} bpp")
        if higher:
            self.losses.append(f"sspc's best D2 PSNR in this sweep is {top['d2_psnr']:.1f} dB "
                               f"({top['bpp']:.2f} bpp); the peers go higher: {'; '.join(higher)}. "
                               f"Above {top['d2_psnr']:.1f} dB only they have operating points.")

    def _speed(self, codec, rows, step, verb):
        key = f"{step}_points_per_s"
        ours = statistics.median(r[key] for r in self.sspc)
        theirs = statistics.median(r[key] for r in rows)
        detail = (f"median over each sweep: sspc {ours / 1e6:.2f}, {codec} {theirs / 1e6:.2f} M points/s, "
                  f"whole process with file I/O")
        if theirs > ours * SPEED_MARGIN:
            self.losses.append(f"{codec} {verb} {theirs / ours:.1f}x faster than sspc ({detail}).")
        elif ours > theirs * SPEED_MARGIN:
            self.wins.append(f"sspc {verb} {ours / theirs:.1f}x faster than {codec} ({detail}).")

    def _memory(self, codec, rows):
        for step in ("encode", "decode"):
            key = f"{step}_peak_rss_mib"
            ours, theirs = max(r[key] for r in self.sspc), max(r[key] for r in rows)
            if abs(ours - theirs) < MEMORY_FLOOR_MIB:
                continue
            if ours > theirs * MEMORY_MARGIN:
                self.losses.append(f"sspc's {step}r peaks at {ours:.0f} MiB resident, {codec}'s at "
                                   f"{theirs:.0f} MiB (largest over each sweep).")
            elif theirs > ours * MEMORY_MARGIN:
                self.wins.append(f"sspc's {step}r peaks at {ours:.0f} MiB resident, {codec}'s at "
                                 f"{theirs:.0f} MiB (largest over each sweep).")

    def _far_points(self, codec, rows):
        """Points the output misses, at sspc's default against the peer's
        cheapest setting at least as good on D2 PSNR: PSNR averages such
        points away."""
        ours = next((r for r in self.sspc if r["setting"].endswith("(default)")), self.sspc[0])
        theirs = cheapest_at_least(rows, ours["d2_psnr"])
        relation = ("its cheapest setting at least as good on D2 PSNR" if theirs["d2_psnr"] >= ours["d2_psnr"]
                    else "its best setting on D2 PSNR")
        a, b = ours["share_d1_above_spacing"], theirs["share_d1_above_spacing"]
        text = (f"At sspc's default ({ours['bpp']:.2f} bpp, {ours['d2_psnr']:.1f} dB) {100 * a:.1f} % of the "
                f"reference points are farther than the spacing from the output; {codec} at "
                f"{theirs['setting']} ({theirs['bpp']:.2f} bpp, {theirs['d2_psnr']:.1f} dB, {relation}) "
                f"leaves {100 * b:.1f} %.")
        if a > b * 1.1 and a - b > 0.001:
            self.losses.append(text)
        elif b > a * 1.1 and b - a > 0.001:
            self.wins.append(text)


def agreement_note(codec, measured, reference):
    """How closely this run's codec matches the peers file at equal qp."""
    ref_by_qp = {qp_of(r["setting"]): r for r in reference}
    pairs = [(r, ref_by_qp[qp_of(r["setting"])]) for r in measured if qp_of(r["setting"]) in ref_by_qp]
    if not pairs:
        return None
    psnr = max(abs(a["d2_psnr"] - b["d2_psnr"]) for a, b in pairs)
    size = max(abs(a["bytes"] - b["bytes"]) / b["bytes"] for a, b in pairs)
    return (f"{codec} rerun here against its figures in peers.csv at the same {len(pairs)} qp: D2 PSNR "
            f"within {psnr:.2f} dB, bytes within {100 * size:.1f} %.")
