#include "io/ply_header.hpp"

#include <array>
#include <charconv>

#include "error/error.hpp"

namespace sspc::io {
namespace {

struct TypeName {
  std::string_view name;
  PlyType type;
};

constexpr std::array<TypeName, 16> kTypeNames{{
    {"char", PlyType::Int8},      {"int8", PlyType::Int8},
    {"uchar", PlyType::UInt8},    {"uint8", PlyType::UInt8},
    {"short", PlyType::Int16},    {"int16", PlyType::Int16},
    {"ushort", PlyType::UInt16},  {"uint16", PlyType::UInt16},
    {"int", PlyType::Int32},      {"int32", PlyType::Int32},
    {"uint", PlyType::UInt32},    {"uint32", PlyType::UInt32},
    {"float", PlyType::Float32},  {"float32", PlyType::Float32},
    {"double", PlyType::Float64}, {"float64", PlyType::Float64},
}};

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

// Accumulates header lines into a PlyHeader, one keyword per method.
class HeaderParser {
 public:
  explicit HeaderParser(SequentialReader& in) : in_(in) {}

  PlyHeader run() {
    expect_magic();
    std::string line;
    for (;;) {
      line_ = in_.line_number();
      if (in_.position() > kMaxPlyHeaderSize) {
        fail("header not terminated within " +
             std::to_string(kMaxPlyHeaderSize) + " bytes");
      }
      if (!in_.read_line(line, kMaxPlyHeaderSize)) {
        fail("header not terminated: no end_header line");
      }
      if (parse_line(split_words(line))) break;
    }
    finish();
    return std::move(header_);
  }

 private:
  [[noreturn]] void fail(const std::string& what,
                         ErrorCode code = ErrorCode::Corrupted) const {
    throw Error(code, in_.name() + ": line " + std::to_string(line_) + ": " +
                          what);
  }

  void expect_magic() {
    line_ = 1;
    std::string line;
    bool ok = false;
    try {
      // A short length cap keeps a non-PLY file without newlines from being
      // scanned in full.
      ok = in_.read_line(line, 16) && line == "ply";
    } catch (const Error& e) {
      if (e.code() != ErrorCode::Corrupted) throw;
    }
    if (!ok) fail("not a PLY file (the first line is not \"ply\")");
  }

  // Returns true at end_header.
  bool parse_line(const std::vector<std::string_view>& words) {
    if (words.empty()) return false;
    const std::string_view key = words[0];
    if (key == "comment" || key == "obj_info") return false;
    if (key == "end_header") return true;
    if (key == "format") {
      parse_format(words);
    } else if (key == "element") {
      parse_element(words);
    } else if (key == "property") {
      parse_property(words);
    } else {
      fail("unknown header keyword \"" + std::string(key) + "\"");
    }
    return false;
  }

  void parse_format(const std::vector<std::string_view>& words) {
    if (seen_format_) fail("second format line");
    if (words.size() != 3) fail("format line needs an encoding and a version");
    if (words[1] == "ascii") {
      header_.format = PlyFormat::Ascii;
    } else if (words[1] == "binary_little_endian") {
      header_.format = PlyFormat::BinaryLittleEndian;
    } else if (words[1] == "binary_big_endian") {
      header_.format = PlyFormat::BinaryBigEndian;
    } else {
      fail("unknown format \"" + std::string(words[1]) + "\"");
    }
    if (words[2] != "1.0" && words[2] != "1") {
      fail("unsupported PLY version \"" + std::string(words[2]) + "\"",
           ErrorCode::VersionUnsupported);
    }
    seen_format_ = true;
  }

  void parse_element(const std::vector<std::string_view>& words) {
    if (words.size() != 3) fail("element line needs a name and a count");
    PlyElement element;
    element.name = std::string(words[1]);
    const std::string_view count = words[2];
    const auto [end, ec] =
        std::from_chars(count.data(), count.data() + count.size(), element.count);
    if (ec != std::errc() || end != count.data() + count.size()) {
      fail("element count \"" + std::string(count) + "\" is not a count");
    }
    header_.elements.push_back(std::move(element));
  }

