"""Rate-distortion plots, one PNG per cloud: bits per point against D2 PSNR
and against D1 PSNR, every codec measured by the run plus the G-PCC figures
of the peers file as reference lines. Every operating point is a marker; the
line joins a codec's Pareto-optimal points (sspc's settings are three families,
--error, --radius and --max-error, so its points in rate order are no curve)."""
import os

from bdrate import pareto_front

STYLE = {"sspc": ("tab:red", "o"), "draco": ("tab:blue", "s"), "pcl_octree": ("tab:green", "^")}
REFERENCE_STYLE = {"gpcc_octree": ("0.35", "x"), "gpcc_trisoup": ("0.6", "+")}


def matplotlib_pyplot():
    """pyplot on the Agg backend, or None when matplotlib is not installed."""
    try:
        import matplotlib
    except ImportError:
        return None
    matplotlib.use("Agg")
    import matplotlib.pyplot as pyplot
    return pyplot


def _plot_codec(axes, rows, psnr_key, colour, marker, label, linestyle):
    points = [(r["bpp"], r[psnr_key]) for r in rows]
    front = pareto_front(points)
    axes.plot([p[0] for p in front], [p[1] for p in front], color=colour, linestyle=linestyle,
              linewidth=1.5 if linestyle == "-" else 1, label=label, marker=marker)
    axes.plot([p[0] for p in points], [p[1] for p in points], color=colour, marker=marker,
              linestyle="none", fillstyle="none")


def _draw(axes, ticker, measured, references, psnr_key, title):
    for codec, rows in measured.items():
        colour, marker = STYLE.get(codec, ("black", "."))
        _plot_codec(axes, rows, psnr_key, colour, marker, codec, "-")
    for codec, rows in references.items():
        colour, marker = REFERENCE_STYLE.get(codec, ("0.5", "."))
        _plot_codec(axes, rows, psnr_key, colour, marker,
                    f"{codec.replace('gpcc_', 'G-PCC ')} (from peers.csv, not rerun)", "--")
    axes.set_xscale("log")
    axes.xaxis.set_major_formatter(ticker.FuncFormatter(lambda value, _: f"{value:g}"))
    axes.set_xlabel("bits per input point")
    axes.set_ylabel(f"{psnr_key[:2].upper()} PSNR (dB)")
    axes.set_title(title)
    axes.grid(True, which="both", alpha=0.3)


def rate_distortion_png(pyplot, path, cloud, measured, references):
    """measured / references: codec -> rows (dicts with bpp, d1_psnr, d2_psnr)."""
    from matplotlib import ticker
    figure, (left, right) = pyplot.subplots(1, 2, figsize=(11, 4.8))
    _draw(left, ticker, measured, references, "d2_psnr", f"{cloud}: D2 (point to plane)")
    _draw(right, ticker, measured, references, "d1_psnr", f"{cloud}: D1 (point to point)")
    handles, labels = left.get_legend_handles_labels()
    figure.legend(handles, labels, loc="lower center", ncol=min(len(labels), 5), fontsize=8, frameon=False)
    figure.tight_layout(rect=(0, 0.07, 1, 1))
    os.makedirs(os.path.dirname(path), exist_ok=True)
    figure.savefig(path, dpi=110)
    pyplot.close(figure)
