#pragma once
// Pass 1 of the out-of-core pipeline: spatial bucketing of a cloud that need
// not fit in memory. A cloud of at most target_points points is one tile,
// kept in memory from the first read. Otherwise three streaming reads of the
// input: the first finds the bounding box, the finite point count and a
// probe of points picked by a hash of their coordinates, from which the
// caller picks the halo width; the second counts points in the cells of a
// fine grid, which a TileLayout splits into tiles of about the target
// population; the third appends each point to its own tile's bucket and to
// the halo bucket of every other tile whose box grown by the halo contains
// it, so each tile can later be coded alone with full patches at its
// border.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/attribute_selection.hpp"
#include "io/multi_file_reader.hpp"
#include "io/point_block.hpp"
#include "io/region_filter.hpp"
#include "io/source_metadata.hpp"
#include "streaming/bucket_file.hpp"
#include "streaming/bucketing_group.hpp"
#include "streaming/coordinate_sample.hpp"
#include "streaming/scratch_dir.hpp"
#include "streaming/tile_layout.hpp"

namespace sspc::streaming {

// A sample of the input's points for choosing the halo: the points (no
// normals or attributes) and the share of the input's finite points they
// are, so that a density measured on them is the input's times that share.
struct PointProbe {
  io::PointBlock points;
  double kept_fraction = 1;
};

struct BucketingOptions {
  // Point files: one, or several read as one scene in a canonical order
  // (io::open_scene_reader), so their order changes nothing. Every read
  // reads the points: a LAS header's box may be stale, and read 1 needs the
  // counts, the probe and the attribute peaks anyway.
  std::vector<std::string> inputs;
  std::string temp_dir;              // parent of the bucket directory
  std::uint64_t target_points = 0;   // own points per tile wanted, at most (unless one cell holds more)
  // Called once, after the first read, unless the input fits one tile (which
  // has no halo), with a probe of at most `probe_points` of the input's
  // finite points (all of them when the input has no more): those a hash
  // of their coordinates keeps (streaming/coordinate_sample.hpp), so the
  // same whatever the order of the points and however the input is cut
  // into files or shares. Returns the halo width R; must return a finite
  // value >= 0.
  std::function<double(const PointProbe& probe)> halo_for;
  std::size_t probe_points = std::size_t{1} << 20;
  std::size_t buffer_budget = std::size_t{16} << 20;  // bytes, all buckets together
  io::AttributeSelection attributes;  // which of the input's attributes are kept
  // Only the points inside this box, in every read: the input as a
  // cropped copy of it would be.
  std::optional<io::RegionBox> crop;
  std::vector<std::size_t> xyz_columns;  // XYZ inputs (io::PointReaderOptions)
  // Whether tiles need their neighbours' points near the border (patches
  // do; kept points, each coded alone, do not): false writes no halo
  // bucket, though the halo width still sizes the grid cells.
  bool halo_points = true;
  // Bucket files hold the coordinates as read (doubles), not float offsets
  // from their tile's base (BucketLayout::exact_coordinates).
  bool exact_coordinates = false;
  // Several inputs: called as each of the reads (1 to 3) goes through them.
  std::function<void(int read, const io::ReadProgress&)> progress;
  // The processes that bucket the input together, each reading its share
  // (io/scene_share.hpp) and writing its part of every bucket; every
  // member gets the same layout and counts, and the buckets' parts in
  // member order hold what one process alone writes. Null: this process
  // alone (SoloGroup). Outlives the call.
  const BucketingGroup* group = nullptr;
};

struct TileCounts {
  std::uint64_t own = 0;
  std::uint64_t halo = 0;
};

// The buckets of one input. Owns the bucket directory and removes it when
// destroyed (in a group, member 0's does).
class TileBuckets {
 public:
  TileBuckets(TileBuckets&&) noexcept = default;
  TileBuckets& operator=(TileBuckets&&) noexcept = default;

