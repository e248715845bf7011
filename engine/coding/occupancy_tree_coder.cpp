#include "engine/coding/occupancy_tree_coder.hpp"

#include <algorithm>
#include <array>
#include <string>
#include <type_traits>

#include "engine/coding/occupancy_contexts.hpp"
#include "error/error.hpp"

namespace sspc::engine {
namespace {

constexpr std::int32_t kNone = -1;
// Node indices are 32-bit.
constexpr std::size_t kMaxLevelNodes = std::size_t{1} << 31;
// Nodes between two checks that a decoded stream has not run past its end.
constexpr std::size_t kOverrunCheckPeriod = 4096;
// Indices of a node's face neighbours at its own level, kNone where empty,
// in the order -x, +x, -y, +y, -z, +z (2 * axis + positive side).
using FaceNeighbours = std::array<std::int32_t, 6>;

// The occupied nodes of one level in Morton order.
struct TreeLevel {
  std::vector<std::uint64_t> code;           // Morton prefix of the node
  std::vector<std::uint8_t> parent;          // the parent's child occupancy
  std::vector<FaceNeighbours> neighbours;    // not kept at the leaf level
  std::vector<std::uint32_t> leaf_begin;     // encoder: the node's cells in
  std::vector<std::uint32_t> leaf_end;       //   the sorted input

  std::size_t size() const { return code.size(); }
  void clear() {
    code.clear();
    parent.clear();
    neighbours.clear();
    leaf_begin.clear();
    leaf_end.clear();
  }
};

struct EncodeChannel {
  RangeEncoder& encoder;
  bool bit(bool value, BitModel& model) {
    encoder.encode(value, model);
    return value;
  }
  bool bit(bool value, std::uint32_t p_zero) {
    encoder.encode(value, p_zero);
    return value;
  }
  std::uint64_t raw(std::uint64_t value, int bits) {
    encoder.encode_raw_bits(value, bits);
    return value;
  }
};

struct DecodeChannel {
  RangeDecoder& decoder;
  bool bit(bool, BitModel& model) { return decoder.decode(model); }
  bool bit(bool, std::uint32_t p_zero) { return decoder.decode(p_zero); }
  std::uint64_t raw(std::uint64_t, int bits) { return decoder.decode_raw_bits(bits); }
};

// Where each child's cells start within [begin, end) of the sorted codes;
// entry 8 is end. `shift` brings the child's 3 bits to the bottom.
std::array<std::uint32_t, 9> child_bounds(std::span<const std::uint64_t> codes,
                                          std::uint32_t begin, std::uint32_t end, int shift) {
  constexpr std::uint32_t kScanLimit = 16;
  std::array<std::uint32_t, 9> bounds{};
  bounds[0] = begin;
  bounds[8] = end;
  auto child = [&](std::uint32_t j) { return static_cast<int>((codes[j] >> shift) & 7u); };
  if (end - begin <= kScanLimit) {
    std::uint32_t j = begin;
    for (int c = 1; c < 8; ++c) {
      while (j < end && child(j) < c) ++j;
      bounds[c] = j;
    }
    return bounds;
  }
  for (int c = 1; c < 8; ++c) {
    std::uint32_t lo = bounds[c - 1], hi = end;
    while (lo < hi) {
      const std::uint32_t mid = lo + (hi - lo) / 2;
      if (child(mid) < c) lo = mid + 1; else hi = mid;
    }
    bounds[c] = lo;
  }
  return bounds;
}

std::uint8_t occupancy_of(const std::array<std::uint32_t, 9>& bounds) {
  unsigned mask = 0;
  for (int c = 0; c < 8; ++c) mask |= static_cast<unsigned>(bounds[c + 1] > bounds[c]) << c;
  return static_cast<std::uint8_t>(mask);
}

// One traversal for both directions: the encoder takes each node's
// occupancy from the sorted codes, the decoder from the stream, and both
// derive the next level and every context from what was coded.
template <class Channel>
class TreeWalk {
 public:
  static constexpr bool kEncoding = std::is_same_v<Channel, EncodeChannel>;

  TreeWalk(Channel channel, std::span<const std::uint64_t> codes, std::size_t count, int depth)
      : channel_(channel), codes_(codes), count_(count), depth_(depth) {}

  std::vector<std::uint64_t> run() {
    TreeLevel level, next;
    level.code.push_back(0);
    level.parent.push_back(1);
    level.neighbours.push_back({kNone, kNone, kNone, kNone, kNone, kNone});
    if constexpr (kEncoding) {
      level.leaf_begin.push_back(0);
      level.leaf_end.push_back(static_cast<std::uint32_t>(codes_.size()));
    }
    for (int l = 0; l < depth_; ++l) {
      code_level(level, l);
      next_level(level, l, next);
      std::swap(level, next);
    }
    std::vector<std::uint64_t> cells;
    if constexpr (!kEncoding) {
      if (direct_.size() + level.size() != count_) {
        channel_.decoder.fail("occupancy tree holds " +
                              std::to_string(direct_.size() + level.size()) + " cells, expected " +
                              std::to_string(count_));
      }
      std::sort(direct_.begin(), direct_.end());
      cells.resize(count_);
      std::merge(level.code.begin(), level.code.end(), direct_.begin(), direct_.end(),
                 cells.begin());
    }
    return cells;
  }

