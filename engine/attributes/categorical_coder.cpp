// Categorical attributes: a per-tile palette of the distinct values, then
// each point's palette index against the votes of its predictors (layout:
// attribute_coder.hpp).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>

#include "engine/attributes/attribute_coder.hpp"
#include "engine/attributes/attribute_streams.hpp"
#include "engine/coding/byte_stream.hpp"
#include "engine/coding/integer_models.hpp"
#include "error/error.hpp"

namespace sspc::engine::attribute_streams {
namespace {

constexpr std::uint32_t kNoSymbol = ~std::uint32_t{0};
constexpr std::uint32_t kPerSymbolFlagLimit = 16;  // c1 joins the flag context up to this palette size
constexpr std::uint32_t kPerSymbolTreeLimit = 32;  // one escape tree per c1 up to this palette size
constexpr std::size_t kVotePatterns = 6;           // (predictors, votes of c1)
constexpr std::size_t kSecondPatterns = 3;
constexpr double kMaxPaletteInteger = 9007199254740992.0;  // 2^53

enum class PaletteForm : std::uint8_t { Integers = 0, Doubles = 1 };

std::uint64_t bits_of(double v) { return std::bit_cast<std::uint64_t>(v); }

bool is_palette_integer(double v) {
  return std::isfinite(v) && std::fabs(v) <= kMaxPaletteInteger && std::trunc(v) == v &&
         !(v == 0 && std::signbit(v));
}

// The candidates of one point: c1, c2 (or kNoSymbol) and the contexts their
// flags use.
struct Vote {
  std::uint32_t first = kNoSymbol;
  std::uint32_t second = kNoSymbol;
  std::size_t first_pattern = 0;
  std::size_t second_pattern = 0;
};

// vote() of three predictors holding s0, s1, s2 (nearest first), spelled
// out: most points have three, and the general loop's branches on the data
// mispredicted there.
inline Vote vote_of_three(std::uint32_t s0, std::uint32_t s1, std::uint32_t s2) {
  Vote v;
  if (s0 == s1) {
    v.first = s0;
    if (s2 == s0) {
      v.first_pattern = 3;  // (3,3)
      return v;
    }
    v.second = s2;
    v.first_pattern = 4, v.second_pattern = 1;  // (3,2), then (3: 2,1)
    return v;
  }
  if (s0 == s2 || s1 == s2) {
    // Two votes for s2's value; the other is the second.
    v.first = s2;
    v.second = s0 == s2 ? s1 : s0;
    v.first_pattern = 4, v.second_pattern = 1;
    return v;
  }
  // Three candidates of one vote: the nearest first, the next nearest second.
  v.first = s0;
  v.second = s1;
  v.first_pattern = 5, v.second_pattern = 2;  // (3,1), then (3: 1,1)
  return v;
}

Vote vote(std::span<const Predictor> preds, std::span<const std::uint32_t> symbols) {
  if (preds.size() == 3)
    return vote_of_three(symbols[preds[0].position], symbols[preds[1].position], symbols[preds[2].position]);
  std::uint32_t candidate[3];
  int votes[3] = {0, 0, 0};
  int distinct = 0;
  for (const Predictor& k : preds) {
    const std::uint32_t s = symbols[k.position];
    int c = 0;
    while (c < distinct && candidate[c] != s) ++c;
    if (c == distinct) candidate[distinct++] = s;
    ++votes[c];
  }
  // Candidates are in order of first sight, nearest first: a strict
  // comparison keeps the nearest among equal votes.
  int best = 0;
  for (int c = 1; c < distinct; ++c)
    if (votes[c] > votes[best]) best = c;
  int second = -1;
  for (int c = 0; c < distinct; ++c)
    if (c != best && (second < 0 || votes[c] > votes[second])) second = c;
  Vote v;
  v.first = candidate[best];
  const std::size_t m = preds.size();
  // (1,1) (2,2) (2,1) (3,3) (3,2) (3,1)
  v.first_pattern = m == 1 ? 0 : m == 2 ? (votes[best] == 2 ? 1 : 2) : 3 + static_cast<std::size_t>(3 - votes[best]);
  if (second >= 0) {
    v.second = candidate[second];
    // (2: 1,1) (3: 2,1) (3: 1,1)
    v.second_pattern = m == 2 ? 0 : votes[best] == 2 ? 1 : 2;
  }
  return v;
}

// The adaptive state of the symbol part, the same on both sides.
class SymbolContexts {
 public:
  explicit SymbolContexts(std::uint32_t palette_size)
      : size_(palette_size),
        flag_symbols_(palette_size <= kPerSymbolFlagLimit ? palette_size : 1),
        first_(kVotePatterns * flag_symbols_),
        second_(kSecondPatterns) {
    const int bits = std::bit_width(palette_size - 1);
    const std::size_t trees = 1 + (palette_size <= kPerSymbolTreeLimit ? palette_size : 1);
    trees_.assign(trees, BitTreeModel(bits));
  }

