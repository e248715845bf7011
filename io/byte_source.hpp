#pragma once
// Random-access read-only bytes: a file read with positioned reads (pread),
// or a buffer in memory. Reads at an offset never move a shared file
// position, so one source may serve several threads at once.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace sspc::io {

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // The file name (or a label for memory) used in every error message.
  virtual const std::string& name() const = 0;
  virtual std::uint64_t size() const = 0;
  // Fills `out` from `offset`; returns the bytes copied, fewer than
  // out.size() only when the source ends first. Throws Io on a failed read.
  virtual std::size_t read_at(std::uint64_t offset,
                              std::span<std::uint8_t> out) const = 0;
};

// Throws Io naming `path` when the file cannot be opened or is not a
// regular file.
std::shared_ptr<const ByteSource> open_file_source(const std::string& path);

std::shared_ptr<const ByteSource> memory_source(std::vector<std::uint8_t> bytes,
                                                std::string name);

// The first `size` bytes of `whole` (all of it when shorter), under its
// name: a reader of a share of a text file sees the file end where the
// share's lines end.
std::shared_ptr<const ByteSource> source_prefix(std::shared_ptr<const ByteSource> whole, std::uint64_t size);

// Reads exactly out.size() bytes at `offset` or throws Truncated, saying
// what was being read (`what`) and where.
void read_exact_at(const ByteSource& source, std::uint64_t offset,
                   std::span<std::uint8_t> out, const char* what);

}  // namespace sspc::io
