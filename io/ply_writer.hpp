#pragma once
// PLY writer. The point count goes into the header, so it is given up
// front; the file is written under a temporary name beside the target and
// renamed onto it only by commit(), so a failure never leaves a partial file.
// Ascii values are printed in the shortest form that reads back to the same
// float or double.
#include <cstdint>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/point_block.hpp"

namespace sspc::io {

enum class PlyEncoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyWriterOptions {
  PlyEncoding encoding = PlyEncoding::BinaryLittleEndian;
  bool write_normals = false;     // blocks must then carry normals
  bool double_precision = false;  // property double instead of float
};

class PlyWriter {
 public:
  // Creates the temporary file and writes the header. Throws Io.
  PlyWriter(std::string path, std::uint64_t point_count,
            PlyWriterOptions options = {});
  ~PlyWriter();  // removes the temporary file unless commit() succeeded
  PlyWriter(const PlyWriter&) = delete;
  PlyWriter& operator=(const PlyWriter&) = delete;

  // Throws InvalidArgument when the block lacks the normals the options ask
  // for or would exceed point_count; Io when the bytes cannot be written.
  void write(const PointBlock& block);
  // Checks that exactly point_count points were written (InvalidArgument),
  // flushes, renames (Io).
  void commit();

  const std::string& path() const { return file_.target(); }
  std::uint64_t points_written() const { return written_; }

 private:
  void write_header();
  void encode_ascii(const PointBlock& block);
  template <bool kBig>
  void encode_binary(const PointBlock& block);

  AtomicFile file_;
  std::uint64_t point_count_;
  std::uint64_t written_ = 0;
  PlyWriterOptions options_;
  std::vector<char> buffer_;  // one block's encoded bytes
};

}  // namespace sspc::io
