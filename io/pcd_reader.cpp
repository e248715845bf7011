#include "io/pcd_reader.hpp"

#include <array>
#include <cmath>
#include <cstring>
#include <optional>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/byte_source.hpp"
#include "io/counted_point_reader.hpp"
#include "io/pcd_header.hpp"
#include "io/sequential_reader.hpp"
#include "io/text_fields.hpp"
#include "io/text_lines.hpp"

namespace sspc::io {
namespace {

constexpr std::size_t kMaxAsciiLine = std::size_t{1} << 24;

double load_value(const std::uint8_t* p, const PcdField& f) {
  if (f.type == 'F') return f.size == 4 ? load_le<float>(p) : load_le<double>(p);
  const bool is_signed = f.type == 'I';
  switch (f.size) {
    case 1: return is_signed ? static_cast<double>(static_cast<std::int8_t>(p[0])) : p[0];
    case 2: return is_signed ? load_le<std::int16_t>(p) : load_le<std::uint16_t>(p);
    case 4: return is_signed ? load_le<std::int32_t>(p) : load_le<std::uint32_t>(p);
    default:
      return is_signed ? static_cast<double>(load_le<std::int64_t>(p))
                       : static_cast<double>(load_le<std::uint64_t>(p));
  }
}

std::optional<ScalarType> pcd_scalar_type(const PcdField& f) {
  if (f.type == 'F') return f.size == 4 ? ScalarType::F32 : ScalarType::F64;
  const bool is_signed = f.type == 'I';
  switch (f.size) {
    case 1: return is_signed ? ScalarType::I8 : ScalarType::U8;
    case 2: return is_signed ? ScalarType::I16 : ScalarType::U16;
    case 4: return is_signed ? ScalarType::I32 : ScalarType::U32;
    case 8: return is_signed ? ScalarType::I64 : ScalarType::U64;
    default: return std::nullopt;  // parse_pcd_header allows no other size
  }
}

// How one PCD field reaches the block.
struct FieldUse {
  enum class Kind { Skip, Geometry, Attribute, Colour };
  Kind kind = Kind::Skip;
  int geometry = 0;         // Geometry: 0..5, x y z nx ny nz
  std::size_t attribute = 0;  // Attribute: its index; Colour: red's, then green, blue, alpha
  int channels = 0;         // Colour: 3 (rgb) or 4 (rgba)
};

class PcdPointReader final : public CountedPointReader {
 public:
  explicit PcdPointReader(std::shared_ptr<const ByteSource> source)
      : CountedPointReader(PointFormat::Pcd), source_(source), in_(std::move(source)),
        header_(parse_pcd_header(in_)) {
    if (header_.data == PcdData::BinaryCompressed) {
      throw Error(ErrorCode::InvalidArgument,
                  in_.name() + ": line " + std::to_string(in_.line_number() - 1) +
                      ": DATA binary_compressed is not supported; convert the file to "
                      "binary or ascii first (pcl_convert_pcd_ascii_binary in.pcd out.pcd 1)");
    }
    const auto nx = header_.find("normal_x"), ny = header_.find("normal_y"),
               nz = header_.find("normal_z");
    const bool normals = nx && ny && nz;
    wanted_ = {*header_.find("x"), *header_.find("y"), *header_.find("z"),
               normals ? *nx : 0, normals ? *ny : 0, normals ? *nz : 0};
    wanted_count_ = normals ? 6 : 3;
    check_count_fits();
    set_points(header_.points, normals);
    choose_attributes();
    set_attributes(attributes_);
  }

  const std::string& path() const override { return in_.name(); }
  std::vector<std::string> dropped_fields() const override { return dropped_; }
  // Binary records have one size; ascii lines are cut by bytes.
  std::uint64_t start_step() const override { return header_.data == PcdData::Binary ? 1 : 0; }
  std::uint64_t text_bytes() const override {
    return header_.data == PcdData::Ascii ? source_->size() - header_.data_offset : 0;
  }
  std::optional<DeclaredLines> declared_lines() const override {
    if (text_bytes() == 0) return std::nullopt;
    return declared();
  }
  bool float_coordinates() const override {
    for (int a = 0; a < 3; ++a)
      if (header_.fields[wanted_[a]].type != 'F' || header_.fields[wanted_[a]].size != 4) return false;
    return true;
  }

