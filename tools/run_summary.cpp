#include "tools/run_summary.hpp"

#include <cstdio>
#include <filesystem>
#include <system_error>

namespace sspc::tools {

std::string count_of(std::uint64_t n, const std::string& word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

std::uint64_t file_bytes(const std::vector<std::string>& paths) {
  std::uint64_t total = 0;
  for (const std::string& p : paths) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(p, ec);
    if (!ec) total += size;
  }
  return total;
}

std::string ratio_text(std::uint64_t in_bytes, std::uint64_t out_bytes) {
  if (out_bytes == 0) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.1f:1", static_cast<double>(in_bytes) / static_cast<double>(out_bytes));
  return text;
}

double bits_per_point(std::uint64_t bytes, std::uint64_t points) {
  return points ? 8.0 * static_cast<double>(bytes) / static_cast<double>(points) : 0;
}

std::string box_text(const std::vector<double>& box) {
  std::string text;
  for (const double v : box) {
    char number[32];
    std::snprintf(number, sizeof number, "%.10g", v);
    text += (text.empty() ? "" : ",") + std::string(number);
  }
  return text;
}

}  // namespace sspc::tools
