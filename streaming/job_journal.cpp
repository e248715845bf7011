#include "streaming/job_journal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/checksum.hpp"

namespace sspc::streaming {

namespace {

constexpr std::array<std::uint8_t, 8> kJournalMagic{'S', 'S', 'P', 'C', 'J', 'R', 'N', 'L'};
constexpr std::uint32_t kJournalVersion = 1;
constexpr std::size_t kPartHeaderSize = 32;
constexpr std::size_t kRecordHeaderSize = 32;
constexpr std::size_t kHashedHeaderBytes = 24;  // of either header, before its own checksum

[[noreturn]] void fail(const std::string& path, const std::string& what, int error) {
  throw Error(ErrorCode::Io, path + ": " + what + ": " + std::strerror(error));
}

// Reads exactly bytes.size() bytes at `offset`; false at the end of the file.
bool read_at(int fd, std::span<std::uint8_t> bytes, std::uint64_t offset, const std::string& path) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::pread(fd, bytes.data() + done, bytes.size() - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(path, "cannot read the journal", errno);
    if (n == 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

void write_all(int fd, std::span<const std::uint8_t> bytes, const std::string& path) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(path, "cannot write the journal", errno);
    done += static_cast<std::size_t>(n);
  }
}

std::uint64_t hash_of_head(std::span<const std::uint8_t> header) {
  return io::xxh64(header.first(kHashedHeaderBytes));
}

std::array<std::uint8_t, kPartHeaderSize> part_header(std::uint64_t key) {
  std::array<std::uint8_t, kPartHeaderSize> h{};
  std::copy(kJournalMagic.begin(), kJournalMagic.end(), h.begin());
  io::store_le<std::uint32_t>(h.data() + 8, kJournalVersion);
  io::store_le<std::uint64_t>(h.data() + 16, key);
  io::store_le<std::uint64_t>(h.data() + kHashedHeaderBytes, hash_of_head(h));
  return h;
}

}  // namespace

std::string JobJournal::part_path(const std::string& output, int part) {
  return part == 0 ? output + ".journal" : output + ".journal-" + std::to_string(part);
}

std::vector<std::string> JobJournal::parts(const std::string& output) {
  const std::filesystem::path out(output);
  const std::filesystem::path dir = out.parent_path().empty() ? std::filesystem::path(".") : out.parent_path();
  const std::string plain = out.filename().string() + ".journal";
  std::vector<std::string> found;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const bool numbered = name.size() > plain.size() + 1 && name.compare(0, plain.size() + 1, plain + "-") == 0 &&
                          std::all_of(name.begin() + static_cast<std::ptrdiff_t>(plain.size() + 1), name.end(),
                                      [](char c) { return c >= '0' && c <= '9'; });
    if (name == plain || numbered) found.push_back((out.parent_path() / name).string());
  }
  std::sort(found.begin(), found.end());
  return found;
}

void JobJournal::remove_all(const std::string& output) noexcept {
  try {
    for (const std::string& p : parts(output)) ::unlink(p.c_str());
  } catch (...) {
    // A journal left beside a complete output only costs its space.
  }
}

JobJournal::JobJournal(std::string output, std::uint64_t key, int part)
    : output_(std::move(output)), key_(key), path_(part_path(output_, part)) {
  try {
    for (const std::string& p : parts(output_)) {
      if (p == path_) continue;
      const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
      if (fd < 0) fail(p, "cannot open the journal", errno);
      files_.push_back(fd);
      file_paths_.push_back(p);
      scan(files_.size() - 1, p);
    }
    own_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (own_ < 0) fail(path_, "cannot open the journal", errno);
    files_.push_back(own_);
    file_paths_.push_back(path_);
    const std::uint64_t end = scan(files_.size() - 1, path_);
    if (end == 0) {
      start_over(own_);
    } else {
      // What a kill cut short goes; new records follow the last whole one.
      if (::ftruncate(own_, static_cast<off_t>(end)) != 0) fail(path_, "cannot cut the journal", errno);
      if (::lseek(own_, static_cast<off_t>(end), SEEK_SET) < 0) fail(path_, "cannot seek in the journal", errno);
    }
  } catch (...) {
    for (int fd : files_) ::close(fd);
    throw;
  }
}

JobJournal::~JobJournal() {
  for (int fd : files_) ::close(fd);
}

void JobJournal::start_over(int fd) {
  if (::ftruncate(fd, 0) != 0) fail(path_, "cannot empty the journal", errno);
  if (::lseek(fd, 0, SEEK_SET) < 0) fail(path_, "cannot seek in the journal", errno);
  write_all(fd, part_header(key_), path_);
  if (::fdatasync(fd) != 0) fail(path_, "cannot flush the journal", errno);
}

std::uint64_t JobJournal::scan(std::size_t file, const std::string& path) {
  const int fd = files_[file];
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail(path, "cannot stat the journal", errno);
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size == 0) return 0;
  std::array<std::uint8_t, kPartHeaderSize> head{};
  if (!read_at(fd, head, 0, path) || head != part_header(key_)) {
    notes_.push_back(path + ": the journal of another job (its inputs, options or sspc build differ): not used");
    return 0;
  }
  std::uint64_t at = kPartHeaderSize;
  std::array<std::uint8_t, kRecordHeaderSize> rh{};
  while (at < size) {
    const bool whole = read_at(fd, rh, at, path);
    const std::uint64_t body = whole ? io::load_le<std::uint64_t>(rh.data() + 8) : 0;
    if (!whole || io::load_le<std::uint64_t>(rh.data() + kHashedHeaderBytes) != hash_of_head(rh) ||
        body > size - at - kRecordHeaderSize) {
      notes_.push_back(path + ": record at byte " + std::to_string(at) +
                       " cut short or damaged: it and what follows are coded again");
      break;
    }
    const auto tile = static_cast<std::size_t>(io::load_le<std::uint64_t>(rh.data()));
    found_.emplace(tile, Location{file, at + kRecordHeaderSize, body, io::load_le<std::uint64_t>(rh.data() + 16)});
    at += kRecordHeaderSize + body;
  }
  return at;
}

std::optional<std::vector<std::uint8_t>> JobJournal::read(std::size_t tile) const {
  const auto it = found_.find(tile);
  if (it == found_.end()) return std::nullopt;
  const Location& l = it->second;
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(l.size));
  try {
    if (!read_at(files_[l.file], bytes, l.offset, file_paths_[l.file])) return std::nullopt;
  } catch (const Error&) {
    return std::nullopt;
  }
  if (io::xxh64(bytes) != l.checksum) return std::nullopt;
  return bytes;
}

void JobJournal::record(std::size_t tile, std::span<const std::uint8_t> bytes) {
  std::array<std::uint8_t, kRecordHeaderSize> rh{};
  io::store_le<std::uint64_t>(rh.data(), tile);
  io::store_le<std::uint64_t>(rh.data() + 8, bytes.size());
  io::store_le<std::uint64_t>(rh.data() + 16, io::xxh64(bytes));
  io::store_le<std::uint64_t>(rh.data() + kHashedHeaderBytes, hash_of_head(rh));
  const std::lock_guard<std::mutex> lock(append_);
  write_all(own_, rh, path_);
  write_all(own_, bytes, path_);
  if (::fdatasync(own_) != 0) fail(path_, "cannot flush the journal", errno);
}

}  // namespace sspc::streaming