 private:
  void code_level(const TreeLevel& level, int l) {
    const int remaining = depth_ - l;  // the nodes have side 2^remaining
    const std::size_t n = level.size();
    occupancy_.assign(n, 0);
    children_.assign(n, 0);
    for (std::size_t k = 0; k < n; ++k) {
      if constexpr (!kEncoding) {
        if (k % kOverrunCheckPeriod == 0 && channel_.decoder.overrun()) {
          channel_.decoder.fail("occupancy tree ends early at level " + std::to_string(l));
        }
      }
      const FaceNeighbours& nb = level.neighbours[k];
      unsigned pattern = 0;
      for (int f = 0; f < 6; ++f) pattern |= static_cast<unsigned>(nb[f] != kNone) << f;
      if (remaining >= 2 && pattern == 0) {
        const bool single = kEncoding && level.leaf_end[k] - level.leaf_begin[k] == 1;
        if (channel_.bit(single, direct_flag_[remaining])) {
          code_direct(level, k, remaining);
          continue;
        }
      }
      const auto neighbour_occupancy = [&](std::int32_t node) {
        return node == kNone ? std::uint8_t{0} : occupancy_[static_cast<std::size_t>(node)];
      };
      ChildContext context{pattern, {}, remaining == 1, level.parent[k], static_cast<unsigned>(level.code[k] & 7u)};
      context.below[1] = neighbour_occupancy(nb[0]);
      context.below[2] = neighbour_occupancy(nb[2]);
      context.below[4] = neighbour_occupancy(nb[4]);
      const std::int32_t xy = hop(level, k, 0, 2), xz = hop(level, k, 0, 4), yz = hop(level, k, 2, 4);
      context.below[3] = neighbour_occupancy(xy);
      context.below[5] = neighbour_occupancy(xz);
      context.below[6] = neighbour_occupancy(yz);
      std::int32_t corner = xy != kNone ? level.neighbours[static_cast<std::size_t>(xy)][4] : kNone;
      if (corner == kNone && xz != kNone) corner = level.neighbours[static_cast<std::size_t>(xz)][2];
      if (corner == kNone && yz != kNone) corner = level.neighbours[static_cast<std::size_t>(yz)][0];
      context.below[7] = neighbour_occupancy(corner);
      std::uint8_t truth = 0;
      if constexpr (kEncoding) {
        truth = occupancy_of(child_bounds(codes_, level.leaf_begin[k], level.leaf_end[k], 3 * (remaining - 1)));
      }
      const std::uint8_t occupancy = contexts_.code_children(channel_, truth, context);
      occupancy_[k] = occupancy;
      children_[k] = occupancy;
    }
    if constexpr (!kEncoding) {
      if (channel_.decoder.overrun()) channel_.decoder.fail("occupancy tree ends early at level " + std::to_string(l));
    }
  }

  // The neighbour one step along face f1 then f2, or f2 then f1.
  static std::int32_t hop(const TreeLevel& level, std::size_t k, int f1, int f2) {
    const FaceNeighbours& nb = level.neighbours[k];
    if (nb[f1] != kNone) {
      const std::int32_t via = level.neighbours[static_cast<std::size_t>(nb[f1])][f2];
      if (via != kNone) return via;
    }
    if (nb[f2] != kNone) return level.neighbours[static_cast<std::size_t>(nb[f2])][f1];
    return kNone;
  }

  // The node holds one cell: its remaining 3 * `remaining` bits go raw.
  void code_direct(const TreeLevel& level, std::size_t k, int remaining) {
    const int bits = 3 * remaining;
    const std::uint64_t low_mask = (std::uint64_t{1} << bits) - 1;
    std::uint64_t low = 0;
    if constexpr (kEncoding) low = codes_[level.leaf_begin[k]] & low_mask;
    low = channel_.raw(low, bits);
    // Later neighbours see the child that holds the cell.
    occupancy_[k] = static_cast<std::uint8_t>(1u << ((low >> (bits - 3)) & 7u));
    if constexpr (!kEncoding) direct_.push_back(level.code[k] << bits | low);
  }

