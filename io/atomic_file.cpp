#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <utility>

#include "error/error.hpp"
#include "io/temporary_paths.hpp"

namespace sspc::io {

namespace {

constexpr std::size_t kBufferBytes = std::size_t{1} << 20;

std::string directory_of(const std::string& target) {
  const std::filesystem::path parent = std::filesystem::path(target).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

int open_unnamed(const std::string& directory) {
#ifdef O_TMPFILE
  return ::open(directory.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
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

}  // namespace

AtomicFile::AtomicFile(std::string target) : target_(std::move(target)) {
  fd_ = open_unnamed(directory_of(target_));
  if (fd_ < 0) {
    // No unnamed files here (an older kernel, a file system without them):
    // a named temporary, which an interrupted run removes.
    const std::string name = target_ + ".partial-" + std::to_string(::getpid());
    temp_path_ = TemporaryPaths::of_process().create([&] {
      fd_ = ::open(name.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
      if (fd_ < 0) fail("cannot create a temporary file beside it", errno);
      return name;
    });
  }
  buffer_.reserve(kBufferBytes);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !temp_path_.empty()) TemporaryPaths::of_process().remove(temp_path_);
}

void AtomicFile::fail(const std::string& what, int error) const {
  std::string message = target_ + ": " + what;
  if (error != 0) message += std::string(": ") + std::strerror(error);
  throw Error(ErrorCode::Io, message);
}

void AtomicFile::write_out(const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd_, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("write failed at byte offset " + std::to_string(flushed_), errno);
    data += n;
    size -= static_cast<std::size_t>(n);
    flushed_ += static_cast<std::uint64_t>(n);
  }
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
  flush_buffer();
  for (std::size_t done = 0; done < size;) {
    const ssize_t n = ::pwrite(fd_, data + done, size - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("rewrite failed at byte offset " + std::to_string(offset + done), errno);
    done += static_cast<std::size_t>(n);
  }
}

void AtomicFile::publish_unnamed() {
  if (link_unnamed(fd_, target_)) return;
  if (errno != EEXIST) fail("cannot give the written file its name", errno);
  // Replacing a file (-f): link under a temporary name, then rename, which
  // replaces the old file in one step.
  const std::string name = target_ + ".partial-" + std::to_string(::getpid());
  if (!link_unnamed(fd_, name)) fail("cannot link the written file as " + name, errno);
  if (std::rename(name.c_str(), target_.c_str()) != 0) {
    const int error = errno;
    ::unlink(name.c_str());
    fail("cannot rename " + name + " onto it", error);
  }
}

void AtomicFile::commit() {
  if (committed_) return;
  flush_buffer();
  // Under the lock of the temporary list: an interrupt cleans up either
  // before the name exists or after it is final, never in between.
  TemporaryPaths::of_process().settle(temp_path_, [&] {
    if (temp_path_.empty()) {
      publish_unnamed();
    } else if (std::rename(temp_path_.c_str(), target_.c_str()) != 0) {
      fail("cannot rename " + temp_path_ + " onto it", errno);
    }
  });
  committed_ = true;
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) fail("close failed", errno);
}

}  // namespace sspc::io
