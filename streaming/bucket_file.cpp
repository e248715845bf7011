#include "streaming/bucket_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <utility>

#include "error/error.hpp"
#include "io/byte_order.hpp"

namespace sspc::streaming {

namespace {

constexpr std::size_t kReadChunkRecords = 1 << 14;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FileHandle = std::unique_ptr<std::FILE, FileCloser>;

[[noreturn]] void fail_io(const std::string& path, const std::string& what) {
  throw Error(ErrorCode::Io, path + ": " + what + ": " + std::strerror(errno));
}

void encode(std::uint8_t* p, const double* xyz, const float* normal, std::uint8_t flag,
            bool normals) {
  for (int a = 0; a < 3; ++a) io::store_le<double>(p + 8 * a, xyz[a]);
  p[24] = flag;
  if (normals)
    for (int a = 0; a < 3; ++a) io::store_le<float>(p + 25 + 4 * a, normal[a]);
}

// Decodes `count` records; `first` is the index of the first one in the file.
void decode(const std::uint8_t* p, std::size_t count, std::uint64_t first, bool normals,
            const std::string& path, io::PointBlock& out, std::vector<std::uint8_t>& flags) {
  const std::size_t size = bucket_record_size(normals);
  for (std::size_t i = 0; i < count; ++i, p += size) {
    for (int a = 0; a < 3; ++a) out.xyz.push_back(io::load_le<double>(p + 8 * a));
    if (p[24] != kOwnPoint && p[24] != kHaloPoint)
      throw Error(ErrorCode::Corrupted, path + ": record " + std::to_string(first + i) +
                                            " (byte offset " + std::to_string((first + i) * size + 24) +
                                            "): flag " + std::to_string(p[24]) + " is neither own nor halo");
    flags.push_back(p[24]);
    if (normals)
      for (int a = 0; a < 3; ++a) out.normals.push_back(io::load_le<float>(p + 25 + 4 * a));
  }
}

}  // namespace

std::string bucket_path(const std::string& directory, std::size_t tile) {
  return (std::filesystem::path(directory) / ("tile-" + std::to_string(tile) + ".bin")).string();
}

BucketWriterSet::BucketWriterSet(std::string directory, std::size_t tiles, bool normals,
                                 std::size_t buffer_budget)
    : directory_(std::move(directory)),
      normals_(normals),
      record_size_(bucket_record_size(normals)),
      buffers_(tiles),
      files_(tiles, nullptr) {
  const std::size_t share = tiles > 0 ? buffer_budget / tiles : buffer_budget;
  const std::size_t records = std::max<std::size_t>(1, std::min(share, kMaxTileBuffer) / record_size_);
  capacity_ = records * record_size_;
  open_ring_.reserve(kMaxOpenFiles);
}

BucketWriterSet::~BucketWriterSet() {
  for (std::size_t tile : open_ring_)
    if (files_[tile] != nullptr) std::fclose(files_[tile]);
}

void BucketWriterSet::append(std::size_t tile, const double* xyz, const float* normal,
                             std::uint8_t flag) {
  std::vector<std::uint8_t>& buffer = buffers_[tile];
  // Buffers are sized on first use, so tiles that never receive a point
  // cost nothing.
  if (buffer.capacity() < capacity_) buffer.reserve(capacity_);
  const std::size_t at = buffer.size();
  buffer.resize(at + record_size_);
  encode(buffer.data() + at, xyz, normal, flag, normals_);
  if (buffer.size() + record_size_ > capacity_) flush(tile);
}

std::FILE* BucketWriterSet::handle(std::size_t tile) {
  if (files_[tile] != nullptr) return files_[tile];
  if (open_ring_.size() == kMaxOpenFiles) {
    close(open_ring_[ring_next_]);
  } else {
    open_ring_.push_back(tile);
    ring_next_ = open_ring_.size() - 1;
  }
  const std::string path = bucket_path(directory_, tile);
  std::FILE* f = std::fopen(path.c_str(), "ab");
  if (f == nullptr) fail_io(path, "cannot open bucket file for appending");
  files_[tile] = f;
  open_ring_[ring_next_] = tile;
  ring_next_ = (ring_next_ + 1) % kMaxOpenFiles;
  return f;
}

void BucketWriterSet::close(std::size_t tile) {
  std::FILE* f = std::exchange(files_[tile], nullptr);
  if (f != nullptr && std::fclose(f) != 0) fail_io(bucket_path(directory_, tile), "cannot close bucket file");
}

void BucketWriterSet::flush(std::size_t tile) {
  std::vector<std::uint8_t>& buffer = buffers_[tile];
  if (buffer.empty()) return;
  std::FILE* f = handle(tile);
  if (std::fwrite(buffer.data(), 1, buffer.size(), f) != buffer.size())
    fail_io(bucket_path(directory_, tile), "cannot write bucket file");
  buffer.clear();
}

void BucketWriterSet::finish() {
  for (std::size_t tile = 0; tile < buffers_.size(); ++tile) {
    flush(tile);
    std::vector<std::uint8_t>().swap(buffers_[tile]);
  }
  for (std::size_t tile : open_ring_) close(tile);
  open_ring_.clear();
}

void read_bucket(const std::string& path, bool normals, std::uint64_t records,
                 io::PointBlock& out, std::vector<std::uint8_t>& flags) {
  out.clear();
  flags.clear();
  const std::size_t size = bucket_record_size(normals);
  std::error_code ec;
  const bool present = std::filesystem::exists(path, ec);
  if (!present && records == 0) return;
  const std::uintmax_t bytes = present ? std::filesystem::file_size(path, ec) : 0;
  if (!present || ec) fail_io(path, "cannot read bucket file");
  if (records > std::numeric_limits<std::uint64_t>::max() / size || bytes != records * size)
    throw Error(ErrorCode::Corrupted, path + ": bucket file holds " + std::to_string(bytes) +
                                          " bytes, expected " + std::to_string(records) +
                                          " records of " + std::to_string(size) + " bytes");
  FileHandle file(std::fopen(path.c_str(), "rb"));
  if (!file) fail_io(path, "cannot open bucket file");
  out.xyz.reserve(3 * records);
  if (normals) out.normals.reserve(3 * records);
  flags.reserve(records);
  std::vector<std::uint8_t> chunk(kReadChunkRecords * size);
  for (std::uint64_t done = 0; done < records;) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(kReadChunkRecords, records - done));
    if (std::fread(chunk.data(), size, n, file.get()) != n)
      throw Error(ErrorCode::Truncated, path + ": bucket file ends inside record " +
                                            std::to_string(done) + " of " + std::to_string(records));
    decode(chunk.data(), n, done, normals, path, out, flags);
    done += n;
  }
}

}  // namespace sspc::streaming
