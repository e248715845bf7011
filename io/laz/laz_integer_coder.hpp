#pragma once
// LASzip's integer compressor, written from the LAZ specification: a
// corrector c = real - predicted, folded into `bits` bits, coded as its
// bit-length class k with a per-context symbol model, then the k low bits
// (the high ones by a model per k, the rest raw). Both directions share
// the models' layout, so encoder and decoder are one class used one way.
#include <cstdint>
#include <memory>
#include <vector>

#include "io/laz/laz_arithmetic_coder.hpp"

namespace sspc::io::laz {

class IntegerCoder {
 public:
  // bits: 1..32 of the values; contexts: how many model sets; bits_high: how
  // many of the k bits are modelled (the format uses 8); range: when not 0,
  // the values lie in [0, range) instead of 2^bits.
  IntegerCoder(std::uint32_t bits = 16, std::uint32_t contexts = 1,
               std::uint32_t bits_high = 8, std::uint32_t range = 0);
  // Fresh models, for the start of a chunk.
  void reset();
  std::int32_t decode(ArithmeticDecoder& in, std::int32_t predicted, std::uint32_t context = 0);
  void encode(ArithmeticEncoder& out, std::int32_t predicted, std::int32_t real,
              std::uint32_t context = 0);
  // The bit-length class k of the last value coded (some items use it as
  // a context for the next field).
  std::uint32_t k() const { return k_; }

 private:
  void build_models();
  // bits and range set the corrector's width below; they need no keeping.
  std::uint32_t contexts_, bits_high_;
  std::uint32_t corr_bits_, corr_range_;
  std::int32_t corr_min_, corr_max_;
  std::uint32_t k_ = 0;
  std::vector<ArithmeticSymbolModel> bit_models_;  // per context: the class k
  ArithmeticBitModel corrector_zero_;              // k = 0: the corrector is 0 or 1
  std::vector<ArithmeticSymbolModel> corrector_;   // k = 1..corr_bits: its high bits
  // The tables of all the symbol models above, in one block (one
  // allocation per coder, not per model).
  std::unique_ptr<std::uint32_t[]> model_words_;
};

}  // namespace sspc::io::laz
