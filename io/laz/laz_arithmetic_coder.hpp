#pragma once
// The adaptive arithmetic coder of the LASzip (LAZ) format, written from
// its published specification: a 32-bit range coder with byte output,
// adaptive binary models and adaptive multi-symbol models whose
// frequencies are rescaled at a growing update interval. Bit-exact with
// the format: a LAZ file's chunks are streams of this coder.
//
// The decoder reads only `bytes` and never past them: a stream that ends
// early reads as zeros there, and the caller judges the outcome (a point
// record's fields) against the format; the decoder itself only throws for
// a model used out of range (Internal).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace sspc::io::laz {

class ArithmeticBitModel {
 public:
  ArithmeticBitModel();
  void reset();

 private:
  friend class ArithmeticDecoder;
  friend class ArithmeticEncoder;
  void update();
  std::uint32_t update_cycle_, bits_until_update_;
  std::uint32_t bit_0_prob_, bit_0_count_, bit_count_;
};

class ArithmeticSymbolModel {
 public:
  // symbols: 2..2048, as the format allows.
  explicit ArithmeticSymbolModel(std::uint32_t symbols);
  ArithmeticSymbolModel(const ArithmeticSymbolModel& other);
  ArithmeticSymbolModel& operator=(const ArithmeticSymbolModel& other);
  ArithmeticSymbolModel(ArithmeticSymbolModel&&) noexcept = default;
  ArithmeticSymbolModel& operator=(ArithmeticSymbolModel&&) noexcept = default;
  ~ArithmeticSymbolModel() = default;
  // Back to the initial distribution, which is built when the model is
  // next used: an item coder holds hundreds of models, most of which a
  // small chunk (COPC's, a fuzz input's) never touches. The tables stay
  // allocated, so a reader's later chunks allocate nothing.
  void reset() { pending_ = true; }
  std::uint32_t symbols() const { return symbols_; }
  // Words the model's tables take (its distribution, counts and table).
  std::size_t words() const;
  // Makes the model keep its tables in `storage` (words() of them, owned
  // by the caller and alive as long as the model) rather than in a block
  // of its own: a coder of many models gives them one block. A copy of
  // the model has a block of its own again.
  void use_storage(std::uint32_t* storage);

 private:
  friend class ArithmeticDecoder;
  friend class ArithmeticEncoder;
  void ready() {
    if (pending_) initialise();
  }
  void initialise();
  void update();
  void allocate();  // the model's own block of the three, on first use
  void point_into(std::uint32_t* base);
  bool pending_ = true;
  std::uint32_t symbols_;
  std::uint32_t last_symbol_, table_size_, table_shift_;
  std::uint32_t update_cycle_ = 0, symbols_until_update_ = 0, total_count_ = 0;
  std::unique_ptr<std::uint32_t[]> words_;  // the model's own block; null until first use, or given storage
  std::uint32_t* distribution_ = nullptr;
  std::uint32_t* symbol_count_ = nullptr;
  std::uint32_t* decoder_table_ = nullptr;
};

// Models of one alphabet indexed by a context (the previous value of a
// field), each made on first use, as the format makes them, in one vector
// that grows with the contexts a file uses (a handful in most). A model
// is used at once and never kept across another context's first use.
// reset() puts every model made back to its initial distribution.
class ContextModels {
 public:
  ContextModels(std::size_t contexts, std::uint32_t symbols);
  // The model of `context` (below the count given, else Internal).
  ArithmeticSymbolModel& operator[](std::size_t context) {
    if (context < slots_.size() && slots_[context] != 0) return models_[slots_[context] - 1];
    return make(context);
  }
  void reset();

 private:
  ArithmeticSymbolModel& make(std::size_t context);
  std::uint32_t symbols_;
  std::vector<std::uint32_t> slots_;  // 1 + the model's index in models_, 0: not made
  std::vector<ArithmeticSymbolModel> models_;
};

class ArithmeticDecoder {
 public:
  // Starts decoding `bytes` (the first four are the initial value).
  explicit ArithmeticDecoder(std::span<const std::uint8_t> bytes);
  std::uint32_t decode_bit(ArithmeticBitModel& model);
  std::uint32_t decode_symbol(ArithmeticSymbolModel& model);
  std::uint32_t read_bits(unsigned bits);  // 1..32 raw bits
  std::uint32_t read_short();              // 16 raw bits
  std::uint32_t read_int();                // 32 raw bits
  std::uint64_t read_int64();              // 64 raw bits
  // Bytes consumed so far (at most bytes.size() + the 4 a stream ends with).
  std::size_t position() const { return position_; }
  // True when the coder has asked for bytes past the end of `bytes`.
  bool overran() const { return overran_; }

