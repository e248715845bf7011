#pragma once
// LAS and LAZ writer. Given a frame (from a LAS input's metadata) it
// writes that version, point format, scale, offset, identification strings
// and coordinate system records (as VLRs, or as EVLRs in LAS 1.4 when over
// 65535 bytes); the version is raised when it does not define the point
// format. Without one it writes LAS 1.2, point format 0, with a scale and
// offset chosen from the first block: the scale is the power of ten at or
// below a 100000th of the block's extent, at most 0.001 units, and the
// offset its minimum corner rounded down to a multiple of a million steps
// (so the whole file may span over 2000 times the first block's extent).
//
// Attributes go in the fields of the point format that bear their names
// (io/las_point_fields.hpp); a field no attribute fills is zero, but for
// return number and number of returns, 1 of 1. Attributes the format has
// no field for go in extra bytes, described by an extra-bytes record (the
// frame's own when it describes exactly them, so its descriptions, scales
// and offsets are kept). Without a frame, the point format is the
// smallest that holds GPS time, colour and NIR when present (0, 1, 2, 3
// or 8; 6 or 7 for an overlap flag or a scanner channel). Wave packets are
// not written (format 4 goes out as 1, 5 as 3, 9 as 6, 10 as 8). The
// counts by return come from the return numbers. Normals are not stored. Coordinates are quantized as round((x - offset) / scale); one
// that does not fit an int32 throws LimitExceeded. The bounding box and the
// point counts are filled in at commit, so the count need not be known.
#include <array>
#include <memory>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "error/error.hpp"
#include "io/atomic_file.hpp"
#include "io/las_format.hpp"
#include "io/las_point_fields.hpp"
#include "io/laz/laz_record_writer.hpp"
#include "io/point_writer.hpp"

namespace sspc::io {

struct LasWriterOptions {
  std::optional<std::uint64_t> point_count;  // empty: unknown
  const LasFrame* frame = nullptr;           // not owned; null: chosen from the data
  // The attributes blocks carry: those the point format has go in their
  // fields, the others in extra bytes.
  std::vector<AttributeField> attributes;
  // LAZ: the points as LASzip chunks of 50,000 (io/laz), with their
  // "laszip encoded" record and chunk table.
  bool compressed = false;
};

class LasWriter final : public PointWriter {
 public:
  // Throws InvalidArgument for an unusable frame, LimitExceeded for records
  // that LAS cannot hold, Io when the temporary file cannot be created.
  explicit LasWriter(std::string path, LasWriterOptions options = {});
  ~LasWriter() override;
  LasWriter(const LasWriter&) = delete;
  LasWriter& operator=(const LasWriter&) = delete;

  // Throws InvalidArgument for a non-finite coordinate, LimitExceeded for
  // one outside int32 after quantization or a count the version cannot hold.
  void write(const PointBlock& block) override;
  void commit() override;

  const std::string& path() const override { return file_.target(); }
  std::vector<std::string> notes() const override { return notes_; }
  std::uint64_t points_written() const override { return written_; }
  const LasFrame& frame() const { return header_.frame; }

 private:
  void adopt_frame(const LasFrame& frame);
  void choose_frame(const PointBlock& first);
  void write_preamble();
  void quantize(const PointBlock& block);
  // Rows [begin, end) of `block` into their records in buffer_ (sized
  // already): the bounds of their stored coordinates, or the error of the
  // first of them that cannot be written. Pieces run side by side.
  struct RecordPiece {
    std::array<double, 3> min{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                              std::numeric_limits<double>::infinity()};
    std::array<double, 3> max{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                              -std::numeric_limits<double>::infinity()};
    std::optional<Error> problem;
  };
  RecordPiece format_records(const PointBlock& block, std::size_t begin, std::size_t end);
  // The points of each return number, into by_return_.
  void count_returns(const PointBlock& block);
  void lay_out_fields(const std::vector<AttributeField>& attributes);

  AtomicFile file_;
  DeclaredCount point_count_;
  LasHeader header_;
  bool frame_fixed_ = false;  // false until the scale and offset are chosen
  std::vector<std::size_t> evlrs_;  // kept_records written after the points
  std::vector<std::uint8_t> buffer_;     // one block's records
  std::vector<AttributeField> attributes_;
  std::vector<LasFieldSlot> slots_;      // of each record, standard then extra
  std::vector<int> slot_source_;         // attribute of each slot, or -1
  std::vector<std::string> notes_;
  std::optional<std::size_t> return_field_;
  std::array<std::uint64_t, 15> by_return_{};
  std::unique_ptr<laz::LazRecordWriter> laz_;  // LAZ: where the records go
  std::uint64_t written_ = 0;
};

}  // namespace sspc::io
