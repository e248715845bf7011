#include "streaming/point_block_bytes.hpp"

#include <cstring>

#include "error/error.hpp"

namespace sspc::streaming {

namespace {

void put(const void* p, std::size_t bytes, std::vector<std::uint8_t>& out) {
  const auto* b = static_cast<const std::uint8_t*>(p);
  out.insert(out.end(), b, b + bytes);
}

// Copies the next `bytes` bytes to `to`.
void take(std::span<const std::uint8_t> from, std::size_t& at, void* to, std::size_t bytes) {
  if (bytes > from.size() - at) throw Error(ErrorCode::Internal, "points between ranks end early");
  if (bytes > 0) std::memcpy(to, from.data() + at, bytes);
  at += bytes;
}

}  // namespace

void append_point_bytes(const io::PointBlock& block, std::size_t count, std::vector<std::uint8_t>& out) {
  const std::uint64_t n = count;
  put(&n, sizeof n, out);
  put(block.xyz.data(), 3 * count * sizeof(double), out);
  if (block.has_normals()) put(block.normals.data(), 3 * count * sizeof(float), out);
  const io::AttributeTable& a = block.attributes;
  for (std::size_t f = 0; f < a.field_count(); ++f)
    put(a.column(f).data(), count * io::scalar_size(a.fields()[f].type), out);
}

void read_point_bytes(std::span<const std::uint8_t> bytes, bool normals, io::PointBlock& block) {
  std::size_t at = 0;
  while (at < bytes.size()) {
    std::uint64_t n = 0;
    take(bytes, at, &n, sizeof n);
    if (n > bytes.size()) throw Error(ErrorCode::Internal, "points between ranks end early");
    const auto count = static_cast<std::size_t>(n);
    const std::size_t before = block.size();
    block.xyz.resize(3 * (before + count));
    take(bytes, at, block.xyz.data() + 3 * before, 3 * count * sizeof(double));
    if (normals) {
      block.normals.resize(3 * (before + count));
      take(bytes, at, block.normals.data() + 3 * before, 3 * count * sizeof(float));
    }
    io::AttributeTable& a = block.attributes;
    if (a.has_fields()) a.resize(before + count);
    for (std::size_t f = 0; f < a.field_count(); ++f) {
      const std::size_t size = io::scalar_size(a.fields()[f].type);
      take(bytes, at, a.column(f).data() + before * size, count * size);
    }
  }
}

}  // namespace sspc::streaming
