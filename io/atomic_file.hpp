#pragma once
// An output file that appears under its name only when complete. On Linux
// the bytes go to an unnamed file in the target's directory (O_TMPFILE),
// which commit() links under the target name: a run that dies, even by
// SIGKILL, leaves no name behind at all. Where the file system cannot make
// unnamed files the bytes go to "<target>.partial-<pid>" instead, listed in
// io::TemporaryPaths so that an interrupted run removes it, and commit()
// renames it onto the target. Without a successful commit the destructor
// discards the bytes, so a failed or abandoned write never leaves a partial
// file behind, and an existing target is untouched until commit().
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace sspc::io {

class AtomicFile {
 public:
  // Throws Io naming the target when no temporary file can be created.
  explicit AtomicFile(std::string target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Throws Io, with the byte offset and the system's reason, when the file
  // system refuses the bytes (a full disk, a file size limit).
  void write(std::span<const std::uint8_t> bytes);
  void write(const char* data, std::size_t size);
  // Replaces bytes already written at `offset` (a header field known only
  // at the end) and goes on appending after them. Throws Io, or Internal
  // when the range is not inside what was written.
  void overwrite(std::uint64_t offset, const char* data, std::size_t size);
  // Writes out what is buffered, then gives the file its name. Throws Io.
  void commit();

  const std::string& target() const { return target_; }
  // The temporary's name, or empty while it has none (an unnamed file).
  const std::string& temp_path() const { return temp_path_; }
  std::uint64_t bytes_written() const { return bytes_written_; }
  bool committed() const { return committed_; }

 private:
  void write_out(const char* data, std::size_t size);  // unbuffered
  void flush_buffer();
  void publish_unnamed();
  [[noreturn]] void fail(const std::string& what, int error) const;

  std::string target_;
  std::string temp_path_;  // empty for an unnamed file
  int fd_ = -1;
  std::vector<char> buffer_;
  std::uint64_t flushed_ = 0;        // bytes handed to the file system
  std::uint64_t bytes_written_ = 0;  // flushed_ plus the buffer
  bool committed_ = false;
};

}  // namespace sspc::io
