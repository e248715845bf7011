#include "io/copc_index.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "error/error.hpp"
#include "io/byte_cursor.hpp"

namespace sspc::io {
namespace {

std::string key_text(const VoxelKey& k) {
  return std::to_string(k.level) + "-" + std::to_string(k.x) + "-" + std::to_string(k.y) + "-" +
         std::to_string(k.z);
}

// On level `level` a coordinate runs over [0, 2^level).
bool on_grid(const VoxelKey& k) {
  if (k.level < 0 || k.level > kCopcMaxLevel) return false;
  const std::int64_t cells = std::int64_t{1} << k.level;
  for (const std::int32_t c : {k.x, k.y, k.z})
    if (c < 0 || c >= cells) return false;
  return true;
}

}  // namespace

CopcInfo decode_copc_info(std::span<const std::uint8_t> payload, const std::string& name) {
  if (payload.size() < kCopcInfoSize) {
    throw Error(ErrorCode::Truncated, name + ": the COPC info record holds " + std::to_string(payload.size()) +
                                          " bytes, " + std::to_string(kCopcInfoSize) + " expected");
  }
  ByteCursor in(payload, name);
  CopcInfo info;
  for (double& c : info.center) c = in.get<double>("COPC center");
  info.halfsize = in.get<double>("COPC halfsize");
  info.spacing = in.get<double>("COPC spacing");
  info.root_page_offset = in.get<std::uint64_t>("COPC root hierarchy offset");
  info.root_page_size = in.get<std::uint64_t>("COPC root hierarchy size");
  info.gps_time_min = in.get<double>("COPC GPS time minimum");
  info.gps_time_max = in.get<double>("COPC GPS time maximum");
  const bool finite = std::isfinite(info.center[0]) && std::isfinite(info.center[1]) &&
                      std::isfinite(info.center[2]) && std::isfinite(info.halfsize);
  if (!finite || !(info.halfsize > 0)) {
    throw Error(ErrorCode::Corrupted, name + ": the COPC info record's octree centre and halfsize (" +
                                          std::to_string(info.halfsize) + ") are not finite with halfsize > 0");
  }
  return info;
}

bool key_within(const VoxelKey& key, const VoxelKey& ancestor) {
  if (key.level < ancestor.level) return false;
  const int d = key.level - ancestor.level;
  if (d > kCopcMaxLevel) return false;
  return (key.x >> d) == ancestor.x && (key.y >> d) == ancestor.y && (key.z >> d) == ancestor.z;
}

bool CopcBox::intersects(const CopcBox& other) const {
  for (int a = 0; a < 3; ++a)
    if (!(min[a] <= other.max[a] && other.min[a] <= max[a])) return false;
  return true;
}

bool CopcBox::contains(const std::array<double, 3>& p) const {
  for (int a = 0; a < 3; ++a)
    if (!(p[a] >= min[a] && p[a] <= max[a])) return false;
  return true;
}

CopcIndex::CopcIndex(std::shared_ptr<const ByteSource> source, CopcInfo info, std::uint64_t data_begin,
                     std::uint64_t data_end)
    : source_(std::move(source)), info_(info), data_begin_(data_begin), data_end_(data_end) {}

CopcBox CopcIndex::cube(const VoxelKey& key) const {
  const double side = std::ldexp(2 * info_.halfsize, -key.level);
  const std::array<std::int32_t, 3> at{key.x, key.y, key.z};
  CopcBox b;
  for (int a = 0; a < 3; ++a) {
    b.min[a] = info_.center[a] - info_.halfsize + side * at[a];
    b.max[a] = b.min[a] + side;
  }
  return b;
}

// A page's bytes are taken once per query: a page met again, or one
// overlapping another, would let a crafted file loop or read the same
// bytes over and over.
void CopcIndex::claim(const PageRef& page) {
  const std::string where =
      source_->name() + ": COPC hierarchy page at byte offset " + std::to_string(page.offset) + " (node " +
      key_text(page.key) + ", " + std::to_string(page.size) + " bytes)";
  const std::uint64_t size = source_->size();
  if (page.offset > size || page.size > size - page.offset)
    throw Error(ErrorCode::Truncated, where + " runs past the end of the file (" + std::to_string(size) + " bytes)");
  if (page.size == 0 || page.size % kCopcEntrySize != 0)
    throw Error(ErrorCode::Corrupted, where + ": not a positive multiple of " + std::to_string(kCopcEntrySize) + " bytes");
  const std::uint64_t end = page.offset + page.size;
  auto next = pages_seen_.lower_bound({page.offset, 0});
  const bool overlaps_next = next != pages_seen_.end() && next->first < end;
  const bool overlaps_previous = next != pages_seen_.begin() && std::prev(next)->second > page.offset;
  if (overlaps_next || overlaps_previous) {
    const bool again = overlaps_next && next->first == page.offset;
    throw Error(ErrorCode::Corrupted, where + (again ? ": the page is referred to twice (a cycle)"
                                                     : ": overlaps another hierarchy page"));
  }
  pages_seen_.insert({page.offset, end});
}

void CopcIndex::read_page(const PageRef& page, const CopcBox& box, std::vector<PageRef>& pending,
                          std::vector<CopcNode>& out) {
  claim(page);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(page.size));
  read_exact_at(*source_, page.offset, bytes, "COPC hierarchy page");
  ++pages_read_;
  page_bytes_read_ += page.size;
  ByteCursor in(bytes, source_->name(), page.offset);
  const std::size_t entries = bytes.size() / kCopcEntrySize;
  for (std::size_t i = 0; i < entries; ++i) {
    VoxelKey key;
    key.level = in.get<std::int32_t>("COPC key level");
    key.x = in.get<std::int32_t>("COPC key x");
    key.y = in.get<std::int32_t>("COPC key y");
    key.z = in.get<std::int32_t>("COPC key z");
    const auto offset = in.get<std::uint64_t>("COPC entry offset");
    const auto byte_size = in.get<std::int32_t>("COPC entry byte size");
    const auto count = in.get<std::int32_t>("COPC entry point count");
    const auto bad = [&](const std::string& what) {
      throw Error(ErrorCode::Corrupted, source_->name() + ": COPC hierarchy page at byte offset " +
                                            std::to_string(page.offset) + ", entry " + std::to_string(i) +
                                            " (node " + key_text(key) + "): " + what);
    };
    if (!on_grid(key)) bad("the key is off its level's grid (level 0.." + std::to_string(kCopcMaxLevel) + ", x, y, z in [0, 2^level))");
    // Pruning a page by its node's cube is sound only if the page stays
    // within that node's subtree.
    if (!key_within(key, page.key)) bad("the node is outside the subtree of node " + key_text(page.key) + " the page holds");
    if (byte_size < 0) bad("negative byte size " + std::to_string(byte_size));
    if (count < -1) bad("point count " + std::to_string(count) + " below -1");
    // An empty node's offset and size say nothing: nothing is read there.
    if (count == 0) continue;
    const auto bytes_of = static_cast<std::uint64_t>(byte_size);
    if (count == -1) {
      if (cube(key).intersects(box)) pending.push_back({key, offset, bytes_of});
      continue;
    }
    if (byte_size == 0) bad(std::to_string(count) + " points in 0 bytes");
    if (offset < data_begin_ || offset > data_end_ || bytes_of > data_end_ - offset) {
      bad("chunk of " + std::to_string(bytes_of) + " bytes at byte offset " + std::to_string(offset) +
          " is outside the point data [" + std::to_string(data_begin_) + ", " + std::to_string(data_end_) + ")");
    }
    if (cube(key).intersects(box)) out.push_back({key, offset, bytes_of, static_cast<std::uint64_t>(count)});
  }
}

