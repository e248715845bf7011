#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <utility>

#include "error/error.hpp"
#include "io/output_target.hpp"
#include "io/temporary_paths.hpp"

namespace sspc::io {

namespace {

constexpr std::size_t kBufferBytes = std::size_t{1} << 20;

std::string directory_of(const std::string& target) {
  const std::filesystem::path parent = std::filesystem::path(target).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

// Where a stream's spool goes: the stream has no directory of its own.
std::string spool_directory() {
  const char* dir = std::getenv("TMPDIR");
  return dir && *dir ? std::string(dir) : std::string("/tmp");
}

int open_unnamed(const std::string& directory) {
#ifdef O_TMPFILE
  return ::open(directory.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0666);
#else
  (void)directory;
  errno = EOPNOTSUPP;
  return -1;
#endif
}

// Gives the unnamed file open as `fd` the name `path`; fails with EEXIST
// when `path` exists.
bool link_unnamed(int fd, const std::string& path) {
  const std::string self = "/proc/self/fd/" + std::to_string(fd);
  if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, path.c_str(), AT_SYMLINK_FOLLOW) == 0) return true;
#ifdef AT_EMPTY_PATH
  // Without /proc mounted (this form needs CAP_DAC_READ_SEARCH).
  if (errno == ENOENT && ::linkat(fd, "", AT_FDCWD, path.c_str(), AT_EMPTY_PATH) == 0) return true;
#endif
  return false;
}

void close_quietly(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

}  // namespace

AtomicFile::AtomicFile(std::string target, WriteOrder order) : target_(std::move(target)) {
  const OutputTarget resolved = resolve_output(target_);
  if (resolved.kind == OutputKind::file) {
    open_file(resolved.path);
  } else {
    open_stream(resolved, order);
  }
  buffer_.reserve(kBufferBytes);
}

AtomicFile::~AtomicFile() {
  close_quietly(fd_);
  close_quietly(stream_fd_);
  // A spool is never published; a file's temporary is, by commit.
  if ((!committed_ || mode_ == Mode::spooled) && !temp_path_.empty())
    TemporaryPaths::of_process().remove(temp_path_);
}

void AtomicFile::open_file(const std::string& path) {
  publish_path_ = path;
  fd_ = open_unnamed(directory_of(path));
  if (fd_ >= 0) return;
  // No unnamed files here (an older kernel, a file system without them):
  // a named temporary, which an interrupted run removes.
  const std::string name = path + ".partial-" + std::to_string(::getpid());
  temp_path_ = TemporaryPaths::of_process().create([&] {
    fd_ = ::open(name.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd_ < 0) fail("cannot create a temporary file beside it", errno);
    return name;
  });
}

void AtomicFile::open_stream(const OutputTarget& target, WriteOrder order) {
  // A FIFO's open waits for its reader, as any writer's does.
  const int fd = target.descriptor >= 0 ? ::fcntl(target.descriptor, F_DUPFD_CLOEXEC, 3)
                                        : ::open(target.path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) fail(target.descriptor >= 0 ? "cannot write to it (descriptor not open)" : "cannot open it for writing", errno);
  if (order == WriteOrder::sequential) {
    mode_ = Mode::stream;
    fd_ = fd;
    return;
  }
  mode_ = Mode::spooled;
  stream_fd_ = fd;
  open_spool();
}

void AtomicFile::open_spool() {
  const std::string dir = spool_directory();
  fd_ = open_unnamed(dir);
  if (fd_ >= 0) return;
  std::string pattern = (std::filesystem::path(dir) / ("sspc-spool-" + std::to_string(::getpid()) + "-XXXXXX")).string();
  temp_path_ = TemporaryPaths::of_process().create([&] {
    fd_ = ::mkostemp(pattern.data(), O_CLOEXEC);
    if (fd_ < 0) fail("cannot create a spool file in " + dir, errno);
    return pattern;
  });
}

void AtomicFile::fail(const std::string& what, int error) const {
  std::string message = output_label(target_) + ": " + what;
  if (error != 0) message += std::string(": ") + std::strerror(error);
  throw Error(ErrorCode::Io, message);
}

void AtomicFile::write_all(int fd, const char* data, std::size_t size, std::uint64_t offset) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("write failed at byte offset " + std::to_string(offset), errno);
    data += n;
    size -= static_cast<std::size_t>(n);
    offset += static_cast<std::uint64_t>(n);
  }
}

