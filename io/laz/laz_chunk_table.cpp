#include "io/laz/laz_chunk_table.hpp"

#include <algorithm>
#include <array>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/laz/laz_arithmetic_coder.hpp"
#include "io/laz/laz_integer_coder.hpp"

namespace sspc::io::laz {
namespace {

// A table entry costs at most a few bytes per value; this bounds how much
// is read for a table of n chunks (the stream's tail included).
std::uint64_t max_table_bytes(std::uint64_t chunks) { return 8 + 20 * chunks + 16; }

[[noreturn]] void fail(ErrorCode code, const std::string& name, std::uint64_t offset,
                       const std::string& what) {
  throw Error(code, name + ": byte offset " + std::to_string(offset) + ": LAZ chunk table: " + what);
}

}  // namespace

LazChunkTable decode_laz_chunk_table(std::span<const std::uint8_t> table, std::uint64_t chunks_start,
                                     std::uint64_t table_offset, std::uint64_t point_count,
                                     std::uint32_t chunk_size, const std::string& name) {
  if (table.size() < 8) fail(ErrorCode::Truncated, name, table_offset, "ends before its 8-byte head");
  const std::uint32_t version = load_le<std::uint32_t>(table.data());
  const std::uint32_t count = load_le<std::uint32_t>(table.data() + 4);
  if (version != 0) {
    fail(ErrorCode::VersionUnsupported, name, table_offset, "version " + std::to_string(version));
  }
  if (table_offset < chunks_start) {
    fail(ErrorCode::Corrupted, name, table_offset, "starts before the chunks at " + std::to_string(chunks_start));
  }
  if (chunk_size == 0) fail(ErrorCode::Corrupted, name, table_offset, "chunk size 0");
  const bool variable = chunk_size == kVariableChunkSize;
  if (!variable) {
    const std::uint64_t needed = point_count / chunk_size + (point_count % chunk_size != 0 ? 1 : 0);
    if (count != needed) {
      fail(ErrorCode::Corrupted, name, table_offset,
           std::to_string(count) + " chunks where " + std::to_string(point_count) + " points in chunks of " +
               std::to_string(chunk_size) + " need " + std::to_string(needed));
    }
  }
  // Every chunk has at least one point and one byte: bound the count
  // before allocating anything for it.
  if (count > point_count || count > table_offset - chunks_start) {
    fail(ErrorCode::Corrupted, name, table_offset,
         std::to_string(count) + " chunks for " + std::to_string(point_count) + " points in " +
             std::to_string(table_offset - chunks_start) + " bytes");
  }
  LazChunkTable t;
  t.table_offset = table_offset;
  t.offsets.resize(count);
  t.sizes.resize(count);
  t.point_counts.resize(count);
  t.first_points.resize(count);
  if (count == 0) {
    if (point_count != 0) fail(ErrorCode::Corrupted, name, table_offset, "no chunks for " + std::to_string(point_count) + " points");
    return t;
  }
  ArithmeticDecoder in(table.subspan(8));
  IntegerCoder coder(32, 2);
  std::uint32_t last_count = 0, last_size = 0;
  std::uint64_t offset = chunks_start, first = 0;
  for (std::uint32_t i = 0; i < count; ++i) {
    std::uint64_t points;
    if (variable) {
      last_count = static_cast<std::uint32_t>(coder.decode(in, static_cast<std::int32_t>(last_count), 0));
      points = last_count;
    } else {
      points = i + 1 < count ? chunk_size : point_count - std::uint64_t{chunk_size} * (count - 1);
    }
    last_size = static_cast<std::uint32_t>(coder.decode(in, static_cast<std::int32_t>(last_size), 1));
    if (in.overran()) fail(ErrorCode::Truncated, name, table_offset, "ends inside entry " + std::to_string(i));
    if (points == 0 || last_size == 0) {
      fail(ErrorCode::Corrupted, name, table_offset,
           "chunk " + std::to_string(i) + " of " + std::to_string(points) + " points in " +
               std::to_string(last_size) + " bytes");
    }
    if (last_size > table_offset - offset) {
      fail(ErrorCode::Corrupted, name, table_offset,
           "chunk " + std::to_string(i) + " at byte offset " + std::to_string(offset) + " of " +
               std::to_string(last_size) + " bytes runs past the table start");
    }
    if (points > point_count - first) {
      fail(ErrorCode::Corrupted, name, table_offset,
           "chunk " + std::to_string(i) + " takes the point count past the header's " + std::to_string(point_count));
    }
    t.offsets[i] = offset;
    t.sizes[i] = last_size;
    t.point_counts[i] = points;
    t.first_points[i] = first;
    offset += last_size;
    first += points;
  }
  if (first != point_count) {
    fail(ErrorCode::Corrupted, name, table_offset,
         "chunks hold " + std::to_string(first) + " points, the header " + std::to_string(point_count));
  }
  return t;
}

std::uint64_t locate_laz_chunk_table(const ByteSource& source, std::uint64_t point_data_offset,
                                    std::uint64_t data_end) {
  const std::string& name = source.name();
  const std::uint64_t file_size = source.size();
  data_end = std::min(data_end, file_size);
  std::array<std::uint8_t, 8> head{};
  if (point_data_offset > file_size || file_size - point_data_offset < 8 ||
      source.read_at(point_data_offset, head) != head.size()) {
    fail(ErrorCode::Truncated, name, point_data_offset, "the file ends before the table offset");
  }
  const std::uint64_t chunks_start = point_data_offset + 8;
  std::int64_t table_offset = load_le<std::int64_t>(head.data());
  std::string source_of_offset = "table offset ";
  if (table_offset == -1) {
    // A writer that could not seek put the offset at the file's end.
    if (file_size < chunks_start + 8 || source.read_at(file_size - 8, head) != head.size()) {
      fail(ErrorCode::Truncated, name, file_size, "no table offset at the end of the file");
    }
    table_offset = load_le<std::int64_t>(head.data());
    source_of_offset = "table offset -1, and the file's last 8 bytes read as ";
  }
  if (table_offset == static_cast<std::int64_t>(point_data_offset)) {
    fail(ErrorCode::Corrupted, name, point_data_offset,
         "missing: the writer stopped before writing it (offset still the point data start)");
  }
  if (table_offset < static_cast<std::int64_t>(chunks_start) ||
      static_cast<std::uint64_t>(table_offset) > file_size) {
    fail(ErrorCode::Corrupted, name, point_data_offset,
         source_of_offset + std::to_string(table_offset) + " outside the point data [" +
             std::to_string(chunks_start) + ", " + std::to_string(file_size) + "]");
  }
  const auto at = static_cast<std::uint64_t>(table_offset);
  if (at > data_end) {
    fail(ErrorCode::Corrupted, name, point_data_offset,
         source_of_offset + std::to_string(at) + " past the end of the point data " + std::to_string(data_end));
  }
  return at;
}

LazChunkTable read_laz_chunk_table(const ByteSource& source, std::uint64_t point_data_offset,
                                   std::uint64_t point_count, std::uint32_t chunk_size,
                                   std::uint64_t data_end) {
  const std::string& name = source.name();
  const std::uint64_t file_size = source.size();
  const std::uint64_t at = locate_laz_chunk_table(source, point_data_offset, data_end);
  const std::uint64_t chunks_start = point_data_offset + 8;
  // The chunk count comes first; it bounds how much of the rest to read.
  std::array<std::uint8_t, 8> table_head{};
  if (file_size - at < 8 || source.read_at(at, table_head) != table_head.size()) {
    fail(ErrorCode::Truncated, name, at, "the file ends inside the table head");
  }
  const std::uint32_t count = load_le<std::uint32_t>(table_head.data() + 4);
  const std::uint64_t want = std::min<std::uint64_t>(file_size - at, max_table_bytes(std::min<std::uint64_t>(count, point_count)));
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(want));
  if (source.read_at(at, bytes) != bytes.size()) fail(ErrorCode::Truncated, name, at, "short read");
  return decode_laz_chunk_table(bytes, chunks_start, at, point_count, chunk_size, name);
}

std::vector<std::uint8_t> encode_laz_chunk_table(std::span<const std::uint64_t> sizes,
                                                 std::span<const std::uint64_t> point_counts,
                                                 bool variable) {
  std::vector<std::uint8_t> out(8);
  store_le<std::uint32_t>(out.data(), 0);
  store_le<std::uint32_t>(out.data() + 4, static_cast<std::uint32_t>(sizes.size()));
  if (sizes.empty()) return out;
  ArithmeticEncoder enc;
  IntegerCoder coder(32, 2);
  std::uint32_t last_count = 0, last_size = 0;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    if (variable) {
      const auto c = static_cast<std::uint32_t>(point_counts[i]);
      coder.encode(enc, static_cast<std::int32_t>(last_count), static_cast<std::int32_t>(c), 0);
      last_count = c;
    }
    const auto s = static_cast<std::uint32_t>(sizes[i]);
    coder.encode(enc, static_cast<std::int32_t>(last_size), static_cast<std::int32_t>(s), 1);
    last_size = s;
  }
  const auto stream = enc.finish();
  out.insert(out.end(), stream.begin(), stream.end());
  return out;
}

}  // namespace sspc::io::laz
