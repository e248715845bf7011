#pragma once
// PLY writer. The point count goes into the header: either it is given up
// front, or the header holds a field of kCountFieldDigits characters that
// commit() overwrites with the count written and trailing spaces, which
// every PLY reader we know of skips (ours, sscanf "%ld", istream >>,
// Python's split()). The
// file is written under a temporary name beside the target and renamed onto
// it only by commit(), so a failure never leaves a partial file.
// Ascii values are printed in the shortest form that reads back to the same
// float or double. Attributes follow x y z [nx ny nz], one property each
// under its canonical name and in its own type (uchar char ushort short
// uint int float double); PLY has no 64-bit integers, so those are written
// as double (exact up to 2^53).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/point_block.hpp"
#include "io/point_encoding.hpp"
#include "io/point_writer.hpp"

namespace sspc::io {

enum class PlyEncoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

inline constexpr std::size_t kPlyCountDigits = kCountFieldDigits;

struct PlyWriterOptions {
  PlyEncoding encoding = PlyEncoding::BinaryLittleEndian;
  bool write_normals = false;     // blocks must then carry normals
  bool double_precision = false;  // property double instead of float
  // The fields every block carries (check_unique_names holds for them).
  std::vector<AttributeField> attributes{};
};

class PlyWriter final : public PointWriter {
 public:
  // Creates the temporary file and writes the header. Throws Io, and
  // InvalidArgument for attribute names check_header_names refuses. Without a
  // point_count (std::nullopt) any number of points may be written.
  PlyWriter(std::string path, std::optional<std::uint64_t> point_count,
            PlyWriterOptions options = {});
  ~PlyWriter() override;  // removes the temporary file unless commit() succeeded
  PlyWriter(const PlyWriter&) = delete;
  PlyWriter& operator=(const PlyWriter&) = delete;

  // Throws InvalidArgument when the block lacks the normals or attributes
  // the options ask for or would exceed point_count; Io when the bytes cannot be written.
  void write(const PointBlock& block) override;
  // With a declared count, checks that exactly that many points were
  // written (InvalidArgument); without one, writes the count into the
  // header. Then flushes and renames (Io).
  void commit() override;

  const std::string& path() const override { return file_.target(); }
  std::uint64_t points_written() const override { return written_; }

 private:
  void write_header();

  AtomicFile file_;
  DeclaredCount point_count_;
  std::uint64_t count_field_offset_ = 0;  // where the count digits start
  std::uint64_t written_ = 0;
  PlyWriterOptions options_;
  RecordLayout layout_;
  std::vector<char> buffer_;  // one block's encoded bytes
};

}  // namespace sspc::io