 private:
  void check_count_fits() const {
    const bool ascii = header_.data == PcdData::Ascii;
    // Fewest bytes of a point: its binary record, or a digit and a separator
    // per value (the last line may lack its newline).
    const std::uint64_t least = ascii ? 2 * header_.value_count : header_.record_size;
    const std::uint64_t budget = in_.remaining() + (ascii ? 1 : 0);
    if (header_.points > budget / least) {
      throw Error(ErrorCode::Truncated,
                  in_.name() + ": byte offset " + std::to_string(header_.data_offset) + ": " +
                      std::to_string(header_.points) + " points of at least " +
                      std::to_string(least) + " bytes declared, the file holds at most " +
                      std::to_string(budget / least));
    }
  }

  // Every single-valued field but the coordinates and normals becomes an
  // attribute; PCL's packed rgb and rgba become red, green, blue (and
  // alpha). Throws Corrupted when two give the same name.
  void choose_attributes() {
    uses_.resize(header_.fields.size());
    for (std::size_t k = 0; k < wanted_count_; ++k) {
      uses_[wanted_[k]] = {FieldUse::Kind::Geometry, static_cast<int>(k), 0, 0};
    }
    std::vector<std::string> spelled;  // the field behind each attribute
    const auto add = [&](const std::string& name, ScalarType type, const std::string& from) {
      AttributeField field = make_attribute_field(name, type);
      for (std::size_t j = 0; j < attributes_.size(); ++j) {
        if (attributes_[j].name != field.name) continue;
        throw Error(ErrorCode::Corrupted,
                    in_.name() + ": fields '" + spelled[j] + "' and '" + from +
                        "' both give the attribute \"" + field.name + "\"");
      }
      attributes_.push_back(std::move(field));
      spelled.push_back(from);
    };
    for (std::size_t i = 0; i < header_.fields.size(); ++i) {
      const PcdField& f = header_.fields[i];
      if (uses_[i].kind == FieldUse::Kind::Geometry) continue;
      if (f.name == "_") continue;  // PCL's padding
      if (f.count != 1) {
        dropped_.push_back("field '" + f.name + "' (" + std::to_string(f.count) + " values)");
        continue;
      }
      if (is_geometry(f.name)) {
        dropped_.push_back("field '" + f.name + "' (" +
                           (f.name[0] == 'n' && wanted_count_ == 3
                                ? "normals need all of normal_x, normal_y and normal_z"
                                : "a second one") +
                           ")");
        continue;
      }
      if ((f.name == "rgb" || f.name == "rgba") && f.size == 4) {
        const int channels = f.name == "rgb" ? 3 : 4;
        uses_[i] = {FieldUse::Kind::Colour, 0, attributes_.size(), channels};
        for (const char* c : {"red", "green", "blue", "alpha"}) {
          if (channels == 3 && c[0] == 'a') break;
          add(c, ScalarType::U8, f.name);
        }
        continue;
      }
      uses_[i] = {FieldUse::Kind::Attribute, 0, attributes_.size(), 0};
      add(f.name, *pcd_scalar_type(f), f.name);
    }
    tokens_.resize(header_.fields.size());
  }

  static bool is_geometry(const std::string& name) {
    for (const char* g : {"x", "y", "z", "normal_x", "normal_y", "normal_z"}) {
      if (name == g) return true;
    }
    return false;
  }

  std::string point_position(std::uint64_t index) const {
    return in_.name() + ": " + (header_.data == PcdData::Ascii ? line_position() + ": " : "") + "point " +
           std::to_string(index);
  }

  // In a share of the lines, which does not count them from the start of
  // the file, by its byte offset (the point numbers count from the share's
  // first line).
  std::string line_position() const {
    return to_end_of_lines_ ? "the line at byte offset " + std::to_string(line_start_)
                            : "line " + std::to_string(line_number_);
  }

