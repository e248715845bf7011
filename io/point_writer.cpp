#include "io/point_writer.hpp"

#include <array>
#include <cmath>

#include "error/error.hpp"
#include "io/las_writer.hpp"
#include "io/output_target.hpp"
#include "io/pcd_writer.hpp"
#include "io/ply_writer.hpp"
#include "io/source_metadata.hpp"
#include "io/xyz_writer.hpp"

namespace sspc::io {
namespace {

// The decimals of a LAS frame whose scales are one power of ten, 10^-d
// with d in 0..12: text output then writes the input's own grid rather
// than 17 digits of the double. -1 otherwise.
int grid_decimals(const SourceMetadata* metadata) {
  if (metadata == nullptr || !metadata->las) return -1;
  const std::array<double, 3>& s = metadata->las->scale;
  if (!(s[0] == s[1] && s[1] == s[2])) return -1;
  for (int d = 0; d <= 12; ++d)
    if (std::fabs(s[0] * std::pow(10.0, d) - 1) < 1e-9) return d;
  return -1;
}

}  // namespace

std::string padded_count(std::uint64_t count) {
  const std::string digits = std::to_string(count);
  return digits + std::string(kCountFieldDigits - digits.size(), ' ');
}

void DeclaredCount::check_room(std::uint64_t written, std::size_t n,
                               const std::string& path) const {
  if (count_ && n > *count_ - written) {
    throw Error(ErrorCode::InvalidArgument,
                path + ": block of " + std::to_string(n) + " points after " +
                    std::to_string(written) + " exceeds the declared " +
                    std::to_string(*count_));
  }
}

void DeclaredCount::check_complete(std::uint64_t written, const std::string& path) const {
  if (count_ && written != *count_) {
    throw Error(ErrorCode::InvalidArgument,
                path + ": " + std::to_string(written) +
                    " points written, the header declares " + std::to_string(*count_));
  }
}

void check_block(const PointBlock& block, bool normals, const std::string& path,
                 const std::vector<AttributeField>* attributes) {
  const std::size_t n = block.size();
  if (block.xyz.size() != 3 * n) {
    throw Error(ErrorCode::InvalidArgument,
                path + ": block coordinates are not a multiple of 3");
  }
  if (normals && block.normals.size() != 3 * n) {
    throw Error(ErrorCode::InvalidArgument,
                path + ": block of " + std::to_string(n) + " points has " +
                    std::to_string(block.normals.size()) +
                    " normal values, 3 per point are needed");
  }
  if (attributes && !attributes->empty() &&
      (block.attributes.fields() != *attributes || block.attributes.size() != n)) {
    throw Error(ErrorCode::InvalidArgument,
                path + ": block attributes differ from the " + std::to_string(attributes->size()) +
                    " fields the writer was opened with");
  }
}

PointFormat point_format_for_path(const std::string& path) {
  const std::string ext = file_extension(path);
  if (ext == ".ply") return PointFormat::Ply;
  if (ext == ".las") return PointFormat::Las;
  if (ext == ".pcd") return PointFormat::Pcd;
  if (ext == ".xyz" || ext == ".txt" || ext == ".csv") return PointFormat::Xyz;
  if (ext == ".laz") return PointFormat::Las;
  // stdout, a pipe or a device has no extension to go by (-o -, /dev/null).
  if (resolve_output(path).kind == OutputKind::stream) return PointFormat::Ply;
  throw Error(ErrorCode::InvalidArgument,
              path + ": extension \"" + ext +
                  "\" names no point format (use .ply, .las, .pcd, .xyz, .txt or .csv)");
}

std::unique_ptr<PointWriter> open_point_writer(const std::string& path,
                                               const PointWriterOptions& options) {
  const PointFormat format = options.format ? *options.format : point_format_for_path(path);
  switch (format) {
    case PointFormat::Ply: {
      PlyWriterOptions ply;
      ply.encoding = options.ascii ? PlyEncoding::Ascii : PlyEncoding::BinaryLittleEndian;
      ply.write_normals = options.write_normals;
      ply.double_precision = options.double_precision;
      ply.attributes = options.attributes;
      return std::make_unique<PlyWriter>(path, options.point_count, ply);
    }
    case PointFormat::Las: {
      const LasFrame* frame =
          options.metadata && options.metadata->las ? &*options.metadata->las : nullptr;
      return std::make_unique<LasWriter>(path, LasWriterOptions{options.point_count, frame, options.attributes,
                                                              file_extension(path) == ".laz"});
    }
    case PointFormat::Pcd:
      return std::make_unique<PcdWriter>(
          path, PcdWriterOptions{options.ascii, options.write_normals, options.double_precision,
                                 options.point_count, options.attributes});
    case PointFormat::Xyz:
      return std::make_unique<XyzWriter>(
          path, XyzWriterOptions{file_extension(path) == ".csv", options.write_normals,
                                 options.double_precision, options.point_count,
                                 options.attributes, grid_decimals(options.metadata)});
  }
  throw Error(ErrorCode::Internal, path + ": unhandled point format");
}

}  // namespace sspc::io
