#pragma once
// XYZ / CSV text writer: one point per line, x y z [nx ny nz] in the
// shortest form that reads back exactly (as float, or as double with
// double_precision), then the attributes, each exactly in its type
// (integers as integers, floats in the shortest form of their float or
// double). Space separated, or for CSV comma separated; a header line names
// the columns ("x,y,z[,nx,ny,nz],intensity,...") for CSV always, for space
// separated files when there are attributes.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/point_encoding.hpp"
#include "io/point_writer.hpp"

namespace sspc::io {

struct XyzWriterOptions {
  bool csv = false;  // commas and a header line
  bool write_normals = false;
  bool double_precision = false;
  std::optional<std::uint64_t> point_count;  // checked when given
  // The fields every block carries (check_unique_names holds for them).
  std::vector<AttributeField> attributes{};
  // Coordinates with this many decimals; -1: the shortest exact form.
  int coordinate_decimals = -1;
};

class XyzWriter final : public PointWriter {
 public:
  explicit XyzWriter(std::string path, XyzWriterOptions options = {});
  ~XyzWriter() override;
  XyzWriter(const XyzWriter&) = delete;
  XyzWriter& operator=(const XyzWriter&) = delete;

  void write(const PointBlock& block) override;
  void commit() override;
  const std::string& path() const override { return file_.target(); }
  std::uint64_t points_written() const override { return written_; }

 private:
  AtomicFile file_;
  XyzWriterOptions options_;
  RecordLayout layout_;
  DeclaredCount point_count_;
  std::vector<char> buffer_;
  std::uint64_t written_ = 0;
};

}  // namespace sspc::io
