#pragma once
// Probability models of the 8 child-occupancy bits of an octree node.
//
// Each bit gets a fine context: the child's index, which of the node's six
// face neighbours are occupied, the children of the neighbour nodes before
// it (one step down x, y or z) that touch the child face to face (exactly)
// and by an edge or corner (counted, 0 to 2+), and every sibling bit coded
// so far: 82,944 contexts. So many contexts learn slowly on the small sets
// a tile holds, so each keeps only a fast, short-memory estimate of its
// probability, and the bit is coded with an adaptive model picked by that
// estimate (32 log-odds buckets), its confidence (0, 1, 2, 3+ bits seen),
// how many children of the neighbours below sit in line two steps away, and
// the level bucket (are the children cells?): 1,024 models that many fine
// contexts share and that therefore learn quickly. It is the idea of
// G-PCC's "OBUF". Splitting the shared models further by child index or
// into 3 to 5 level buckets cost 0.3 to 1 % on the scans of bench/lattice;
// a plain model per fine context cost 2 to 6 %.
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <vector>

#include "engine/coding/bit_model.hpp"

namespace sspc::engine {

struct ChildContext {
  unsigned face_pattern;                 // bit f: face neighbour f occupied (-x +x -y +y -z +z)
  // Child occupancy of the neighbour nodes before this one, at offset o
  // (bit a set: one step down axis a), 0 if none; entry 0 is unused.
  std::array<std::uint8_t, 8> below;
  bool leaf_children;  // the tree level bucket: the children are cells
};

// Where child i's contexts start, how many of its axes have a neighbour
// child below it (those with bit i clear), and those bits packed.
struct ChildContextLayout {
  std::array<unsigned, 9> base{};
  std::array<unsigned, 9> base_planar{};
  std::array<unsigned, 8> zero_axes{};
  std::array<std::array<unsigned, 8>, 8> compact{};
  // For the neighbours one step down the axes of m: outside[m][o] holds the
  // children i whose neighbour lies in the node at offset o (o = m & ~i),
  // and permuted[m][x] moves bit i ^ m of x to bit i.
  std::array<std::array<std::uint8_t, 8>, 8> outside{};
  std::array<std::array<std::uint8_t, 256>, 8> permuted{};
};
constexpr ChildContextLayout make_child_context_layout() {
  ChildContextLayout layout;
  unsigned offset = 0, planar_offset = 0;
  for (unsigned i = 0; i < 8; ++i) {
    unsigned zeros = 0;
    for (unsigned a = 0; a < 3; ++a) zeros += (i >> a & 1u) ? 0 : 1;
    layout.base[i] = offset;
    layout.zero_axes[i] = zeros;
    for (unsigned touching = 0; touching < 8; ++touching) {
      unsigned packed = 0, at = 0;
      for (unsigned a = 0; a < 3; ++a) {
        if (i >> a & 1u) continue;
        packed |= (touching >> a & 1u) << at++;
      }
      layout.compact[i][touching] = packed;
    }
    offset += (3 * 64u << zeros) << i;
    layout.base_planar[i] = planar_offset;
    planar_offset += (36u << zeros) << i;
    for (unsigned m = 1; m < 8; ++m) {
      layout.outside[m][m & ~i] = static_cast<std::uint8_t>(layout.outside[m][m & ~i] | 1u << i);
    }
  }
  for (unsigned m = 0; m < 8; ++m) {
    for (unsigned x = 0; x < 256; ++x) {
      unsigned moved = 0;
      for (unsigned i = 0; i < 8; ++i) moved |= (x >> (i ^ m) & 1u) << i;
      layout.permuted[m][x] = static_cast<std::uint8_t>(moved);
    }
  }
  layout.base[8] = offset;
  layout.base_planar[8] = planar_offset;
  return layout;
}

class OccupancyContexts {
 public:
  OccupancyContexts();

