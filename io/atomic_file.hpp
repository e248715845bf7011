#pragma once
// An output file that appears under its name only when complete: bytes go
// to "<target>.partial-<pid>" in the same directory, and commit() flushes,
// closes and renames it onto the target. Without a successful commit the
// destructor removes the temporary, so a failed or abandoned write never
// leaves a partial file behind.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <span>
#include <string>

namespace sspc::io {

class AtomicFile {
 public:
  // Throws Io naming the temporary file when it cannot be created.
  explicit AtomicFile(std::string target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Throws Io when the stream refuses the bytes.
  void write(std::span<const std::uint8_t> bytes);
  void write(const char* data, std::size_t size);
  // Replaces bytes already written at `offset` (a header field known only
  // at the end) and goes on appending after them. Throws Io, or Internal
  // when the range is not inside what was written.
  void overwrite(std::uint64_t offset, const char* data, std::size_t size);
  // Flushes, closes, checks the stream state, renames. Throws Io.
  void commit();

  const std::string& target() const { return target_; }
  const std::string& temp_path() const { return temp_path_; }
  std::uint64_t bytes_written() const { return bytes_written_; }
  bool committed() const { return committed_; }

 private:
  [[noreturn]] void fail(const std::string& what) const;

  std::string target_;
  std::string temp_path_;
  std::ofstream out_;
  std::uint64_t bytes_written_ = 0;
  bool committed_ = false;
};

}  // namespace sspc::io
