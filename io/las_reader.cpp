#include "io/las_reader.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "error/error.hpp"
#include "io/byte_cursor.hpp"
#include "io/byte_source.hpp"
#include "io/copc_index.hpp"
#include "io/counted_point_reader.hpp"
#include "io/las_format.hpp"
#include "io/las_point_fields.hpp"
#include "io/laz/laz_record_reader.hpp"
#include "io/laz/laz_vlr.hpp"
#include "io/sequential_reader.hpp"

namespace sspc::io {
namespace {

// Coordinate system records larger than this in total are refused: they
// must fit the metadata blob with room to spare.
constexpr std::uint64_t kMaxCrsBytes = kMaxSourceMetadataBytes / 2;

[[noreturn]] void fail(ErrorCode code, const ByteSource& source, std::uint64_t offset,
                       const std::string& what) {
  throw Error(code, source.name() + ": byte offset " + std::to_string(offset) + ": " + what);
}

LasHeader read_header(const ByteSource& source) {
  std::vector<std::uint8_t> head(
      static_cast<std::size_t>(std::min<std::uint64_t>(source.size(), kLasMaxHeaderSize)));
  read_exact_at(source, 0, head, "LAS header");
  return decode_las_header(head, source.name());
}

// One record header, VLR or EVLR: the fields both have.
struct RecordHeader {
  std::string user_id;
  std::uint16_t record_id = 0;
  std::uint64_t length = 0;
  std::string description;
};

RecordHeader read_record_header(const ByteSource& source, std::uint64_t offset,
                                bool extended) {
  const std::size_t size = extended ? kLasEvlrHeaderSize : kLasVlrHeaderSize;
  std::vector<std::uint8_t> raw(size);
  read_exact_at(source, offset, raw, extended ? "EVLR header" : "VLR header");
  ByteCursor in(raw, source.name(), offset);
  RecordHeader r;
  in.take(2, "reserved");
  r.user_id = in.fixed_string(16, "user id");
  r.record_id = in.get<std::uint16_t>("record id");
  r.length = extended ? in.get<std::uint64_t>("record length")
                      : in.get<std::uint16_t>("record length");
  r.description = in.fixed_string(32, "description");
  return r;
}

// Reads the VLRs and EVLRs, keeping the coordinate system ones.
class RecordScanner {
 public:
  RecordScanner(const ByteSource& source, const LasHeader& header, LasFrame& frame)
      : source_(source), header_(header), frame_(frame) {}

  void scan_vlrs() {
    const std::uint64_t begin = header_.header_size;
    const std::uint64_t end = header_.point_data_offset;
    if (header_.vlr_count > (end - begin) / kLasVlrHeaderSize) {
      fail(ErrorCode::Corrupted, source_, 100,
           std::to_string(header_.vlr_count) + " VLRs cannot fit in the " +
               std::to_string(end - begin) + " bytes before the point data");
    }
    walk(begin, header_.vlr_count, end, false, ErrorCode::Corrupted,
         "the start of the point data at byte offset " + std::to_string(end));
  }

  // The LASzip record of a LAZ file, when one was seen.
  const std::vector<std::uint8_t>& laszip_record() const { return laszip_; }
  // The COPC info record, when one was seen.
  const std::vector<std::uint8_t>& copc_info() const { return copc_info_; }

  void scan_evlrs(std::uint64_t points_end) {
    if (header_.evlr_count == 0) return;
    const std::uint64_t size = source_.size();
    std::uint64_t at = header_.first_evlr_offset;
    if (at < points_end || at > size) {
      fail(ErrorCode::Corrupted, source_, 235,
           "first EVLR at byte offset " + std::to_string(at) +
               " is not between the end of the point data (" + std::to_string(points_end) +
               ") and the end of the file (" + std::to_string(size) + ")");
    }
    if (header_.evlr_count > (size - at) / kLasEvlrHeaderSize) {
      fail(ErrorCode::Truncated, source_, 243,
           std::to_string(header_.evlr_count) + " EVLRs cannot fit in the " +
               std::to_string(size - at) + " bytes after the point data");
    }
    walk(at, header_.evlr_count, size, true, ErrorCode::Truncated, "the end of the file");
  }

