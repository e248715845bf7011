#pragma once
// What every reader of a format with a known point count shares: read()
// bounds each block by the points left, sizes the block, and once decoding
// has failed every later read fails alike (the position inside the file is
// lost). A format supplies decode() and, when it has any, its metadata.
// A text format may read to the end of its lines instead, its count not
// known (a share of its bytes, read_text_bytes; XYZ opened without its
// count): decode() then returns fewer points than asked at that end.
#include <cstddef>
#include <cstdint>
#include <optional>

#include "error/error.hpp"
#include "io/point_reader.hpp"
#include "io/source_metadata.hpp"

namespace sspc::io {

class CountedPointReader : public PointReader {
 public:
  std::uint64_t point_count() const final { return count_; }
  bool has_normals() const final { return normals_; }
  const std::vector<AttributeField>& attribute_fields() const final { return attributes_; }
  std::size_t read(PointBlock& block, std::size_t max_points) final;
  const SourceMetadata& metadata() const final { return metadata_; }
  void start_at(std::uint64_t record) final;
  void read_text_bytes(std::uint64_t first, std::uint64_t last) final;

 protected:
  explicit CountedPointReader(PointFormat format) { metadata_.format = format; }
  // Called once by the format's constructor, after it checked `count`
  // against the bytes of the file.
  void set_points(std::uint64_t count, bool normals) {
    count_ = count;
    normals_ = normals;
  }
  // Instead of set_points, for a text format opened without its count:
  // reads go on to the end of its lines.
  void set_unknown_points(bool normals) {
    count_ = 0;
    normals_ = normals;
    count_known_ = false;
    to_end_of_lines_ = true;
  }
  // Before the first read: the attributes every block will carry. Throws
  // Corrupted when two share a name.
  void set_attributes(std::vector<AttributeField> fields);
  // Decodes the next n >= 1 points into xyz (3n), when the file has
  // normals normals (3n), and the attribute values of rows [0, n) of
  // `attributes` (sized to n, with the fields set); `first` is the index
  // of the first, for messages. Returns n, or fewer at the end of the
  // lines of a read that goes to their end (and only then). Throws
  // Truncated or Corrupted (an attribute value that cannot be stored too).
  virtual std::size_t decode(std::uint64_t first, std::size_t n, double* xyz,
                             float* normals, AttributeTable& attributes) = 0;

  // Moves the format's position to record `record`, which start_at has
  // checked against start_step(); only formats with a start step have one.
  virtual void move_to(std::uint64_t record);
  // Makes the format read only the lines that start in bytes [first, last)
  // of its data, which read_text_bytes has checked against text_bytes();
  // only text formats have lines.
  virtual void keep_lines(std::uint64_t first, std::uint64_t last);

  SourceMetadata metadata_;

 private:
  std::uint64_t count_ = 0;
  std::uint64_t done_ = 0;
  bool count_known_ = true;
  bool to_end_of_lines_ = false;  // reads end where the lines do, not at count_
  bool normals_ = false;
  std::vector<AttributeField> attributes_;
  std::optional<Error> failure_;
};

}  // namespace sspc::io
