"""Decoding at a requested spacing through the module: the count follows
the spacing, a box query and a tile decoded alone give exactly their share
of a full decode at the same spacing (and equal the command line's), the
attributes come along, and bad requests raise InvalidArgument."""

import math

import numpy as np
import pytest

import sspc
from conftest import read_ply, run

SHEET_AREA = 4.0 * 3.0  # the sample cloud's extent; its waves add about 3 %


@pytest.fixture(scope="module")
def tiled_file(tmp_path_factory, cloud):
    path = tmp_path_factory.mktemp("spacing") / "s.sspc"
    sspc.compress(cloud[0], cloud[1], output=path, threads=2, tile_points=7000)
    return path


def stored_spacing(path):
    full, _ = sspc.decompress(path, attributes="none")
    return math.sqrt(SHEET_AREA / len(full)), len(full)


def test_four_times_the_spacing_gives_a_sixteenth(tiled_file):
    # A spacing is in the measure of the input's own, which the file stores.
    unit = sspc.Container(tiled_file).info["input_spacing"]
    assert unit is not None and unit > 0
    full = len(sspc.decompress(tiled_file, attributes="none")[0])
    coarse, _ = sspc.decompress(tiled_file, spacing=4 * unit, attributes="none")
    assert 0.75 * full / 16 <= len(coarse) <= 1.25 * full / 16, (len(coarse), full)


def test_a_density_is_one_lattice_everywhere(tiled_file):
    area_spacing, full = stored_spacing(tiled_file)
    coarse, _ = sspc.decompress(tiled_file, points_per_unit_area=1 / (4 * area_spacing) ** 2, attributes="none")
    assert 0.75 * full / 16 <= len(coarse) <= 1.25 * full / 16, (len(coarse), full)


@pytest.mark.parametrize("factor", [3.0, 0.6])
def test_query_and_tiles_give_their_share_of_a_full_decode(tmp_path, cli, tiled_file, factor):
    spacing = factor * stored_spacing(tiled_file)[0]
    c = sspc.Container(tiled_file)
    full, full_attributes = c.decode(spacing=spacing)
    assert len(full_attributes["intensity"]) == len(full) > 0
    parts = [c.decode(tiles=[t.index], spacing=spacing)[0] for t in c.tiles]
    np.testing.assert_array_equal(np.concatenate(parts), full)
    x0, y0, z0, x1, y1, z1 = c.info["bbox"]
    bbox = (x0 + 0.2 * (x1 - x0), y0 + 0.3 * (y1 - y0), -np.inf, x0 + 0.6 * (x1 - x0), y1, np.inf)
    xyz, attributes = c.query(bbox, spacing=spacing)
    lo, hi = np.array(bbox[:3]), np.array(bbox[3:])
    inside = np.all((full >= lo) & (full <= hi), axis=1)
    assert 0 < len(xyz) < len(full)
    np.testing.assert_array_equal(full[inside], xyz)
    np.testing.assert_array_equal(full_attributes["intensity"][inside], attributes["intensity"])
    box = ",".join(repr(float(v)) for v in bbox)
    run(cli, "decompress", tiled_file, "-o", tmp_path / "box.ply", "--bbox", box, "--spacing", repr(spacing), "-q")
    cli_xyz, cli_attributes = read_ply(tmp_path / "box.ply")
    np.testing.assert_array_equal(xyz.astype(np.float32), cli_xyz.astype(np.float32))
    np.testing.assert_array_equal(attributes["intensity"], cli_attributes["intensity"])


@pytest.mark.parametrize("options", [{"spacing": 0.1, "points_per_unit_area": 100.0}, {"spacing": 0.0},
                                     {"spacing": -1.0}, {"spacing": math.inf}, {"spacing": math.nan},
                                     {"points_per_unit_area": 0.0}, {"points_per_unit_area": -3.0}])
def test_bad_requests_are_refused(tiled_file, options):
    with pytest.raises(sspc.Error) as refused:
        sspc.decompress(tiled_file, **options)
    assert refused.value.code == "InvalidArgument"
    with pytest.raises(sspc.Error):
        sspc.Container(tiled_file).query((-1, -1, -1, 1, 1, 1), **options)
