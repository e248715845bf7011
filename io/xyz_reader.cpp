#include "io/xyz_reader.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <optional>
#include <string_view>

#include "error/error.hpp"
#include "io/byte_source.hpp"
#include "io/counted_point_reader.hpp"
#include "io/sequential_reader.hpp"
#include "io/text_fields.hpp"
#include "io/text_lines.hpp"

namespace sspc::io {
namespace {

constexpr std::size_t kMaxLine = std::size_t{1} << 20;
constexpr char kWhitespace = 0;

enum class LineKind { Blank, Comment, Content };

std::string_view trimmed(std::string_view text) {
  const auto space = [](char c) { return c == ' ' || c == '\t'; };
  while (!text.empty() && space(text.front())) text.remove_prefix(1);
  while (!text.empty() && space(text.back())) text.remove_suffix(1);
  return text;
}

LineKind classify(std::string_view line) {
  line = trimmed(line);
  if (line.empty()) return LineKind::Blank;
  if (line[0] == '#' || line.substr(0, 2) == "//") return LineKind::Comment;
  return LineKind::Content;
}

char pick_delimiter(std::string_view line) {
  if (line.find(';') != std::string_view::npos) return ';';
  if (line.find(',') != std::string_view::npos) return ',';
  return kWhitespace;
}

void split_fields(std::string_view line, char delimiter, std::vector<std::string_view>& out) {
  out.clear();
  if (delimiter == kWhitespace) {
    WordTokens tokens(line);
    std::string_view token;
    while (tokens.next(token)) out.push_back(token);
    return;
  }
  for (;;) {
    const std::size_t end = line.find(delimiter);
    out.push_back(trimmed(line.substr(0, end)));
    if (end == std::string_view::npos) return;
    line.remove_prefix(end + 1);
  }
}

// A header field without its quotes, as spelled.
std::string column_name(std::string_view field) {
  field = trimmed(field);
  if (field.size() >= 2 && (field.front() == '"' || field.front() == '\'') &&
      field.back() == field.front()) {
    field = field.substr(1, field.size() - 2);
  }
  return std::string(trimmed(field));
}

std::string lowered(std::string name) {
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

bool is_geometry_name(const std::string& lower) {
  for (const char* g : {"x", "y", "z", "nx", "ny", "nz", "normal_x", "normal_y", "normal_z"}) {
    if (lower == g) return true;
  }
  return false;
}

// Text says nothing of a column's type: a categorical name (classification,
// return_number, ...) is int32, whose values are whole numbers, any other
// float64, which holds every number a text column can write exactly
// enough.
AttributeField text_attribute_field(const std::string& spelled) {
  const std::string canonical = canonical_attribute_name(spelled);
  const bool categorical =
      default_attribute_kind(canonical, ScalarType::F64) == AttributeKind::Categorical;
  return make_attribute_field(spelled, categorical ? ScalarType::I32 : ScalarType::F64);
}

// What the opening scan learns: how lines split, which columns to take,
// where the data lines begin, how many points there are.
struct XyzLayout {
  char delimiter = kWhitespace;
  std::array<std::size_t, 6> columns{};
  bool normals = false;
  std::uint64_t header_line = 0;  // 0: no header line
  // Byte offset of the first data line (the file's size without one): the
  // header line and the comments before it lie before.
  std::uint64_t data_begin = 0;
  std::uint64_t points = 0;  // when counted
  // The named columns but the coordinates and normals; attribute_columns[j]
  // holds attributes[j].
  std::vector<std::size_t> attribute_columns;
  std::vector<AttributeField> attributes;
  std::vector<std::string> dropped;
};

// Columns of x y z [nx ny nz] and the attributes from header names (as
// spelled); false without x, y, z. A named column that is not a number on
// the first data line (`numeric` lists those that are; null without data)
// holds text, such as point names, and is left out. Throws Corrupted
// naming `file` when two columns give the same attribute name.
bool columns_from_names(const std::vector<std::string>& spelled, XyzLayout& layout,
                        const std::string& file, const std::vector<std::size_t>* numeric) {
  std::vector<std::string> names;
  for (const std::string& n : spelled) names.push_back(lowered(n));
  const auto find = [&](std::initializer_list<const char*> aliases) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < names.size(); ++i) {
      for (const char* alias : aliases) {
        if (names[i] == alias) return i;
      }
    }
    return std::nullopt;
  };
  const auto x = find({"x"}), y = find({"y"}), z = find({"z"});
  if (!x || !y || !z) return false;
  const auto nx = find({"nx", "normal_x"}), ny = find({"ny", "normal_y"}),
             nz = find({"nz", "normal_z"});
  layout.normals = nx && ny && nz;
  layout.columns = {*x, *y, *z, nx.value_or(0), ny.value_or(0), nz.value_or(0)};
  const auto used = layout.columns.begin() + (layout.normals ? 6 : 3);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i].empty()) continue;  // a trailing delimiter
    if (is_geometry_name(names[i])) {
      if (std::find(layout.columns.begin(), used, i) == used) {
        layout.dropped.push_back("column '" + spelled[i] + "' (" +
                                 (names[i][0] == 'n' && !layout.normals
                                      ? "normals need all of nx, ny and nz"
                                      : "a second one") +
                                 ")");
      }
      continue;
    }
    if (numeric && std::find(numeric->begin(), numeric->end(), i) == numeric->end()) {
      layout.dropped.push_back("column '" + spelled[i] + "' (not a number on the first data line)");
      continue;
    }
    AttributeField field = text_attribute_field(spelled[i]);
    for (std::size_t j = 0; j < layout.attributes.size(); ++j) {
      if (layout.attributes[j].name != field.name) continue;
      throw Error(ErrorCode::Corrupted,
                  file + ": columns '" + spelled[layout.attribute_columns[j]] + "' and '" +
                      spelled[i] + "' both give the attribute \"" + field.name + "\"");
    }
    layout.attribute_columns.push_back(i);
    layout.attributes.push_back(std::move(field));
  }
  return true;
}

