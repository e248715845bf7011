// COPC region reads on the shared COPC files: the hierarchy parses and
// accounts for every point, each node's cube holds its points (to within a
// coordinate step), a box read
// gives exactly the points of a full read inside the box while reading
// fewer chunks and bytes, and a damaged hierarchy fails with its code.
// Skipped (with a warning) when the shared data is absent.
#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <optional>
#include <vector>

#include "io/byte_order.hpp"
#include "io/copc_index.hpp"
#include "io/las_format.hpp"
#include "io/las_reader.hpp"
#include "io/laz/laz_record_reader.hpp"
#include "io/laz/laz_vlr.hpp"
#include "io/region_filter.hpp"
#include "io_test_support.hpp"

namespace sspc::io {
namespace {

using test::require_error;

const char* const kCopcFiles[] = {"lone-star.copc.laz", "1.2-with-color.copc.laz"};

// Counts the bytes read through it, to see what a region read costs.
class CountingSource final : public ByteSource {
 public:
  explicit CountingSource(std::shared_ptr<const ByteSource> inner) : inner_(std::move(inner)) {}
  const std::string& name() const override { return inner_->name(); }
  std::uint64_t size() const override { return inner_->size(); }
  std::size_t read_at(std::uint64_t offset, std::span<std::uint8_t> out) const override {
    const std::size_t n = inner_->read_at(offset, out);
    bytes_ += n;
    return n;
  }
  std::uint64_t bytes() const { return bytes_; }

 private:
  std::shared_ptr<const ByteSource> inner_;
  mutable std::atomic<std::uint64_t> bytes_{0};
};

// What the tests need of a COPC file, found apart from the reader: the
// header, the info record (the first VLR) and the LASzip record.
struct CopcFile {
  std::string path;
  std::vector<std::uint8_t> bytes;
  LasHeader header;
  CopcInfo info;
  std::vector<std::uint8_t> laszip;
  std::uint64_t table_offset = 0;

