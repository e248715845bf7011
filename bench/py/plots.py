"""Rate-distortion plots, one PNG per cloud: bits per point against D2 PSNR
and against D1 PSNR, every codec measured by the run plus the G-PCC figures
of the peers file as reference lines."""
import os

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


def _series(rows, psnr_key):
    points = sorted((r["bpp"], r[psnr_key]) for r in rows)
    return [p[0] for p in points], [p[1] for p in points]


def _draw(axes, ticker, measured, references, psnr_key, title):
    for codec, rows in measured.items():
        colour, marker = STYLE.get(codec, ("black", "."))
        xs, ys = _series(rows, psnr_key)
        axes.plot(xs, ys, color=colour, marker=marker, label=codec, linewidth=1.5)
    for codec, rows in references.items():
        colour, marker = REFERENCE_STYLE.get(codec, ("0.5", "."))
        xs, ys = _series(rows, psnr_key)
        axes.plot(xs, ys, color=colour, marker=marker, linestyle="--", linewidth=1,
                  label=f"{codec.replace('gpcc_', 'G-PCC ')} (from peers.csv, not rerun)")
    axes.set_xscale("log")
    axes.xaxis.set_major_formatter(ticker.FuncFormatter(lambda value, _: f"{value:g}"))
    axes.set_xlabel("bits per input point")
    axes.set_ylabel(f"{psnr_key[:2].upper()} PSNR (dB)")
    axes.set_title(title)
    axes.grid(True, which="both", alpha=0.3)


def rate_distortion_png(pyplot, path, cloud, measured, references):
    """measured / references: codec -> rows (dicts with bpp, d1_psnr, d2_psnr)."""
    from matplotlib import ticker
    figure, (left, right) = pyplot.subplots(1, 2, figsize=(11, 4.2))
    _draw(left, ticker, measured, references, "d2_psnr", f"{cloud}: D2 (point to plane)")
    _draw(right, ticker, measured, references, "d1_psnr", f"{cloud}: D1 (point to point)")
    left.legend(fontsize=7, loc="lower right")
    figure.tight_layout()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    figure.savefig(path, dpi=110)
    pyplot.close(figure)