std::vector<CopcNode> CopcIndex::select(const CopcBox& box) {
  pages_seen_.clear();
  pages_read_ = 0;
  page_bytes_read_ = 0;
  std::vector<CopcNode> out;
  std::vector<PageRef> pending{{VoxelKey{}, info_.root_page_offset, info_.root_page_size}};
  while (!pending.empty()) {
    const PageRef page = pending.back();
    pending.pop_back();
    read_page(page, box, pending, out);
  }
  std::sort(out.begin(), out.end(), [](const CopcNode& a, const CopcNode& b) { return a.offset < b.offset; });
  return out;
}

std::vector<CopcNode> CopcIndex::all_nodes() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return select(CopcBox{{-kInf, -kInf, -kInf}, {kInf, kInf, kInf}});
}

std::vector<std::size_t> copc_node_chunks(const std::vector<CopcNode>& nodes, const laz::LazChunkTable& table,
                                          const std::string& name) {
  std::vector<std::size_t> chunks;
  chunks.reserve(nodes.size());
  for (const CopcNode& n : nodes) {
    const auto it = std::lower_bound(table.offsets.begin(), table.offsets.end(), n.offset);
    const auto i = static_cast<std::size_t>(it - table.offsets.begin());
    const std::string where = name + ": COPC node " + key_text(n.key) + " at byte offset " + std::to_string(n.offset);
    if (it == table.offsets.end() || *it != n.offset)
      throw Error(ErrorCode::Corrupted, where + " does not start a LAZ chunk");
    if (table.sizes[i] != n.byte_size || table.point_counts[i] != n.point_count) {
      throw Error(ErrorCode::Corrupted, where + ": " + std::to_string(n.point_count) + " points in " +
                                            std::to_string(n.byte_size) + " bytes, its LAZ chunk holds " +
                                            std::to_string(table.point_counts[i]) + " in " +
                                            std::to_string(table.sizes[i]));
    }
    chunks.push_back(i);
  }
  // Nodes come by increasing offset, so a repeat sits next to its twin.
  if (std::adjacent_find(chunks.begin(), chunks.end()) != chunks.end())
    throw Error(ErrorCode::Corrupted, name + ": two COPC nodes share one LAZ chunk");
  return chunks;
}

}  // namespace sspc::io
