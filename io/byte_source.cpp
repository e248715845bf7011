#include "io/byte_source.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "error/error.hpp"

namespace sspc::io {
namespace {

class FileByteSource final : public ByteSource {
 public:
  FileByteSource(std::string path, int fd, std::uint64_t size)
      : path_(std::move(path)), fd_(fd), size_(size) {}
  ~FileByteSource() override { ::close(fd_); }
  FileByteSource(const FileByteSource&) = delete;
  FileByteSource& operator=(const FileByteSource&) = delete;

  const std::string& name() const override { return path_; }
  std::uint64_t size() const override { return size_; }

  std::size_t read_at(std::uint64_t offset,
                      std::span<std::uint8_t> out) const override {
    std::size_t done = 0;
    while (done < out.size()) {
      const ssize_t got =
          ::pread(fd_, out.data() + done, out.size() - done,
                  static_cast<off_t>(offset + done));
      if (got < 0) {
        if (errno == EINTR) continue;
        throw Error(ErrorCode::Io, path_ + ": read failed at byte offset " +
                                       std::to_string(offset + done) + ": " +
                                       std::strerror(errno));
      }
      if (got == 0) break;
      done += static_cast<std::size_t>(got);
    }
    return done;
  }

 private:
  std::string path_;
  int fd_;
  std::uint64_t size_;
};

class MemoryByteSource final : public ByteSource {
 public:
  MemoryByteSource(std::vector<std::uint8_t> bytes, std::string name)
      : bytes_(std::move(bytes)), name_(std::move(name)) {}

  const std::string& name() const override { return name_; }
  std::uint64_t size() const override { return bytes_.size(); }

  std::size_t read_at(std::uint64_t offset,
                      std::span<std::uint8_t> out) const override {
    if (offset >= bytes_.size() || out.empty()) return 0;
    const std::size_t n = static_cast<std::size_t>(
        std::min<std::uint64_t>(out.size(), bytes_.size() - offset));
    std::memcpy(out.data(), bytes_.data() + offset, n);
    return n;
  }

 private:
  std::vector<std::uint8_t> bytes_;
  std::string name_;
};

// The first bytes of another source.
class PrefixByteSource final : public ByteSource {
 public:
  PrefixByteSource(std::shared_ptr<const ByteSource> whole, std::uint64_t size)
      : whole_(std::move(whole)), size_(std::min(size, whole_->size())) {}

  const std::string& name() const override { return whole_->name(); }
  std::uint64_t size() const override { return size_; }

  std::size_t read_at(std::uint64_t offset, std::span<std::uint8_t> out) const override {
    if (offset >= size_) return 0;
    const std::uint64_t left = size_ - offset;
    return whole_->read_at(offset, out.first(static_cast<std::size_t>(std::min<std::uint64_t>(out.size(), left))));
  }

 private:
  std::shared_ptr<const ByteSource> whole_;
  std::uint64_t size_;
};

}  // namespace

std::shared_ptr<const ByteSource> open_file_source(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw Error(ErrorCode::Io,
                path + ": cannot open for reading: " + std::strerror(errno));
  }
  struct stat info {};
  if (::fstat(fd, &info) != 0) {
    const int err = errno;
    ::close(fd);
    throw Error(ErrorCode::Io, path + ": cannot stat: " + std::strerror(err));
  }
  if (!S_ISREG(info.st_mode)) {
    ::close(fd);
    throw Error(ErrorCode::Io, path + ": not a regular file");
  }
  return std::make_shared<FileByteSource>(
      path, fd, static_cast<std::uint64_t>(info.st_size));
}

std::shared_ptr<const ByteSource> memory_source(std::vector<std::uint8_t> bytes,
                                                std::string name) {
  return std::make_shared<MemoryByteSource>(std::move(bytes), std::move(name));
}

std::shared_ptr<const ByteSource> source_prefix(std::shared_ptr<const ByteSource> whole, std::uint64_t size) {
  return std::make_shared<PrefixByteSource>(std::move(whole), size);
}

void read_exact_at(const ByteSource& source, std::uint64_t offset,
                   std::span<std::uint8_t> out, const char* what) {
  const std::size_t got = source.read_at(offset, out);
  if (got != out.size()) {
    throw Error(ErrorCode::Truncated,
                source.name() + ": byte offset " + std::to_string(offset) +
                    ": " + what + " needs " + std::to_string(out.size()) +
                    " bytes, only " + std::to_string(got) + " present");
  }
}

}  // namespace sspc::io