  // Fills `next` (its buffers are reused from level to level).
  void next_level(const TreeLevel& level, int l, TreeLevel& next) {
    const std::size_t n = level.size();
    first_child_.resize(n);
    std::size_t total = 0;
    for (std::size_t k = 0; k < n; ++k) {
      first_child_[k] = static_cast<std::uint32_t>(total);
      total += kBitCount[children_[k]];
    }
    if constexpr (!kEncoding) {
      if (direct_.size() + total > count_ || total > kMaxLevelNodes) {
        channel_.decoder.fail("occupancy tree level " + std::to_string(l + 1) + " holds over " +
                              std::to_string(count_) + " cells");
      }
    }
    const bool leaf_level = l + 1 == depth_;
    next.clear();
    // The encoder is done with the cells; the decoder returns them.
    if (kEncoding && leaf_level) return;
    next.code.reserve(total);
    next.parent.reserve(total);
    if (!leaf_level) next.neighbours.reserve(total);
    if constexpr (kEncoding) {
      next.leaf_begin.reserve(total);
      next.leaf_end.reserve(total);
    }
    for (std::size_t k = 0; k < n; ++k) {
      const unsigned mask = children_[k];
      if (mask == 0) continue;
      std::array<std::uint32_t, 9> bounds{};
      if constexpr (kEncoding) {
        bounds = child_bounds(codes_, level.leaf_begin[k], level.leaf_end[k], 3 * (depth_ - l - 1));
      }
      for (int c = 0; c < 8; ++c) {
        if (!((mask >> c) & 1u)) continue;
        next.code.push_back(level.code[k] << 3 | static_cast<std::uint64_t>(c));
        next.parent.push_back(static_cast<std::uint8_t>(mask));
        if (!leaf_level) next.neighbours.push_back(child_neighbours(level, k, c));
        if constexpr (kEncoding) {
          next.leaf_begin.push_back(bounds[c]);
          next.leaf_end.push_back(bounds[c + 1]);
        }
      }
    }
  }

  // Index of child c of `node` in the next level, kNone if absent.
  std::int32_t child_index(std::int32_t node, int c) const {
    if (node == kNone) return kNone;
    const unsigned mask = children_[static_cast<std::size_t>(node)];
    if (!((mask >> c) & 1u)) return kNone;
    return static_cast<std::int32_t>(first_child_[static_cast<std::size_t>(node)] +
                                     kBitCount[mask & ((1u << c) - 1)]);
  }

  // A child's face neighbour is a sibling or a child of the parent's face
  // neighbour on that side.
  FaceNeighbours child_neighbours(const TreeLevel& level, std::size_t k, int c) const {
    const FaceNeighbours& nb = level.neighbours[k];
    const auto self = static_cast<std::int32_t>(k);
    FaceNeighbours out{};
    for (int a = 0; a < 3; ++a) {
      const int b = 1 << a;
      if (c & b) {
        out[2 * a] = child_index(self, c ^ b);
        out[2 * a + 1] = child_index(nb[2 * a + 1], c ^ b);
      } else {
        out[2 * a] = child_index(nb[2 * a], c | b);
        out[2 * a + 1] = child_index(self, c | b);
      }
    }
    return out;
  }

  Channel channel_;
  std::span<const std::uint64_t> codes_;
  std::size_t count_;
  int depth_;
  OccupancyContexts contexts_;
  std::array<BitModel, kMaxTreeDepth + 1> direct_flag_{};
  // Per node of the level being coded: the occupancy its later neighbours
  // see, the children that exist at the next level, and where they start.
  std::vector<std::uint8_t> occupancy_;
  std::vector<std::uint8_t> children_;
  std::vector<std::uint32_t> first_child_;
  std::vector<std::uint64_t> direct_;  // decoder: cells coded directly
};

void check_depth(int depth) {
  if (depth < 0 || depth > kMaxTreeDepth) {
    throw Error(ErrorCode::InvalidArgument,
                "occupancy tree: depth " + std::to_string(depth) + " outside [0, 21]");
  }
}

}  // namespace

void encode_occupancy_tree(RangeEncoder& encoder, std::span<const std::uint64_t> codes,
                           int depth) {
  check_depth(depth);
  if (codes.empty() || depth == 0) return;
  if (codes.size() > kMaxLevelNodes) {
    throw Error(ErrorCode::LimitExceeded, "occupancy tree: over 2^31 cells");
  }
  TreeWalk<EncodeChannel>(EncodeChannel{encoder}, codes, codes.size(), depth).run();
}

std::vector<std::uint64_t> decode_occupancy_tree(RangeDecoder& decoder, std::size_t count,
                                                 int depth) {
  check_depth(depth);
  if (count == 0) return {};
  if (depth == 0) {
    if (count != 1) decoder.fail("a cube of side 1 holds one cell, not " + std::to_string(count));
    return {0};
  }
  return TreeWalk<DecodeChannel>(DecodeChannel{decoder}, {}, count, depth).run();
}

}  // namespace sspc::engine
