#pragma once
// The point file formats sspc reads and writes, how a file's format is told
// from its first bytes, and the one entry point that opens any of them.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "io/point_reader.hpp"

namespace sspc::io {

// Pinned values: SourceMetadata stores them in its serialized form.
enum class PointFormat : std::uint8_t { Ply = 0, Las = 1, Pcd = 2, Xyz = 3 };

const char* point_format_name(PointFormat format);

// The extension of `path` in lower case with its dot (".las"), or "".
std::string file_extension(const std::string& path);

// Bytes detection looks at; PCD and XYZ are told from their first lines.
inline constexpr std::size_t kDetectionBytes = 4096;

// From the content: "ply\n" is PLY, "LASF" is LAS, a "# .PCD" comment or a
// VERSION or FIELDS line is PCD, whatever the name says. Other content
// under a .ply, .las or .pcd name is taken as that format, so that its
// reader says what is wrong with it; otherwise text with a numeric line is
// XYZ. LAZ is LAS (its reader decodes the compressed points). Throws Io when the file
// cannot be read, Corrupted when the bytes are none of these (an empty
// file is XYZ only under an XYZ name).
PointFormat detect_point_format(const std::string& path);

// The same over the first bytes of a file (at most kDetectionBytes are
// looked at); `name` is used in messages and for the .laz and empty-file
// rules.
PointFormat detect_point_format(std::span<const std::uint8_t> head,
                                const std::string& name);

struct PointReaderOptions {
  // XYZ only: zero-based columns of x y z, or of x y z nx ny nz. Empty:
  // taken from a header line, else the first three numeric columns.
  std::vector<std::size_t> xyz_columns;
  // x0, y0, z0, x1, y1, z1: a hint that only points in this closed box are
  // wanted. A COPC file then reads only the octree nodes that meet it (see
  // LasRegion); every other file is read whole. Points outside may still
  // come: the caller drops them.
  std::optional<std::array<double, 6>> region;
  // XYZ only: false skips the scan of the whole file that counts its
  // points when it is opened (point_count() is then 0 and reads go on to
  // the end of its lines): a process reading a share of the file
  // (io/scene_share.hpp) reads only that share.
  bool count_text_points = true;
};

// "0,1,2" or "3,4,5,0,1,2" to column indices. Throws InvalidArgument.
std::vector<std::size_t> parse_column_list(const std::string& text);

// Detects the format and opens the matching reader. Throws as
// detect_point_format and as the reader of that format.
std::unique_ptr<PointReader> open_point_reader(
    const std::string& path, const PointReaderOptions& options = {});

// The same over bytes in memory (for tests and fuzzing).
std::unique_ptr<PointReader> open_point_reader_from_bytes(
    std::vector<std::uint8_t> bytes, std::string name,
    const PointReaderOptions& options = {});

}  // namespace sspc::io
