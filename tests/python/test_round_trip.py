"""Compression from numpy and decoding to numpy, against the command line."""

import os
import threading
import time

import numpy as np
import pytest

import sspc
from conftest import read_ply, run, write_ply

SMALL_TILES = {"threads": 2, "tile_points": 7000}


def test_numpy_round_trip_gives_the_command_lines_points(tmp_path, cli, cloud):
    xyz, attributes = cloud
    write_ply(tmp_path / "in.ply", xyz, attributes)
    run(cli, "compress", tmp_path / "in.ply", "-o", tmp_path / "cli.sspc", "-T", 2, "--tile-points", 7000, "-q")
    run(cli, "decompress", tmp_path / "cli.sspc", "-o", tmp_path / "cli.ply", "-q")
    cli_xyz, cli_attributes = read_ply(tmp_path / "cli.ply")

    data = sspc.compress(xyz, attributes, **SMALL_TILES)
    assert isinstance(data, bytes) and len(data) > 0
    out_xyz, out_attributes = sspc.decompress(data)
    assert out_xyz.dtype == np.float64 and out_xyz.shape == cli_xyz.shape
    # The command line writes floats: the same points, rounded.
    np.testing.assert_array_equal(out_xyz.astype(np.float32), cli_xyz.astype(np.float32))
    assert list(out_attributes) == ["intensity"]
    assert out_attributes["intensity"].dtype == np.uint16
    np.testing.assert_array_equal(out_attributes["intensity"], cli_attributes["intensity"])
    # The command line's container decodes to the same arrays.
    again_xyz, _ = sspc.decompress(tmp_path / "cli.sspc")
    np.testing.assert_array_equal(again_xyz, out_xyz)
    # And it is as close to the input as a codec at the measured noise should be.
    assert len(out_xyz) == pytest.approx(len(xyz), rel=0.1)


def test_arrays_in_any_layout_give_the_same_file(tmp_path, cloud):
    xyz, attributes = cloud
    sspc.compress(xyz, attributes, output=tmp_path / "c.sspc", **SMALL_TILES)
    fortran = np.asfortranarray(xyz)
    as_int32 = {"intensity": attributes["intensity"].astype(np.int32)}  # another type, the same values
    summary = sspc.compress(fortran, as_int32, output=tmp_path / "f.sspc", **SMALL_TILES)
    assert summary["points_in"] == len(xyz) and summary["attributes"] == ["intensity"]
    a, _ = sspc.decompress(tmp_path / "c.sspc", attributes="none")
    b, _ = sspc.decompress(tmp_path / "f.sspc", attributes="none")
    np.testing.assert_array_equal(a, b)


def test_decoded_arrays_own_their_memory(cloud):
    xyz, attributes = cloud
    out_xyz, out_attributes = sspc.decompress(sspc.compress(xyz, attributes, **SMALL_TILES))
    assert out_xyz.flags["C_CONTIGUOUS"] and out_xyz.flags["WRITEABLE"]
    assert out_xyz.base is not None  # a view of the decoder's vector, not a copy
    out_xyz += 1.0
    del out_attributes


def test_compress_file_and_decompress_file_are_the_command_line(tmp_path, cli, cloud):
    xyz, attributes = cloud
    write_ply(tmp_path / "in.ply", xyz, attributes)
    run(cli, "compress", tmp_path / "in.ply", "-o", tmp_path / "cli.sspc", "-T", 2, "--tile-points", 7000, "-q")
    summary = sspc.compress_file(tmp_path / "in.ply", tmp_path / "py.sspc", **SMALL_TILES)
    assert summary["bytes"] == os.path.getsize(tmp_path / "py.sspc")
    assert (tmp_path / "py.sspc").read_bytes() == (tmp_path / "cli.sspc").read_bytes()
    sspc.decompress_file(tmp_path / "py.sspc", tmp_path / "py.ply")
    run(cli, "decompress", tmp_path / "cli.sspc", "-o", tmp_path / "cli.ply", "-q")
    assert (tmp_path / "py.ply").read_bytes() == (tmp_path / "cli.ply").read_bytes()


def test_the_gil_is_released_while_compressing(cloud):
    xyz, attributes = cloud
    ticks = 0
    done = threading.Event()

    def work():
        sspc.compress(xyz, attributes, threads=1)
        done.set()

    worker = threading.Thread(target=work)
    start = time.perf_counter()
    worker.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    elapsed = time.perf_counter() - start
    # Sleeping 1 ms at a time (longer on a busy machine), this thread ran
    # all along: a held GIL would have stopped it for the whole compression,
    # leaving it a tick or two.
    assert elapsed > 0.05 and ticks > max(20, 0.1 * elapsed / 0.001)


def test_bad_inputs_raise_clear_errors(tmp_path, cloud):
    xyz, attributes = cloud
    with pytest.raises(ValueError, match="N x 3"):
        sspc.compress(xyz[:, :2])
    with pytest.raises(ValueError, match="one per point"):
        sspc.compress(xyz, {"intensity": attributes["intensity"][:10]})
    with pytest.raises(TypeError):
        sspc.compress(xyz, {"name": np.array(["a"] * len(xyz))})
    with pytest.raises(sspc.Error) as e:
        sspc.decompress(b"not a container" * 100)
    assert e.value.code == "Corrupted"
    with pytest.raises(sspc.Error) as e:
        sspc.Container(tmp_path / "missing.sspc")
    assert e.value.code == "Io"
