#include "io/laz/laz_integer_coder.hpp"

#include <limits>
#include <string>

#include "error/error.hpp"

namespace sspc::io::laz {

IntegerCoder::IntegerCoder(std::uint32_t bits, std::uint32_t contexts, std::uint32_t bits_high,
                           std::uint32_t range)
    : contexts_(contexts), bits_high_(bits_high) {
  if (contexts == 0 || bits_high == 0 || bits_high > 11 || bits > 32) {
    throw Error(ErrorCode::Internal, "laz: integer coder of " + std::to_string(bits) +
                                         " bits, " + std::to_string(contexts) + " contexts");
  }
  if (range != 0) {
    // The corrector needs as many bits as the range, one fewer when the
    // range is a power of two.
    corr_bits_ = 0;
    for (std::uint32_t r = range; r != 0; r >>= 1) ++corr_bits_;
    if (range == (1u << (corr_bits_ - 1))) --corr_bits_;
    corr_range_ = range;
    corr_min_ = -static_cast<std::int32_t>(corr_range_ / 2);
    corr_max_ = static_cast<std::int32_t>(static_cast<std::uint32_t>(corr_min_) + corr_range_ - 1);
  } else if (bits != 0 && bits < 32) {
    corr_bits_ = bits;
    corr_range_ = 1u << bits;
    corr_min_ = -static_cast<std::int32_t>(corr_range_ / 2);
    corr_max_ = static_cast<std::int32_t>(static_cast<std::uint32_t>(corr_min_) + corr_range_ - 1);
  } else {
    corr_bits_ = 32;
    corr_range_ = 0;
    corr_min_ = std::numeric_limits<std::int32_t>::min();
    corr_max_ = std::numeric_limits<std::int32_t>::max();
  }
  build_models();
}

void IntegerCoder::build_models() {
  bit_models_.clear();
  corrector_.clear();
  bit_models_.reserve(contexts_);
  for (std::uint32_t i = 0; i < contexts_; ++i) bit_models_.emplace_back(corr_bits_ + 1);
  corrector_.reserve(corr_bits_);
  for (std::uint32_t i = 1; i <= corr_bits_; ++i) {
    corrector_.emplace_back(i <= bits_high_ ? 1u << i : 1u << bits_high_);
  }
  std::size_t words = 0;
  for (const auto& m : bit_models_) words += m.words();
  for (const auto& m : corrector_) words += m.words();
  // Left unset: each model writes its part when first used.
  model_words_ = std::make_unique_for_overwrite<std::uint32_t[]>(words);
  std::uint32_t* at = model_words_.get();
  for (auto* models : {&bit_models_, &corrector_}) {
    for (auto& m : *models) {
      m.use_storage(at);
      at += m.words();
    }
  }
  corrector_zero_.reset();
}

void IntegerCoder::reset() {
  for (auto& m : bit_models_) m.reset();
  for (auto& m : corrector_) m.reset();
  corrector_zero_.reset();
  k_ = 0;
}

std::int32_t IntegerCoder::decode(ArithmeticDecoder& in, std::int32_t predicted,
                                  std::uint32_t context) {
  if (context >= contexts_) {
    throw Error(ErrorCode::Internal, "laz: integer context " + std::to_string(context));
  }
  // All arithmetic in uint32: the format wraps, and a corrupt stream must
  // not reach signed overflow.
  std::uint32_t c;
  k_ = in.decode_symbol(bit_models_[context]);
  if (k_ == 0) {
    c = in.decode_bit(corrector_zero_);
  } else if (k_ < 32) {
    if (k_ <= bits_high_) {
      c = in.decode_symbol(corrector_[k_ - 1]);
    } else {
      const std::uint32_t k1 = k_ - bits_high_;
      c = in.decode_symbol(corrector_[k_ - 1]);
      c = (c << k1) | in.read_bits(k1);
    }
    // Back from [0, 2^k) to [-(2^k - 1), -2^(k-1)] or [2^(k-1) + 1, 2^k].
    if (c >= (1u << (k_ - 1))) {
      c += 1;
    } else {
      c -= (1u << k_) - 1;
    }
  } else {
    c = static_cast<std::uint32_t>(corr_min_);
  }
  std::uint32_t real = static_cast<std::uint32_t>(predicted) + c;
  if (corr_range_ != 0) {
    if (static_cast<std::int32_t>(real) < 0) {
      real += corr_range_;
    } else if (real >= corr_range_) {
      real -= corr_range_;
    }
  }
  return static_cast<std::int32_t>(real);
}

void IntegerCoder::encode(ArithmeticEncoder& out, std::int32_t predicted, std::int32_t real,
                          std::uint32_t context) {
  if (context >= contexts_) {
    throw Error(ErrorCode::Internal, "laz: integer context " + std::to_string(context));
  }
  std::int32_t corr = static_cast<std::int32_t>(static_cast<std::uint32_t>(real) -
                                                static_cast<std::uint32_t>(predicted));
  // Fold into [corr_min, corr_max]: the values wrap at the range.
  if (corr < corr_min_) {
    corr = static_cast<std::int32_t>(static_cast<std::uint32_t>(corr) + corr_range_);
  } else if (corr > corr_max_) {
    corr = static_cast<std::int32_t>(static_cast<std::uint32_t>(corr) - corr_range_);
  }
  const std::uint32_t c = static_cast<std::uint32_t>(corr);
  // k: the tightest [-(2^k - 1), 2^k] holding the corrector.
  std::uint32_t c1 = corr <= 0 ? 0u - c : c - 1;
  std::uint32_t k = 0;
  while (c1 != 0) {
    c1 >>= 1;
    ++k;
  }
  k_ = k;
  out.encode_symbol(bit_models_[context], k);
  if (k == 0) {
    out.encode_bit(corrector_zero_, c);
    return;
  }
  if (k == 32) return;  // only corr_min, all said by k
  const std::uint32_t v = corr < 0 ? c + ((1u << k) - 1) : c - 1;
  if (k <= bits_high_) {
    out.encode_symbol(corrector_[k - 1], v);
  } else {
    const std::uint32_t k1 = k - bits_high_;
    out.encode_symbol(corrector_[k - 1], v >> k1);
    out.write_bits(k1, v & ((1u << k1) - 1));
  }
}

}  // namespace sspc::io::laz
