#include "tools/byte_size.hpp"

#include <cctype>
#include <cmath>
#include <string>

#include "error/error.hpp"

namespace sspc::tools {

namespace {

[[noreturn]] void reject(std::string_view text, const char* why) {
  throw Error(ErrorCode::InvalidArgument, "size \"" + std::string(text) + "\": " + why);
}

int exponent_of(char suffix) {
  switch (std::toupper(static_cast<unsigned char>(suffix))) {
    case 'K': return 10;
    case 'M': return 20;
    case 'G': return 30;
    case 'T': return 40;
    default: return -1;
  }
}

}  // namespace

std::uint64_t parse_byte_size(std::string_view text) {
  std::string_view s = text;
  if (s.size() >= 2 && (s.substr(s.size() - 2) == "iB" || s.substr(s.size() - 2) == "ib")) s.remove_suffix(2);
  else if (!s.empty() && (s.back() == 'B' || s.back() == 'b')) s.remove_suffix(1);
  int exponent = 0;
  if (!s.empty() && std::isalpha(static_cast<unsigned char>(s.back()))) {
    exponent = exponent_of(s.back());
    if (exponent < 0) reject(text, "unknown suffix (use K, M, G or T)");
    s.remove_suffix(1);
  }
  if (s.empty()) reject(text, "not a number");
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(std::string(s), &used);
  } catch (const std::exception&) {
    reject(text, "not a number");
  }
  if (used != s.size() || !std::isfinite(value) || value < 0) reject(text, "not a number");
  const double bytes = std::ldexp(value, exponent);
  if (bytes > std::ldexp(1.0, 50)) reject(text, "too large");
  return static_cast<std::uint64_t>(bytes);
}

}  // namespace sspc::tools
