#pragma once
// Coding of one per-point attribute of a tile, on the tile's decoded points,
// in the order and with the predictors of a CodingOrder built from those
// points (coding_order.hpp), so the decoder needs nothing but the decoded
// positions, the attribute's AttributeCoding and the stream.
//
// Values are doubles (the io layer converts native types). A Continuous
// attribute (intensity, colour, GPS time) is quantised to q = round(v/step),
// |q| <= 2^61, and decodes to exactly q * step, so within step/2 of v. A
// Categorical attribute (classification, return number, point source) is
// coded exactly, any double (bit pattern) included.
//
// Stream layout, one stream per attribute and tile (little-endian; varint =
// unsigned LEB128, svarint = zigzag then LEB128, as engine/coding/
// byte_stream.hpp). A tile of zero points has an empty stream (0 bytes).
// Otherwise the first byte is the scheme id; a decoder refuses ids it does
// not know (Corrupted), so new schemes never change the meaning of old
// streams, and the ids of the two kinds are disjoint so a stream read with
// the wrong kind fails cleanly.
//
//   u8 scheme
//   Continuous
//     0  Constant         svarint q: every point decodes to q * step.
//     1  Weighted         svarint q_min, varint q_span (1 to 2^62,
//                         q_min + q_span <= 2^61 and q_min >= -2^61),
//                         then the residual part: every point predicted by
//                         the inverse squared distance weighted mean of
//                         its predictors (below).
//     2  Nearest          as 1, every point predicted by its nearest
//                         predictor: large values on small steps such as
//                         GPS time, whose weighted mean helps little.
//     3  Referenced       as 1, then i8 gain g (sixteenths, not 0), and
//                         every prediction of scheme 1 shifted by
//                         llround(g / 16 * o) for o the reference
//                         attribute's own scheme 1 residual at that point
//                         times its step over this one's (below): colour
//                         channels after the first.
//     4  Recurring        as 2, each residual coded through the move-to-
//                         front table of recurring_residuals.hpp (its new
//                         values with the ResidualModel of the point's
//                         context): GPS time, whose gaps to a neighbour's
//                         recur.
//   Categorical
//     16 Constant         f64 value: every point decodes to it.
//     17 Palette          varint P (2 to min(65536, point count)), u8 form,
//                         the P palette entries, then the symbol part.
//                         form 0 (all entries integers of magnitude <= 2^53,
//                         no -0.0): svarint first entry, then P - 1 varints,
//                         each entry minus the previous minus 1 (entries
//                         strictly increase). form 1: P f64, their bit
//                         patterns strictly increasing as u64.
//
// The residual / symbol part is one range-coded stream (engine/coding/
// range_coder.hpp, adaptive bits of bit_model.hpp, bit trees of
// integer_models.hpp) running to the last byte of the attribute stream,
// which must end exactly where its last symbol does. Points go in coding
// order, and predictors are those of coding_order.hpp (lattice, Morton
// sort, window search).
//   Residual part: for each point, r = q - prediction through the
//   ResidualModel (residual_model.hpp) of context 0 when the point has no
//   predictor, else 1 + min(bit_width(max - min of its predictors' q), 14).
//   Prediction: with no predictor, q_min + floor(q_span / 2); scheme 2, q of
//   the nearest predictor; scheme 1, b + llround(sum_k w_k (q_k - b) /
//   sum_k w_k) with b the nearest predictor's q and w_k = 1 / max(1, d_k)
//   for d_k its squared lattice distance (IEEE doubles, summed nearest
//   first, no contraction), clamped to [q_min, q_min + q_span]; scheme 3,
//   that plus the shift (the shift clamped to +-2^62 first), clamped
//   again. Every decoded q must lie in [q_min, q_min + q_span].
//   Scheme 3 shift: llround(c) with c = (g / 16.0) * o clamped to
//   [-2^62, 2^62], o = double(r - p_r) * (step_ref / step), where r is the
//   reference quantised as its own encoder does (llround(v / step_ref)) and
//   p_r scheme 1's prediction from r at the same predictors (unclamped);
//   o = 0 at the first point. Scheme 3 contexts: the spread context plus
//   16 * min(bit_width(floor(min(|c|, 1e6) + 0.5)), 3).
//   Symbol part: the predictors' symbols vote; c1 has the most votes (ties:
//   the nearest), c2 the most among the others (ties: the nearest). With no
//   predictor, the symbol is coded alone in a bit tree of bit_width(P - 1)
//   bits (context "none"). Otherwise a flag, 0 for "symbol == c1" (context: the
//   vote pattern (number of predictors, votes of c1), times c1 when
//   P <= 16); if not, and c2 exists, a flag, 0 for "symbol == c2" (context: the
//   vote pattern); if neither, the symbol in a bit tree (one per c1 when
//   P <= 32, else one shared), which must be < P and differ from c1 and c2.
//
// Errors of decode_attribute, each naming `context`: Truncated when the
// stream ends before its content does, Corrupted when its bytes contradict
// the layout (unknown scheme, values out of the declared range, bytes left
// over), LimitExceeded when a declared count is over a limit above;
// InvalidArgument when the caller's coding, order and point count disagree.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/attributes/coding_order.hpp"

