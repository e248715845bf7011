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

std::size_t coordinate_bytes(const BucketLayout& layout) { return layout.exact_coordinates ? 24 : 12; }

void encode(std::uint8_t* p, const io::PointBlock& block, std::size_t i, const std::array<double, 3>& base,
            const BucketLayout& layout) {
  const double* xyz = &block.xyz[3 * i];
  for (int a = 0; a < 3; ++a) {
    if (layout.exact_coordinates)
      io::store_le<double>(p + 8 * a, xyz[a]);
    else
      io::store_le<float>(p + 4 * a, static_cast<float>(xyz[a] - base[a]));
  }
  p += coordinate_bytes(layout);
  if (layout.normals)
    for (int a = 0; a < 3; ++a) io::store_le<float>(p + 4 * a, block.normals[3 * i + a]);
  if (block.attributes.has_fields()) block.attributes.write_row(i, p + (layout.normals ? 12 : 0));
}

void decode(const std::uint8_t* p, std::size_t count, const std::array<double, 3>& base,
            const BucketLayout& layout, io::PointBlock& out) {
  const std::size_t size = layout.record_size();
  const bool normals = layout.normals;
  const bool attributes = !layout.attributes.empty();
  const std::size_t coordinates = coordinate_bytes(layout);
  for (std::size_t i = 0; i < count; ++i, p += size) {
    for (int a = 0; a < 3; ++a)
      out.xyz.push_back(layout.exact_coordinates ? io::load_le<double>(p + 8 * a)
                                                 : base[a] + static_cast<double>(io::load_le<float>(p + 4 * a)));
    if (normals)
      for (int a = 0; a < 3; ++a) out.normals.push_back(io::load_le<float>(p + coordinates + 4 * a));
    if (attributes) out.attributes.append_row(p + coordinates + (normals ? 12 : 0));
  }
}

// Bytes of the bucket file, 0 when there is none.
std::uintmax_t bucket_bytes(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found) return 0;
  const std::uintmax_t bytes = ec ? 0 : std::filesystem::file_size(path, ec);
  if (ec) throw Error(ErrorCode::Io, path + ": cannot read bucket file: " + ec.message());
  return bytes;
}

}  // namespace

std::size_t BucketLayout::record_size() const {
  std::size_t bytes = coordinate_bytes(*this) + (normals ? 3 * 4 : 0);
  for (const io::AttributeField& f : attributes) bytes += io::scalar_size(f.type);
  return bytes;
}

std::string bucket_path(const std::string& directory, std::size_t tile, BucketKind kind) {
  const char* suffix = kind == BucketKind::Own ? "-own.bin" : "-halo.bin";
  return (std::filesystem::path(directory) / ("tile-" + std::to_string(tile) + suffix)).string();
}

std::string bucket_part_path(const std::string& directory, std::size_t tile, BucketKind kind, int part) {
  const char* what = kind == BucketKind::Own ? "-own." : "-halo.";
  return (std::filesystem::path(directory) / ("tile-" + std::to_string(tile) + what + std::to_string(part) + ".bin"))
      .string();
}

BucketWriterSet::BucketWriterSet(std::string directory, std::vector<std::array<double, 3>> bases,
                                 BucketLayout layout, std::size_t buffer_budget, int part)
    : directory_(std::move(directory)),
      part_(part),
      bases_(std::move(bases)),
      layout_(std::move(layout)),
      record_size_(layout_.record_size()),
      buffers_(2 * bases_.size()),
      files_(2 * bases_.size(), nullptr) {
  const std::size_t share = buffers_.empty() ? buffer_budget : buffer_budget / buffers_.size();
  const std::size_t records = std::max<std::size_t>(1, std::min(share, kMaxBucketBuffer) / record_size_);
  capacity_ = records * record_size_;
  open_ring_.reserve(kMaxOpenFiles);
}

BucketWriterSet::~BucketWriterSet() {
  for (std::size_t s : open_ring_)
    if (files_[s] != nullptr) std::fclose(files_[s]);
}

std::string BucketWriterSet::path(std::size_t slot) const {
  const auto kind = static_cast<BucketKind>(slot % 2);
  return part_ < 0 ? bucket_path(directory_, slot / 2, kind) : bucket_part_path(directory_, slot / 2, kind, part_);
}

void BucketWriterSet::append(std::size_t tile, BucketKind kind, const io::PointBlock& block, std::size_t i) {
  const std::size_t s = slot(tile, kind);
  std::vector<std::uint8_t>& buffer = buffers_[s];
  // Buffers are sized on first use, so buckets that never receive a point
  // cost nothing.
  if (buffer.capacity() < capacity_) buffer.reserve(capacity_);
  const std::size_t at = buffer.size();
  buffer.resize(at + record_size_);
  encode(buffer.data() + at, block, i, bases_[tile], layout_);
  if (buffer.size() + record_size_ > capacity_) flush(s);
}

