#pragma once
// Probability of each of the 8 child-occupancy bits of an octree node.
//
// Four context models each keep a fast, short-memory estimate per context
// (count-based rate, 1/n up to 1/16):
// - neighbourhood: the child's index, which of the node's six face
//   neighbours are occupied, the children of the neighbour nodes before it
//   (one step down x, y or z) that touch the child face to face (exactly)
//   and by an edge or corner (counted, 0 to 2+), and every sibling bit coded
//   so far: 82,944 contexts;
// - planar: the child's index, the touching children, the sibling bits, how
//   many children of the face neighbours below sit in line two steps away,
//   and, per axis, whether the neighbours below on the other axes hold
//   children in the child's half of the node or only in the other half
//   (counted): 15,552 contexts;
// - lateral: the plane counts and touching children of the planar context,
//   the face neighbours, and the number of siblings so far in place of the
//   sibling bits: 62,208 contexts (with the in-line count too, 4 times as
//   many, for no gain);
// - parent: the occupancy of the node's parent (the node and its siblings),
//   the node's place in it, the child's index and the number of siblings
//   so far: 65,536 contexts, the surface's course one level up.
// The first two estimates, quantised (16 log-odds buckets each) with their
// confidence and the level bucket (are the children cells?), pick one of
// 2,048 shared adaptive models: fine contexts learn slowly on the small
// sets a tile holds, the shared models quickly (the idea of G-PCC's "OBUF").
// A logistic mixer, with weights per level bucket and child index, combines
// the shared model and the four estimates into the coded probability.
// Measured on the scans of bench/lattice: the shared models by the first
// estimate alone cost 1 to 3 % more, without the mixer 1 to 2 % more, a
// plain model per neighbourhood context 2 to 6 % more.
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <vector>

#include "engine/coding/bit_model.hpp"
#include "engine/coding/logistic_mixer.hpp"

namespace sspc::engine {

struct ChildContext {
  unsigned face_pattern;  // bit f: face neighbour f occupied (-x +x -y +y -z +z)
  // Child occupancy of the neighbour nodes before this one, at offset o
  // (bit a set: one step down axis a), 0 if none; entry 0 is unused.
  std::array<std::uint8_t, 8> below;
  bool leaf_children;  // the level bucket: the children are cells
  unsigned parent;     // the parent's child occupancy
  unsigned place;      // the node's index among its siblings
};

// Set bits of each byte: std::popcount compiles to a library call on the
// baseline x86-64 target.
constexpr std::array<std::uint8_t, 256> kBitCount = [] {
  std::array<std::uint8_t, 256> table{};
  for (unsigned x = 0; x < 256; ++x) table[x] = static_cast<std::uint8_t>((x & 1u) + table[x >> 1]);
  return table;
}();

// Index arithmetic of the four context models.
struct ChildContextLayout {
  // Where child i's contexts start in each model (entry 8: the total).
  std::array<unsigned, 9> neighbourhood{};
  std::array<unsigned, 9> planar{};
  std::array<unsigned, 9> lateral{};
  // How many axes have a neighbour child below child i in another node
  // (those with bit i clear), and the touching bits of those axes packed.
  std::array<unsigned, 8> zero_axes{};
  std::array<std::array<unsigned, 8>, 8> compact{};
  // For the neighbours one step down the axes of m: outside[m][o] holds the
  // children i whose neighbour lies in the node at offset o (o = m & ~i),
  // and permuted[m][x] moves bit i ^ m of x to bit i.
  std::array<std::array<std::uint8_t, 8>, 8> outside{};
  std::array<std::array<std::uint8_t, 256>, 8> permuted{};
};

constexpr unsigned kDiagonalClasses = 3;   // 0, 1, 2+ edge or corner neighbours
constexpr unsigned kPlaneClasses = 9;      // (agree 0..2+) x (disagree 0..2+)
constexpr unsigned kInLineClasses = 4;     // 0 to 3 children in line below
constexpr unsigned kSiblingClasses = 4;    // 0, 1, 2, 3+ siblings so far
constexpr unsigned kFacePatterns = 64;

constexpr ChildContextLayout make_child_context_layout() {
  ChildContextLayout layout;
  unsigned neighbourhood = 0, planar = 0, lateral = 0;
  for (unsigned i = 0; i < 8; ++i) {
    unsigned zeros = 0;
    for (unsigned a = 0; a < 3; ++a) zeros += (i >> a & 1u) ? 0 : 1;
    layout.zero_axes[i] = zeros;
    for (unsigned touching = 0; touching < 8; ++touching) {
      unsigned packed = 0, at = 0;
      for (unsigned a = 0; a < 3; ++a) {
        if (i >> a & 1u) continue;
        packed |= (touching >> a & 1u) << at++;
      }
      layout.compact[i][touching] = packed;
    }
    layout.neighbourhood[i] = neighbourhood;
    neighbourhood += (kDiagonalClasses * kFacePatterns << zeros) << i;
    layout.planar[i] = planar;
    planar += (kPlaneClasses * kInLineClasses << zeros) << i;
    layout.lateral[i] = lateral;
    lateral += kPlaneClasses * kFacePatterns * kSiblingClasses << zeros;
    for (unsigned m = 1; m < 8; ++m) {
      layout.outside[m][m & ~i] = static_cast<std::uint8_t>(layout.outside[m][m & ~i] | 1u << i);
    }
  }
  layout.neighbourhood[8] = neighbourhood;
  layout.planar[8] = planar;
  layout.lateral[8] = lateral;
  for (unsigned m = 0; m < 8; ++m) {
    for (unsigned x = 0; x < 256; ++x) {
      unsigned moved = 0;
      for (unsigned i = 0; i < 8; ++i) moved |= (x >> (i ^ m) & 1u) << i;
      layout.permuted[m][x] = static_cast<std::uint8_t>(moved);
    }
  }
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
    const unsigned level = context.leaf_children ? 1 : 0;
    unsigned occupancy = 0;
    for (unsigned i = 0; i < 8; ++i) {
      if (i == 7 && occupancy == 0) return 0x80;
      const unsigned touching = (seen[1] >> i & 1u) | (seen[2] >> i & 1u) << 1 | (seen[4] >> i & 1u) << 2;
      const unsigned packed = kLayout.compact[i][touching];
      const unsigned zeros = kLayout.zero_axes[i];
      const unsigned diagonal = std::min(
          (seen[3] >> i & 1u) + (seen[5] >> i & 1u) + (seen[6] >> i & 1u) + (seen[7] >> i & 1u), 2u);
      const unsigned planes = plane_class(context, i) * kInLineClasses + in_line(context, i);
      const std::array<unsigned, 4> at = {
          kLayout.neighbourhood[i] + (((((diagonal * kFacePatterns + context.face_pattern) << zeros) | packed) << i) |
                                      occupancy),
          kLayout.planar[i] + ((((planes << zeros) | packed) << i) | occupancy),
          kLayout.lateral[i] + ((((planes / kInLineClasses * kFacePatterns + context.face_pattern) * kSiblingClasses +
                                  std::min<unsigned>(kBitCount[occupancy], kSiblingClasses - 1))
                                 << zeros) |
                                packed),
          ((context.parent * 8 + context.place) * 8 + i) * kSiblingClasses +
              std::min<unsigned>(kBitCount[occupancy], kSiblingClasses - 1)};
      const bool bit = code(channel, (truth >> i) & 1u, at, level * 8 + i);
      occupancy |= static_cast<unsigned>(bit) << i;
    }
    return static_cast<std::uint8_t>(occupancy);
  }

