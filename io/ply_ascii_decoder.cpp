// Ascii PLY records: one record per line, values separated by spaces or
// tabs. Blank lines between records are tolerated.
#include <string>
#include <string_view>
#include <vector>

#include "error/error.hpp"
#include "io/ply_vertex_decoder.hpp"
#include "io/text_fields.hpp"
#include "io/text_lines.hpp"

namespace sspc::io {
namespace {

// A record line is at most this long; longer input is taken as garbage.
constexpr std::size_t kMaxAsciiLine = std::size_t{1} << 24;

bool parse_value(std::string_view token, PlyType type, double& value) {
  return parse_real(token, type == PlyType::Float32, value);
}

// Reads the next non-blank line; false at the end of the input.
bool next_record_line(SequentialReader& in, std::string& line,
                      std::uint64_t& line_number, std::uint64_t& line_start) {
  for (;;) {
    line_number = in.line_number();
    line_start = in.position();
    if (!in.read_line(line, kMaxAsciiLine)) return false;
    if (!WordTokens(line).at_end()) return true;
  }
}

class AsciiVertexDecoder final : public VertexDecoder {
 public:
  AsciiVertexDecoder(const PlyElement& vertex, const VertexFields& fields)
      : vertex_(vertex), slot_(vertex.properties.size(), -1) {
    const int wanted = fields.has_normals ? 6 : 3;
    for (int k = 0; k < wanted; ++k) slot_[fields.property[k]] = k;
    for (std::size_t j = 0; j < fields.attribute_property.size(); ++j) {
      slot_[fields.attribute_property[j]] = kFirstAttribute + static_cast<int>(j);
    }
    attribute_tokens_.resize(fields.attribute_property.size());
  }

  std::size_t decode(SequentialReader& in, std::uint64_t first, std::size_t n,
                     double* xyz, float* normals, AttributeTable& attributes) override {
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t index = first + i;
      if (!next_record_line(in, line_, line_number_, line_start_)) {
        if (to_end_of_lines_) return i;
        throw lines_end_early(in.name(), line_number_, index, {vertex_.count, kVertexNoun});
      }
      decode_line(in, index, xyz + 3 * i, normals ? normals + 3 * i : nullptr, attributes, i);
    }
    return n;
  }

 private:
  [[noreturn]] void fail(const SequentialReader& in, ErrorCode code,
                         const std::string& what) const {
    throw Error(code, in.name() + ": " + line_position() + ": " + what);
  }

  // In a share of the lines, which does not count them from the start of
  // the file, by its byte offset (the vertex numbers count from the share's
  // first line).
  std::string line_position() const {
    return to_end_of_lines_ ? "the line at byte offset " + std::to_string(line_start_)
                            : "line " + std::to_string(line_number_);
  }

  void decode_line(const SequentialReader& in, std::uint64_t index, double* xyz,
                   float* normal, AttributeTable& attributes, std::size_t row) {
    WordTokens tokens(line_);
    std::string_view token;
    std::size_t values = 0;
    for (std::size_t p = 0; p < vertex_.properties.size(); ++p) {
      const PlyProperty& property = vertex_.properties[p];
      if (!tokens.next(token)) {
        fail(in, ErrorCode::Truncated,
             "vertex " + std::to_string(index) + " of " +
                 std::to_string(vertex_.count) + " is short: " +
                 std::to_string(values) + " values read, property " +
                 property.name + " missing");
      }
      ++values;
      if (property.is_list) {
        skip_list(in, tokens, token, index, values);
        continue;
      }
      const int slot = slot_[p];
      if (slot >= kFirstAttribute) {
        // Parsed once the coordinates are known (parse_attribute_token).
        attribute_tokens_[static_cast<std::size_t>(slot - kFirstAttribute)] = token;
        continue;
      }
      double value = 0;
      if (!parse_value(token, property.type, value)) {
        fail(in, ErrorCode::Corrupted,
             in_quotes(token) + " is not a number (vertex " +
                 std::to_string(index) + ", property " + property.name + ")");
      }
      if (slot >= 3) {
        normal[slot - 3] = static_cast<float>(value);
      } else if (slot >= 0) {
        xyz[slot] = value;
      }
    }
    if (!tokens.at_end()) {
      fail(in, ErrorCode::Corrupted,
           "vertex " + std::to_string(index) +
               " has more values than its properties");
    }
    const bool finite = finite_point(xyz);
    for (std::size_t j = 0; j < attribute_tokens_.size(); ++j) {
      parse_attribute_token(
          attribute_tokens_[j], attributes, j, row,
          [&] {
            return in.name() + ": " + line_position() + ": vertex " + std::to_string(index);
          },
          finite);
    }
  }

  void skip_list(const SequentialReader& in, WordTokens& tokens,
                 std::string_view count_token, std::uint64_t index,
                 std::size_t& values) {
    std::int64_t count = 0;
    if (!parse_number(count_token, count) || count < 0) {
      fail(in, ErrorCode::Corrupted,
           in_quotes(count_token) + " is not a list length (vertex " + std::to_string(index) + ")");
    }
    std::string_view token;
    for (std::int64_t k = 0; k < count; ++k, ++values) {
      if (!tokens.next(token)) {
        fail(in, ErrorCode::Truncated,
             "vertex " + std::to_string(index) + " is short: list of " +
                 std::to_string(count) + " has " + std::to_string(k) +
                 " values");
      }
    }
  }

  const PlyElement& vertex_;
  // Per property: 0..5 x y z nx ny nz, kFirstAttribute + j attribute j,
  // -1 unused.
  static constexpr int kFirstAttribute = 6;
  std::vector<int> slot_;
  std::vector<std::string_view> attribute_tokens_;  // into line_
  std::string line_;
  std::uint64_t line_number_ = 0;
  std::uint64_t line_start_ = 0;  // byte offset of line_
};

}  // namespace

std::unique_ptr<VertexDecoder> make_ascii_vertex_decoder(
    const PlyHeader& header, const VertexFields& fields) {
  return std::make_unique<AsciiVertexDecoder>(
      header.elements[header.vertex_element], fields);
}

void skip_ascii_element(SequentialReader& in, const PlyElement& element) {
  if (element.properties.empty()) return;  // such records have no text
  std::string line;
  std::uint64_t line_number = 0, line_start = 0;
  for (std::uint64_t i = 0; i < element.count; ++i) {
    if (!next_record_line(in, line, line_number, line_start)) {
      throw Error(ErrorCode::Truncated,
                  in.name() + ": line " + std::to_string(line_number) +
                      ": file ends after " + std::to_string(i) + " of " +
                      std::to_string(element.count) + " records of element " +
                      element.name);
    }
  }
}

}  // namespace sspc::io