// The opening pass: to the first data line, or (count) over the whole file.
class XyzScanner {
 public:
  XyzScanner(SequentialReader& in, const std::vector<std::size_t>& columns)
      : in_(in), given_(columns) {}

  XyzLayout run(bool count) {
    std::string line;
    layout_.data_begin = in_.position() + in_.remaining();
    for (;;) {
      const std::uint64_t number = in_.line_number();
      const std::uint64_t start = in_.position();
      if (!in_.read_line(line, kMaxLine)) break;
      if (seen_data_) {
        if (classify(line) == LineKind::Content) ++layout_.points;
        continue;
      }
      scan_opening_line(line, number, start);
      if (seen_data_ && !count) break;
    }
    choose_columns();
    return layout_;
  }

 private:
  void scan_opening_line(const std::string& line, std::uint64_t number, std::uint64_t start) {
    const LineKind kind = classify(line);
    if (kind == LineKind::Blank) return;
    if (kind == LineKind::Comment) {
      std::string_view text = trimmed(line);
      text.remove_prefix(text[0] == '#' ? 1 : 2);
      last_comment_ = std::string(text);
      return;
    }
    if (!seen_content_) {
      seen_content_ = true;
      layout_.delimiter = pick_delimiter(line);
    }
    split_fields(line, layout_.delimiter, fields_);
    std::vector<std::size_t> numeric;
    double value = 0;
    for (std::size_t i = 0; i < fields_.size(); ++i) {
      if (parse_number(fields_[i], value)) numeric.push_back(i);
    }
    if (numeric.size() < 3 && layout_.header_line == 0) {
      layout_.header_line = number;
      header_ = names_of(line);
      return;
    }
    seen_data_ = true;
    first_numeric_ = numeric;
    data_line_ = number;
    layout_.data_begin = start;
    ++layout_.points;
  }

  std::vector<std::string> names_of(std::string_view line) {
    std::vector<std::string_view> fields;
    split_fields(line, pick_delimiter(line), fields);
    std::vector<std::string> names;
    for (std::string_view f : fields) names.push_back(column_name(f));
    return names;
  }

  void choose_columns() {
    if (!given_.empty()) {
      if (given_.size() != 3 && given_.size() != 6) {
        throw Error(ErrorCode::InvalidArgument,
                    in_.name() + ": " + std::to_string(given_.size()) +
                        " columns given; give 3 (x y z) or 6 (x y z nx ny nz)");
      }
      std::copy(given_.begin(), given_.end(), layout_.columns.begin());
      layout_.normals = given_.size() == 6;
      return;
    }
    const std::vector<std::size_t>* numeric = seen_data_ ? &first_numeric_ : nullptr;
    if (columns_from_names(header_, layout_, in_.name(), numeric)) return;
    if (layout_.header_line == 0 &&
        columns_from_names(names_of(last_comment_), layout_, in_.name(), numeric)) {
      return;
    }
    if (!seen_data_) return;  // no points: the columns do not matter
    if (first_numeric_.size() < 3) {
      throw Error(ErrorCode::Corrupted, in_.name() + ": line " + std::to_string(data_line_) +
                                            ": fewer than three numeric columns");
    }
    layout_.columns = {first_numeric_[0], first_numeric_[1], first_numeric_[2], 0, 0, 0};
  }

  SequentialReader& in_;
  const std::vector<std::size_t>& given_;
  XyzLayout layout_;
  bool seen_content_ = false;
  bool seen_data_ = false;
  std::vector<std::string_view> fields_;
  std::vector<std::string> header_;
  std::string last_comment_;
  std::vector<std::size_t> first_numeric_;
  std::uint64_t data_line_ = 0;
};