 private:
  static constexpr ChildContextLayout kLayout = make_child_context_layout();
  static constexpr int kBuckets = 16;
  static constexpr int kBucketShift = 6;  // the estimate's top 10 bits index bucket_
  static constexpr int kConfident = 2;    // bits seen before an estimate counts as known
  static constexpr int kFineShiftLimit = 4;
  static constexpr std::array<unsigned, 3> kHighHalf = {0xAA, 0xCC, 0xF0};  // children with bit a set

  struct FineState {
    std::uint16_t p_one = 1u << 15;
    std::uint8_t seen = 0;
  };

  // Children of the face neighbours below that sit two steps away, in line.
  static unsigned in_line(const ChildContext& context, unsigned i) {
    unsigned count = 0;
    for (unsigned a = 0; a < 3; ++a) {
      if (i >> a & 1u) count += context.below[1u << a] >> i & 1u;
    }
    return count;
  }

  // Along each axis, do the face neighbours below on the other two axes hold
  // children in the child's half of the node, or only in the other half?
  static unsigned plane_class(const ChildContext& context, unsigned i) {
    unsigned agree = 0, disagree = 0;
    for (unsigned a = 0; a < 3; ++a) {
      const unsigned half = (i >> a & 1u) ? kHighHalf[a] : (~kHighHalf[a] & 0xFFu);
      const unsigned lateral = context.below[1u << ((a + 1) % 3)] | context.below[1u << ((a + 2) % 3)];
      if (lateral == 0) continue;
      if (lateral & half) ++agree; else ++disagree;
    }
    return std::min(agree, 2u) * 3 + std::min(disagree, 2u);
  }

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
  bool code(Channel& channel, bool value, const std::array<unsigned, 4>& at, unsigned mixer_set) {
    FineState& parent = parent_[at[3]];
    FineState& neighbourhood = neighbourhood_[at[0]];
    FineState& planar = planar_[at[1]];
    FineState& lateral = lateral_[at[2]];
    const unsigned confidence = (neighbourhood.seen < kConfident ? 0u : 1u) + (planar.seen < kConfident ? 0u : 2u);
    BitModel& model =
        shared_[(((mixer_set / 8) * 4 + confidence) * kBuckets + bucket_[neighbourhood.p_one >> kBucketShift]) *
                    kBuckets +
                bucket_[planar.p_one >> kBucketShift]];
    constexpr int kToMixer = 16 - LogisticMixer::kProbabilityBits;
    const std::array<int, LogisticMixer::kInputs> inputs = {
        LogisticMixer::stretch((65536u - model.p_zero()) >> kToMixer),
        LogisticMixer::stretch(neighbourhood.p_one >> kToMixer), LogisticMixer::stretch(planar.p_one >> kToMixer),
        LogisticMixer::stretch(lateral.p_one >> kToMixer), LogisticMixer::stretch(parent.p_one >> kToMixer),
        LogisticMixer::kBias};
    const std::uint32_t p_one = mixer_.mix(inputs, static_cast<int>(mixer_set));
    const bool bit = channel.bit(value, ((1u << LogisticMixer::kProbabilityBits) - p_one) << kToMixer);
    model.update(bit);
    adapt(neighbourhood, bit);
    adapt(planar, bit);
    adapt(lateral, bit);
    adapt(parent, bit);
    mixer_.update(bit);
    return bit;
  }

  std::vector<FineState> neighbourhood_;
  std::vector<FineState> planar_;
  std::vector<FineState> lateral_;
  std::vector<FineState> parent_;
  std::vector<BitModel> shared_;
  LogisticMixer mixer_{16};
  std::array<std::uint8_t, (1u << 16 >> kBucketShift)> bucket_{};
};

}  // namespace sspc::engine
