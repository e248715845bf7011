"""Container queries against `sspc decompress --bbox`, progress and
cancellation."""

import os
import signal
import time

import numpy as np
import pytest

import sspc
from conftest import read_ply, run, write_ply

SMALL_TILES = {"threads": 2, "tile_points": 7000}


@pytest.fixture(scope="module")
def container_file(tmp_path_factory, cloud):
    path = tmp_path_factory.mktemp("container") / "c.sspc"
    sspc.compress(cloud[0], cloud[1], output=path, **SMALL_TILES)
    return path


def box_text(bbox):
    return ",".join(repr(float(v)) for v in bbox)


def test_info_and_tiles_describe_the_file(container_file, cloud):
    c = sspc.Container(container_file)
    info = c.info
    assert info["input_points"] == len(cloud[0])
    assert info["tiles"] == len(c.tiles) > 1
    assert info["file_bytes"] == os.path.getsize(container_file)
    assert info["radius"] > 0 and info["max_error"] is None and not info["keep_points"]
    assert [a["name"] for a in info["attributes"]] == ["intensity"]
    assert info["attributes"][0]["type"] == "uint16"
    assert sum(t.points for t in c.tiles) == info["input_points"]
    assert [t.index for t in c.tiles] == list(range(info["tiles"]))
    lo, hi = np.array(info["bbox"][:3]), np.array(info["bbox"][3:])
    assert np.all(cloud[0].min(axis=0) >= lo) and np.all(cloud[0].max(axis=0) <= hi)
    assert "points" in repr(c)


def test_query_equals_decompress_bbox(tmp_path, cli, container_file):
    c = sspc.Container(container_file)
    x0, y0, z0, x1, y1, z1 = c.info["bbox"]
    bbox = (x0 + 0.2 * (x1 - x0), y0 + 0.3 * (y1 - y0), -np.inf, x0 + 0.6 * (x1 - x0), y1, np.inf)
    xyz, attributes = c.query(bbox)
    run(cli, "decompress", container_file, "-o", tmp_path / "box.ply", "--bbox", box_text(bbox), "-q")
    cli_xyz, cli_attributes = read_ply(tmp_path / "box.ply")
    assert 0 < len(xyz) < c.info["input_points"]
    np.testing.assert_array_equal(xyz.astype(np.float32), cli_xyz.astype(np.float32))
    np.testing.assert_array_equal(attributes["intensity"], cli_attributes["intensity"])
    # The same as decompress(bbox=...), and the full decode's points in the box.
    np.testing.assert_array_equal(sspc.decompress(container_file, bbox=bbox)[0], xyz)
    all_xyz, _ = c.decode()
    lo, hi = np.array(bbox[:3]), np.array(bbox[3:])
    np.testing.assert_array_equal(all_xyz[np.all((all_xyz >= lo) & (all_xyz <= hi), axis=1)], xyz)


def test_tiles_decode_alone_as_with_the_whole_file(tmp_path, cli, container_file):
    c = sspc.Container(container_file)
    all_xyz, _ = c.decode()
    parts = [c.decode(tiles=[t.index], attributes="none")[0] for t in c.tiles]
    np.testing.assert_array_equal(np.concatenate(parts), all_xyz)
    run(cli, "decompress", container_file, "-o", tmp_path / "t1.ply", "--tiles", "1", "-q")
    np.testing.assert_array_equal(parts[1].astype(np.float32), read_ply(tmp_path / "t1.ply")[0].astype(np.float32))


def test_compress_file_reports_progress_and_stops_when_asked(tmp_path, cloud):
    write_ply(tmp_path / "in.ply", *cloud)
    events = []
    summary = sspc.compress_file(str(tmp_path / "in.ply"), tmp_path / "a.sspc", progress=events.append,
                                 **SMALL_TILES)
    stages = [e.stage for e in events]
    assert stages[0] == "bucketing" and "dictionary" in stages and stages[-1] == "coding"
    assert events[-1].tiles_done == events[-1].tiles_total == summary["tiles"]
    assert events[-1].points_done == summary["points_in"]

    def stop_after_one_tile(p):
        return not (p.stage == "coding" and p.tiles_done >= 1)

    with pytest.raises(sspc.Cancelled):
        sspc.compress_file(tmp_path / "in.ply", tmp_path / "b.sspc", progress=stop_after_one_tile, **SMALL_TILES)
    assert sorted(os.listdir(tmp_path)) == ["a.sspc", "in.ply"]


def test_an_exception_in_the_callback_stops_the_job_and_is_raised(tmp_path, container_file):
    class Stop(Exception):
        pass

    def fail(p):
        raise Stop(p.stage)

    with pytest.raises(Stop, match="decoding"):
        sspc.decompress_file(container_file, tmp_path / "out.ply", progress=fail)
    assert os.listdir(tmp_path) == []
    with pytest.raises(sspc.Cancelled):
        sspc.Container(container_file).query((-1e9, -1e9, -1e9, 1e9, 1e9, 1e9), progress=lambda p: False)


def test_a_real_scan_query_equals_decompress_bbox(tmp_path, cli, shared_data):
    scan = os.path.join(shared_data, "bunny-bun000-scan.ply")
    if not os.path.exists(scan):
        pytest.skip("%s is absent" % scan)
    sspc.compress_file(scan, tmp_path / "bunny.sspc", threads=2, tile_points=15000)
    c = sspc.Container(tmp_path / "bunny.sspc")
    x0, y0, z0, x1, y1, z1 = c.info["bbox"]
    bbox = (x0, y0, z0, 0.5 * (x0 + x1), 0.5 * (y0 + y1), z1)
    xyz, _ = c.query(bbox)
    run(cli, "decompress", tmp_path / "bunny.sspc", "-o", tmp_path / "box.ply", "--bbox", box_text(bbox), "-q")
    assert len(xyz) > 0
    np.testing.assert_array_equal(xyz.astype(np.float32), read_ply(tmp_path / "box.ply")[0].astype(np.float32))


def test_a_signal_stops_the_job_and_its_handler_raises_in_the_caller(tmp_path, cloud):
    class Interrupted(Exception):
        pass

    def handler(signum, frame):
        raise Interrupted()

    def interrupt_at_the_first_tile(p):
        if p.stage == "coding" and p.tiles_done == 1:
            os.kill(os.getpid(), signal.SIGINT)
        if p.stage == "coding" and p.tiles_done >= 1:
            time.sleep(0.02)  # leave the waiting caller time to see the signal before the job ends

    previous = signal.signal(signal.SIGINT, handler)
    try:
        with pytest.raises(Interrupted):
            sspc.compress(cloud[0], cloud[1], output=tmp_path / "a.sspc", threads=2, tile_points=2000,
                          progress=interrupt_at_the_first_tile)
    finally:
        signal.signal(signal.SIGINT, previous)
    assert os.listdir(tmp_path) == []