  std::uint32_t size() const { return size_; }
  BitModel& first_flag(const Vote& v) {
    return first_[v.first_pattern * flag_symbols_ + (flag_symbols_ > 1 ? v.first : 0)];
  }
  BitModel& second_flag(const Vote& v) { return second_[v.second_pattern]; }
  BitTreeModel& lone_tree() { return trees_[0]; }
  BitTreeModel& escape_tree(const Vote& v) { return trees_[trees_.size() > 2 ? 1 + v.first : 1]; }

 private:
  std::uint32_t size_;
  std::uint32_t flag_symbols_;
  std::vector<BitModel> first_;
  std::vector<BitModel> second_;
  std::vector<BitTreeModel> trees_;  // [0]: no predictor; then per c1, or one shared
};

void write_palette(ByteWriter& w, std::span<const double> palette, PaletteForm form) {
  w.write_varint(palette.size());
  w.write_u8(static_cast<std::uint8_t>(form));
  if (form == PaletteForm::Doubles) {
    for (const double v : palette) w.write_f64(v);
    return;
  }
  auto previous = static_cast<std::int64_t>(palette[0]);
  w.write_signed_varint(previous);
  for (std::size_t k = 1; k < palette.size(); ++k) {
    const auto v = static_cast<std::int64_t>(palette[k]);
    w.write_varint(static_cast<std::uint64_t>(v - previous - 1));
    previous = v;
  }
}

std::vector<double> read_palette(ByteReader& r, std::size_t point_count) {
  const std::uint64_t size = r.read_count(kMaxPaletteSize, "palette size");
  if (size < 2 || size > point_count) {
    throw Error(ErrorCode::Corrupted, r.context() + ": palette of " + std::to_string(size) + " values for " +
                                          std::to_string(point_count) + " points");
  }
  const auto form = static_cast<PaletteForm>(r.read_u8());
  // Each entry takes one byte at least: checked before allocating.
  if (r.remaining() < size) throw Error(ErrorCode::Truncated, r.context() + ": palette ends early");
  std::vector<double> palette(size);
  if (form == PaletteForm::Doubles) {
    for (std::size_t k = 0; k < size; ++k) {
      palette[k] = r.read_f64();
      if (k > 0 && bits_of(palette[k]) <= bits_of(palette[k - 1])) {
        throw Error(ErrorCode::Corrupted, r.context() + ": palette entries out of order");
      }
    }
    return palette;
  }
  if (form != PaletteForm::Integers) {
    throw Error(ErrorCode::Corrupted,
                r.context() + ": unknown palette form " + std::to_string(static_cast<unsigned>(form)));
  }
  const auto limit = static_cast<std::int64_t>(kMaxPaletteInteger);
  std::int64_t value = r.read_signed_varint();
  for (std::size_t k = 0;; ++k) {
    if (value < -limit || value > limit) {
      throw Error(ErrorCode::Corrupted, r.context() + ": palette entry past 2^53");
    }
    palette[k] = static_cast<double>(value);
    if (k + 1 == size) break;
    const std::uint64_t gap = r.read_varint();
    if (gap >= static_cast<std::uint64_t>(2 * limit)) {
      throw Error(ErrorCode::Corrupted, r.context() + ": palette entry past 2^53");
    }
    value += static_cast<std::int64_t>(gap) + 1;
  }
  return palette;
}

// The distinct bit patterns of `values`, ascending. A set of the patterns
// seen rather than a sort of all of them: a tile's categorical field holds
// a few values at its 100,000 points, and sorting them all was 2.5 % of
// autzen's encode.
std::vector<std::uint64_t> distinct_bit_patterns(std::span<const double> values) {
  // Open addressing, linear probing, kept under half full.
  std::size_t capacity = 64;
  std::vector<std::uint64_t> slot(capacity);
  std::vector<std::uint8_t> used(capacity, 0);
  std::vector<std::uint64_t> distinct;
  const auto home = [&](std::uint64_t key) {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 32) & (capacity - 1);
  };
  const auto place = [&](std::uint64_t key) {
    std::size_t at = home(key);
    while (used[at] && slot[at] != key) at = (at + 1) & (capacity - 1);
    if (used[at]) return false;
    used[at] = 1, slot[at] = key;
    return true;
  };
  std::uint64_t previous = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::uint64_t key = bits_of(values[i]);
    if (i > 0 && key == previous) continue;  // runs of one value are common
    previous = key;
    if (!place(key)) continue;
    distinct.push_back(key);
    if (2 * distinct.size() > capacity) {
      capacity *= 4;
      slot.assign(capacity, 0);
      used.assign(capacity, 0);
      for (const std::uint64_t d : distinct) place(d);
    }
  }
  std::sort(distinct.begin(), distinct.end());
  return distinct;
}

}  // namespace

