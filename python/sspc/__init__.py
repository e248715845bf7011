"""sspc: point clouds compressed by the self-similarity of their surfaces.

Points are numpy arrays: ``xyz`` of shape (N, 3) and ``attributes``, a dict
of name to N values (``{"intensity": uint16 array, "red": ...}``). Boxes are
six numbers ``(x0, y0, z0, x1, y1, z1)``, closed, as ``sspc decompress
--bbox`` takes them. Every call releases the GIL while it works.

``progress`` callbacks get an :class:`Progress` at the start of each stage
and after each tile; returning ``False`` stops the job, which then removes
what it wrote and raises :class:`Cancelled`. An exception in the callback
(KeyboardInterrupt too) stops it the same way and is raised instead.

Failures raise :class:`Error`, whose ``code`` names the cause
("InvalidArgument", "Io", "Truncated", "Corrupted", "ChecksumMismatch",
"VersionUnsupported", "LimitExceeded", "Internal").
"""

import os as _os

from ._core import Cancelled, Error, Progress, Tile, __version__, tune_process_allocator
from ._core import Container as _Container
from ._core import _compress, _compress_file, _decompress, _decompress_file

__all__ = ["compress", "compress_file", "decompress", "decompress_file", "Container",
           "Error", "Cancelled", "Progress", "Tile", "tune_process_allocator", "__version__"]


def _options(**options):
    return {k: v for k, v in options.items() if v is not None}


def compress(xyz, attributes=None, *, output=None, error=None, max_error=None, radius=None,
             bins=None, atoms=None, sparsity=None, min_neighbors=None, keep_points=False,
             flat_radius=False, grow_dictionary=False, attribute_steps=None, crop=None,
             threads=0, memory_budget=None, tile_points=None, temp_dir=None, progress=None):
    """Compresses points: the .sspc file's bytes, or, with ``output``, writes
    that file and returns a summary dict.

    ``xyz`` (N x 3) and the attribute arrays are read in place when they are
    C-contiguous in a stored type (float64 coordinates; integers, booleans,
    float32, float64 attributes); others are converted first. The points
    are spooled a block at a time into a scratch PLY under ``temp_dir``
    (default: the output's directory, else $TMPDIR or /tmp), which the
    out-of-core compressor reads, as ``sspc compress`` would read that file.
    The other options are the command line's (``memory_budget`` in bytes).
    """
    options = _options(error=error, max_error=max_error, radius=radius, bins=bins, atoms=atoms,
                       sparsity=sparsity, min_neighbors=min_neighbors, keep_points=keep_points,
                       flat_radius=flat_radius, grow_dictionary=grow_dictionary,
                       attribute_steps=attribute_steps, crop=crop, threads=threads,
                       memory_budget=memory_budget, tile_points=tile_points, temp_dir=temp_dir)
    return _compress(xyz, attributes, options, output, progress)


def compress_file(inputs, output, *, progress=None, attributes=None, **options):
    """Compresses point files (one path, or several as one scene) into
    ``output``, as ``sspc compress``; returns a summary dict.

    ``attributes``: "all" (default), "none" or a list of names to keep. The
    other keyword options are :func:`compress`'s.
    """
    options = _options(attributes=attributes, **options)
    return _compress_file(inputs, output, options, progress)


def decompress(data_or_path, bbox=None, tiles=None, *, attributes=None, skip_corrupt=False,
               spacing=None, points_per_unit_area=None, threads=0, progress=None):
    """Decodes an .sspc file (a path, or its bytes) into ``(xyz, attributes)``.

    The points are those ``sspc decompress`` writes, in its order, as
    float64 (a float PLY holds them rounded to float32). ``bbox`` or
    ``tiles`` decode only part of the file, reading only the tiles needed;
    ``attributes``: "all" (default), "none" or a list of names.
    ``spacing`` (file units, in the measure of the input's own median
    nearest-neighbour distance, ``Container(path).info["input_spacing"]``:
    twice it keeps a quarter of the points) or ``points_per_unit_area`` (one
    lattice everywhere): decode at that density rather than the stored one,
    as ``sspc decompress --spacing`` / ``--points-per-unit-area``.
    """
    options = _options(bbox=bbox, tiles=tiles, attributes=attributes, skip_corrupt=skip_corrupt,
                       spacing=spacing, points_per_unit_area=points_per_unit_area, threads=threads)
    if isinstance(data_or_path, (bytes, bytearray, memoryview)):
        return _decompress(data_or_path, options, progress)
    return _decompress(_os.fspath(data_or_path), options, progress)


def decompress_file(input, output, bbox=None, tiles=None, *, attributes=None, skip_corrupt=False,
                    spacing=None, points_per_unit_area=None, threads=0, progress=None):
    """Decodes an .sspc file into a point file whose extension gives the
    format (.ply .las .laz .pcd .xyz), as ``sspc decompress``; returns a
    summary dict. An existing ``output`` is replaced once the new one is
    complete. ``spacing`` / ``points_per_unit_area``: as :func:`decompress`."""
    options = _options(bbox=bbox, tiles=tiles, attributes=attributes, skip_corrupt=skip_corrupt,
                       spacing=spacing, points_per_unit_area=points_per_unit_area, threads=threads)
    return _decompress_file(input, output, options, progress)


class Container(_Container):
    """An .sspc file opened for queries.

    ``info`` is a dict of what the file holds; ``tiles`` lists its tiles
    (index, bbox, points, seeds, direct_points, bytes); ``query(bbox)`` and
    ``decode(tiles=...)`` give ``(xyz, attributes)`` as :func:`decompress`,
    reading only the tiles they need.
    """

    def query(self, bbox, spacing=None, *, points_per_unit_area=None, attributes=None, threads=0,
              progress=None):
        """The points ``sspc decompress --bbox`` gives for this box, at
        ``spacing`` (or ``points_per_unit_area``) when given."""
        return self._decode(_options(bbox=bbox, spacing=spacing, points_per_unit_area=points_per_unit_area,
                                     attributes=attributes, threads=threads), progress)

    def decode(self, tiles=None, *, attributes=None, skip_corrupt=False, spacing=None,
               points_per_unit_area=None, threads=0, progress=None):
        """These tiles' points (all of them by default), at ``spacing`` (or
        ``points_per_unit_area``) when given."""
        return self._decode(_options(tiles=tiles, attributes=attributes, skip_corrupt=skip_corrupt,
                                     spacing=spacing, points_per_unit_area=points_per_unit_area,
                                     threads=threads), progress)

    def __repr__(self):
        info = self.info
        return "Container(%r: %d points in %d tiles)" % (self.path, info["input_points"], info["tiles"])
