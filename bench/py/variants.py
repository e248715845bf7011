"""Variants of a binary little-endian float PLY (x, y, z only) that carry
what real scans carry and clean test scenes do not, deterministic from the
seed:

  duplicates     a share of the points written twice, exactly
  dense-spots    a few small discs of the surface sampled many times over,
                 with little noise (a scanner that dwelt there)
  near-returns   a spinning LiDAR frame (sensor at the origin) with returns
                 from the vehicle within 1 m of the sensor, a share of them
                 exact duplicates, as some sensors report them
  rings:K        of a frame written laser by laser (sspc synth --kind lidar),
                 only every K-th laser: a sensor with fewer rings

Usage: variants.py IN OUT KIND [KIND ...] [--seed S]: the kinds apply in turn."""
import argparse
import math
import random
import struct


def read_xyz(path):
    with open(path, "rb") as f:
        header = b""
        while not header.endswith(b"end_header\n"):
            line = f.readline()
            if not line:
                raise SystemExit(f"{path}: no end_header")
            header += line
        text = header.decode("ascii", "replace")
        props = [l.split()[1:] for l in text.splitlines() if l.startswith("property")]
        if "binary_little_endian" not in text or props != [["float", "x"], ["float", "y"], ["float", "z"]]:
            raise SystemExit(f"{path}: expected a binary little-endian PLY of float x, y, z only")
        count = int(next(l.split()[2] for l in text.splitlines() if l.startswith("element vertex")))
        body = f.read(12 * count)
        if len(body) != 12 * count:
            raise SystemExit(f"{path}: truncated")
    return [list(p) for p in struct.iter_unpack("<fff", body)]


def write_xyz(path, points, comment):
    with open(path, "wb") as f:
        f.write((f"ply\nformat binary_little_endian 1.0\ncomment {comment}\nelement vertex {len(points)}\n"
                 "property float x\nproperty float y\nproperty float z\nend_header\n").encode("ascii"))
        f.write(b"".join(struct.pack("<fff", *p) for p in points))


def median_spacing(points, rng, samples=300):
    """Median distance to the nearest other point over a sample, on a grid
    of cells sized from the bounding box (exact within the cells looked at)."""
    lo = [min(p[a] for p in points) for a in range(3)]
    hi = [max(p[a] for p in points) for a in range(3)]
    extent = max(hi[a] - lo[a] for a in range(3)) or 1.0
    cell = extent / max(1.0, len(points) ** 0.5)
    grid = {}
    for i, p in enumerate(points):
        grid.setdefault(tuple(int((p[a] - lo[a]) / cell) for a in range(3)), []).append(i)
    found = []
    for i in rng.sample(range(len(points)), min(samples, len(points))):
        p = points[i]
        key = tuple(int((p[a] - lo[a]) / cell) for a in range(3))
        best = math.inf
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for j in grid.get((key[0] + dx, key[1] + dy, key[2] + dz), ()):
                        d = math.dist(p, points[j])
                        if 0 < d < best:
                            best = d
        if math.isfinite(best):
            found.append(best)
    found.sort()
    return found[len(found) // 2] if found else cell


def duplicates(points, rng, share=0.1):
    copies = rng.sample(range(len(points)), int(share * len(points)))
    return points + [list(points[i]) for i in copies]


def dense_spots(points, rng, spots=3, share=0.25):
    """Each spot: a disc of the surface around a random point, resampled
    from its own points with a hundredth of the spacing as jitter."""
    spacing = median_spacing(points, rng)
    extra = []
    per_spot = int(share * len(points) / spots)
    for _ in range(spots):
        centre = points[rng.randrange(len(points))]
        reach = 6 * spacing
        near = [p for p in points if math.dist(p, centre) <= reach]
        for _ in range(per_spot):
            p = near[rng.randrange(len(near))]
            extra.append([p[a] + rng.gauss(0, 0.01 * spacing) for a in range(3)])
    return points + extra


def near_returns(points, rng, share=0.23, duplicated=0.1):
    """Returns off the vehicle's roof and pillars, within 1 m of the
    sensor: `share` of the result, and `duplicated` of the result exact
    copies of them."""
    wanted = int(share * len(points) / (1 - share))
    near = []
    while len(near) < wanted:
        azimuth = rng.uniform(-math.pi, math.pi)
        r = rng.uniform(0.35, 0.95)
        if rng.random() < 0.7:  # the roof, a little below the sensor
            near.append([r * math.cos(azimuth), r * math.sin(azimuth), -0.25 + rng.gauss(0, 0.003)])
        else:  # a pillar's face
            near.append([0.6 + rng.gauss(0, 0.003), rng.uniform(-0.7, 0.7), rng.uniform(-0.25, 0.1)])
    copies = int(duplicated * (len(points) + len(near)))
    near += [list(near[rng.randrange(len(near))]) for _ in range(copies)]
    return points + near


def rings(points, keep_every):
    """Lasers are told apart by the azimuth jumping back to the start of a
    sweep (sspc synth writes each laser from behind the car round to it)."""
    out, laser = [], 0
    previous = None
    for p in points:
        azimuth = math.atan2(p[1], p[0])
        if previous is not None and azimuth - previous > 3:
            laser += 1
        previous = azimuth
        if laser % keep_every == 0:
            out.append(p)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("input")
    parser.add_argument("output")
    parser.add_argument("kinds", nargs="+")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    points = read_xyz(args.input)
    for kind in args.kinds:
        if kind == "duplicates":
            points = duplicates(points, rng)
        elif kind == "dense-spots":
            points = dense_spots(points, rng)
        elif kind == "near-returns":
            points = near_returns(points, rng)
        elif kind.startswith("rings:"):
            points = rings(points, int(kind.split(":")[1]))
        else:
            raise SystemExit(f"unknown variant {kind}")
    write_xyz(args.output, points, "variant " + " ".join(args.kinds) + f" seed {args.seed}")


if __name__ == "__main__":
    main()
