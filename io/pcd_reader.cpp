#include "io/pcd_reader.hpp"

#include <array>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/byte_source.hpp"
#include "io/counted_point_reader.hpp"
#include "io/pcd_header.hpp"
#include "io/sequential_reader.hpp"
#include "io/text_fields.hpp"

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

class PcdPointReader final : public CountedPointReader {
 public:
  explicit PcdPointReader(std::shared_ptr<const ByteSource> source)
      : CountedPointReader(PointFormat::Pcd), in_(std::move(source)),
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
  }

  const std::string& path() const override { return in_.name(); }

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

  void decode(std::uint64_t first, std::size_t n, double* xyz, float* normals) override {
    for (std::size_t i = 0; i < n; ++i) {
      if (header_.data == PcdData::Ascii) {
        decode_line(first + i);
      } else {
        decode_record(first + i);
      }
      for (int k = 0; k < 3; ++k) xyz[3 * i + k] = values_[k];
      if (normals) {
        for (int k = 0; k < 3; ++k) normals[3 * i + k] = static_cast<float>(values_[3 + k]);
      }
    }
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

  [[noreturn]] void fail_line(ErrorCode code, const std::string& what) const {
    throw Error(code, in_.name() + ": line " + std::to_string(line_number_) + ": " + what);
  }

  void decode_line(std::uint64_t index) {
    do {
      line_number_ = in_.line_number();
      if (!in_.read_line(line_, kMaxAsciiLine)) {
        fail_line(ErrorCode::Truncated, "file ends after " + std::to_string(index) + " of " +
                                            std::to_string(header_.points) + " points");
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
      parse_wanted(field, token, index);
    }
    if (value < header_.value_count) {
      fail_line(ErrorCode::Truncated, "point " + std::to_string(index) + " has " +
                                          std::to_string(value) + " of its " +
                                          std::to_string(header_.value_count) + " values");
    }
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

  SequentialReader in_;
  PcdHeader header_;
  std::array<std::size_t, 6> wanted_{};  // field indices of x y z nx ny nz
  std::size_t wanted_count_ = 3;
  std::array<double, 6> values_{};
  std::vector<std::uint8_t> record_;
  std::string line_;
  std::uint64_t line_number_ = 0;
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