std::vector<std::uint8_t> encode_categorical(const CodingOrder& order, std::span<const double> values) {
  const std::size_t n = order.size();
  // Distinct values by bit pattern, so -0.0 and NaN payloads stay apart.
  const std::vector<std::uint64_t> distinct = distinct_bit_patterns(values);
  ByteWriter w;
  if (distinct.size() == 1) {
    w.write_u8(static_cast<std::uint8_t>(AttributeScheme::CategoricalConstant));
    w.write_f64(values[0]);
    return w.take();
  }
  if (distinct.size() > kMaxPaletteSize) {
    throw Error(ErrorCode::InvalidArgument, "attribute coder: " + std::to_string(distinct.size()) +
                                                " distinct categorical values in a tile, over 65536");
  }
  std::vector<double> palette(distinct.size());
  for (std::size_t k = 0; k < palette.size(); ++k) palette[k] = std::bit_cast<double>(distinct[k]);
  const bool integers = std::all_of(palette.begin(), palette.end(), is_palette_integer);
  if (integers) std::sort(palette.begin(), palette.end());
  const PaletteForm form = integers ? PaletteForm::Integers : PaletteForm::Doubles;
  // Palette index by bit pattern.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> index(palette.size());
  for (std::size_t k = 0; k < palette.size(); ++k) index[k] = {bits_of(palette[k]), static_cast<std::uint32_t>(k)};
  std::sort(index.begin(), index.end());
  std::vector<std::uint32_t> symbols(n);
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint64_t key = bits_of(values[order.point(p)]);
    const auto at = std::lower_bound(index.begin(), index.end(), std::make_pair(key, std::uint32_t{0}));
    symbols[p] = at->second;
  }

  w.write_u8(static_cast<std::uint8_t>(AttributeScheme::CategoricalPalette));
  write_palette(w, palette, form);
  SymbolContexts models(static_cast<std::uint32_t>(palette.size()));
  RangeEncoder enc;
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint32_t s = symbols[p];
    const std::span<const Predictor> preds = order.predictors(p);
    if (preds.empty()) {
      models.lone_tree().encode(enc, s);
      continue;
    }
    const Vote v = vote(preds, symbols);
    enc.encode(s != v.first, models.first_flag(v));
    if (s == v.first) continue;
    if (v.second != kNoSymbol) {
      enc.encode(s != v.second, models.second_flag(v));
      if (s == v.second) continue;
    }
    models.escape_tree(v).encode(enc, s);
  }
  w.write_bytes(enc.finish());
  return w.take();
}

std::vector<double> decode_categorical(const CodingOrder& order, std::span<const std::uint8_t> bytes,
                                       const std::string& context) {
  ByteReader r(bytes, context);
  const auto scheme = static_cast<AttributeScheme>(r.read_u8());
  const std::size_t n = order.size();
  if (scheme == AttributeScheme::CategoricalConstant) {
    const double value = r.read_f64();
    r.expect_end();
    return std::vector<double>(n, value);
  }
  if (scheme != AttributeScheme::CategoricalPalette) {
    throw Error(ErrorCode::Corrupted, context + ": unknown categorical attribute scheme " +
                                          std::to_string(static_cast<unsigned>(scheme)));
  }
  const std::vector<double> palette = read_palette(r, n);
  SymbolContexts models(static_cast<std::uint32_t>(palette.size()));
  std::vector<std::uint32_t> symbols(n);
  RangeDecoder dec(r.read_bytes(r.remaining()), context);
  decode_range_part(dec, [&] {
    for (std::size_t p = 0; p < n; ++p) {
      if (p % kOverrunCheckPeriod == 0 && dec.overrun()) fail_range_part(dec, "stream ends early");
      const std::span<const Predictor> preds = order.predictors(p);
      std::uint32_t s;
      if (preds.empty()) {
        s = models.lone_tree().decode(dec);
      } else {
        const Vote v = vote(preds, symbols);
        if (!dec.decode(models.first_flag(v))) {
          symbols[p] = v.first;
          continue;
        }
        if (v.second != kNoSymbol && !dec.decode(models.second_flag(v))) {
          symbols[p] = v.second;
          continue;
        }
        s = models.escape_tree(v).decode(dec);
        if (s == v.first || s == v.second) fail_range_part(dec, "escaped symbol equals a candidate at point " + std::to_string(p));
      }
      if (s >= palette.size()) fail_range_part(dec, "symbol past the palette at point " + std::to_string(p));
      symbols[p] = s;
    }
  });
  std::vector<double> values(n);
  for (std::size_t p = 0; p < n; ++p) values[order.point(p)] = palette[symbols[p]];
  return values;
}

}  // namespace sspc::engine::attribute_streams