  // Codes the 8 bits of `truth` (ignored by a decoding channel) and returns
  // the coded occupancy, never 0: when the first 7 bits are 0 the last is 1
  // and is not coded.
  template <class Channel>
  std::uint8_t code_children(Channel& channel, std::uint8_t truth, const ChildContext& context) {
    // seen[m] bit i: the neighbour of child i one step down the axes of m
    // lies in an earlier node and is occupied.
    std::array<unsigned, 8> seen{};
    for (unsigned m = 1; m < 8; ++m) {
      for (unsigned o = m; o != 0; o = (o - 1) & m) {
        seen[m] |= kLayout.permuted[m][context.below[o]] & kLayout.outside[m][o];
      }
    }
    unsigned occupancy = 0;
    const unsigned last_level = context.leaf_children ? 1 : 0;
    for (unsigned i = 0; i < 8; ++i) {
      if (i == 7 && occupancy == 0) return 0x80;
      // Along each axis, the touching neighbour child below in the node before.
      const unsigned touching = (seen[1] >> i & 1u) | (seen[2] >> i & 1u) << 1 | (seen[4] >> i & 1u) << 2;
      unsigned diagonal =
          (seen[3] >> i & 1u) + (seen[5] >> i & 1u) + (seen[6] >> i & 1u) + (seen[7] >> i & 1u);
      diagonal = std::min(diagonal, 2u);
      const unsigned neighbourhood =
          ((diagonal * 64 + context.face_pattern) << kLayout.zero_axes[i]) | kLayout.compact[i][touching];
      const unsigned fine = kLayout.base[i] + ((neighbourhood << i) | occupancy);
      // Children of the neighbours below that sit two steps away, in line.
      unsigned in_line = 0;
      for (unsigned a = 0; a < 3; ++a) {
        if (i >> a & 1u) in_line += context.below[1u << a] >> i & 1u;
      }
      // Along each axis, do the face neighbours below on the other two axes
      // hold children in the child's half, or only in the other half?
      unsigned agree = 0, disagree = 0;
      for (unsigned a = 0; a < 3; ++a) {
        const unsigned half = (i >> a & 1u) ? kHighHalf[a] : static_cast<unsigned>(~kHighHalf[a] & 0xFFu);
        const unsigned lateral = context.below[1u << ((a + 1) % 3)] | context.below[1u << ((a + 2) % 3)];
        if (lateral == 0) continue;
        if (lateral & half) ++agree; else ++disagree;
      }
      const unsigned planes = std::min(agree, 2u) * 3 + std::min(disagree, 2u);
      const unsigned planar = kLayout.base_planar[i] +
                              (((((planes * 4 + in_line) << kLayout.zero_axes[i]) | kLayout.compact[i][touching]) << i) | occupancy);
      const bool bit = code(channel, (truth >> i) & 1u, fine, planar, last_level);
      occupancy |= static_cast<unsigned>(bit) << i;
    }
    return static_cast<std::uint8_t>(occupancy);
  }

 private:
  static constexpr ChildContextLayout kLayout = make_child_context_layout();

 public:
  static constexpr unsigned kFineContexts = kLayout.base[8];

 private:
  static constexpr int kBuckets = 32;
  static constexpr int kConfidences = 4;
  static constexpr int kBuckets2 = 16;
  static constexpr int kInLineClasses = 4;
  static constexpr std::array<unsigned, 3> kHighHalf = {0xAA, 0xCC, 0xF0};
  // Fine estimates adapt at 1/n up to this shift: short memory.
  static constexpr int kFineShiftLimit = 4;

  struct FineState {
    std::uint16_t p_one = 1u << 15;
    std::uint8_t seen = 0;
  };

  static void adapt(FineState& state, bool bit) {
    const int shift = std::min(static_cast<int>(std::bit_width(std::uint32_t{state.seen} + 1u)),
                               kFineShiftLimit);
    if (bit) {
      state.p_one = static_cast<std::uint16_t>(state.p_one + ((65536u - state.p_one) >> shift));
    } else {
      state.p_one = static_cast<std::uint16_t>(state.p_one - (state.p_one >> shift));
    }
    if (state.seen < 255) ++state.seen;
  }

  template <class Channel>
  bool code(Channel& channel, bool value, unsigned fine, unsigned planar, unsigned last_level) {
    FineState& first = fine_[fine];
    FineState& second = planar_[planar];
    const unsigned confidence = (first.seen < 2 ? 0u : 1u) + (second.seen < 2 ? 0u : 2u);
    BitModel& model = shared_[((last_level * 4 + confidence) * kBuckets2 + bucket_[first.p_one >> kBucketShift] / 2) *
                                  kBuckets2 +
                              bucket_[second.p_one >> kBucketShift] / 2];
    const bool bit = channel.bit(value, model);
    adapt(first, bit);
    adapt(second, bit);
    return bit;
  }

  static constexpr int kBucketShift = 6;  // 1024 entries of the estimate
  std::vector<FineState> fine_;
  std::vector<FineState> planar_;
  std::vector<BitModel> shared_;
  std::array<std::uint8_t, (1u << 16 >> kBucketShift)> bucket_{};
};

}  // namespace sspc::engine
