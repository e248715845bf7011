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
//
// A target that is a symbolic link is followed: the temporary goes beside
// the file the link names and replaces that file, and the link stays. A
// target that is a stream (stdout, a pipe, a FIFO, a character device such
// as /dev/null; io/output_target.hpp) is never renamed over: the bytes are
// written through to it in order. A writer that goes back to fill in a
// header (WriteOrder::rewrites, overwrite()) cannot do that on a pipe, so
// its bytes go to an unnamed spool file in $TMPDIR (or /tmp) and are copied
// to the stream at commit(): nothing reaches the stream before the output
// is complete. A sequential writer's stream gets its bytes as they come, so
// a failed run may have sent part of them (a reader of the .sspc container
// refuses such a stream: its footer is missing).
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace sspc::io {

struct OutputTarget;  // io/output_target.hpp

// Whether a writer only appends, or also rewrites bytes already written.
enum class WriteOrder { sequential, rewrites };

class AtomicFile {
 public:
  // Throws Io naming the target when no temporary file can be created or
  // the stream cannot be opened; InvalidArgument for a target that cannot
  // take an output (a directory, a block device: io::resolve_output).
  explicit AtomicFile(std::string target, WriteOrder order = WriteOrder::sequential);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Throws Io, with the byte offset and the system's reason, when the file
  // system refuses the bytes (a full disk, a file size limit, a closed pipe).
  void write(std::span<const std::uint8_t> bytes);
  void write(const char* data, std::size_t size);
  // Replaces bytes already written at `offset` (a header field known only
  // at the end) and goes on appending after them. Throws Io, or Internal
  // when the range is not inside what was written or the file was opened
  // WriteOrder::sequential on a stream.
  void overwrite(std::uint64_t offset, const char* data, std::size_t size);
  // Writes out what is buffered, then gives the file its name (or copies
  // the spool to the stream). Throws Io.
  void commit();

  // The name given, for messages.
  const std::string& target() const { return target_; }
  // The temporary's name, or empty while it has none (an unnamed file).
  const std::string& temp_path() const { return temp_path_; }
  std::uint64_t bytes_written() const { return bytes_written_; }
  bool committed() const { return committed_; }
  // Written through to a stream rather than renamed onto a file.
  bool streams() const { return mode_ != Mode::file; }

 private:
  enum class Mode { file, stream, spooled };

  void open_file(const std::string& path);
  void open_stream(const OutputTarget& target, WriteOrder order);
  void open_spool();
  void write_out(const char* data, std::size_t size);  // unbuffered
  void write_all(int fd, const char* data, std::size_t size, std::uint64_t offset);
  void flush_buffer();
  void publish_unnamed();
  void publish();
  void copy_spool();
  [[noreturn]] void fail(const std::string& what, int error) const;

  std::string target_;
  std::string publish_path_;  // file: where the output gets its name (links followed)
  std::string temp_path_;     // empty for an unnamed file
  Mode mode_ = Mode::file;
  int fd_ = -1;               // where write() goes: the temporary, the stream or the spool
  int stream_fd_ = -1;        // spooled: the stream the spool goes to at commit
  std::vector<char> buffer_;
  std::uint64_t flushed_ = 0;        // bytes handed to the file system
  std::uint64_t bytes_written_ = 0;  // flushed_ plus the buffer
  bool committed_ = false;
};

}  // namespace sspc::io