std::FILE* BucketWriterSet::handle(std::size_t slot) {
  if (files_[slot] != nullptr) return files_[slot];
  if (open_ring_.size() == kMaxOpenFiles) {
    close(open_ring_[ring_next_]);
  } else {
    open_ring_.push_back(slot);
    ring_next_ = open_ring_.size() - 1;
  }
  const std::string file = path(slot);
  std::FILE* f = std::fopen(file.c_str(), "ab");
  if (f == nullptr) fail_io(file, "cannot open bucket file for appending");
  files_[slot] = f;
  open_ring_[ring_next_] = slot;
  ring_next_ = (ring_next_ + 1) % kMaxOpenFiles;
  return f;
}

void BucketWriterSet::close(std::size_t slot) {
  std::FILE* f = std::exchange(files_[slot], nullptr);
  if (f != nullptr && std::fclose(f) != 0) fail_io(path(slot), "cannot close bucket file");
}

void BucketWriterSet::flush(std::size_t slot) {
  std::vector<std::uint8_t>& buffer = buffers_[slot];
  if (buffer.empty()) return;
  std::FILE* f = handle(slot);
  if (std::fwrite(buffer.data(), 1, buffer.size(), f) != buffer.size())
    fail_io(path(slot), "cannot write bucket file");
  buffer.clear();
}

void BucketWriterSet::finish() {
  for (std::size_t s = 0; s < buffers_.size(); ++s) {
    flush(s);
    std::vector<std::uint8_t>().swap(buffers_[s]);
  }
  for (std::size_t s : open_ring_) close(s);
  open_ring_.clear();
}

void read_bucket(const std::string& path, const std::array<double, 3>& base, const BucketLayout& layout,
                 std::uint64_t records, io::PointBlock& out) {
  const bool normals = layout.normals;
  if (out.normals.size() != (normals ? out.xyz.size() : 0))
    throw Error(ErrorCode::InvalidArgument, path + ": the block to append to " +
                                                (normals ? "lacks" : "has") + " normals");
  if (out.attributes.fields() != layout.attributes)
    throw Error(ErrorCode::InvalidArgument, path + ": the block to append to has other attributes");
  const std::size_t size = layout.record_size();
  const std::uintmax_t bytes = bucket_bytes(path);
  if (records > std::numeric_limits<std::uint64_t>::max() / size || bytes != records * size)
    throw Error(ErrorCode::Corrupted, path + ": bucket file holds " + std::to_string(bytes) +
                                          " bytes, expected " + std::to_string(records) +
                                          " records of " + std::to_string(size) + " bytes");
  if (records == 0) return;
  FileHandle file(std::fopen(path.c_str(), "rb"));
  if (!file) fail_io(path, "cannot open bucket file");
  out.xyz.reserve(out.xyz.size() + 3 * records);
  out.attributes.reserve(out.attributes.size() + records);
  if (normals) out.normals.reserve(out.normals.size() + 3 * records);
  std::vector<std::uint8_t> chunk(kReadChunkRecords * size);
  for (std::uint64_t done = 0; done < records;) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(kReadChunkRecords, records - done));
    const std::size_t got = std::fread(chunk.data(), size, n, file.get());
    if (got != n)
      throw Error(ErrorCode::Truncated, path + ": bucket file ends inside record " +
                                            std::to_string(done + got) + " of " + std::to_string(records) +
                                            " (byte offset " + std::to_string((done + got) * size) + ")");
    decode(chunk.data(), n, base, layout, out);
    done += n;
  }
}

void read_bucket_parts(const std::string& directory, std::size_t tile, BucketKind kind, int parts,
                       const std::array<double, 3>& base, const BucketLayout& layout, std::uint64_t records,
                       io::PointBlock& out) {
  if (parts == 0) return read_bucket(bucket_path(directory, tile, kind), base, layout, records, out);
  const std::size_t size = layout.record_size();
  std::uint64_t read = 0;
  for (int part = 0; part < parts; ++part) {
    const std::string path = bucket_part_path(directory, tile, kind, part);
    // A size that is not whole records is read_bucket's to report.
    const std::uint64_t in_part = (bucket_bytes(path) + size - 1) / size;
    if (in_part > records - read)
      throw Error(ErrorCode::Corrupted, path + ": the parts of the bucket hold more than its " +
                                            std::to_string(records) + " records");
    read_bucket(path, base, layout, in_part, out);
    read += in_part;
  }
  if (read != records)
    throw Error(ErrorCode::Corrupted, bucket_path(directory, tile, kind) + ": its " + std::to_string(parts) +
                                          " parts hold " + std::to_string(read) + " records, expected " +
                                          std::to_string(records));
}

io::PointBlock read_tile_buckets(const std::string& directory, std::size_t tile, int parts,
                                 const std::array<double, 3>& base, const BucketLayout& layout, std::uint64_t own,
                                 std::uint64_t halo) {
  io::PointBlock out;
  out.set_attribute_fields(layout.attributes);
  out.attributes.fold_repeats();
  out.xyz.reserve(3 * (own + halo));
  out.attributes.reserve(own + halo);
  if (layout.normals) out.normals.reserve(3 * (own + halo));
  read_bucket_parts(directory, tile, BucketKind::Own, parts, base, layout, own, out);
  read_bucket_parts(directory, tile, BucketKind::Halo, parts, base, layout, halo, out);
  return out;
}

}  // namespace sspc::streaming
