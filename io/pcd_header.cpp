#include "io/pcd_header.hpp"

#include <limits>
#include <string_view>

#include "error/error.hpp"
#include "io/text_fields.hpp"

namespace sspc::io {
namespace {

std::vector<std::string_view> words_of(std::string_view line) {
  std::vector<std::string_view> words;
  WordTokens tokens(line);
  std::string_view word;
  while (tokens.next(word)) words.push_back(word);
  return words;
}

// Accumulates the header lines, one keyword per method.
class PcdHeaderParser {
 public:
  explicit PcdHeaderParser(SequentialReader& in) : in_(in) {}

  PcdHeader run() {
    std::string line;
    for (;;) {
      line_ = in_.line_number();
      if (in_.position() > kMaxPcdHeaderSize) {
        fail("header not ended by DATA within " + std::to_string(kMaxPcdHeaderSize) + " bytes");
      }
      if (!in_.read_line(line, kMaxPcdHeaderSize)) fail("header not ended: no DATA line");
      const auto words = words_of(line);
      if (words.empty() || words[0][0] == '#') continue;
      if (keyword(words)) break;
    }
    finish();
    header_.data_offset = in_.position();
    return std::move(header_);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(ErrorCode::Corrupted, in_.name() + ": line " + std::to_string(line_) + ": " + what);
  }

  std::uint64_t count_of(std::string_view word, std::uint64_t limit) const {
    std::uint64_t value = 0;
    if (!parse_number(word, value) || value > limit) {
      fail(in_quotes(word) + " is not a count (at most " + std::to_string(limit) + ")");
    }
    return value;
  }

  void expect_args(const std::vector<std::string_view>& words, std::size_t n) const {
    if (words.size() != n + 1) {
      fail(std::string(words[0]) + " takes " + std::to_string(n) + " values, " +
           std::to_string(words.size() - 1) + " given");
    }
  }

  // Returns true at DATA, the last header line.
  bool keyword(const std::vector<std::string_view>& words) {
    const std::string_view key = words[0];
    const std::vector<std::string_view> values(words.begin() + 1, words.end());
    if (key == "VERSION" || key == "VIEWPOINT") return false;
    if (key == "FIELDS" || key == "COLUMNS") {
      names_.assign(values.begin(), values.end());
    } else if (key == "SIZE") {
      sizes_.assign(values.begin(), values.end());
    } else if (key == "TYPE") {
      types_.assign(values.begin(), values.end());
    } else if (key == "COUNT") {
      counts_.assign(values.begin(), values.end());
    } else if (key == "WIDTH") {
      expect_args(words, 1);
      width_ = count_of(values[0], std::numeric_limits<std::uint64_t>::max());
    } else if (key == "HEIGHT") {
      expect_args(words, 1);
      header_.height = count_of(values[0], std::numeric_limits<std::uint64_t>::max());
    } else if (key == "POINTS") {
      expect_args(words, 1);
      points_ = count_of(values[0], std::numeric_limits<std::uint64_t>::max());
    } else if (key == "DATA") {
      expect_args(words, 1);
      data(values[0]);
      return true;
    } else {
      fail("unknown header keyword " + in_quotes(key));
    }
    return false;
  }

  void data(std::string_view encoding) {
    if (encoding == "ascii") {
      header_.data = PcdData::Ascii;
    } else if (encoding == "binary") {
      header_.data = PcdData::Binary;
    } else if (encoding == "binary_compressed") {
      header_.data = PcdData::BinaryCompressed;
    } else {
      fail("unknown DATA encoding " + in_quotes(encoding));
    }
  }

  void finish() {
    if (names_.empty()) fail("no FIELDS line before DATA");
    if (!width_) fail("no WIDTH line before DATA");
    const std::size_t n = names_.size();
    if (sizes_.size() != n || types_.size() != n || (!counts_.empty() && counts_.size() != n)) {
      fail(std::to_string(n) + " FIELDS but " + std::to_string(sizes_.size()) + " SIZE, " +
           std::to_string(types_.size()) + " TYPE and " + std::to_string(counts_.size()) +
           " COUNT values");
    }
    for (std::size_t i = 0; i < n; ++i) add_field(i);
    header_.width = *width_;
    if (header_.height != 0 &&
        header_.width > std::numeric_limits<std::uint64_t>::max() / header_.height) {
      fail("WIDTH * HEIGHT overflows");
    }
    header_.points = header_.width * header_.height;
    if (points_ && *points_ != header_.points) {
      fail("POINTS " + std::to_string(*points_) + " is not WIDTH * HEIGHT = " +
           std::to_string(header_.points));
    }
    for (const char* axis : {"x", "y", "z"}) {
      if (!header_.find(axis)) fail(std::string("no single-valued field ") + axis);
    }
  }

  void add_field(std::size_t i) {
    PcdField field;
    field.name = names_[i];
    if (types_[i].size() != 1) fail("TYPE " + in_quotes(types_[i]) + " is not F, I or U");
    field.type = types_[i][0];
    field.size = static_cast<std::size_t>(count_of(sizes_[i], 8));
    field.count = counts_.empty() ? 1 : static_cast<std::size_t>(count_of(counts_[i], kMaxPcdFieldCount));
    const bool integer_size = field.size == 1 || field.size == 2 || field.size == 4 || field.size == 8;
    const bool valid = field.type == 'F' ? (field.size == 4 || field.size == 8)
                                         : (field.type == 'I' || field.type == 'U') && integer_size;
    if (!valid || field.count == 0) {
      fail("field " + field.name + ": TYPE " + std::string(1, field.type) + " SIZE " +
           std::to_string(field.size) + " COUNT " + std::to_string(field.count) +
           " is not a PCD value type");
    }
    field.offset = header_.record_size;
    field.first_value = header_.value_count;
    header_.record_size += field.size * field.count;
    header_.value_count += field.count;
    header_.fields.push_back(std::move(field));
  }

  SequentialReader& in_;
  PcdHeader header_;
  // Copies: the line they come from is overwritten by the next one.
  std::vector<std::string> names_, sizes_, types_, counts_;
  std::optional<std::uint64_t> width_, points_;
  std::uint64_t line_ = 1;
};

}  // namespace

std::optional<std::size_t> PcdHeader::find(const std::string& name) const {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].name == name && fields[i].count == 1) return i;
  }
  return std::nullopt;
}

PcdHeader parse_pcd_header(SequentialReader& in) { return PcdHeaderParser(in).run(); }

}  // namespace sspc::io
