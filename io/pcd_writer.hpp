#pragma once
// PCD 0.7 writer: DATA binary (little-endian) or ascii, fields x y z and
// optionally normal_x normal_y normal_z, all F 4 or all F 8. An unorganized
// cloud: HEIGHT 1, WIDTH = POINTS. Without a count up front WIDTH and
// POINTS are written as 20 zero-padded digits and overwritten at commit.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/point_writer.hpp"

namespace sspc::io {

struct PcdWriterOptions {
  bool ascii = false;
  bool write_normals = false;
  bool double_precision = false;
  std::optional<std::uint64_t> point_count;  // empty: unknown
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
  DeclaredCount point_count_;
  std::uint64_t width_offset_ = 0;   // where the WIDTH digits start
  std::uint64_t points_offset_ = 0;  // where the POINTS digits start
  std::vector<char> buffer_;
  std::uint64_t written_ = 0;
};

}  // namespace sspc::io