  DeclaredLines declared() const { return {header_.points, "points"}; }

  void move_to(std::uint64_t record) override { in_.seek(header_.data_offset + record * header_.record_size); }

  // A share of the lines: the file ends, for this reader, where they do.
  void keep_lines(std::uint64_t first, std::uint64_t last) override {
    const LineSpan span = lines_starting_in(*source_, header_.data_offset, first, last);
    in_ = SequentialReader(source_prefix(source_, span.end));
    in_.seek(span.begin);
    to_end_of_lines_ = true;
  }

  std::size_t decode(std::uint64_t first, std::size_t n, double* xyz, float* normals,
                     AttributeTable& attributes) override {
    for (std::size_t i = 0; i < n; ++i) {
      if (header_.data == PcdData::Ascii) {
        if (!decode_line(first + i)) return i;
      } else {
        decode_record(first + i);
      }
      for (int k = 0; k < 3; ++k) xyz[3 * i + k] = values_[k];
      if (normals) {
        for (int k = 0; k < 3; ++k) normals[3 * i + k] = static_cast<float>(values_[3 + k]);
      }
      if (!attributes_.empty()) {
        if (header_.data == PcdData::Ascii) {
          parse_attributes(first + i, i, attributes);
        } else {
          copy_attributes(first + i, i, attributes);
        }
      }
    }
    return n;
  }

  void decode_record(std::uint64_t index) {
    record_.resize(header_.record_size);
    if (in_.read(record_) != record_.size()) {
      throw Error(ErrorCode::Truncated,
                  in_.name() + ": byte offset " + std::to_string(in_.position()) +
                      ": file ends within point " + std::to_string(index) + " of " +
                      std::to_string(header_.points));
    }
    for (std::size_t k = 0; k < wanted_count_; ++k) {
      const PcdField& f = header_.fields[wanted_[k]];
      values_[k] = load_value(record_.data() + f.offset, f);
    }
  }

  static void put_colour(AttributeTable& t, const FieldUse& use, std::size_t row,
                         std::uint32_t packed) {
    // PCL packs 0xAARRGGBB; rgb's top byte is padding.
    const int shifts[4] = {16, 8, 0, 24};
    for (int c = 0; c < use.channels; ++c) {
      t.column(use.attribute + c)[row] = static_cast<std::uint8_t>(packed >> shifts[c]);
    }
  }

  // A binary record's attribute values, as they are: PCD is little-endian
  // like the columns, and each field's type is its attribute's.
  void copy_attributes(std::uint64_t index, std::size_t row, AttributeTable& t) const {
    for (std::size_t i = 0; i < uses_.size(); ++i) {
      const FieldUse& use = uses_[i];
      const std::uint8_t* p = record_.data() + header_.fields[i].offset;
      if (use.kind == FieldUse::Kind::Colour) {
        put_colour(t, use, row, load_le<std::uint32_t>(p));
      } else if (use.kind == FieldUse::Kind::Attribute) {
        const PcdField& f = header_.fields[i];
        std::uint8_t* out = t.column(use.attribute).data() + row * f.size;
        std::memcpy(out, p, f.size);
        if (f.type == 'F' && !std::isfinite(load_value(p, f))) {
          if (finite_point(values_.data())) {
            check_value(t.fields()[use.attribute], load_value(p, f), point_position(index));
          }
          std::memset(out, 0, f.size);  // a point without a position: see parse_attribute_token
        }
      }
    }
  }

  void parse_attributes(std::uint64_t index, std::size_t row, AttributeTable& t) const {
    const bool finite = finite_point(values_.data());
    const auto where = [&] { return point_position(index); };
    for (std::size_t i = 0; i < uses_.size(); ++i) {
      const FieldUse& use = uses_[i];
      if (use.kind == FieldUse::Kind::Attribute) {
        parse_attribute_token(tokens_[i], t, use.attribute, row, where, finite);
      } else if (use.kind == FieldUse::Kind::Colour) {
        put_colour(t, use, row, parse_colour(tokens_[i], index));
      }
    }
  }

