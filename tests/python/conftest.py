"""Shared by the module's tests: a sample cloud, PLY files read and written
with numpy alone, and the command line (SSPC_CLI) to compare against."""

import os
import subprocess

import numpy as np
import pytest

_PLY_TYPES = {"char": "i1", "uchar": "u1", "short": "<i2", "ushort": "<u2", "int": "<i4", "uint": "<u4",
              "float": "<f4", "double": "<f8", "int8": "i1", "uint8": "u1", "int16": "<i2", "uint16": "<u2",
              "int32": "<i4", "uint32": "<u4", "float32": "<f4", "float64": "<f8"}


def write_ply(path, xyz, attributes=None):
    """A binary little-endian PLY of doubles with the attributes in their types."""
    attributes = attributes or {}
    names = {np.dtype("u1"): "uchar", np.dtype("<u2"): "ushort", np.dtype("<f4"): "float",
             np.dtype("<f8"): "double", np.dtype("<i4"): "int", np.dtype("<u4"): "uint"}
    fields = [("x", "<f8"), ("y", "<f8"), ("z", "<f8")] + [(k, v.dtype.str) for k, v in attributes.items()]
    rows = np.empty(len(xyz), dtype=fields)
    rows["x"], rows["y"], rows["z"] = xyz[:, 0], xyz[:, 1], xyz[:, 2]
    for k, v in attributes.items():
        rows[k] = v
    header = ["ply", "format binary_little_endian 1.0", "element vertex %d" % len(xyz)]
    header += ["property double %s" % a for a in "xyz"]
    header += ["property %s %s" % (names[v.dtype], k) for k, v in attributes.items()]
    with open(path, "wb") as f:
        f.write(("\n".join(header + ["end_header"]) + "\n").encode())
        rows.tofile(f)


def read_ply(path):
    """(xyz as float64, {name: values}) of a binary little-endian PLY of one element."""
    with open(path, "rb") as f:
        fields = []
        line = f.readline().strip()
        assert line == b"ply"
        while line != b"end_header":
            line = f.readline().strip()
            words = line.decode().split()
            if words[:1] == ["format"]:
                assert words[1] == "binary_little_endian", words
            elif words[:1] == ["element"]:
                count = int(words[2])
            elif words[:1] == ["property"]:
                fields.append((words[2], _PLY_TYPES[words[1]]))
        rows = np.fromfile(f, dtype=fields, count=count)
    xyz = np.stack([rows["x"], rows["y"], rows["z"]], axis=1).astype(np.float64)
    return xyz, {name: rows[name] for name, _ in fields if name not in "xyz"}


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("SSPC_CLI")
    if not path:
        pytest.skip("SSPC_CLI (the sspc command line) not set: run through ctest")
    return path


def run(*args):
    subprocess.run([str(a) for a in args], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


@pytest.fixture(scope="session")
def cloud():
    """A noisy waved sheet of 24,000 points with a height-driven intensity."""
    rng = np.random.default_rng(5)
    uv = rng.random((24000, 2)) * [4.0, 3.0]
    z = 0.2 * np.sin(2.5 * uv[:, 0]) * np.cos(1.5 * uv[:, 1]) + rng.normal(0, 0.002, len(uv))
    xyz = np.column_stack([uv, z])
    intensity = (1000 + 5000 * (z + 0.25)).astype(np.uint16)
    return xyz, {"intensity": intensity}


@pytest.fixture
def shared_data():
    path = os.environ.get("SSPC_SHARED_DATA", "")
    if not os.path.isdir(path):
        pytest.skip("the shared scans (%s) are absent" % (path or "SSPC_SHARED_DATA unset"))
    return path