namespace sspc::engine {

enum class AttributeKind : std::uint8_t { Continuous = 0, Categorical = 1 };

struct AttributeCoding {
  AttributeKind kind = AttributeKind::Continuous;
  // Continuous only: the quantisation step (finite, > 0). Categorical
  // attributes ignore it.
  double step = 1;
};

// The scheme ids of the layout above.
enum class AttributeScheme : std::uint8_t {
  ContinuousConstant = 0,
  ContinuousWeighted = 1,
  ContinuousNearest = 2,
  ContinuousReferenced = 3,
  ContinuousRecurring = 4,
  CategoricalConstant = 16,
  CategoricalPalette = 17,
};

// Limits of the layout above.
inline constexpr std::int64_t kMaxQuantisedMagnitude = std::int64_t{1} << 61;
inline constexpr std::uint32_t kMaxPaletteSize = 65536;

// A continuous attribute of the same tile coded before this one, whose
// prediction residuals predict this one's (scheme 3): green for red and
// blue. Its values are the ones given to its encoder or, equally, the ones
// its decoder returned (the same integers as long as |v / step| < 2^50);
// the encoder and the decoder of the dependent attribute must be given the
// same reference. Empty values: none.
struct AttributeReference {
  AttributeCoding coding;
  std::span<const double> values;
  // Optional: reference_residuals() of these values in the coding order the
  // dependent attribute is coded in, so that red and blue, which share
  // green, do not each work them out again. Empty: worked out from values.
  std::span<const std::int64_t> residuals = {};
};

// Per position of `order`, the reference's quantised value (llround(v /
// step)) less scheme 1's prediction of it from the earlier ones, unclamped;
// 0 at the first position. What scheme 3 scales by its gain. InvalidArgument
// as encode_attribute, or when the reference is not continuous with a value
// per point.
std::vector<std::int64_t> reference_residuals(const CodingOrder& order, const AttributeReference& reference);

// values: one per decoded point, by point index (not coding order); as many
// as order.size(). InvalidArgument for a bad step, a non-finite continuous
// value, |v / step| past 2^61, or more than 65536 distinct categorical values.
// The encoder keeps the smallest of the schemes that fit. A reference is
// used by continuous attributes only (InvalidArgument if it is not
// continuous with a value per point).
std::vector<std::uint8_t> encode_attribute(const AttributeCoding& coding, const CodingOrder& order,
                                           std::span<const double> values, const AttributeReference& reference = {});

// The values, by point index, of point_count points (== order.size()).
// A scheme 3 stream without a reference is Corrupted.
std::vector<double> decode_attribute(const AttributeCoding& coding, const CodingOrder& order,
                                     std::span<const std::uint8_t> bytes, std::size_t point_count,
                                     const std::string& context, const AttributeReference& reference = {});

// The stream of an attribute whose every point holds `value`, as
// encode_attribute writes it then (the constant scheme: the same bytes
// whatever the point count, so no coding order is needed). InvalidArgument
// as encode_attribute.
std::vector<std::uint8_t> encode_uniform_attribute(const AttributeCoding& coding, double value);

// The value of every point of a non-empty stream in the constant scheme of
// its kind, checked as decode_attribute checks it; none for another scheme
// (whose points need a coding order).
std::optional<double> uniform_attribute_value(const AttributeCoding& coding, std::span<const std::uint8_t> bytes,
                                              const std::string& context);

// The coarsest step base_step * 2^k (k >= 0, at most 2^20) whose uniform
// quantisation noise, step^2 / 12, stays within `share` of transfer_mse:
// pass the mse() of nearest-neighbour transfer (AttributeTransfer::measure)
// to spend no bits on precision the resampled geometry cannot hold. With
// share 1/8 the coded error stays within about 0.5 dB of the transfer's.
// base_step when transfer_mse is not positive. InvalidArgument for a
// base_step or share that is not finite and positive.
double suggested_step(double base_step, double transfer_mse, double share = 1.0 / 8);

// The scheme a non-empty stream says it uses (its first byte, unchecked),
// for reports.
const char* attribute_scheme_name(std::uint8_t scheme);

}  // namespace sspc::engine
