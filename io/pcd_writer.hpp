#pragma once
// PCD 0.7 writer: DATA binary (little-endian) or ascii, fields x y z and
// optionally normal_x normal_y normal_z, all F 4 or all F 8, then one field
// per attribute under its canonical name in its own type (I/U 1 2 4 8, F 4
// 8). red, green and blue, when all three are uint8, are packed into one
// field as PCL does: rgb (F 4, the bits 0xFFRRGGBB) or, with a uint8 alpha,
// rgba (U 4, 0xAARRGGBB), at red's place; ascii writes the packed value
// as an unsigned integer, as PCL does. An unorganized cloud: HEIGHT 1,
// WIDTH = POINTS. Without a count up front WIDTH and POINTS are written as
// a 20-character field and overwritten at commit (the count, then spaces).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/point_encoding.hpp"
#include "io/point_writer.hpp"

namespace sspc::io {

struct PcdWriterOptions {
  bool ascii = false;
  bool write_normals = false;
  bool double_precision = false;
  std::optional<std::uint64_t> point_count;  // empty: unknown
  // The fields every block carries (check_unique_names holds for them).
  std::vector<AttributeField> attributes{};
};

class PcdWriter final : public PointWriter {
 public:
  explicit PcdWriter(std::string path, PcdWriterOptions options = {});
  ~PcdWriter() override;
  PcdWriter(const PcdWriter&) = delete;
  PcdWriter& operator=(const PcdWriter&) = delete;

  void write(const PointBlock& block) override;
  void commit() override;
  const std::string& path() const override { return file_.target(); }
  std::uint64_t points_written() const override { return written_; }

 private:
  void write_header();

  AtomicFile file_;
  PcdWriterOptions options_;
  RecordLayout layout_;
  DeclaredCount point_count_;
  std::uint64_t width_offset_ = 0;   // where the WIDTH digits start
  std::uint64_t points_offset_ = 0;  // where the POINTS digits start
  std::vector<char> buffer_;
  std::uint64_t written_ = 0;
};

}  // namespace sspc::io