 private:
  // Reads `count` records from `at`, each of which must end by `end` (else
  // `overrun`), keeping the coordinate system ones.
  void walk(std::uint64_t at, std::uint32_t count, std::uint64_t end, bool extended,
            ErrorCode overrun, const std::string& end_name) {
    const std::uint64_t header = extended ? kLasEvlrHeaderSize : kLasVlrHeaderSize;
    for (std::uint32_t i = 0; i < count; ++i) {
      const RecordHeader r = read_record_header(source_, at, extended);
      const std::uint64_t data = at + header;
      if (r.length > end - std::min(end, data)) {
        fail(overrun, source_, at,
             std::string(extended ? "EVLR " : "VLR ") + std::to_string(i) + " of " +
                 std::to_string(r.length) + " bytes runs past " + end_name);
      }
      keep_if_wanted(r, data);
      at = data + r.length;
    }
  }

  void keep_if_wanted(const RecordHeader& r, std::uint64_t data_offset) {
    if (header_.compressed && r.user_id == laz::kLazVlrUserId && r.record_id == laz::kLazVlrRecordId) {
      laszip_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(r.length, kMaxCrsBytes)));
      read_exact_at(source_, data_offset, laszip_, "LASzip record");
      return;
    }
    if (header_.compressed && r.user_id == kCopcUserId && r.record_id == kCopcInfoRecordId) {
      copc_info_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(r.length, kCopcInfoSize)));
      read_exact_at(source_, data_offset, copc_info_, "COPC info record");
      return;
    }
    if (!is_kept_record(r.user_id, r.record_id)) return;
    kept_ += r.length;
    if (kept_ > kMaxCrsBytes) {
      fail(ErrorCode::LimitExceeded, source_, data_offset,
           "coordinate system and extra-bytes records exceed " + std::to_string(kMaxCrsBytes) + " bytes");
    }
    LasRecord record{r.user_id, r.record_id, r.description, {}};
    record.data.resize(static_cast<std::size_t>(r.length));
    read_exact_at(source_, data_offset, record.data, "kept record");
    frame_.kept_records.push_back(std::move(record));
  }

  const ByteSource& source_;
  const LasHeader& header_;
  LasFrame& frame_;
  std::uint64_t kept_ = 0;
  std::vector<std::uint8_t> laszip_;
  std::vector<std::uint8_t> copc_info_;
};

// Returns the byte offset just past the last point record.
std::uint64_t check_points_fit(const ByteSource& source, const LasHeader& h) {
  const std::uint64_t size = source.size();
  const std::uint64_t available = size - std::min<std::uint64_t>(size, h.point_data_offset);
  if (h.point_data_offset > size || h.point_count > available / h.record_length) {
    fail(ErrorCode::Truncated, source, h.point_data_offset,
         "the header declares " + std::to_string(h.point_count) + " points of " +
             std::to_string(h.record_length) + " bytes, the file holds " +
             std::to_string(available / h.record_length) + " of them");
  }
  return h.point_data_offset + h.point_count * h.record_length;
}

class LasPointReader final : public CountedPointReader {
 public:
  LasPointReader(std::shared_ptr<const ByteSource> source, const std::optional<LasRegion>& region)
      : CountedPointReader(PointFormat::Las),
        header_(read_header(*source)),
        in_(source) {
    LasFrame frame = header_.frame;
    RecordScanner scanner(*source, header_, frame);
    scanner.scan_vlrs();
    if (header_.compressed) {
      if (frame.version_minor >= 4) scanner.scan_evlrs(header_.point_data_offset);
      open_laz(source, scanner.laszip_record());
      if (region && !scanner.copc_info().empty()) limit_to_region(source, scanner.copc_info(), *region);
    } else {
      const std::uint64_t points_end = check_points_fit(*source, header_);
      if (frame.version_minor >= 4) scanner.scan_evlrs(points_end);
    }
    slots_ = record_slots(frame, header_, source->name());
    std::vector<AttributeField> fields;
    for (const LasFieldSlot& s : slots_) {
      if (!is_integer(s.field.type)) float_fields_.push_back(fields.size());
      fields.push_back(s.field);
    }
    set_attributes(std::move(fields));
    metadata_.las = std::move(frame);
    set_points(laz_ ? points_read_ : header_.point_count, false);
    if (!laz_) in_.skip(header_.point_data_offset);
  }

