#pragma once
// Numbers in text formats (ascii PLY, ascii PCD, XYZ): splitting a line
// into words, parsing a word as a number exactly, printing a number in the
// shortest form that reads back to the same value.
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/point_attributes.hpp"

namespace sspc::io {

// Words of a line separated by spaces and tabs.
class WordTokens {
 public:
  explicit WordTokens(std::string_view line) : line_(line) {}

  bool next(std::string_view& token) {
    skip_space();
    if (pos_ == line_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < line_.size() && !is_space(line_[pos_])) ++pos_;
    token = line_.substr(start, pos_ - start);
    return true;
  }
  bool at_end() {
    skip_space();
    return pos_ == line_.size();
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t'; }
  void skip_space() {
    while (pos_ < line_.size() && is_space(line_[pos_])) ++pos_;
  }
  std::string_view line_;
  std::size_t pos_ = 0;
};

inline std::string in_quotes(std::string_view text) {
  std::string out;
  out.reserve(text.size() + 2);
  out += '"';
  out += text;
  out += '"';
  return out;
}

// The whole token as a T; "nan", "inf" and "-inf" are numbers.
template <class T>
bool parse_number(std::string_view token, T& value) {
  // from_chars rejects a leading '+', which some writers emit.
  if (token.size() > 1 && token[0] == '+') token.remove_prefix(1);
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

// A value stored as float is parsed as float, so that a float printed with
// enough digits reads back as exactly that float, not the nearest double.
inline bool parse_real(std::string_view token, bool single, double& value) {
  if (!single) return parse_number(token, value);
  float f = 0;
  if (!parse_number(token, f)) return false;
  value = f;
  return true;
}

namespace text_detail {

enum class Parsed { Ok, NotANumber, NotStorable };

// An integer token, or a real one that is a whole number in range ("255.0"
// is the integer 255). Sets `value` in every case but NotANumber.
template <class T>
Parsed parse_integer(std::string_view token, double& value, std::uint8_t* out) {
  T v = 0;
  if (!parse_number(token, v)) {
    // Digits past the type's range ("300" for a uint8) are a double still.
    if (!parse_number(token, value)) return Parsed::NotANumber;
    // A 64-bit maximum is 2^64 - 1 or 2^63 - 1, which a double rounds up
    // past the range: take the largest double below it, so the cast below
    // stays defined.
    const double max = static_cast<double>(std::numeric_limits<T>::max());
    const double hi = sizeof(T) < 8 ? max : std::nextafter(max, 0.0);
    if (!(value >= static_cast<double>(std::numeric_limits<T>::min()) && value <= hi) ||
        value != std::nearbyint(value)) {
      return Parsed::NotStorable;
    }
    v = static_cast<T>(value);
  }
  value = static_cast<double>(v);
  store_le<T>(out, v);
  return Parsed::Ok;
}

template <class T>
Parsed parse_real(std::string_view token, double& value, std::uint8_t* out) {
  T v = 0;
  if (!parse_number(token, v)) return Parsed::NotANumber;
  value = static_cast<double>(v);
  if (!std::isfinite(v)) return Parsed::NotStorable;
  store_le<T>(out, v);
  return Parsed::Ok;
}

}  // namespace text_detail

// Parses a whole token as the value of row `row` of attribute `field` of
// `table`: integers exactly (64-bit ones too, which a double would round),
// floats as their type so a shortest printed float reads back exactly.
// `where()` gives the position ("file: line 12: vertex 3") for messages:
// Corrupted for a token that is not a number, or not a whole number in an
// integer field, and (check_value) for NaN, infinity or a value
// outside the field's type, except that NaN and infinity are stored as 0
// when the point itself has no finite position (`point_finite` false):
// such points are dropped before coding, and organized clouds are full of
// them.
template <class Where>
void parse_attribute_token(std::string_view token, AttributeTable& table, std::size_t field,
                           std::size_t row, const Where& where, bool point_finite = true) {
  using text_detail::Parsed;
  const AttributeField& f = table.fields()[field];
  std::uint8_t* out = table.column(field).data() + row * scalar_size(f.type);
  double value = 0;
  Parsed parsed = Parsed::NotANumber;
  switch (f.type) {
    case ScalarType::U8: parsed = text_detail::parse_integer<std::uint8_t>(token, value, out); break;
    case ScalarType::I8: parsed = text_detail::parse_integer<std::int8_t>(token, value, out); break;
    case ScalarType::U16: parsed = text_detail::parse_integer<std::uint16_t>(token, value, out); break;
    case ScalarType::I16: parsed = text_detail::parse_integer<std::int16_t>(token, value, out); break;
    case ScalarType::U32: parsed = text_detail::parse_integer<std::uint32_t>(token, value, out); break;
    case ScalarType::I32: parsed = text_detail::parse_integer<std::int32_t>(token, value, out); break;
    case ScalarType::U64: parsed = text_detail::parse_integer<std::uint64_t>(token, value, out); break;
    case ScalarType::I64: parsed = text_detail::parse_integer<std::int64_t>(token, value, out); break;
    case ScalarType::F32: parsed = text_detail::parse_real<float>(token, value, out); break;
    case ScalarType::F64: parsed = text_detail::parse_real<double>(token, value, out); break;
  }
  if (parsed == Parsed::Ok) return;
  if (!point_finite && !std::isfinite(value)) {
    table.set(field, row, 0);
    return;
  }
  if (parsed == Parsed::NotANumber) {
    throw Error(ErrorCode::Corrupted,
                where() + ": " + in_quotes(token) + " is not a number (attribute " + f.name + ")");
  }
  check_value(f, value, where());
  if (value != std::nearbyint(value)) {
    throw Error(ErrorCode::Corrupted, where() + ": " + in_quotes(token) +
                                          " is not a whole number (attribute " + f.name + ", " +
                                          scalar_type_name(f.type) + ")");
  }
  // In range as a double, not as the integer (2^64 in a uint64).
  throw Error(ErrorCode::Corrupted, where() + ": attribute \"" + f.name + "\" value " +
                                              std::string(token) + " is outside the range of " +
                                              scalar_type_name(f.type));
}

// Whether x, y and z are all finite.
inline bool finite_point(const double* xyz) {
  return std::isfinite(xyz[0]) && std::isfinite(xyz[1]) && std::isfinite(xyz[2]);
}

// Appends the shortest decimal form that parses back to exactly `value`,
// then `separator`.
template <class T>
void append_number(std::vector<char>& out, T value, char separator) {
  char text[64];
  const auto [end, ec] = std::to_chars(text, text + sizeof(text), value);
  out.insert(out.end(), text, end);
  out.push_back(separator);
}

// Appends `value` with exactly `decimals` digits after the point (a grid of
// 10^-decimals, as a LAS scale of 0.01 is), then `separator`.
inline void append_fixed(std::vector<char>& out, double value, int decimals, char separator) {
  char text[400];
  const auto [end, ec] = std::to_chars(text, text + sizeof(text), value, std::chars_format::fixed, decimals);
  out.insert(out.end(), text, ec == std::errc() ? end : text);
  out.push_back(separator);
}

}  // namespace sspc::io