  // PCL writes ascii rgb as the unsigned integer of its bits (a float rgb
  // with alpha 255 is a NaN), older versions as the float itself.
  std::uint32_t parse_colour(std::string_view token, std::uint64_t index) const {
    std::uint32_t bits = 0;
    if (parse_number(token, bits)) return bits;
    std::int32_t signed_bits = 0;
    if (parse_number(token, signed_bits)) return static_cast<std::uint32_t>(signed_bits);
    float f = 0;
    if (parse_number(token, f)) {
      std::memcpy(&bits, &f, sizeof bits);
      return bits;
    }
    throw Error(ErrorCode::Corrupted, point_position(index) + ": " + in_quotes(token) +
                                          " is not a packed colour");
  }

  [[noreturn]] void fail_line(ErrorCode code, const std::string& what) const {
    throw Error(code, in_.name() + ": " + line_position() + ": " + what);
  }

  // False at the end of a share's lines.
  bool decode_line(std::uint64_t index) {
    do {
      line_number_ = in_.line_number();
      line_start_ = in_.position();
      if (!in_.read_line(line_, kMaxAsciiLine)) {
        if (to_end_of_lines_) return false;
        throw lines_end_early(in_.name(), line_number_, index, declared());
      }
    } while (WordTokens(line_).at_end());
    WordTokens tokens(line_);
    std::string_view token;
    std::size_t field = 0, value = 0;
    for (; tokens.next(token); ++value) {
      if (value == header_.value_count) {
        fail_line(ErrorCode::Corrupted, "point " + std::to_string(index) + " has more than " +
                                            std::to_string(header_.value_count) + " values");
      }
      while (header_.fields[field].first_value + header_.fields[field].count <= value) ++field;
      if (header_.fields[field].count == 1) tokens_[field] = token;
      parse_wanted(field, token, index);
    }
    if (value < header_.value_count) {
      fail_line(ErrorCode::Truncated, "point " + std::to_string(index) + " has " +
                                          std::to_string(value) + " of its " +
                                          std::to_string(header_.value_count) + " values");
    }
    return true;
  }

  void parse_wanted(std::size_t field, std::string_view token, std::uint64_t index) {
    const PcdField& f = header_.fields[field];
    if (f.count != 1) return;
    for (std::size_t k = 0; k < wanted_count_; ++k) {
      if (wanted_[k] != field) continue;
      if (!parse_real(token, f.type == 'F' && f.size == 4, values_[k])) {
        fail_line(ErrorCode::Corrupted, in_quotes(token) + " is not a number (point " +
                                            std::to_string(index) + ", field " + f.name + ")");
      }
    }
  }

  std::shared_ptr<const ByteSource> source_;  // the whole file
  SequentialReader in_;
  PcdHeader header_;
  std::array<std::size_t, 6> wanted_{};  // field indices of x y z nx ny nz
  std::size_t wanted_count_ = 3;
  std::array<double, 6> values_{};
  std::vector<FieldUse> uses_;  // per field
  std::vector<AttributeField> attributes_;
  std::vector<std::string> dropped_;
  std::vector<std::string_view> tokens_;  // per single-valued field, into line_
  std::vector<std::uint8_t> record_;
  std::string line_;
  std::uint64_t line_number_ = 0;
  std::uint64_t line_start_ = 0;  // byte offset of line_
  bool to_end_of_lines_ = false;  // a share of the lines: they end the input
};

}  // namespace

std::unique_ptr<PointReader> open_pcd_reader(const std::string& path) {
  return std::make_unique<PcdPointReader>(open_file_source(path));
}

std::unique_ptr<PointReader> open_pcd_reader_from_bytes(std::vector<std::uint8_t> bytes,
                                                        std::string name) {
  return std::make_unique<PcdPointReader>(memory_source(std::move(bytes), std::move(name)));
}

}  // namespace sspc::io
