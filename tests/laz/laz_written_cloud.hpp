#pragma once
// A small generated cloud of point format 3 written by LazRecordWriter, as
// a file of an 8-byte stand-in header and then the point data, for the
// tests that break its chunks and its chunk table.
#include <catch2/catch.hpp>

#include <cstdint>
#include <span>
#include <vector>

#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "io/byte_source.hpp"
#include "io/laz/laz_record_reader.hpp"
#include "io/laz/laz_record_writer.hpp"

namespace sspc::io::laz::test {

template <class F>
Error error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  FAIL("no sspc::Error thrown");
  return Error(ErrorCode::Internal, "unreachable");
}

struct Written {
  std::vector<std::uint8_t> file;
  std::vector<std::uint8_t> records;
  LazWriteResult result;
  static constexpr std::uint64_t kDataOffset = 8;
  static constexpr std::uint16_t kLength = 34;
};

inline Written write_cloud(std::size_t points, std::uint32_t chunk_size) {
  Written w;
  w.records.resize(points * Written::kLength);
  for (std::size_t i = 0; i < points; ++i) {
    std::uint8_t* r = w.records.data() + i * Written::kLength;
    store_le<std::int32_t>(r, static_cast<std::int32_t>(1000 + 3 * i + (i % 7)));
    store_le<std::int32_t>(r + 4, static_cast<std::int32_t>(-500 + 2 * i));
    store_le<std::int32_t>(r + 8, static_cast<std::int32_t>((i * i) % 1000));
    store_le<std::uint16_t>(r + 12, static_cast<std::uint16_t>(i % 300));
    r[14] = static_cast<std::uint8_t>(1 | (1 << 3));
    r[15] = static_cast<std::uint8_t>(i % 3);
    r[16] = static_cast<std::uint8_t>(i % 5);
    store_le<double>(r + 20, 1000.0 + 0.001 * static_cast<double>(i));
    store_le<std::uint16_t>(r + 28, static_cast<std::uint16_t>(i * 11));
    store_le<std::uint16_t>(r + 30, static_cast<std::uint16_t>(i * 13));
    store_le<std::uint16_t>(r + 32, static_cast<std::uint16_t>(i * 17));
  }
  w.file.assign(Written::kDataOffset, 0);
  LazRecordWriter writer(3, Written::kLength,
                         [&](std::span<const std::uint8_t> b) { w.file.insert(w.file.end(), b.begin(), b.end()); },
                         Written::kDataOffset, chunk_size);
  writer.write(w.records, points);
  w.result = writer.finish();
  store_le<std::int64_t>(w.file.data() + Written::kDataOffset, static_cast<std::int64_t>(w.result.chunk_table_offset));
  return w;
}

inline LazRecordReader reader_of(const std::vector<std::uint8_t>& file, std::size_t points, const LazVlr& vlr) {
  return LazRecordReader(memory_source(file, "bad.laz"), Written::kDataOffset, points, Written::kLength, 3, vlr);
}

inline std::vector<std::uint8_t> read_all(LazRecordReader& reader) {
  std::vector<std::uint8_t> out(reader.point_count() * reader.record_length());
  std::size_t done = 0;
  while (std::size_t n = reader.read(std::span<std::uint8_t>(out).subspan(done * reader.record_length()), 4096)) {
    done += n;
  }
  return out;
}

}  // namespace sspc::io::laz::test
