#include "io/laz/laz_arithmetic_coder.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <span>
#include <string>

#include "error/error.hpp"

namespace sspc::io::laz {
namespace {

using coder_detail::kBitLengthShift;
using coder_detail::kMinLength;
using coder_detail::kSymbolLengthShift;
constexpr std::uint32_t kBitMaxCount = 1u << kBitLengthShift;
constexpr std::uint32_t kSymbolMaxCount = 1u << kSymbolLengthShift;
constexpr std::uint32_t kMaxLength = 0xFFFFFFFFu;

// The decoder table of an alphabet: 2^bits slots of the cumulative
// distribution's top bits for more than 16 symbols, none below.
struct TableGeometry {
  std::uint32_t size = 0, shift = 0;
};

constexpr TableGeometry table_geometry(std::uint32_t symbols) {
  if (symbols <= 16) return {};
  std::uint32_t table_bits = 3;
  while (symbols > (1u << (table_bits + 2))) ++table_bits;
  return {1u << table_bits, kSymbolLengthShift - table_bits};
}

// The cumulative distribution of `counts` (summing to `total`) in 15 bits,
// and the decoder table over it: the step every model update makes.
constexpr void build_distribution(std::uint32_t symbols, TableGeometry table, std::uint32_t total,
                                  const std::uint32_t* counts, std::uint32_t* distribution,
                                  std::uint32_t* decoder_table) {
  const std::uint32_t scale = 0x80000000u / total;
  std::uint32_t sum = 0;
  if (table.size == 0) {
    for (std::uint32_t k = 0; k < symbols; ++k) {
      distribution[k] = (scale * sum) >> (31 - kSymbolLengthShift);
      sum += counts[k];
    }
    return;
  }
  std::uint32_t s = 0;
  for (std::uint32_t k = 0; k < symbols; ++k) {
    distribution[k] = (scale * sum) >> (31 - kSymbolLengthShift);
    sum += counts[k];
    const std::uint32_t w = distribution[k] >> table.shift;
    while (s < w) decoder_table[++s] = k - 1;
  }
  decoder_table[0] = 0;
  while (s <= table.size) decoder_table[++s] = symbols - 1;
}

// A fresh model's distribution, counts (all 1) and decoder table, back to
// back as the model keeps them, built at compile time.
template <std::uint32_t Symbols>
constexpr auto initial_words() {
  constexpr TableGeometry table = table_geometry(Symbols);
  std::array<std::uint32_t, 2 * Symbols + (table.size != 0 ? table.size + 2 : 0)> words{};
  for (std::uint32_t k = 0; k < Symbols; ++k) words[Symbols + k] = 1;
  build_distribution(Symbols, table, Symbols, words.data() + Symbols, words.data(), words.data() + 2 * Symbols);
  return words;
}

template <std::uint32_t Symbols>
inline constexpr auto kInitialWords = initial_words<Symbols>();

// The fresh state of the alphabets the item codecs use most (integer
// coders' correctors of 1..8 bits and bit-length classes of 8, 16 and 32
// bits, byte and flag models), copied in rather than computed: a chunk's
// models start there, and a short chunk (a fuzz input, a small COPC
// node) spends most of its time starting them. Empty for other sizes.
std::span<const std::uint32_t> initial_words(std::uint32_t symbols) {
  switch (symbols) {
    case 2: return kInitialWords<2>;
    case 4: return kInitialWords<4>;
    case 8: return kInitialWords<8>;
    case 9: return kInitialWords<9>;
    case 16: return kInitialWords<16>;
    case 17: return kInitialWords<17>;
    case 32: return kInitialWords<32>;
    case 33: return kInitialWords<33>;
    case 64: return kInitialWords<64>;
    case 128: return kInitialWords<128>;
    case 256: return kInitialWords<256>;
    default: return {};
  }
}

}  // namespace

// --- models ---------------------------------------------------------------

ArithmeticBitModel::ArithmeticBitModel() { reset(); }

void ArithmeticBitModel::reset() {
  // Equiprobable, with frequent updates at first.
  bit_0_count_ = 1;
  bit_count_ = 2;
  bit_0_prob_ = 1u << (kBitLengthShift - 1);
  update_cycle_ = bits_until_update_ = 4;
}

void ArithmeticBitModel::update() {
  if ((bit_count_ += update_cycle_) > kBitMaxCount) {
    bit_count_ = (bit_count_ + 1) >> 1;
    bit_0_count_ = (bit_0_count_ + 1) >> 1;
    if (bit_0_count_ == bit_count_) ++bit_count_;
  }
  const std::uint32_t scale = 0x80000000u / bit_count_;
  bit_0_prob_ = (bit_0_count_ * scale) >> (31 - kBitLengthShift);
  update_cycle_ = (5 * update_cycle_) >> 2;
  if (update_cycle_ > 64) update_cycle_ = 64;
  bits_until_update_ = update_cycle_;
}

ArithmeticSymbolModel::ArithmeticSymbolModel(std::uint32_t symbols) : symbols_(symbols) {
  if (symbols < 2 || symbols > 2048) {
    throw Error(ErrorCode::Internal,
                "laz: a symbol model of " + std::to_string(symbols) + " symbols");
  }
  last_symbol_ = symbols - 1;
  // Alphabets above 16 symbols decode through a table of the cumulative
  // distribution's top bits; the search then only refines within a slot.
  const TableGeometry table = table_geometry(symbols);
  table_size_ = table.size;
  table_shift_ = table.shift;
}

ArithmeticSymbolModel::ArithmeticSymbolModel(const ArithmeticSymbolModel& other)
    : pending_(other.pending_),
      symbols_(other.symbols_),
      last_symbol_(other.last_symbol_),
      table_size_(other.table_size_),
      table_shift_(other.table_shift_),
      update_cycle_(other.update_cycle_),
      symbols_until_update_(other.symbols_until_update_),
      total_count_(other.total_count_) {
  if (other.distribution_ != nullptr) {
    allocate();
    std::copy_n(other.distribution_, words(), distribution_);
  }
}

ArithmeticSymbolModel& ArithmeticSymbolModel::operator=(const ArithmeticSymbolModel& other) {
  if (this != &other) *this = ArithmeticSymbolModel(other);
  return *this;
}

std::size_t ArithmeticSymbolModel::words() const {
  return 2 * std::size_t{symbols_} + (table_size_ != 0 ? table_size_ + 2 : 0);
}

void ArithmeticSymbolModel::allocate() {
  words_ = std::make_unique_for_overwrite<std::uint32_t[]>(words());
  point_into(words_.get());
}

void ArithmeticSymbolModel::use_storage(std::uint32_t* storage) {
  words_.reset();
  pending_ = true;
  point_into(storage);
}

void ArithmeticSymbolModel::point_into(std::uint32_t* base) {
  distribution_ = base;
  symbol_count_ = base + symbols_;
  decoder_table_ = symbol_count_ + symbols_;
}

void ArithmeticSymbolModel::initialise() {
  pending_ = false;
  if (distribution_ == nullptr) allocate();
  const std::span<const std::uint32_t> fresh = initial_words(symbols_);
  if (!fresh.empty()) {
    // What the update below computes, as computed at compile time.
    std::memcpy(distribution_, fresh.data(), fresh.size_bytes());
    total_count_ = symbols_;
  } else {
    total_count_ = 0;
    update_cycle_ = symbols_;
    std::fill_n(symbol_count_, symbols_, 1u);
    update();
  }
  symbols_until_update_ = update_cycle_ = (symbols_ + 6) >> 1;
}

void ArithmeticSymbolModel::update() {
  if ((total_count_ += update_cycle_) > kSymbolMaxCount) {
    total_count_ = 0;
    for (std::uint32_t k = 0; k < symbols_; ++k) total_count_ += (symbol_count_[k] = (symbol_count_[k] + 1) >> 1);
  }
  build_distribution(symbols_, {table_size_, table_shift_}, total_count_, symbol_count_, distribution_,
                     decoder_table_);
  update_cycle_ = (5 * update_cycle_) >> 2;
  const std::uint32_t max_cycle = (symbols_ + 6) << 3;
  if (update_cycle_ > max_cycle) update_cycle_ = max_cycle;
  symbols_until_update_ = update_cycle_;
}

ContextModels::ContextModels(std::size_t contexts, std::uint32_t symbols)
    : symbols_(symbols), slots_(contexts, 0) {}

ArithmeticSymbolModel& ContextModels::make(std::size_t context) {
  if (context >= slots_.size()) {
    throw Error(ErrorCode::Internal, "laz: model context " + std::to_string(context) + " of " +
                                         std::to_string(slots_.size()));
  }
  models_.emplace_back(symbols_);
  slots_[context] = static_cast<std::uint32_t>(models_.size());
  return models_.back();
}

void ContextModels::reset() {
  for (auto& m : models_) m.reset();
}

// --- decoder --------------------------------------------------------------

ArithmeticDecoder::ArithmeticDecoder(std::span<const std::uint8_t> bytes) : bytes_(bytes) {
  for (int i = 0; i < 4; ++i) value_ = (value_ << 8) | next_byte();
}

std::uint32_t ArithmeticDecoder::read_bits(unsigned bits) {
  if (bits == 0 || bits > 32) throw Error(ErrorCode::Internal, "laz: read of " + std::to_string(bits) + " raw bits");
  if (bits > 19) {
    const std::uint32_t low = read_short();
    const std::uint32_t high = read_bits(bits - 16);
    return (high << 16) | low;
  }
  const std::uint32_t sym = value_ / (length_ >>= bits);
  value_ -= length_ * sym;
  if (length_ < kMinLength) renormalize();
  // A corrupt stream can give a quotient past the field; keep the width.
  return sym & ((1u << bits) - 1);
}

std::uint32_t ArithmeticDecoder::read_short() {
  const std::uint32_t sym = value_ / (length_ >>= 16);
  value_ -= length_ * sym;
  if (length_ < kMinLength) renormalize();
  return sym & 0xFFFFu;
}

std::uint32_t ArithmeticDecoder::read_int() {
  const std::uint32_t low = read_short();
  const std::uint32_t high = read_short();
  return (high << 16) | low;
}

std::uint64_t ArithmeticDecoder::read_int64() {
  const std::uint64_t low = read_int();
  const std::uint64_t high = read_int();
  return (high << 32) | low;
}

// --- encoder --------------------------------------------------------------

ArithmeticEncoder::ArithmeticEncoder() { out_.reserve(1 << 16); }

void ArithmeticEncoder::propagate_carry() {
  // The carry runs back over the bytes already out: 0xFF becomes 0 and
  // the first byte below 0xFF takes the one. A stream starts below
  // 0xFF.. (base < 2^32), so the run always ends inside out_.
  for (std::size_t i = out_.size(); i-- > 0;) {
    if (out_[i] != 0xFF) {
      ++out_[i];
      return;
    }
    out_[i] = 0;
  }
}

void ArithmeticEncoder::renormalize() {
  do {
    out_.push_back(static_cast<std::uint8_t>(base_ >> 24));
    base_ <<= 8;
  } while ((length_ <<= 8) < kMinLength);
}

void ArithmeticEncoder::encode_bit(ArithmeticBitModel& m, std::uint32_t bit) {
  const std::uint32_t x = m.bit_0_prob_ * (length_ >> kBitLengthShift);
  if (bit == 0) {
    length_ = x;
    ++m.bit_0_count_;
  } else {
    const std::uint32_t init_base = base_;
    base_ += x;
    length_ -= x;
    if (init_base > base_) propagate_carry();
  }
  if (length_ < kMinLength) renormalize();
  if (--m.bits_until_update_ == 0) m.update();
}

void ArithmeticEncoder::encode_symbol(ArithmeticSymbolModel& m, std::uint32_t sym) {
  m.ready();
  if (sym > m.last_symbol_) {
    throw Error(ErrorCode::Internal, "laz: symbol " + std::to_string(sym) + " of a " +
                                         std::to_string(m.symbols_) + "-symbol model");
  }
  const std::uint32_t init_base = base_;
  if (sym == m.last_symbol_) {
    const std::uint32_t x = m.distribution_[sym] * (length_ >> kSymbolLengthShift);
    base_ += x;
    length_ -= x;
  } else {
    const std::uint32_t x = m.distribution_[sym] * (length_ >>= kSymbolLengthShift);
    base_ += x;
    length_ = m.distribution_[sym + 1] * length_ - x;
  }
  if (init_base > base_) propagate_carry();
  if (length_ < kMinLength) renormalize();
  ++m.symbol_count_[sym];
  if (--m.symbols_until_update_ == 0) m.update();
}

void ArithmeticEncoder::write_bits(unsigned bits, std::uint32_t value) {
  if (bits == 0 || bits > 32) throw Error(ErrorCode::Internal, "laz: write of " + std::to_string(bits) + " raw bits");
  if (bits > 19) {
    write_short(value & 0xFFFFu);
    value >>= 16;
    bits -= 16;
  }
  value &= (1u << bits) - 1;
  const std::uint32_t init_base = base_;
  base_ += value * (length_ >>= bits);
  if (init_base > base_) propagate_carry();
  if (length_ < kMinLength) renormalize();
}

void ArithmeticEncoder::write_short(std::uint32_t value) {
  const std::uint32_t init_base = base_;
  base_ += (value & 0xFFFFu) * (length_ >>= 16);
  if (init_base > base_) propagate_carry();
  if (length_ < kMinLength) renormalize();
}

void ArithmeticEncoder::write_int(std::uint32_t value) {
  write_short(value & 0xFFFFu);
  write_short(value >> 16);
}

void ArithmeticEncoder::write_int64(std::uint64_t value) {
  write_int(static_cast<std::uint32_t>(value));
  write_int(static_cast<std::uint32_t>(value >> 32));
}

std::vector<std::uint8_t> ArithmeticEncoder::finish() {
  // One or two more bytes pin the final interval; the zeros after them
  // are what the decoder reads ahead, so it never runs past the stream.
  const std::uint32_t init_base = base_;
  bool another_byte = true;
  if (length_ > 2 * kMinLength) {
    base_ += kMinLength;
    length_ = kMinLength >> 1;
  } else {
    base_ += kMinLength >> 1;
    length_ = kMinLength >> 9;
    another_byte = false;
  }
  if (init_base > base_) propagate_carry();
  renormalize();
  out_.push_back(0);
  out_.push_back(0);
  if (another_byte) out_.push_back(0);
  length_ = kMaxLength;
  base_ = 0;
  return std::move(out_);
}

}  // namespace sspc::io::laz