 private:
  std::uint8_t next_byte();
  void renormalize();
  std::span<const std::uint8_t> bytes_;
  std::size_t position_ = 0;
  bool overran_ = false;
  std::uint32_t value_ = 0, length_ = 0xFFFFFFFFu;
};

class ArithmeticEncoder {
 public:
  ArithmeticEncoder();
  void encode_bit(ArithmeticBitModel& model, std::uint32_t bit);
  void encode_symbol(ArithmeticSymbolModel& model, std::uint32_t symbol);
  void write_bits(unsigned bits, std::uint32_t value);  // 1..32 raw bits
  void write_short(std::uint32_t value);
  void write_int(std::uint32_t value);
  void write_int64(std::uint64_t value);
  // Flushes the coder and returns its bytes; the encoder is then spent.
  std::vector<std::uint8_t> finish();

 private:
  void propagate_carry();
  void renormalize();
  std::vector<std::uint8_t> out_;
  std::uint32_t base_ = 0, length_ = 0xFFFFFFFFu;
};

// The coder's fixed-point layout, as the format defines it: binary models
// keep probabilities in 13 bits, symbol models distributions in 15 bits,
// and the interval length is renormalized below 2^24.
namespace coder_detail {
inline constexpr std::uint32_t kBitLengthShift = 13;
inline constexpr std::uint32_t kSymbolLengthShift = 15;
inline constexpr std::uint32_t kMinLength = 0x01000000u;
}  // namespace coder_detail

// The decoder's per-symbol steps are inline: they are most of a LAZ
// decode's time.
inline std::uint8_t ArithmeticDecoder::next_byte() {
  if (position_ < bytes_.size()) return bytes_[position_++];
  // Past the end reads as zeros; the caller sees overran() and rejects
  // the stream, so a short chunk never reads foreign memory.
  ++position_;
  overran_ = true;
  return 0;
}

inline void ArithmeticDecoder::renormalize() {
  do {
    value_ = (value_ << 8) | next_byte();
  } while ((length_ <<= 8) < coder_detail::kMinLength);
}

inline std::uint32_t ArithmeticDecoder::decode_bit(ArithmeticBitModel& m) {
  const std::uint32_t x = m.bit_0_prob_ * (length_ >> coder_detail::kBitLengthShift);
  const std::uint32_t bit = value_ >= x;
  if (bit == 0) {
    length_ = x;
    ++m.bit_0_count_;
  } else {
    value_ -= x;
    length_ -= x;
  }
  if (length_ < coder_detail::kMinLength) renormalize();
  if (--m.bits_until_update_ == 0) m.update();
  return bit;
}

inline std::uint32_t ArithmeticDecoder::decode_symbol(ArithmeticSymbolModel& m) {
  m.ready();
  std::uint32_t n, sym, x, y = length_;
  if (m.table_size_ != 0) {
    const std::uint32_t dv = value_ / (length_ >>= coder_detail::kSymbolLengthShift);
    std::uint32_t t = dv >> m.table_shift_;
    // Only a corrupt stream puts the value past the interval; clamping
    // keeps the look-up inside the table (the symbol is then garbage,
    // which the item codecs tolerate).
    if (t > m.table_size_) t = m.table_size_;
    sym = m.decoder_table_[t];
    n = m.decoder_table_[t + 1] + 1;
    while (n > sym + 1) {
      const std::uint32_t k = (sym + n) >> 1;
      if (m.distribution_[k] > dv) {
        n = k;
      } else {
        sym = k;
      }
    }
    x = m.distribution_[sym] * length_;
    if (sym != m.last_symbol_) y = m.distribution_[sym + 1] * length_;
  } else {
    x = sym = 0;
    length_ >>= coder_detail::kSymbolLengthShift;
    n = m.symbols_;
    std::uint32_t k = n >> 1;
    do {
      const std::uint32_t z = length_ * m.distribution_[k];
      if (z > value_) {
        n = k;
        y = z;
      } else {
        sym = k;
        x = z;
      }
    } while ((k = (sym + n) >> 1) != sym);
  }
  value_ -= x;
  length_ = y - x;
  if (length_ < coder_detail::kMinLength) renormalize();
  ++m.symbol_count_[sym];
  if (--m.symbols_until_update_ == 0) m.update();
  return sym;
}

}  // namespace sspc::io::laz
