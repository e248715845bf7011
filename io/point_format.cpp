#include "io/point_format.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <optional>
#include <string_view>

#include "error/error.hpp"
#include "io/byte_source.hpp"
#include "io/las_format.hpp"
#include "io/las_reader.hpp"
#include "io/pcd_reader.hpp"
#include "io/ply_reader.hpp"
#include "io/text_fields.hpp"
#include "io/xyz_reader.hpp"

namespace sspc::io {
namespace {


bool starts_with(std::string_view text, std::string_view prefix) {
  return text.substr(0, prefix.size()) == prefix;
}

// The binary formats a name may claim; XYZ is the text fallback.
std::optional<PointFormat> claimed_format(const std::string& name) {
  const std::string ext = file_extension(name);
  if (ext == ".ply") return PointFormat::Ply;
  if (ext == ".las" || ext == ".laz") return PointFormat::Las;
  if (ext == ".pcd") return PointFormat::Pcd;
  return std::nullopt;
}

// A word separated by whitespace, commas or semicolons parses as a number.
bool has_number(std::string_view line) {
  std::size_t i = 0;
  const auto separator = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == ';'; };
  while (i < line.size()) {
    while (i < line.size() && separator(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !separator(line[i])) ++i;
    double value = 0;
    if (i > start && parse_number(line.substr(start, i - start), value)) return true;
  }
  return false;
}

// PCD or XYZ from the text lines of `head`; nothing for anything else.
std::optional<PointFormat> detect_text(std::string_view head) {
  std::size_t content_lines = 0;
  while (!head.empty() && content_lines < 2) {
    const std::size_t end = std::min(head.find('\n'), head.size());
    std::string_view line = head.substr(0, end);
    head.remove_prefix(std::min(end + 1, head.size()));
    // Binary data may follow a PCD header, never text lines before it.
    if (line.find('\0') != std::string_view::npos) return std::nullopt;
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    if (line.empty() || line.front() == '\r') continue;
    if (line.front() == '#') {
      if (line.find(".PCD") != std::string_view::npos) return PointFormat::Pcd;
      continue;
    }
    if (starts_with(line, "//")) continue;
    if (starts_with(line, "VERSION") || starts_with(line, "FIELDS")) return PointFormat::Pcd;
    if (has_number(line)) return PointFormat::Xyz;
    ++content_lines;  // a header line of names may come first
  }
  if (content_lines == 0) return PointFormat::Xyz;  // comments only: no points
  return std::nullopt;
}

}  // namespace

const char* point_format_name(PointFormat format) {
  switch (format) {
    case PointFormat::Ply: return "PLY";
    case PointFormat::Las: return "LAS";
    case PointFormat::Pcd: return "PCD";
    case PointFormat::Xyz: return "XYZ";
  }
  return "unknown";
}

std::string file_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

PointFormat detect_point_format(std::span<const std::uint8_t> head, const std::string& name) {
  head = head.first(std::min(head.size(), kDetectionBytes));
  const std::string_view text(reinterpret_cast<const char*>(head.data()), head.size());
  if (starts_with(text, "ply\n") || starts_with(text, "ply\r\n")) return PointFormat::Ply;
  if (starts_with(text, "LASF")) return PointFormat::Las;  // LAZ too
  // Content that is none of them under a name that says PLY, LAS or PCD:
  // that format's reader says best what is wrong with it.
  const auto from_text = text.empty() ? std::nullopt : detect_text(text);
  if (from_text == PointFormat::Pcd) return PointFormat::Pcd;
  if (const auto claimed = claimed_format(name)) return *claimed;
  if (from_text) return *from_text;
  const std::string ext = file_extension(name);
  if (text.empty() && (ext == ".xyz" || ext == ".txt" || ext == ".csv")) return PointFormat::Xyz;
  throw Error(ErrorCode::Corrupted,
              name + ": byte offset 0: " + (text.empty() ? "empty file" : "not a point file") +
                  " (not PLY, LAS, PCD or numeric text)");
}

PointFormat detect_point_format(const std::string& path) {
  const auto source = open_file_source(path);
  std::vector<std::uint8_t> head(
      static_cast<std::size_t>(std::min<std::uint64_t>(source->size(), kDetectionBytes)));
  read_exact_at(*source, 0, head, "start of the file");
  return detect_point_format(head, path);
}

std::vector<std::size_t> parse_column_list(const std::string& text) {
  std::vector<std::size_t> columns;
  std::string_view rest = text;
  for (;;) {
    const std::size_t end = std::min(rest.find(','), rest.size());
    std::size_t column = 0;
    if (!parse_number(rest.substr(0, end), column)) {
      throw Error(ErrorCode::InvalidArgument,
                  "column list " + in_quotes(text) + ": " + in_quotes(rest.substr(0, end)) +
                      " is not a column index");
    }
    columns.push_back(column);
    if (end == rest.size()) break;
    rest.remove_prefix(end + 1);
  }
  if (columns.size() != 3 && columns.size() != 6) {
    throw Error(ErrorCode::InvalidArgument,
                "column list " + in_quotes(text) + ": give 3 (x,y,z) or 6 (x,y,z,nx,ny,nz) indices");
  }
  return columns;
}

std::unique_ptr<PointReader> open_point_reader(const std::string& path,
                                               const PointReaderOptions& options) {
  switch (detect_point_format(path)) {
    case PointFormat::Ply: return open_ply_reader(path);
    case PointFormat::Las: return open_las_reader(path, options.region);
    case PointFormat::Pcd: return open_pcd_reader(path);
    case PointFormat::Xyz: return open_xyz_reader(path, options.xyz_columns, options.count_text_points);
  }
  throw Error(ErrorCode::Internal, path + ": unhandled point format");
}

std::unique_ptr<PointReader> open_point_reader_from_bytes(std::vector<std::uint8_t> bytes,
                                                          std::string name,
                                                          const PointReaderOptions& options) {
  switch (detect_point_format(bytes, name)) {
    case PointFormat::Ply: return open_ply_reader_from_bytes(std::move(bytes), std::move(name));
    case PointFormat::Las: return open_las_reader_from_bytes(std::move(bytes), std::move(name));
    case PointFormat::Pcd: return open_pcd_reader_from_bytes(std::move(bytes), std::move(name));
    case PointFormat::Xyz:
      return open_xyz_reader_from_bytes(std::move(bytes), std::move(name), options.xyz_columns);
  }
  throw Error(ErrorCode::Internal, name + ": unhandled point format");
}

}  // namespace sspc::io
