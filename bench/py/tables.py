"""Markdown tables of the benchmark page."""
import statistics


def table(header, rows, align=None):
    align = align or ["---"] + ["---:"] * (len(header) - 1)
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(align) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def si(value, digits=3):
    return f"{value:.{digits}g}"


def percent(value):
    return "—" if value is None else f"{value:+.0f} %"


def span(values, digits=3):
    lo, hi = min(values), max(values)
    return si(lo, digits) if lo == hi else f"{si(lo, digits)}–{si(hi, digits)}"


def speed_memory(measured):
    """One row per codec: the spread of times and the medians of rates over
    its sweep, the largest peak RSS."""
    rows = []
    for codec, group in measured.items():
        rows.append([
            codec, len(group),
            span([r["encode_s"] for r in group]), span([r["decode_s"] for r in group]),
            f"{statistics.median(r['encode_points_per_s'] for r in group) / 1e6:.2f}",
            f"{statistics.median(r['decode_points_per_s'] for r in group) / 1e6:.2f}",
            f"{max(r['encode_peak_rss_mib'] for r in group):.0f}",
            f"{max(r['decode_peak_rss_mib'] for r in group):.0f}",
        ])
    return table(["codec", "settings", "encode s", "decode s", "encode M pts/s (median)",
                  "decode M pts/s (median)", "encode peak RSS MiB", "decode peak RSS MiB"], rows)


def operating_points(measured):
    rows = []
    for codec, group in measured.items():
        for r in group:
            rows.append([codec, r["setting"], f"{r['points_out']:,}", f"{r['bytes']:,}", f"{r['bpp']:.3f}",
                         f"{r['d1_psnr']:.2f}", f"{r['d2_psnr']:.2f}", si(r["d2_rmse"]),
                         si(r["hausdorff_trimmed"]), f"{100 * r['share_d1_above_spacing']:.2f} %",
                         f"{r['encode_s']:.2f}", f"{r['decode_s']:.2f}",
                         f"{r['encode_peak_rss_mib']:.0f} / {r['decode_peak_rss_mib']:.0f}"])
    return table(["codec", "setting", "points out", "bytes", "bpp", "D1 PSNR", "D2 PSNR", "D2 RMSE",
                  "Hausdorff 99.9 %", "share D1 > spacing", "enc s", "dec s", "RSS MiB enc / dec"],
                 rows, ["---", "---"] + ["---:"] * 11)


def bd_rates(results):
    """results: codec -> {"d2": BdRate, "d1": BdRate}."""
    def cells(r):
        if r.percent is None:
            return ["—", r.reason]
        return [percent(r.percent), f"{r.lo:.1f}–{r.hi:.1f}"]
    rows = [[codec] + cells(by_metric["d2"]) + cells(by_metric["d1"]) for codec, by_metric in results.items()]
    return table(["sspc against", "BD-rate on D2", "over D2 PSNR dB", "BD-rate on D1", "over D1 PSNR dB"], rows,
                 ["---", "---:", "---:", "---:", "---:"])


def micro(rows):
    body = [[r["stage"], f"{int(r['points']):,}", r["ms_per_run"], r["s_per_million_points"], r["reached"]]
            for r in rows]
    return table(["stage", "points", "ms per run", "s per million points", "what it reached"], body,
                 ["---", "---:", "---:", "---:", "---"])
