#pragma once
// COPC 1.0 (Cloud Optimized Point Cloud): a LAZ 1.4 file of point format
// 6, 7 or 8 whose variable-size chunks are the nodes of an octree, one
// chunk per node. Two records describe the tree, all little-endian:
//   "info" VLR (user id "copc", record 1, the first VLR, 160 bytes):
//     0 center x, y, z f64, 24 halfsize f64, 32 spacing f64,
//     40 root hierarchy page offset u64, 48 its size u64,
//     56 GPS time min f64, 64 max f64, 72 reserved u64[11];
//   hierarchy EVLR (user id "copc", record 1000): pages of 32-byte
//     entries: key (level, x, y, z: i32 each), offset u64, byte size i32,
//     point count i32. A count > 0 is a node's chunk at offset; -1 says
//     offset and byte size are those of a page holding that node and its
//     descendants; 0 is an empty node (its children may hold points).
// The node (level, x, y, z) is the cube of side 2 halfsize / 2^level whose
// minimum corner is center - halfsize + side * (x, y, z). A query reads
// only the pages whose subtree cube meets it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "io/byte_source.hpp"
#include "io/laz/laz_chunk_table.hpp"

namespace sspc::io {

inline constexpr const char* kCopcUserId = "copc";
inline constexpr std::uint16_t kCopcInfoRecordId = 1;
inline constexpr std::uint16_t kCopcHierarchyRecordId = 1000;
inline constexpr std::size_t kCopcInfoSize = 160;
inline constexpr std::size_t kCopcEntrySize = 32;
// Keys hold i32 coordinates, so no level past 31 can be addressed.
inline constexpr std::int32_t kCopcMaxLevel = 31;

struct CopcInfo {
  std::array<double, 3> center{};
  double halfsize = 0;
  double spacing = 0;
  std::uint64_t root_page_offset = 0;
  std::uint64_t root_page_size = 0;
  double gps_time_min = 0;
  double gps_time_max = 0;
};

// Decodes the info record's payload (at least 160 bytes). Throws Truncated
// when shorter, Corrupted for a centre or halfsize that is not finite (or a
// halfsize <= 0), naming `name`.
CopcInfo decode_copc_info(std::span<const std::uint8_t> payload, const std::string& name);

struct VoxelKey {
  std::int32_t level = 0;
  std::int32_t x = 0, y = 0, z = 0;
  bool operator==(const VoxelKey&) const = default;
};

// True when `key` is `ancestor` or lies below it.
bool key_within(const VoxelKey& key, const VoxelKey& ancestor);

// A closed axis-aligned box.
struct CopcBox {
  std::array<double, 3> min{};
  std::array<double, 3> max{};
  bool intersects(const CopcBox& other) const;
  bool contains(const std::array<double, 3>& p) const;
};

// A node that holds points: its chunk's offset, bytes and points.
struct CopcNode {
  VoxelKey key;
  std::uint64_t offset = 0;
  std::uint64_t byte_size = 0;
  std::uint64_t point_count = 0;
};

class CopcIndex {
 public:
  // `source` is the whole file; node chunks must lie in [data_begin,
  // data_end) (after the chunk table offset, before the chunk table).
  CopcIndex(std::shared_ptr<const ByteSource> source, CopcInfo info, std::uint64_t data_begin,
            std::uint64_t data_end);

  const CopcInfo& info() const { return info_; }
  CopcBox cube(const VoxelKey& key) const;

  // The nodes holding points whose cube meets `box`, by increasing offset
  // (file order). Reads the root page and then only the pages whose
  // subtree's cube meets the box, each at most once per call. Throws
  // Truncated when a page lies past the end of the file, Corrupted for an
  // entry that contradicts the format (a negative size, a count below -1,
  // a key off its level's grid or outside its page's subtree, a chunk
  // outside the point data, a page seen twice or overlapping another),
  // naming the file, the page offset and the entry.
  std::vector<CopcNode> select(const CopcBox& box);
  // Every node holding points.
  std::vector<CopcNode> all_nodes();

  // Pages and hierarchy bytes the last select() read.
  std::size_t pages_read() const { return pages_read_; }
  std::uint64_t page_bytes_read() const { return page_bytes_read_; }

 private:
  struct PageRef {
    VoxelKey key;  // the node whose subtree the page holds
    std::uint64_t offset = 0;
    std::uint64_t size = 0;
  };
  void read_page(const PageRef& page, const CopcBox& box, std::vector<PageRef>& pending,
                 std::vector<CopcNode>& out);
  void claim(const PageRef& page);

  std::shared_ptr<const ByteSource> source_;
  CopcInfo info_;
  std::uint64_t data_begin_ = 0;
  std::uint64_t data_end_ = 0;
  // Page byte ranges read by the current select(), by offset.
  std::set<std::pair<std::uint64_t, std::uint64_t>> pages_seen_;
  std::size_t pages_read_ = 0;
  std::uint64_t page_bytes_read_ = 0;
};

// The chunk of `table` each node is (same offset, bytes and points, else
// Corrupted naming the file and node), as increasing chunk indices; two
// nodes on one chunk are Corrupted too.
std::vector<std::size_t> copc_node_chunks(const std::vector<CopcNode>& nodes, const laz::LazChunkTable& table,
                                          const std::string& name);

}  // namespace sspc::io
