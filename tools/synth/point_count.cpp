#include "tools/synth/point_count.hpp"

#include <cctype>
#include <string>

#include "error/error.hpp"

namespace sspc::tools {
namespace {

constexpr std::uint64_t kMaxFractionScale = 1'000'000'000ull;     // nine decimals
constexpr std::uint64_t kMaxIntegerPart = 10'000'000'000'000ull;  // 1e13: no overflow below

[[noreturn]] void reject(std::string_view text, const std::string& why) {
  throw Error(ErrorCode::InvalidArgument, "point count '" + std::string(text) + "': " + why);
}

std::uint64_t multiplier_of(char suffix) {
  switch (std::toupper(static_cast<unsigned char>(suffix))) {
    case 'K': return 1'000ull;
    case 'M': return 1'000'000ull;
    case 'G': return 1'000'000'000ull;
    default: return 0;
  }
}

}  // namespace

std::uint64_t parse_point_count(std::string_view text, std::uint64_t max_points) {
  std::string_view digits = text;
  std::uint64_t multiplier = 1;
  if (!digits.empty() && !std::isdigit(static_cast<unsigned char>(digits.back()))) {
    multiplier = multiplier_of(digits.back());
    if (multiplier == 0) reject(text, "unknown suffix (use K, M or G)");
    digits.remove_suffix(1);
  }
  std::uint64_t whole = 0, fraction = 0, scale = 1;
  bool seen_point = false, seen_digit = false;
  for (const char c : digits) {
    if (c == '.' && !seen_point) {
      seen_point = true;
      continue;
    }
    if (!std::isdigit(static_cast<unsigned char>(c))) reject(text, "not a number");
    seen_digit = true;
    const auto d = static_cast<std::uint64_t>(c - '0');
    if (seen_point) {
      if (scale == kMaxFractionScale) reject(text, "too many decimals");
      fraction = fraction * 10 + d;
      scale *= 10;
    } else {
      if (whole > kMaxIntegerPart) reject(text, "too large");
      whole = whole * 10 + d;
    }
  }
  if (!seen_digit) reject(text, "not a number");
  if (whole > kMaxIntegerPart / multiplier) reject(text, "too large");
  // fraction < 1e9 and multiplier <= 1e9: the product fits in 64 bits.
  if ((fraction * multiplier) % scale != 0) reject(text, "not a whole number of points");
  const std::uint64_t count = whole * multiplier + fraction * multiplier / scale;
  if (count < 1 || count > max_points)
    reject(text, "outside [1, " + std::to_string(max_points) + "]");
  return count;
}

}  // namespace sspc::tools