  CopcIndex index() const {
    return CopcIndex(memory_source(bytes, path), info, header.point_data_offset + 8, table_offset);
  }
  // The file's point data as LAZ, chunk by chunk.
  laz::LazRecordReader records() const {
    const laz::LazVlr vlr = laz::decode_laz_vlr(laszip, header.frame.point_format, header.record_length, path);
    return laz::LazRecordReader(memory_source(bytes, path), header.point_data_offset, header.point_count,
                                header.record_length, header.frame.point_format, vlr);
  }
};

std::optional<CopcFile> open_copc(const std::string& name) {
  const std::filesystem::path path = std::filesystem::path(SSPC_SHARED_DATA) / "las" / name;
  if (!std::filesystem::exists(path)) {
    WARN("skipped: " << path << " is absent");
    return std::nullopt;
  }
  CopcFile f;
  f.path = path.string();
  f.bytes = test::read_bytes(f.path);
  f.header = decode_las_header(f.bytes, name);
  std::uint64_t at = f.header.header_size;
  for (std::uint32_t v = 0; v < f.header.vlr_count; ++v) {
    const std::string user(reinterpret_cast<const char*>(f.bytes.data() + at + 2));
    const auto record = load_le<std::uint16_t>(f.bytes.data() + at + 18);
    const auto length = load_le<std::uint16_t>(f.bytes.data() + at + 20);
    const std::span<const std::uint8_t> payload(f.bytes.data() + at + kLasVlrHeaderSize, length);
    if (user == kCopcUserId && record == kCopcInfoRecordId) {
      CHECK(v == 0);  // the specification puts it first
      f.info = decode_copc_info(payload, name);
    }
    if (user == laz::kLazVlrUserId && record == laz::kLazVlrRecordId) f.laszip.assign(payload.begin(), payload.end());
    at += kLasVlrHeaderSize + length;
  }
  f.table_offset = static_cast<std::uint64_t>(load_le<std::int64_t>(f.bytes.data() + f.header.point_data_offset));
  return f;
}

// A point and every attribute as numbers, to compare point sets.
using PointRow = std::vector<double>;

std::vector<PointRow> rows_inside(const PointBlock& b, const LasRegion& box) {
  std::vector<PointRow> rows;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!region_contains(box, &b.xyz[3 * i])) continue;
    PointRow r(b.xyz.begin() + 3 * i, b.xyz.begin() + 3 * i + 3);
    for (std::size_t f = 0; f < b.attributes.field_count(); ++f) r.push_back(b.attributes.get(f, i));
    rows.push_back(std::move(r));
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

// A box over part of the header's bounds: `lo` to `hi` of each axis's
// extent (z whole).
LasRegion part_of(const LasHeader& h, double lo, double hi) {
  LasRegion r{};
  for (int a = 0; a < 2; ++a) {
    const double extent = h.max[a] - h.min[a];
    r[a] = h.min[a] + lo * extent;
    r[3 + a] = h.min[a] + hi * extent;
  }
  r[2] = h.min[2];
  r[5] = h.max[2];
  return r;
}

TEST_CASE("COPC: the hierarchy accounts for every point, one node per LAZ chunk", "[io][copc]") {
  for (const char* name : kCopcFiles) {
    const auto f = open_copc(name);
    if (!f) continue;
    INFO(name);
    CopcIndex index = f->index();
    const std::vector<CopcNode> nodes = index.all_nodes();
    std::uint64_t points = 0;
    for (const CopcNode& n : nodes) points += n.point_count;
    CHECK(points == f->header.point_count);
    const laz::LazRecordReader laz = f->records();
    const std::vector<std::size_t> chunks = copc_node_chunks(nodes, laz.chunks(), name);
    CHECK(chunks.size() == laz.chunks().size());
    CHECK(index.pages_read() >= 1);
  }
}

TEST_CASE("COPC: every node's cube holds its points", "[io][copc]") {
  for (const char* name : kCopcFiles) {
    const auto f = open_copc(name);
    if (!f) continue;
    INFO(name);
    CopcIndex index = f->index();
    const std::vector<CopcNode> nodes = index.all_nodes();
    const laz::LazRecordReader laz = f->records();
    const std::vector<std::size_t> chunks = copc_node_chunks(nodes, laz.chunks(), name);
    std::vector<std::uint8_t> records;
    std::size_t outside = 0;
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      laz.decode_chunk(chunks[k], records);
      // Within one coordinate step: a point's node is chosen before its
      // coordinates are rounded.
      CopcBox cube = index.cube(nodes[k].key);
      for (int a = 0; a < 3; ++a) {
        cube.min[a] -= f->header.frame.scale[a];
        cube.max[a] += f->header.frame.scale[a];
      }
      for (std::size_t p = 0; p < records.size(); p += f->header.record_length) {
        std::array<double, 3> xyz{};
        for (int a = 0; a < 3; ++a)
          xyz[a] = load_le<std::int32_t>(records.data() + p + 4 * a) * f->header.frame.scale[a] +
                   f->header.frame.offset[a];
        if (!cube.contains(xyz)) {
          ++outside;
          UNSCOPED_INFO("node " << nodes[k].key.level << "-" << nodes[k].key.x << "-" << nodes[k].key.y << "-"
                                << nodes[k].key.z << " point " << std::setprecision(17) << xyz[0] << " " << xyz[1]
                                << " " << xyz[2] << " cube " << cube.min[0] << " " << cube.min[1] << " "
                                << cube.min[2] << " .. " << cube.max[0] << " " << cube.max[1] << " " << cube.max[2]);
        }
      }
    }
    CHECK(outside == 0);
  }
}

TEST_CASE("COPC: a box read gives the full read's points in the box, from fewer chunks", "[io][copc]") {
  for (const char* name : kCopcFiles) {
    const auto f = open_copc(name);
    if (!f) continue;
    INFO(name);
    const auto whole_source = std::make_shared<CountingSource>(open_file_source(f->path));
    const PointBlock whole = read_all(*open_las_reader(whole_source));
    REQUIRE(whole.size() == f->header.point_count);
    for (const auto& [lo, hi] : {std::pair{0.4, 0.5}, std::pair{0.0, 0.3}, std::pair{0.0, 1.0}}) {
      const LasRegion box = part_of(f->header, lo, hi);
      INFO("box over " << lo << ".." << hi << " of x and y");
      const auto source = std::make_shared<CountingSource>(open_file_source(f->path));
      const auto reader = open_las_reader(source, box);
      const PointBlock part = read_all(*reader);
      CHECK(part.size() == reader->point_count());
      const auto expected = rows_inside(whole, box);
      CHECK(rows_inside(part, box) == expected);
      CopcIndex index = f->index();
      // The nodes the reader decodes: those meeting the box grown by a step.
      const auto& step = f->header.frame.scale;
      const std::size_t nodes = index
                                    .select(CopcBox{{box[0] - step[0], box[1] - step[1], box[2] - step[2]},
                                                    {box[3] + step[0], box[4] + step[1], box[5] + step[2]}})
                                    .size();
      const std::size_t all = index.all_nodes().size();
      WARN(name << ": box " << lo << ".." << hi << ": " << nodes << " of " << all << " chunks, " << part.size()
                << " of " << whole.size() << " points decoded (" << expected.size() << " in the box), "
                << source->bytes() << " of " << whole_source->bytes() << " bytes read");
      if (hi - lo < 1) {
        CHECK(nodes < all);
        CHECK(part.size() < whole.size());
        CHECK(source->bytes() < whole_source->bytes());
      } else {
        CHECK(part.size() == whole.size());
      }
    }
    // A box away from the cloud reads no chunk at all.
    const LasRegion away{1e9, 1e9, 1e9, 2e9, 2e9, 2e9};
    const auto reader = open_las_reader(open_file_source(f->path), away);
    CHECK(reader->point_count() == 0);
    CHECK(read_all(*reader).size() == 0);
  }
}

// The root page's first entry holding points, as a byte offset in the file.
std::size_t first_data_entry(const CopcFile& f) {
  for (std::uint64_t at = f.info.root_page_offset; at < f.info.root_page_offset + f.info.root_page_size;
       at += kCopcEntrySize)
    if (load_le<std::int32_t>(f.bytes.data() + at + 28) > 0) return static_cast<std::size_t>(at);
  FAIL("no entry with points in the root page");
  return 0;
}

TEST_CASE("COPC: a damaged hierarchy fails with its code when a region is read", "[io][copc]") {
  const auto f = open_copc(kCopcFiles[0]);
  if (!f) return;
  const LasRegion everywhere = part_of(f->header, 0, 1);
  const std::size_t entry = first_data_entry(*f);
  const auto open_damaged = [&](auto&& damage) {
    std::vector<std::uint8_t> bytes = f->bytes;
    damage(bytes.data());
    return open_las_reader(memory_source(std::move(bytes), "damaged.copc.laz"), everywhere);
  };
  const auto expect = [&](ErrorCode code, const char* fragment, auto&& damage) {
    require_error([&] { open_damaged(damage); }, code, fragment);
  };
  const std::uint64_t size = f->bytes.size();
  SECTION("a chunk past the end of the file") {
    expect(ErrorCode::Corrupted, "outside the point data", [&](std::uint8_t* b) { store_le<std::uint64_t>(b + entry + 16, size + 100); });
  }
  SECTION("a chunk that is not the LAZ chunk at its offset") {
    expect(ErrorCode::Corrupted, "does not start a LAZ chunk",
           [&](std::uint8_t* b) { store_le<std::uint64_t>(b + entry + 16, load_le<std::uint64_t>(b + entry + 16) + 1); });
  }
  SECTION("a page referring back to itself") {
    expect(ErrorCode::Corrupted, "cycle", [&](std::uint8_t* b) {
      store_le<std::uint64_t>(b + entry + 16, f->info.root_page_offset);
      store_le<std::int32_t>(b + entry + 24, static_cast<std::int32_t>(f->info.root_page_size));
      store_le<std::int32_t>(b + entry + 28, -1);
    });
  }
  SECTION("a child page past the end of the file") {
    expect(ErrorCode::Truncated, "past the end of the file", [&](std::uint8_t* b) {
      store_le<std::uint64_t>(b + entry + 16, size - 16);
      store_le<std::int32_t>(b + entry + 28, -1);
    });
  }
  SECTION("a key off its level's grid") {
    expect(ErrorCode::Corrupted, "off its level's grid", [&](std::uint8_t* b) { store_le<std::int32_t>(b + entry + 4, 1 << 20); });
  }
  SECTION("a point count below -1") {
    expect(ErrorCode::Corrupted, "below -1", [&](std::uint8_t* b) { store_le<std::int32_t>(b + entry + 28, -7); });
  }
  SECTION("a root page that is not whole entries") {
    // The info record's data starts after the header and the VLR header.
    expect(ErrorCode::Corrupted, "multiple of 32", [&](std::uint8_t* b) {
      store_le<std::uint64_t>(b + f->header.header_size + kLasVlrHeaderSize + 48, f->info.root_page_size - 4);
    });
  }
  SECTION("without a region the hierarchy is not read") {
    std::vector<std::uint8_t> bytes = f->bytes;
    store_le<std::int32_t>(bytes.data() + entry + 28, -7);
    CHECK(read_all(*open_las_reader(memory_source(std::move(bytes), "damaged.copc.laz"))).size() == f->header.point_count);
  }
}

}  // namespace
}  // namespace sspc::io