  std::size_t tile_count() const { return layout_.tile_count(); }
  const TileLayout& layout() const { return layout_; }
  TileBox tile_box(std::size_t tile) const { return layout_.box(tile); }
  TileCounts counts(std::size_t tile) const { return counts_.at(tile); }
  std::uint64_t point_count() const { return finite_points_; }  // finite, each once
  std::uint64_t dropped_non_finite() const { return dropped_; }
  const std::array<double, 3>& bbox_min() const { return bbox_min_; }
  const std::array<double, 3>& bbox_max() const { return bbox_max_; }
  bool has_normals() const { return layout_of_points_.normals; }
  // The attributes every point carries, as kept.
  const std::vector<io::AttributeField>& attribute_fields() const { return layout_of_points_.attributes; }
  // What the input's reader left out (io::PointReader::dropped_fields).
  const std::vector<std::string>& dropped_fields() const { return dropped_fields_; }
  // What the reader had to say about the input (io::PointReader::notes).
  const std::vector<std::string>& notes() const { return notes_; }
  // The largest magnitude each attribute takes, for its default step.
  const std::vector<double>& attribute_peaks() const { return attribute_peaks_; }
  const std::string& directory() const { return directory_; }
  // 0: one file per bucket; else the number of parts (bucket_part_path).
  int parts() const { return parts_; }
  // The input's points this process read (each of the three reads): all of
  // them alone, its share in a group.
  std::uint64_t points_read() const { return points_read_; }
  double halo() const { return halo_; }
  // What the input's reader learned of its format and frame, and the input
  // files with the points read from each.
  const io::SourceMetadata& metadata() const { return metadata_; }

  // Replaces `out` with tile `tile`'s own points in input order, then its
  // halo points in input order: counts(tile).own tells where the halo
  // starts. Points come back as the tile box minimum plus a float offset
  // (as read, with BucketingOptions::exact_coordinates).
  // Throws InvalidArgument for a tile out of range, Io/Corrupted/Truncated
  // naming the bucket file otherwise.
  void load(std::size_t tile, io::PointBlock& out) const;
  // As load, except that a cloud held in memory (one tile) is handed over,
  // not copied: it cannot be loaded again (Internal).
  void hand_over(std::size_t tile, io::PointBlock& out);
  // Takes back the points hand_over gave out, for a cloud held in memory
  // whose coding changed its course (they can be handed over again).
  // Throws Internal when nothing was handed over.
  void hand_back(io::PointBlock points);

 private:
  friend TileBuckets bucket_points(const BucketingOptions& options);
  TileBuckets(std::optional<ScratchDir> dir, std::string directory, TileLayout layout)
      : dir_(std::move(dir)), directory_(std::move(directory)), layout_(std::move(layout)) {}
  void check_loadable(std::size_t tile) const;

  std::optional<ScratchDir> dir_;  // on the member that made it
  std::string directory_;
  int parts_ = 0;
  std::uint64_t points_read_ = 0;
  TileLayout layout_;
  std::vector<TileCounts> counts_;
  std::uint64_t finite_points_ = 0;
  std::uint64_t dropped_ = 0;
  std::array<double, 3> bbox_min_{};
  std::array<double, 3> bbox_max_{};
  BucketLayout layout_of_points_;
  std::vector<std::string> dropped_fields_;
  std::vector<std::string> notes_;
  std::vector<double> attribute_peaks_;
  double halo_ = 0;
  io::SourceMetadata metadata_;
  io::PointBlock resident_;  // the only tile's points, when the input fits one
  bool in_memory_ = false;
  bool handed_over_ = false;  // resident_ is gone
};

// Throws InvalidArgument for unusable options (target_points 0, no halo
// function, empty paths) or a halo function returning a negative or
// non-finite width; Io when the temporary directory cannot be made or a
// bucket file cannot be written; the reader's errors for a bad input;
// Corrupted when the input changes between the reads. Every message names
// the file. The bucket directory is removed on any error. In a group,
// collective: an error on any member is thrown on every member, and
// InvalidArgument when the members see different inputs.
TileBuckets bucket_points(const BucketingOptions& options);

}  // namespace sspc::streaming
