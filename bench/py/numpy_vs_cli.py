"""A compression from numpy arrays against the command line on the same
points: what the Python module's path (arrays spooled to a scratch PLY,
then the out-of-core compressor) costs over reading the file directly.

    python3 bench/py/numpy_vs_cli.py prepare SSPC POINTS DIR   # DIR/cloud.ply and DIR/cloud.npy
    python3 bench/py/numpy_vs_cli.py compress DIR [THREADS] [tuned]   # DIR/cloud.npy -> DIR/numpy.sspc

then, with farm-bench (medians of paired runs):

    farm-bench -n 3 --warmup 0 --timeout 3600 \\
        --vs "SSPC compress DIR/cloud.ply -o DIR/cli.sspc -f -q -T 2" \\
        -- /usr/bin/python3 bench/py/numpy_vs_cli.py compress DIR 2

The module must be importable (scripts/setup.sh, or PYTHONPATH=build/python).
"tuned" first calls sspc.tune_process_allocator(), the allocator settings
the command line makes for itself; without it the script runs as any
Python program does.
Both sides read their input from the page cache: the .npy is mapped, not
read into memory first, so neither pays for a copy the other does not.
"""
import subprocess
import sys

import numpy as np


def read_ply_xyz(path):
    """x, y, z of a binary little-endian PLY whose vertex holds only coordinates."""
    types = {"float": "<f4", "double": "<f8", "float32": "<f4", "float64": "<f8"}
    with open(path, "rb") as f:
        fields, count = [], 0
        line = b""
        while line != b"end_header":
            line = f.readline().strip()
            words = line.decode().split()
            if words[:1] == ["element"]:
                count = int(words[2])
            elif words[:1] == ["property"]:
                fields.append((words[2], types[words[1]]))
        rows = np.fromfile(f, dtype=fields, count=count)
    return np.column_stack([rows["x"], rows["y"], rows["z"]]).astype(np.float64)


def prepare(sspc, points, directory):
    ply = f"{directory}/cloud.ply"
    subprocess.run([sspc, "synth", "-o", ply, "--points", points, "-f"], check=True)
    np.save(f"{directory}/cloud.npy", read_ply_xyz(ply))


def compress(directory, threads, tuned):
    import sspc
    if tuned:
        sspc.tune_process_allocator()
    xyz = np.load(f"{directory}/cloud.npy", mmap_mode="r")
    summary = sspc.compress(xyz, output=f"{directory}/numpy.sspc", threads=threads)
    print(f"{summary['points_in']} points, {summary['bytes']} bytes, {summary['seconds']:.2f} s")


if __name__ == "__main__":
    if sys.argv[1:2] == ["prepare"] and len(sys.argv) == 5:
        prepare(*sys.argv[2:])
    elif sys.argv[1:2] == ["compress"] and len(sys.argv) in (3, 4, 5) and sys.argv[4:] in ([], ["tuned"]):
        compress(sys.argv[2], int(sys.argv[3]) if len(sys.argv) >= 4 else 0, sys.argv[4:] == ["tuned"])
    else:
        sys.exit(__doc__)