  const std::string& path() const override { return in_.name(); }
  // Uncompressed records have a fixed length; LAZ starts at a chunk, when
  // every chunk but the last holds the same number of points (a COPC
  // file's octree nodes do not, nor does a region's selection of them).
  std::uint64_t start_step() const override { return laz_ ? laz_step_ : 1; }
  // Chunks of several sizes (COPC): a read starts at any of them.
  std::vector<std::uint64_t> chunk_starts() const override { return chunk_starts_; }
  std::vector<std::string> dropped_fields() const override {
    if (!las_has_wave_packets(header_.frame.point_format)) return {};
    return {"wave packet descriptors of point format " + std::to_string(header_.frame.point_format) +
            " (the waveform data they point to is not kept)"};
  }
  std::vector<std::string> notes() const override {
    if (!laz_) return {};
    return laz_->notes();
  }

 private:
  // The standard fields of the point format, then the extra bytes as the
  // extra-bytes record describes them (undocumented bytes without one).
  static std::vector<LasFieldSlot> record_slots(const LasFrame& frame, const LasHeader& h,
                                                const std::string& name) {
    std::vector<LasFieldSlot> slots = las_standard_slots(frame.point_format);
    const std::uint16_t standard = kLasRecordLength[frame.point_format];
    std::span<const std::uint8_t> descriptors;
    for (const LasRecord& r : frame.kept_records)
      if (is_extra_bytes_record(r.user_id, r.record_id)) descriptors = r.data;
    if (h.record_length > standard || !descriptors.empty()) {
      const auto extra = las_extra_slots(descriptors, standard, h.record_length, slots, name);
      slots.insert(slots.end(), extra.begin(), extra.end());
    }
    return slots;
  }

  // LAZ: the points come from the LASzip chunks, which end where the
  // EVLRs (if any) begin.
  void open_laz(const std::shared_ptr<const ByteSource>& source, const std::vector<std::uint8_t>& record) {
    if (record.empty()) {
      throw Error(ErrorCode::Corrupted, source->name() + ": a LAZ file (compressed point format) without its " +
                                            "\"laszip encoded\" record");
    }
    const std::uint8_t format = header_.frame.point_format;
    laz::LazVlr vlr = laz::decode_laz_vlr(record, format, header_.record_length, source->name());
    const std::uint64_t end = header_.evlr_count > 0 && header_.first_evlr_offset > header_.point_data_offset
                                  ? header_.first_evlr_offset
                                  : source->size();
    laz_ = std::make_unique<laz::LazRecordReader>(source, header_.point_data_offset, header_.point_count,
                                                  header_.record_length, format, std::move(vlr), end);
    points_read_ = header_.point_count;
    laz_step_ = even_chunk_points(laz_->chunks());
    if (laz_step_ == 0) chunk_starts_ = starts_of(laz_->chunks().point_counts);
  }

  // COPC: only the chunks of the octree nodes whose cube meets the region,
  // in file order; the points outside it in those nodes are the caller's
  // to drop.
  void limit_to_region(const std::shared_ptr<const ByteSource>& source, const std::vector<std::uint8_t>& info,
                       const LasRegion& region) {
    const laz::LazChunkTable& table = laz_->chunks();
    CopcIndex index(source, decode_copc_info(info, source->name()), header_.point_data_offset + 8,
                    table.table_offset);
    // A point on a cube's face may lie a rounding outside it (the cube's
    // corners are computed in doubles: 1e-13 on a shared file), or a
    // writer may have placed it before its coordinates were rounded: the
    // box grows by one coordinate step.
    CopcBox box;
    for (int a = 0; a < 3; ++a) {
      box.min[a] = region[a] - header_.frame.scale[a];
      box.max[a] = region[3 + a] + header_.frame.scale[a];
    }
    const std::vector<CopcNode> nodes = index.select(box);
    points_read_ = 0;
    std::vector<std::uint64_t> counts;
    for (const CopcNode& n : nodes) {
      points_read_ += n.point_count;
      counts.push_back(n.point_count);
    }
    laz_->select_chunks(copc_node_chunks(nodes, table, source->name()));
    laz_step_ = 0;
    chunk_starts_ = starts_of(counts);
  }

  // The first record of each chunk of these point counts, in order.
  template <class Counts>
  static std::vector<std::uint64_t> starts_of(const Counts& counts) {
    std::vector<std::uint64_t> starts;
    std::uint64_t first = 0;
    for (const auto n : counts) {
      starts.push_back(first);
      first += n;
    }
    return starts;
  }

