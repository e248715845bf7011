"""BD-rate on D2 PSNR of sspc with extra compress options against sspc
without them, on one cloud: each curve is the default --error and its
multiples (0.5x to 8x the noise the default file measured), every point
compressed, decompressed and measured with `sspc compare`.

    python3 bench/py/option_bdrate.py SSPC CLOUD [--base "--tile-points 40000"] -- --flat-radius

--base options go to both curves (a tile size, a scratch directory); the
options under test, after --, only to the second. Prints each point and the BD-rate
(negative: the options save rate at equal D2 PSNR)."""
import argparse
import json
import os
import shlex
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bdrate import bd_rate  # noqa: E402
from measure import run_checked  # noqa: E402

ERROR_FACTORS = [0.5, 1.0, 2.0, 4.0, 8.0]


def point(sspc, cloud, args, scratch):
    """(bpp, D2 PSNR) of one compress-decompress round trip."""
    encoded, decoded = os.path.join(scratch, "x.sspc"), os.path.join(scratch, "x.ply")
    run_checked([sspc, "compress", cloud, "-o", encoded, "-f", "-q"] + args, "sspc compress", capture=False)
    run_checked([sspc, "decompress", encoded, "-o", decoded, "-f", "-q"], "sspc decompress", capture=False)
    metrics = json.loads(run_checked([sspc, "compare", cloud, decoded, "--json"], "sspc compare"))
    return 8.0 * os.path.getsize(encoded) / metrics["points_ref"], metrics["d2_psnr"]


def measured_noise(sspc, cloud, base, scratch):
    encoded = os.path.join(scratch, "noise.sspc")
    run_checked([sspc, "compress", cloud, "-o", encoded, "-f", "-q"] + base, "sspc compress", capture=False)
    return json.loads(run_checked([sspc, "info", encoded, "--json"], "sspc info"))["error"]


def curve(sspc, cloud, args, noise, scratch, label):
    points = []
    for f in ERROR_FACTORS:
        bpp, psnr = point(sspc, cloud, args + ["--error", repr(f * noise)], scratch)
        print(f"{label:>10}  --error {f:g}x noise  {bpp:.4f} bpp  D2 PSNR {psnr:.3f} dB", flush=True)
        points.append((bpp, psnr))
    return points


def main():
    argv = sys.argv[1:]
    if "--" not in argv:
        sys.exit("usage: option_bdrate.py SSPC CLOUD [--base OPTIONS] -- OPTIONS UNDER TEST")
    cut = argv.index("--")
    tested = argv[cut + 1:]
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sspc")
    parser.add_argument("cloud")
    parser.add_argument("--base", default="", help="compress options of both curves, as one string")
    a = parser.parse_args(argv[:cut])
    if not tested:
        sys.exit("option_bdrate.py: no options to test after --")
    base = shlex.split(a.base)
    with tempfile.TemporaryDirectory() as scratch:
        noise = measured_noise(a.sspc, a.cloud, base, scratch)
        without = curve(a.sspc, a.cloud, base, noise, scratch, "without")
        with_options = curve(a.sspc, a.cloud, base + tested, noise, scratch, "with")
    r = bd_rate(with_options, without)
    if r.reason:
        print(f"BD-rate: not computed ({r.reason})")
    else:
        print(f"BD-rate of `{' '.join(tested)}` on {os.path.basename(a.cloud)}: {r.percent:+.2f} % "
              f"over D2 PSNR {r.lo:.2f}..{r.hi:.2f} dB")


if __name__ == "__main__":
    main()
