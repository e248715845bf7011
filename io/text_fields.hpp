#pragma once
// Numbers in text formats (ascii PLY, ascii PCD, XYZ): splitting a line
// into words, parsing a word as a number exactly, printing a number in the
// shortest form that reads back to the same value.
#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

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

// Appends the shortest decimal form that parses back to exactly `value`,
// then `separator`.
template <class T>
void append_number(std::vector<char>& out, T value, char separator) {
  char text[64];
  const auto [end, ec] = std::to_chars(text, text + sizeof(text), value);
  out.insert(out.end(), text, end);
  out.push_back(separator);
}

}  // namespace sspc::io
