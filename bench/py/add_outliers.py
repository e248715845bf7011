"""Writes a copy of a binary little-endian float PLY (x, y, z only) with a
share of extra points uniform in its bounding box, deterministic from the
seed: the outlier experiment of the self-similarity paper (its Fig. 11)."""
import argparse
import random
import struct


def read_xyz_float_ply(path):
    with open(path, "rb") as f:
        header = b""
        while not header.endswith(b"end_header\n"):
            line = f.readline()
            if not line:
                raise SystemExit(f"{path}: no end_header")
            header += line
        text = header.decode("ascii", "replace")
        if "binary_little_endian" not in text:
            raise SystemExit(f"{path}: not a binary little-endian PLY")
        props = [l.split() for l in text.splitlines() if l.startswith("property")]
        if [p[1:] for p in props] != [["float", "x"], ["float", "y"], ["float", "z"]]:
            raise SystemExit(f"{path}: expected exactly float x, y, z")
        count = int(next(l.split()[2] for l in text.splitlines() if l.startswith("element vertex")))
        body = f.read(12 * count)
        if len(body) != 12 * count:
            raise SystemExit(f"{path}: truncated")
        return count, body


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("input")
    parser.add_argument("output")
    parser.add_argument("--share", type=float, default=0.1, help="outliers per input point")
    parser.add_argument("--seed", type=int, default=11)
    args = parser.parse_args()
    count, body = read_xyz_float_ply(args.input)
    points = list(struct.iter_unpack("<fff", body))
    lo = [min(p[a] for p in points) for a in range(3)]
    hi = [max(p[a] for p in points) for a in range(3)]
    rng = random.Random(args.seed)
    extra = int(count * args.share)
    with open(args.output, "wb") as out:
        out.write(f"ply\nformat binary_little_endian 1.0\nelement vertex {count + extra}\n"
                  "property float x\nproperty float y\nproperty float z\nend_header\n".encode())
        out.write(body)
        for _ in range(extra):
            out.write(struct.pack("<fff", *(rng.uniform(lo[a], hi[a]) for a in range(3))))
    print(f"{args.output}: {count} points and {extra} outliers")


if __name__ == "__main__":
    main()
