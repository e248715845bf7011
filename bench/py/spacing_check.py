"""Decoding at a coarser spacing against thinning a full decode.

For one cloud and its .sspc file: the input's median spacing m (the
threshold `sspc compare IN IN --json` reports, the median nearest-neighbour
distance), a full decode, a decode at `--spacing FACTOR*m`, and the full
decode thinned uniformly at random (fixed seed) to the coarse decode's
count. Prints one JSON object: the counts, their ratio (1/FACTOR^2 is the
aim), and D2 (and D1) of both against the input, from `sspc compare --json`.

    python3 spacing_check.py SSPC INPUT CONTAINER SCRATCH [--factor 4] [--seed 1]
"""
import argparse
import json
import os
import random
import subprocess
import sys

_PLY_TYPES = {"float": ("f", 4), "float32": ("f", 4), "double": ("d", 8), "float64": ("d", 8)}


def run(argv):
    done = subprocess.run(argv, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(argv)}: exit {done.returncode}: {done.stderr.strip()}")
    return done.stdout


def compare(sspc, reference, test):
    return json.loads(run([sspc, "compare", reference, test, "--json"]))


def read_ply(path):
    """(header bytes, vertex count, record size, body) of a binary PLY."""
    with open(path, "rb") as f:
        header = b""
        while not header.endswith(b"end_header\n"):
            line = f.readline()
            if not line:
                sys.exit(f"{path}: no end_header")
            header += line
        text = header.decode("ascii", "replace")
        if "binary_little_endian" not in text:
            sys.exit(f"{path}: not a binary little-endian PLY")
        count = int(next(l.split()[2] for l in text.splitlines() if l.startswith("element vertex")))
        size = 0
        for l in text.splitlines():
            if l.startswith("property"):
                kind = l.split()[1]
                if kind not in _PLY_TYPES:
                    sys.exit(f"{path}: property type {kind}: decode with --attributes none")
                size += _PLY_TYPES[kind][1]
        body = f.read(size * count)
        if len(body) != size * count:
            sys.exit(f"{path}: truncated")
        return header, count, size, body


def thin_at_random(source, target, keep, seed):
    """Writes `keep` of source's points, drawn uniformly at random, in order."""
    header, count, size, body = read_ply(source)
    chosen = sorted(random.Random(seed).sample(range(count), keep))
    lines = [f"element vertex {keep}".encode() if l.startswith(b"element vertex") else l
             for l in header.split(b"\n")]
    with open(target, "wb") as f:
        f.write(b"\n".join(lines))
        f.write(b"".join(body[i * size:(i + 1) * size] for i in chosen))


def vertex_count(path):
    return read_ply(path)[1]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("sspc")
    parser.add_argument("input")
    parser.add_argument("container")
    parser.add_argument("scratch")
    parser.add_argument("--factor", type=float, default=4.0)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=0)
    a = parser.parse_args()
    os.makedirs(a.scratch, exist_ok=True)
    spacing = compare(a.sspc, a.input, a.input)["threshold"]
    full = os.path.join(a.scratch, "full.ply")
    coarse = os.path.join(a.scratch, "coarse.ply")
    thinned = os.path.join(a.scratch, "thinned.ply")
    decode = [a.sspc, "decompress", a.container, "--attributes", "none", "-f", "-q", "-T", str(a.threads)]
    run(decode + ["-o", full])
    run(decode + ["-o", coarse, "--spacing", repr(a.factor * spacing)])
    n_full, n_coarse = vertex_count(full), vertex_count(coarse)
    thin_at_random(full, thinned, n_coarse, a.seed)
    at_spacing = compare(a.sspc, a.input, coarse)
    at_random = compare(a.sspc, a.input, thinned)
    print(json.dumps({
        "input": a.input,
        "median_spacing": spacing,
        "spacing": a.factor * spacing,
        "points_full": n_full,
        "points_spaced": n_coarse,
        "ratio": n_coarse / n_full if n_full else None,
        "aim": 1 / a.factor ** 2,
        "d2_rmse_spaced": at_spacing["d2_rmse"],
        "d2_rmse_thinned": at_random["d2_rmse"],
        "d1_rmse_spaced": at_spacing["d1_rmse"],
        "d1_rmse_thinned": at_random["d1_rmse"],
        "d2_psnr_spaced": at_spacing["d2_psnr"],
        "d2_psnr_thinned": at_random["d2_psnr"],
    }))


if __name__ == "__main__":
    main()