  void move_to(std::uint64_t record) override {
    if (laz_ && laz_step_ > 0) return laz_->seek_chunk(static_cast<std::size_t>(record / laz_step_));
    if (laz_) {
      // start_at has found `record` among the starts: the first chunk there
      // (a chunk of no points starts where the next does).
      const auto at = std::lower_bound(chunk_starts_.begin(), chunk_starts_.end(), record);
      return laz_->seek_chunk(static_cast<std::size_t>(at - chunk_starts_.begin()));
    }
    in_.seek(header_.point_data_offset + record * header_.record_length);
  }

  // The points of each chunk when all but the last hold as many; else 0.
  static std::uint64_t even_chunk_points(const laz::LazChunkTable& table) {
    if (table.size() == 0 || table.point_counts[0] == 0) return 0;
    for (std::size_t i = 0; i + 1 < table.size(); ++i)
      if (table.point_counts[i] != table.point_counts[0] || table.first_points[i] != i * table.point_counts[0])
        return 0;
    return table.point_counts[0];
  }

  std::size_t decode(std::uint64_t first, std::size_t n, double* xyz, float*, AttributeTable& attributes) override {
    const std::size_t stride = header_.record_length;
    buffer_.resize(n * stride);
    if (laz_) {
      for (std::size_t done = 0; done < n;) {
        const std::size_t got = laz_->read(std::span<std::uint8_t>(buffer_).subspan(done * stride), n - done);
        if (got == 0) {
          throw Error(ErrorCode::Corrupted, in_.name() + ": the LAZ chunks hold " + std::to_string(first + done) +
                                                " points, " + std::to_string(points_read_) + " expected");
        }
        done += got;
      }
    } else if (in_.read(buffer_) != buffer_.size()) {
      throw Error(ErrorCode::Truncated,
                  in_.name() + ": byte offset " + std::to_string(in_.position()) +
                      ": file ends within points " + std::to_string(first) + ".." +
                      std::to_string(first + n - 1));
    }
    const auto& scale = header_.frame.scale;
    const auto& offset = header_.frame.offset;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t* record = buffer_.data() + i * stride;
      for (int a = 0; a < 3; ++a) {
        const auto q = load_le<std::int32_t>(record + 4 * a);
        xyz[3 * i + a] = static_cast<double>(q) * scale[a] + offset[a];
      }
    }
    read_las_slots(slots_, buffer_.data(), stride, n, attributes);
    check_finite(attributes, first, n);
    return n;
  }

  // The first point, in file order, whose floating-point field is not finite
  // is an error (the field first among several at that point).
  void check_finite(const AttributeTable& attributes, std::uint64_t first, std::size_t n) const {
    std::optional<std::pair<std::size_t, std::size_t>> bad;  // (point, field)
    for (std::size_t f : float_fields_) {
      const std::size_t limit = bad ? bad->first : n;
      const std::vector<double> values = attributes.column_values(f, limit);
      const auto at = std::find_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); });
      if (at != values.end()) bad = std::pair{static_cast<std::size_t>(at - values.begin()), f};
    }
    if (bad)
      check_value(slots_[bad->second].field, attributes.get(bad->second, bad->first),
                  in_.name() + ": point " + std::to_string(first + bad->first));
  }

  LasHeader header_;
  std::vector<LasFieldSlot> slots_;
  std::unique_ptr<laz::LazRecordReader> laz_;  // LAZ: the records' source
  std::uint64_t points_read_ = 0;  // LAZ: the header's count, or the region's nodes' sum
  std::uint64_t laz_step_ = 0;     // LAZ: the start step (start_step)
  std::vector<std::uint64_t> chunk_starts_;  // LAZ without a step: the chunks' first records
  std::vector<std::size_t> float_fields_;  // GPS time, float extra bytes: checked finite
  SequentialReader in_;
  std::vector<std::uint8_t> buffer_;
};

}  // namespace

std::unique_ptr<PointReader> open_las_reader(const std::string& path, const std::optional<LasRegion>& region) {
  return std::make_unique<LasPointReader>(open_file_source(path), region);
}

std::unique_ptr<PointReader> open_las_reader(std::shared_ptr<const ByteSource> source,
                                             const std::optional<LasRegion>& region) {
  return std::make_unique<LasPointReader>(std::move(source), region);
}

std::unique_ptr<PointReader> open_las_reader_from_bytes(std::vector<std::uint8_t> bytes,
                                                        std::string name) {
  return std::make_unique<LasPointReader>(memory_source(std::move(bytes), std::move(name)), std::nullopt);
}

}  // namespace sspc::io