class XyzPointReader final : public CountedPointReader {
 public:
  XyzPointReader(std::shared_ptr<const ByteSource> source,
                 const std::vector<std::size_t>& columns, bool count)
      : CountedPointReader(PointFormat::Xyz), source_(source), in_(source) {
    SequentialReader scan(std::move(source));
    layout_ = XyzScanner(scan, columns).run(count);
    if (count) set_points(layout_.points, layout_.normals);
    else set_unknown_points(layout_.normals);
    to_end_ = !count;
    set_attributes(layout_.attributes);
  }

  const std::string& path() const override { return in_.name(); }
  std::vector<std::string> dropped_fields() const override { return layout_.dropped; }
  std::uint64_t text_bytes() const override { return source_->size() - layout_.data_begin; }

 private:
  // A share of the lines: the file ends, for this reader, where they do.
  void keep_lines(std::uint64_t first, std::uint64_t last) override {
    const LineSpan span = lines_starting_in(*source_, layout_.data_begin, first, last);
    in_ = SequentialReader(source_prefix(source_, span.end));
    in_.seek(span.begin);
    lines_from_start_ = false;
    to_end_ = true;
  }

  // The line's number when the reader began at the start of the file,
  // else its byte offset.
  [[noreturn]] void fail(ErrorCode code, const std::string& what) const {
    throw Error(code, in_.name() + (lines_from_start_ ? ": line " + std::to_string(line_number_)
                                                      : ": the line at byte offset " + std::to_string(line_start_)) +
                          ": " + what);
  }

  // False at the end of a read to the end of the lines.
  bool next_data_line(std::uint64_t index) {
    for (;;) {
      line_number_ = in_.line_number();
      line_start_ = in_.position();
      if (!in_.read_line(line_, kMaxLine)) {
        if (to_end_) return false;
        fail(ErrorCode::Truncated, "file ends after " + std::to_string(index) + " of " +
                                       std::to_string(point_count()) + " points");
      }
      // The header line lies before the data, where a share never begins.
      if (lines_from_start_ && line_number_ == layout_.header_line) continue;
      if (classify(line_) == LineKind::Content) return true;
    }
  }

  std::size_t decode(std::uint64_t first, std::size_t n, double* xyz, float* normals,
                     AttributeTable& attributes) override {
    const int wanted = layout_.normals ? 6 : 3;
    for (std::size_t i = 0; i < n; ++i) {
      if (!next_data_line(first + i)) return i;
      split_fields(line_, layout_.delimiter, fields_);
      for (int k = 0; k < wanted; ++k) {
        const std::size_t column = layout_.columns[k];
        if (column >= fields_.size()) {
          fail(ErrorCode::Corrupted, std::to_string(fields_.size()) + " columns, column " +
                                         std::to_string(column) + " is needed");
        }
        double value = 0;
        if (!parse_number(fields_[column], value)) {
          fail(ErrorCode::Corrupted, in_quotes(fields_[column]) + " in column " +
                                         std::to_string(column) + " is not a number");
        }
        if (k < 3) {
          xyz[3 * i + k] = value;
        } else {
          normals[3 * i + k - 3] = static_cast<float>(value);
        }
      }
      const bool finite = finite_point(xyz + 3 * i);
      for (std::size_t j = 0; j < layout_.attribute_columns.size(); ++j) {
        const std::size_t column = layout_.attribute_columns[j];
        if (column >= fields_.size()) {
          fail(ErrorCode::Corrupted, std::to_string(fields_.size()) + " columns, column " +
                                         std::to_string(column) + " (" +
                                         layout_.attributes[j].name + ") is needed");
        }
        parse_attribute_token(
            fields_[column], attributes, j, i,
            [&] {
              return in_.name() + (lines_from_start_ ? ": line " + std::to_string(line_number_)
                                                     : ": the line at byte offset " + std::to_string(line_start_));
            },
            finite);
      }
    }
    return n;
  }

  std::shared_ptr<const ByteSource> source_;  // the whole file
  SequentialReader in_;
  XyzLayout layout_;
  bool to_end_ = false;             // reads end at the end of the lines, not at a count
  bool lines_from_start_ = true;    // line numbers count from the file's start
  std::string line_;
  std::uint64_t line_number_ = 0;
  std::uint64_t line_start_ = 0;    // byte offset of line_
  std::vector<std::string_view> fields_;
};

}  // namespace

std::unique_ptr<PointReader> open_xyz_reader(const std::string& path,
                                             const std::vector<std::size_t>& columns, bool count_points) {
  return std::make_unique<XyzPointReader>(open_file_source(path), columns, count_points);
}

std::unique_ptr<PointReader> open_xyz_reader_from_bytes(std::vector<std::uint8_t> bytes,
                                                        std::string name,
                                                        const std::vector<std::size_t>& columns,
                                                        bool count_points) {
  return std::make_unique<XyzPointReader>(memory_source(std::move(bytes), std::move(name)),
                                          columns, count_points);
}

}  // namespace sspc::io
