#pragma once
// The two halves of attribute_coder.cpp, one per kind; the layout they
// share is at the top of attribute_coder.hpp. Only attribute_coder.cpp
// calls these: it has checked the sizes and the kind, and that the stream
// is not empty.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/attributes/attribute_coder.hpp"
#include "engine/attributes/coding_order.hpp"
#include "engine/coding/range_coder.hpp"

namespace sspc::engine::attribute_streams {

std::vector<std::uint8_t> encode_continuous(double step, const CodingOrder& order, std::span<const double> values,
                                            const AttributeReference& reference);
std::vector<double> decode_continuous(double step, const CodingOrder& order, std::span<const std::uint8_t> bytes,
                                      const std::string& context, const AttributeReference& reference);

std::vector<std::int64_t> reference_residuals(const CodingOrder& order, const AttributeReference& reference);

std::vector<std::uint8_t> encode_categorical(const CodingOrder& order, std::span<const double> values);
std::vector<double> decode_categorical(const CodingOrder& order, std::span<const std::uint8_t> bytes,
                                       const std::string& context);

// Throws Truncated when the decoder has read past its stream (a wrong value
// there is the consequence, not the cause), else Corrupted; both name the
// decoder's context.
[[noreturn]] void fail_range_part(const RangeDecoder& decoder, const std::string& what);
// Runs the decoding of a range-coded part, turning its Corrupted errors
// into Truncated when the decoder overran, then checks that the part ended
// exactly.
template <class Decode>
void decode_range_part(RangeDecoder& decoder, Decode&& decode);

// How often (in points) the decoding loops stop on an overrun.
inline constexpr std::size_t kOverrunCheckPeriod = 4096;

}  // namespace sspc::engine::attribute_streams

#include "error/error.hpp"

namespace sspc::engine::attribute_streams {

template <class Decode>
void decode_range_part(RangeDecoder& decoder, Decode&& decode) {
  try {
    decode();
  } catch (const Error& e) {
    if (e.code() == ErrorCode::Corrupted && decoder.overrun()) fail_range_part(decoder, e.what());
    throw;
  }
  if (decoder.overrun()) fail_range_part(decoder, "stream ends early");
  if (!decoder.at_exact_end()) fail_range_part(decoder, "stream length does not match its content");
}

}  // namespace sspc::engine::attribute_streams
