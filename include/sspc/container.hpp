#pragma once
// An .sspc file opened for queries: what it holds, its tiles, and the
// points of a box or of some tiles. Opening reads the header, the blobs and
// the tile index; a query reads only the tiles it needs.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sspc/decompress.hpp"
#include "sspc/error.hpp"
#include "sspc/points.hpp"

namespace sspc {

struct AttributeInfo {
  std::string name;
  ValueType type = ValueType::F32;
  bool continuous = true;  // else categorical: every value decoded is one the input had
  double step = 0;         // continuous: coded within this
};

struct ContainerInfo {
  std::uint32_t version = 0;  // of the format (docs/format.md)
  std::uint64_t file_bytes = 0;
  std::uint64_t input_points = 0;
  Box bbox;                   // of the input points
  std::size_t tiles = 0;
  double radius = 0;          // patch radius R, file units
  double target_error = 0;
  // The input's median nearest-neighbour distance, the unit of a decode at
  // another spacing (DecodeRequest::spacing); unset in files that do not
  // store it.
  std::optional<double> input_spacing;
  std::optional<double> max_error;  // when every input point is bound within it
  bool keep_points = false;
  std::vector<AttributeInfo> attributes;
};

struct TileInfo {
  std::size_t index = 0;
  Box box;  // the tile's own region
  std::uint64_t points = 0;  // input points it owns
  std::uint32_t seeds = 0;
  std::uint32_t direct_points = 0;
  std::uint64_t bytes = 0;  // of its frame
};

class Container {
 public:
  // Throws sspc::Error: Io (cannot open), Truncated, Corrupted,
  // ChecksumMismatch, VersionUnsupported, LimitExceeded.
  explicit Container(std::string path);

  const std::string& path() const { return path_; }
  const ContainerInfo& info() const { return info_; }
  const std::vector<TileInfo>& tiles() const { return tiles_; }

  // The points `sspc decompress --bbox` gives. request.box is replaced by
  // `box`.
  PointCloud query(const Box& box, DecodeRequest request = {}) const;
  // The points of these tiles, in tile order (`--tiles`).
  PointCloud decode_tiles(const std::vector<std::size_t>& tiles, DecodeRequest request = {}) const;
  // Whatever `request` asks for (everything by default).
  PointCloud decode(const DecodeRequest& request = {}, DecodeSummary* summary = nullptr) const;

 private:
  std::string path_;
  ContainerInfo info_;
  std::vector<TileInfo> tiles_;
};

}  // namespace sspc