  PlyType type_of(std::string_view name) const {
    const auto type = ply_type_from_name(name);
    if (!type) fail("unknown property type \"" + std::string(name) + "\"");
    return *type;
  }

  void parse_property(const std::vector<std::string_view>& words) {
    if (header_.elements.empty()) fail("property before any element");
    PlyProperty property;
    if (words.size() >= 2 && words[1] == "list") {
      if (words.size() != 5) fail("list property needs two types and a name");
      property.is_list = true;
      property.count_type = type_of(words[2]);
      if (!ply_type_is_integer(property.count_type)) {
        fail("list count type \"" + std::string(words[2]) +
             "\" is not an integer type");
      }
      property.type = type_of(words[3]);
      property.name = std::string(words[4]);
    } else {
      if (words.size() != 3) fail("property line needs a type and a name");
      property.type = type_of(words[1]);
      property.name = std::string(words[2]);
    }
    header_.elements.back().properties.push_back(std::move(property));
  }

  void finish() {
    if (!seen_format_) fail("no format line before end_header");
    bool found = false;
    for (std::size_t i = 0; i < header_.elements.size(); ++i) {
      if (header_.elements[i].name != "vertex") continue;
      if (found) fail("more than one vertex element");
      header_.vertex_element = i;
      found = true;
    }
    if (!found) fail("no vertex element");
    check_vertex_properties(header_.elements[header_.vertex_element]);
    header_.data_offset = in_.position();
  }

  void check_vertex_properties(const PlyElement& vertex) const {
    for (const char* axis : {"x", "y", "z"}) {
      std::size_t seen = 0;
      for (const PlyProperty& p : vertex.properties) {
        if (p.name != axis) continue;
        if (p.is_list) fail(std::string("vertex property ") + axis + " is a list");
        ++seen;
      }
      if (seen == 0) fail(std::string("vertex element has no property ") + axis);
      if (seen > 1) fail(std::string("vertex property ") + axis + " appears twice");
    }
  }

  SequentialReader& in_;
  PlyHeader header_;
  bool seen_format_ = false;
  std::uint64_t line_ = 1;
};

}  // namespace

std::size_t ply_type_size(PlyType type) {
  switch (type) {
    case PlyType::Int8: case PlyType::UInt8: return 1;
    case PlyType::Int16: case PlyType::UInt16: return 2;
    case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

bool ply_type_is_integer(PlyType type) {
  return type != PlyType::Float32 && type != PlyType::Float64;
}

std::optional<PlyType> ply_type_from_name(std::string_view name) {
  for (const TypeName& entry : kTypeNames) {
    if (entry.name == name) return entry.type;
  }
  return std::nullopt;
}

ScalarType ply_scalar_type(PlyType type) {
  switch (type) {
    case PlyType::Int8: return ScalarType::I8;
    case PlyType::UInt8: return ScalarType::U8;
    case PlyType::Int16: return ScalarType::I16;
    case PlyType::UInt16: return ScalarType::U16;
    case PlyType::Int32: return ScalarType::I32;
    case PlyType::UInt32: return ScalarType::U32;
    case PlyType::Float32: return ScalarType::F32;
    case PlyType::Float64: return ScalarType::F64;
  }
  return ScalarType::F64;
}

bool PlyElement::has_lists() const {
  for (const PlyProperty& p : properties) {
    if (p.is_list) return true;
  }
  return false;
}

std::uint64_t PlyElement::min_binary_record_size() const {
  std::uint64_t size = 0;
  for (const PlyProperty& p : properties) {
    size += ply_type_size(p.is_list ? p.count_type : p.type);
  }
  return size;
}

PlyHeader parse_ply_header(SequentialReader& in) {
  return HeaderParser(in).run();
}

}  // namespace sspc::io
