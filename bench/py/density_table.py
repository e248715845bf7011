"""What the same surface costs at several sampling densities: a cloud and
random subsets of it (written beforehand, e.g. with numpy and a fixed seed),
each compressed at the same --error (or the default), decoded, and measured
against the full cloud with `sspc compare --json`.

    python3 bench/py/density_table.py SSPC FULL.ply SUBSET.ply ... [--error E] [--flags "..."]

Prints, per cloud, the bytes, R, seeds, the decoded points over the cloud's
own points, and D2 (RMSE and PSNR) against FULL. The bytes of the last cloud
over the first's are printed at the end: give the sparsest subset first and
FULL last to read how the rate follows the density."""
import argparse
import json
import os
import shlex
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from measure import run_checked  # noqa: E402


def row(sspc, full, cloud, args, scratch):
    encoded, decoded = os.path.join(scratch, "x.sspc"), os.path.join(scratch, "x.ply")
    run_checked([sspc, "compress", cloud, "-o", encoded, "-f", "-q"] + args, "sspc compress", capture=False)
    run_checked([sspc, "decompress", encoded, "-o", decoded, "-f", "-q"], "sspc decompress", capture=False)
    info = json.loads(run_checked([sspc, "info", encoded, "--json"], "sspc info"))
    own = json.loads(run_checked([sspc, "compare", cloud, decoded, "--json"], "sspc compare"))
    against_full = json.loads(run_checked([sspc, "compare", full, decoded, "--json"], "sspc compare"))
    return {"cloud": os.path.basename(cloud), "bytes": info["file_bytes"], "radius": info["radius"],
            "seeds": info["seeds"], "error": info["error"], "points": own["points_ref"],
            "out_over_in": own["points_test"] / own["points_ref"], "d2": against_full["d2_rmse"],
            "d2_psnr": against_full["d2_psnr"]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sspc")
    parser.add_argument("full")
    parser.add_argument("clouds", nargs="+", help="the clouds to code, sparsest first (FULL may be one)")
    parser.add_argument("--error", type=float)
    parser.add_argument("--flags", default="", help="more compress options, as one string")
    a = parser.parse_args()
    args = shlex.split(a.flags) + (["--error", repr(a.error)] if a.error else [])
    rows = []
    with tempfile.TemporaryDirectory(prefix="sspc-density-") as scratch:
        for cloud in a.clouds:
            r = row(a.sspc, a.full, cloud, args, scratch)
            rows.append(r)
            print(f"{r['cloud']:28} {r['points']:>8} pts  {r['bytes']:>8} B  R {r['radius']:.4g}  "
                  f"seeds {r['seeds']:>6}  E {r['error']:.3g}  out/in {r['out_over_in']:.3f}  "
                  f"D2 vs full {r['d2']:.4g} ({r['d2_psnr']:.2f} dB)", flush=True)
    print(f"bytes last / first: {rows[-1]['bytes'] / rows[0]['bytes']:.3f}")
    print(json.dumps(rows))


if __name__ == "__main__":
    main()
