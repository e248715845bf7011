#include "io/las_writer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "error/error.hpp"
#include "io/byte_cursor.hpp"

namespace sspc::io {
namespace {

constexpr std::uint16_t kMaxVlrData = 0xFFFF;
constexpr std::uint64_t kMaxLegacyCount = std::numeric_limits<std::uint32_t>::max();
// Global encoding bits that stay true of what sspc writes: GPS time type
// and "coordinate system as WKT". Waveform and synthetic-return bits go.
constexpr std::uint16_t kKeptGlobalEncoding = 0x0011;
// The default scale resolves a 100000th of the first block's extent (at
// most 0.001 units), so int32 spans over two thousand such extents beyond
// the offset: room for the blocks that follow.
constexpr double kStepsPerExtent = 1e5;
constexpr int kCoarsestScaleExponent = -3;
constexpr int kFinestScaleExponent = -12;

std::uint8_t return_one_of_one(std::uint8_t point_format) {
  return point_format >= 6 ? 0x11 : 0x09;
}

void check_frame(const LasFrame& f, const std::string& path) {
  if (f.point_format > kLasMaxPointFormat || f.version_minor > 4) {
    throw Error(ErrorCode::InvalidArgument,
                path + ": LAS 1." + std::to_string(f.version_minor) + " point format " +
                    std::to_string(f.point_format) + " does not exist");
  }
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(f.scale[a]) || f.scale[a] == 0 || !std::isfinite(f.offset[a])) {
      throw Error(ErrorCode::InvalidArgument,
                  path + ": LAS scale and offset must be finite and the scale non-zero");
    }
  }
}

void append_record(ByteAppender& out, const LasRecord& r, bool extended,
                   std::uint16_t reserved) {
  out.put<std::uint16_t>(reserved);
  out.fixed_string(r.user_id, 16);
  out.put<std::uint16_t>(r.record_id);
  if (extended) {
    out.put<std::uint64_t>(r.data.size());
  } else {
    out.put<std::uint16_t>(static_cast<std::uint16_t>(r.data.size()));
  }
  out.fixed_string(r.description, 32);
  out.append(r.data);
}

}  // namespace

LasWriter::LasWriter(std::string path, LasWriterOptions options)
    : file_(std::move(path)), point_count_(options.point_count) {
  header_.frame.system_identifier = "OTHER";
  header_.frame.generating_software = "sspc";
  if (options.frame) adopt_frame(*options.frame);
  write_preamble();
}

LasWriter::~LasWriter() = default;

void LasWriter::adopt_frame(const LasFrame& frame) {
  check_frame(frame, path());
  LasFrame& f = header_.frame;
  f = frame;
  f.version_minor = std::max(f.version_minor, las_min_minor(f.point_format));
  f.global_encoding &= kKeptGlobalEncoding;
  for (std::size_t i = 0; i < f.crs_records.size(); ++i) {
    if (f.crs_records[i].data.size() <= kMaxVlrData) continue;
    if (f.version_minor < 4) {
      throw Error(ErrorCode::LimitExceeded,
                  path() + ": coordinate system record of " +
                      std::to_string(f.crs_records[i].data.size()) +
                      " bytes needs an EVLR, which LAS 1." +
                      std::to_string(f.version_minor) + " does not have");
    }
    evlrs_.push_back(i);
  }
  frame_fixed_ = true;
}

void LasWriter::write_preamble() {
  const LasFrame& f = header_.frame;
  header_.header_size = las_header_size(f.version_minor);
  header_.record_length = kLasRecordLength[f.point_format];
  ByteAppender records;
  std::uint32_t vlrs = 0;
  // LAS 1.0 names the reserved field "record signature" and wants 0xAABB.
  const std::uint16_t reserved = f.version_minor == 0 ? 0xAABB : 0;
  for (std::size_t i = 0; i < f.crs_records.size(); ++i) {
    if (std::find(evlrs_.begin(), evlrs_.end(), i) != evlrs_.end()) continue;
    append_record(records, f.crs_records[i], false, reserved);
    ++vlrs;
  }
  if (f.version_minor == 0) records.append(kLas10DataStart);
  const std::uint64_t data_offset = header_.header_size + records.bytes().size();
  if (data_offset > std::numeric_limits<std::uint32_t>::max()) {
    throw Error(ErrorCode::LimitExceeded, path() + ": LAS records do not fit before 4 GiB");
  }
  header_.vlr_count = vlrs;
  header_.point_data_offset = static_cast<std::uint32_t>(data_offset);
  const auto head = encode_las_header(header_);
  file_.write(reinterpret_cast<const char*>(head.data()), head.size());
  file_.write(records.bytes());
}