void AtomicFile::write_out(const char* data, std::size_t size) {
  write_all(fd_, data, size, flushed_);
  flushed_ += size;
}

void AtomicFile::flush_buffer() {
  write_out(buffer_.data(), buffer_.size());
  buffer_.clear();
}

void AtomicFile::write(const char* data, std::size_t size) {
  if (committed_) throw Error(ErrorCode::Internal, target_ + ": write after commit");
  if (buffer_.size() + size > kBufferBytes) flush_buffer();
  if (size >= kBufferBytes) {
    write_out(data, size);
  } else {
    buffer_.insert(buffer_.end(), data, data + size);
  }
  bytes_written_ += size;
}

void AtomicFile::write(std::span<const std::uint8_t> bytes) {
  write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

void AtomicFile::overwrite(std::uint64_t offset, const char* data, std::size_t size) {
  if (committed_ || offset > bytes_written_ || size > bytes_written_ - offset) {
    throw Error(ErrorCode::Internal,
                target_ + ": overwrite of " + std::to_string(size) + " bytes at byte offset " +
                    std::to_string(offset) + " outside the " + std::to_string(bytes_written_) +
                    " bytes written");
  }
  if (mode_ == Mode::stream)
    throw Error(ErrorCode::Internal, target_ + ": a header rewritten on a stream opened for sequential writing");
  flush_buffer();
  for (std::size_t done = 0; done < size;) {
    const ssize_t n = ::pwrite(fd_, data + done, size - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("rewrite failed at byte offset " + std::to_string(offset + done), errno);
    done += static_cast<std::size_t>(n);
  }
}

void AtomicFile::publish_unnamed() {
  if (link_unnamed(fd_, publish_path_)) return;
  if (errno != EEXIST) fail("cannot give the written file its name", errno);
  // Replacing a file (-f): link under a temporary name, then rename, which
  // replaces the old file in one step.
  const std::string name = publish_path_ + ".partial-" + std::to_string(::getpid());
  if (!link_unnamed(fd_, name)) fail("cannot link the written file as " + name, errno);
  if (std::rename(name.c_str(), publish_path_.c_str()) != 0) {
    const int error = errno;
    ::unlink(name.c_str());
    fail("cannot rename " + name + " onto it", error);
  }
}

void AtomicFile::publish() {
  // Under the lock of the temporary list: an interrupt cleans up either
  // before the name exists or after it is final, never in between.
  TemporaryPaths::of_process().settle(temp_path_, [&] {
    if (temp_path_.empty()) {
      publish_unnamed();
    } else if (std::rename(temp_path_.c_str(), publish_path_.c_str()) != 0) {
      fail("cannot rename " + temp_path_ + " onto it", errno);
    }
  });
}

// The spool, from its first byte, to the stream, through the buffer.
void AtomicFile::copy_spool() {
  buffer_.resize(kBufferBytes);
  std::uint64_t sent = 0;
  while (sent < flushed_) {
    const ssize_t n = ::pread(fd_, buffer_.data(), buffer_.size(), static_cast<off_t>(sent));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("cannot read back the spool file at byte offset " + std::to_string(sent), n < 0 ? errno : 0);
    write_all(stream_fd_, buffer_.data(), static_cast<std::size_t>(n), sent);
    sent += static_cast<std::uint64_t>(n);
  }
  buffer_.clear();
}

void AtomicFile::commit() {
  if (committed_) return;
  flush_buffer();
  if (mode_ == Mode::file) publish();
  if (mode_ == Mode::spooled) copy_spool();
  committed_ = true;
  // The stream's close is the one that can report a late write error.
  const int fd = std::exchange(mode_ == Mode::spooled ? stream_fd_ : fd_, -1);
  if (::close(fd) != 0 && errno != EINTR) fail("close failed", errno);
}

}  // namespace sspc::io
