#include "io/las_writer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <tbb/parallel_for.h>

#include "error/error.hpp"
#include "io/byte_cursor.hpp"
#include "io/byte_order.hpp"
#include "io/laz/laz_vlr.hpp"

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

bool has(const std::vector<AttributeField>& fields, const char* name) {
  return std::any_of(fields.begin(), fields.end(), [&](const AttributeField& f) { return f.name == name; });
}

// The smallest point format with a field for each of these attributes.
std::uint8_t point_format_for(const std::vector<AttributeField>& a) {
  const bool time = has(a, "gps_time");
  const bool colour = has(a, "red") || has(a, "green") || has(a, "blue");
  if (has(a, "nir")) return 8;
  if (has(a, "overlap") || has(a, "scanner_channel")) return colour ? 7 : 6;
  if (colour) return time ? 3 : 2;
  return time ? 1 : 0;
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
    : file_(std::move(path), WriteOrder::rewrites), point_count_(options.point_count) {
  header_.compressed = options.compressed;
  header_.frame.system_identifier = "OTHER";
  header_.frame.generating_software = "sspc";
  if (options.frame) adopt_frame(*options.frame);
  lay_out_fields(options.attributes);
  write_preamble();
}

LasWriter::~LasWriter() = default;

void LasWriter::adopt_frame(const LasFrame& frame) {
  check_frame(frame, path());
  LasFrame& f = header_.frame;
  f = frame;
  f.version_minor = std::max(f.version_minor, las_min_minor(f.point_format));
  f.global_encoding &= kKeptGlobalEncoding;
  for (std::size_t i = 0; i < f.kept_records.size(); ++i) {
    if (f.kept_records[i].data.size() <= kMaxVlrData) continue;
    if (f.version_minor < 4) {
      throw Error(ErrorCode::LimitExceeded,
                  path() + ": coordinate system record of " +
                      std::to_string(f.kept_records[i].data.size()) +
                      " bytes needs an EVLR, which LAS 1." +
                      std::to_string(f.version_minor) + " does not have");
    }
    evlrs_.push_back(i);
  }
  frame_fixed_ = true;
}

void LasWriter::lay_out_fields(const std::vector<AttributeField>& attributes) {
  check_unique_names(attributes, path());
  attributes_ = attributes;
  LasFrame& f = header_.frame;
  if (!frame_fixed_) f.point_format = point_format_for(attributes);
  f.point_format = las_format_without_waves(f.point_format);
  f.version_minor = std::max(f.version_minor, las_min_minor(f.point_format));
  slots_ = las_standard_slots(f.point_format);
  std::vector<bool> placed(attributes.size(), false);
  for (const LasFieldSlot& s : slots_) {
    int source = -1;
    for (std::size_t a = 0; a < attributes.size(); ++a) {
      if (attributes[a].name == s.field.name) {
        source = static_cast<int>(a);
        placed[a] = true;
      }
    }
    slot_source_.push_back(source);
    if (source >= 0 && !is_integer(attributes[source].type) && is_integer(s.field.type))
      notes_.push_back(s.field.name + " (" + scalar_type_name(attributes[source].type) +
                       ") is rounded to whole numbers in its LAS field (" + scalar_type_name(s.field.type) + ")");
    if (s.field.name == "return_number" && source >= 0) return_field_ = static_cast<std::size_t>(source);
  }
  std::vector<AttributeField> extra;
  std::vector<int> extra_source;
  for (std::size_t a = 0; a < attributes.size(); ++a) {
    if (placed[a]) continue;
    extra.push_back(attributes[a]);
    extra_source.push_back(static_cast<int>(a));
  }
  // The frame's description of its extra bytes goes back only when it
  // describes exactly the attributes left over.
  std::vector<std::uint8_t> descriptors;
  for (const LasRecord& r : f.kept_records)
    if (is_extra_bytes_record(r.user_id, r.record_id)) descriptors = r.data;
  std::erase_if(f.kept_records, [](const LasRecord& r) { return is_extra_bytes_record(r.user_id, r.record_id); });
  const std::uint16_t standard = kLasRecordLength[f.point_format];
  std::size_t length = standard;
  for (const AttributeField& e : extra) length += scalar_size(e.type);
  if (length > 0xFFFF) throw Error(ErrorCode::LimitExceeded, path() + ": LAS records cannot hold " + std::to_string(extra.size()) + " extra attributes");
  std::vector<LasFieldSlot> extra_slots;
  if (!extra.empty() && !descriptors.empty()) {
    try {
      extra_slots = las_extra_slots(descriptors, standard, static_cast<std::uint16_t>(length), slots_, path());
    } catch (const Error&) {
      extra_slots.clear();
    }
    bool same = extra_slots.size() == extra.size();
    for (std::size_t i = 0; same && i < extra.size(); ++i)
      same = extra_slots[i].field.name == extra[i].name && extra_slots[i].field.type == extra[i].type;
    if (!same) {
      extra_slots.clear();
      descriptors.clear();
    }
  }
  if (!extra.empty() && extra_slots.empty()) {
    descriptors = las_extra_bytes_descriptors(extra);
    extra_slots = las_extra_slots(descriptors, standard, static_cast<std::uint16_t>(length), slots_, path());
  }
  if (!extra.empty()) {
    f.kept_records.push_back(LasRecord{"LASF_Spec", 4, "Extra Bytes Record", descriptors});
  }
  slots_.insert(slots_.end(), extra_slots.begin(), extra_slots.end());
  slot_source_.insert(slot_source_.end(), extra_source.begin(), extra_source.end());
  header_.record_length = static_cast<std::uint16_t>(length);
}

void LasWriter::write_preamble() {
  const LasFrame& f = header_.frame;
  header_.header_size = las_header_size(f.version_minor);
  ByteAppender records;
  std::uint32_t vlrs = 0;
  // LAS 1.0 names the reserved field "record signature" and wants 0xAABB.
  const std::uint16_t reserved = f.version_minor == 0 ? 0xAABB : 0;
  for (std::size_t i = 0; i < f.kept_records.size(); ++i) {
    if (std::find(evlrs_.begin(), evlrs_.end(), i) != evlrs_.end()) continue;
    append_record(records, f.kept_records[i], false, reserved);
    ++vlrs;
  }
  if (header_.compressed) {
    const laz::LazVlr vlr = laz::default_laz_vlr(f.point_format, header_.record_length);
    append_record(records, LasRecord{laz::kLazVlrUserId, laz::kLazVlrRecordId, "sspc", laz::encode_laz_vlr(vlr)},
                  false, reserved);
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
  if (header_.compressed) {
    laz_ = std::make_unique<laz::LazRecordWriter>(
        f.point_format, header_.record_length, [this](std::span<const std::uint8_t> bytes) { file_.write(bytes); },
        header_.point_data_offset);
  }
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
  check_block(block, false, path(), &attributes_);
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
  if (laz_) {
    laz_->write(buffer_, n);
  } else {
    file_.write(buffer_);
  }
  written_ += n;
}

namespace {

// Records formatted per piece of this many rows, the pieces side by side:
// a decoded tile with its attributes comes as one block of every point.
constexpr std::size_t kPieceRows = 16384;

}  // namespace

LasWriter::RecordPiece LasWriter::format_records(const PointBlock& block, std::size_t begin, std::size_t end) {
  const LasFrame& f = header_.frame;
  const std::size_t stride = header_.record_length;
  RecordPiece piece;
  const std::uint8_t returns = return_one_of_one(f.point_format);
  for (std::size_t i = begin; i < end; ++i) buffer_[i * stride + kLasReturnByte] = returns;
  // The attributes field by field; a value that does not fit is reported
  // after the coordinates of the points before it, as point by point.
  const std::optional<LasSlotMisfit> misfit =
      write_las_slots(slots_, slot_source_, block.attributes, begin, end, buffer_.data(), stride);
  const std::size_t checked = misfit ? misfit->row + 1 : end;
  for (std::size_t i = begin; i < checked; ++i) {
    std::uint8_t* record = buffer_.data() + i * stride;
    for (int a = 0; a < 3; ++a) {
      const double x = block.xyz[3 * i + a];
      const double q = std::round((x - f.offset[a]) / f.scale[a]);
      const auto where = [&] {
        return path() + ": point " + std::to_string(written_ + i) + " axis " + std::to_string(a) + ": ";
      };
      if (!std::isfinite(x)) {
        piece.problem = Error(ErrorCode::InvalidArgument, where() + "LAS cannot store a non-finite coordinate");
        return piece;
      }
      if (!(q >= std::numeric_limits<std::int32_t>::min() && q <= std::numeric_limits<std::int32_t>::max())) {
        piece.problem = Error(ErrorCode::LimitExceeded, where() + std::to_string(x) +
                                                            " does not fit a LAS int32 at scale " +
                                                            std::to_string(f.scale[a]) + " and offset " +
                                                            std::to_string(f.offset[a]));
        return piece;
      }
      store_le<std::int32_t>(record + 4 * a, static_cast<std::int32_t>(q));
      const double stored = q * f.scale[a] + f.offset[a];
      piece.min[a] = std::min(piece.min[a], stored);
      piece.max[a] = std::max(piece.max[a], stored);
    }
  }
  if (misfit)
    piece.problem = Error(ErrorCode::LimitExceeded,
                          path() + ": point " + std::to_string(written_ + misfit->row) + ": " + misfit->message);
  return piece;
}

void LasWriter::quantize(const PointBlock& block) {
  const std::size_t n = block.size();
  buffer_.assign(n * header_.record_length, 0);
  std::vector<RecordPiece> pieces((n + kPieceRows - 1) / kPieceRows);
  tbb::parallel_for(std::size_t{0}, pieces.size(), [&](std::size_t p) {
    pieces[p] = format_records(block, p * kPieceRows, std::min(n, (p + 1) * kPieceRows));
  });
  // The first point that cannot be written is the one reported, as when
  // point after point.
  for (const RecordPiece& piece : pieces)
    if (piece.problem) throw *piece.problem;
  for (std::size_t p = 0; p < pieces.size(); ++p)
    for (int a = 0; a < 3; ++a) {
      const bool first = written_ == 0 && p == 0;
      header_.min[a] = first ? pieces[p].min[a] : std::min(header_.min[a], pieces[p].min[a]);
      header_.max[a] = first ? pieces[p].max[a] : std::max(header_.max[a], pieces[p].max[a]);
    }
  count_returns(block);
}

void LasWriter::count_returns(const PointBlock& block) {
  if (!return_field_) {
    by_return_[0] += block.size();
    return;
  }
  for (const double r : block.attributes.column_values(*return_field_, block.size()))
    if (r >= 1 && r <= 15) ++by_return_[static_cast<std::size_t>(r) - 1];
}

void LasWriter::commit() {
  if (file_.committed()) return;
  point_count_.check_complete(written_, path());
  header_.point_count = written_;
  header_.count_by_return = by_return_;
  if (laz_) {
    const laz::LazWriteResult r = laz_->finish();
    std::array<std::uint8_t, 8> table{};
    store_le<std::int64_t>(table.data(), static_cast<std::int64_t>(r.chunk_table_offset));
    file_.overwrite(header_.point_data_offset, reinterpret_cast<const char*>(table.data()), table.size());
  }
  if (!evlrs_.empty()) {
    header_.first_evlr_offset = file_.bytes_written();
    header_.evlr_count = static_cast<std::uint32_t>(evlrs_.size());
    ByteAppender records;
    for (std::size_t i : evlrs_) append_record(records, header_.frame.kept_records[i], true, 0);
    file_.write(records.bytes());
  }
  const auto head = encode_las_header(header_);
  file_.overwrite(0, reinterpret_cast<const char*>(head.data()), head.size());
  file_.commit();
}

}  // namespace sspc::io