void LasWriter::choose_frame(const PointBlock& first) {
  std::array<double, 3> lo{}, hi{};
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < first.xyz.size(); ++i) {
    const double v = first.xyz[i];
    if (!std::isfinite(v)) continue;
    lo[i % 3] = std::min(lo[i % 3], v);
    hi[i % 3] = std::max(hi[i % 3], v);
  }
  double extent = 0;
  for (int a = 0; a < 3; ++a) {
    if (lo[a] <= hi[a]) extent = std::max(extent, hi[a] - lo[a]);
  }
  int exponent = kCoarsestScaleExponent;
  if (extent > 0) {
    exponent = static_cast<int>(std::floor(std::log10(extent / kStepsPerExtent)));
    exponent = std::clamp(exponent, kFinestScaleExponent, kCoarsestScaleExponent);
  }
  LasFrame& f = header_.frame;
  const double step = std::pow(10.0, exponent + 6);
  for (int a = 0; a < 3; ++a) {
    f.scale[a] = std::pow(10.0, exponent);
    f.offset[a] = lo[a] <= hi[a] ? std::floor(lo[a] / step) * step : 0.0;
  }
  frame_fixed_ = true;
}

void LasWriter::write(const PointBlock& block) {
  check_block(block, false, path());
  const std::size_t n = block.size();
  point_count_.check_room(written_, n, path());
  if (header_.frame.version_minor < 4 && written_ + n > kMaxLegacyCount) {
    throw Error(ErrorCode::LimitExceeded,
                path() + ": LAS 1." + std::to_string(header_.frame.version_minor) +
                    " holds at most " + std::to_string(kMaxLegacyCount) + " points");
  }
  if (n == 0) return;
  if (!frame_fixed_) choose_frame(block);
  quantize(block);
  file_.write(buffer_);
  written_ += n;
}

void LasWriter::quantize(const PointBlock& block) {
  const LasFrame& f = header_.frame;
  const std::size_t stride = header_.record_length;
  buffer_.assign(block.size() * stride, 0);
  const std::uint8_t returns = return_one_of_one(f.point_format);
  for (std::size_t i = 0; i < block.size(); ++i) {
    std::uint8_t* record = buffer_.data() + i * stride;
    for (int a = 0; a < 3; ++a) {
      const double x = block.xyz[3 * i + a];
      const double q = std::round((x - f.offset[a]) / f.scale[a]);
      const auto where = [&] {
        return path() + ": point " + std::to_string(written_ + i) + " axis " +
               std::to_string(a) + ": ";
      };
      if (!std::isfinite(x)) {
        throw Error(ErrorCode::InvalidArgument,
                    where() + "LAS cannot store a non-finite coordinate");
      }
      if (!(q >= std::numeric_limits<std::int32_t>::min() &&
            q <= std::numeric_limits<std::int32_t>::max())) {
        throw Error(ErrorCode::LimitExceeded,
                    where() + std::to_string(x) + " does not fit a LAS int32 at scale " +
                        std::to_string(f.scale[a]) + " and offset " +
                        std::to_string(f.offset[a]));
      }
      store_le<std::int32_t>(record + 4 * a, static_cast<std::int32_t>(q));
      const double stored = q * f.scale[a] + f.offset[a];
      header_.min[a] = written_ + i == 0 ? stored : std::min(header_.min[a], stored);
      header_.max[a] = written_ + i == 0 ? stored : std::max(header_.max[a], stored);
    }
    record[kLasReturnByte] = returns;
  }
}

void LasWriter::commit() {
  if (file_.committed()) return;
  point_count_.check_complete(written_, path());
  header_.point_count = written_;
  header_.count_by_return.fill(0);
  header_.count_by_return[0] = written_;
  if (!evlrs_.empty()) {
    header_.first_evlr_offset = file_.bytes_written();
    header_.evlr_count = static_cast<std::uint32_t>(evlrs_.size());
    ByteAppender records;
    for (std::size_t i : evlrs_) append_record(records, header_.frame.crs_records[i], true, 0);
    file_.write(records.bytes());
  }
  const auto head = encode_las_header(header_);
  file_.overwrite(0, reinterpret_cast<const char*>(head.data()), head.size());
  file_.commit();
}

}  // namespace sspc::io
