#include "io/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "error/error.hpp"

namespace sspc::io {

AtomicFile::AtomicFile(std::string target)
    : target_(std::move(target)),
      temp_path_(target_ + ".partial-" + std::to_string(::getpid())) {
  errno = 0;
  out_.open(temp_path_, std::ios::binary | std::ios::trunc);
  if (!out_) fail("cannot create temporary file " + temp_path_);
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::error_code ignored;
  std::filesystem::remove(temp_path_, ignored);
}

void AtomicFile::fail(const std::string& what) const {
  std::string message = target_ + ": " + what;
  if (errno != 0) message += std::string(": ") + std::strerror(errno);
  throw Error(ErrorCode::Io, message);
}

void AtomicFile::write(const char* data, std::size_t size) {
  if (committed_) {
    throw Error(ErrorCode::Internal, target_ + ": write after commit");
  }
  errno = 0;
  out_.write(data, static_cast<std::streamsize>(size));
  if (!out_) fail("write failed at byte offset " + std::to_string(bytes_written_));
  bytes_written_ += size;
}

void AtomicFile::overwrite(std::uint64_t offset, const char* data,
                           std::size_t size) {
  if (committed_ || offset > bytes_written_ || size > bytes_written_ - offset) {
    throw Error(ErrorCode::Internal,
                target_ + ": overwrite of " + std::to_string(size) +
                    " bytes at byte offset " + std::to_string(offset) +
                    " outside the " + std::to_string(bytes_written_) +
                    " bytes written");
  }
  errno = 0;
  out_.seekp(static_cast<std::streamoff>(offset));
  out_.write(data, static_cast<std::streamsize>(size));
  out_.seekp(0, std::ios::end);
  if (!out_) fail("rewrite failed at byte offset " + std::to_string(offset));
}

void AtomicFile::write(std::span<const std::uint8_t> bytes) {
  write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

void AtomicFile::commit() {
  if (committed_) return;
  errno = 0;
  out_.flush();
  if (!out_) fail("flush of " + temp_path_ + " failed");
  out_.close();
  if (!out_) fail("close of " + temp_path_ + " failed");
  std::error_code ec;
  std::filesystem::rename(temp_path_, target_, ec);
  if (ec) {
    errno = 0;
    fail("cannot rename " + temp_path_ + " onto it: " + ec.message());
  }
  committed_ = true;
}

}  // namespace sspc::io
