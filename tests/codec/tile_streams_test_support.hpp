#pragma once
// Shared by the tile stream tests: exact round trips, the range every
// decoded field keeps, and what a damaged payload may do.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/codec/tile_streams.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace sspc::test {

using ::sspc::Error;
using ::sspc::ErrorCode;
using ::sspc::engine::CodecParameters;
using ::sspc::engine::decode_tile_streams;
using ::sspc::engine::encode_tile_streams;
using ::sspc::engine::EncodedTile;
using ::sspc::engine::DirectCell;
using ::sspc::engine::SeedRecord;
using ::sspc::engine::TileContent;

inline TileContent content(std::vector<SeedRecord> records, std::vector<DirectCell> direct = {}) {
  return TileContent::of(std::move(records), std::move(direct));
}

inline void require_round_trip(const TileContent& in, const CodecParameters& p) {
  const EncodedTile tile = encode_tile_streams(in, p);
  const TileContent back = decode_tile_streams(tile.payload, p, "test tile");
  REQUIRE(back.records.size() == in.records.size());
  for (std::size_t i = 0; i < in.records.size(); ++i) {
    INFO("record " << i);
    REQUIRE(same_record(back.records[i], in.records[i]));
  }
  CHECK(back.direct == in.direct);
  CHECK(tile.direct_points == in.direct.size());
  // The head lists the counts and the stream sizes the encoder reported.
  const auto head = sspc::engine::tile_stream_head(tile.payload, p, "test tile");
  CHECK(head.seeds == in.records.size());
  CHECK(head.direct.count == in.direct.size());
  std::size_t total = 0;
  for (int s = 0; s < sspc::engine::kTileStreamCount; ++s) {
    CHECK(head.sizes[s] == tile.stream_bytes[s]);
    total += head.sizes[s];
  }
  CHECK(total < tile.payload.size());
}

inline void require_round_trip(const std::vector<SeedRecord>& records, const CodecParameters& p) {
  require_round_trip(content(records), p);
}

// Every field of a decoded record is within the range its stream codes.
inline void require_in_range(const std::vector<SeedRecord>& records, const CodecParameters& p) {
  for (const SeedRecord& r : records) {
    REQUIRE(r.frame.normal_u < (1u << p.normal_bits));
    REQUIRE(r.frame.normal_v < (1u << p.normal_bits));
    REQUIRE(r.frame.angle < (1u << p.angle_bits));
    for (auto e : r.support.extent) REQUIRE(e <= sspc::engine::PatchSupport::kLevels);
    REQUIRE(r.code.atoms.size() == r.code.levels.size());
    for (std::size_t k = 0; k < r.code.atoms.size(); ++k) {
      REQUIRE(r.code.atoms[k] < p.atoms);
      if (k > 0) REQUIRE(r.code.atoms[k - 1] < r.code.atoms[k]);
      REQUIRE(r.code.levels[k] != 0);
      REQUIRE(std::abs(r.code.levels[k]) <= (1 << 24));
    }
    if (!r.empty) {
      REQUIRE(r.density_level >= sspc::engine::kMinDensityLevel);
      REQUIRE(r.density_level <= sspc::engine::kMaxDensityLevel);
    }
  }
}

inline bool morton_ascending(const std::vector<SeedRecord>& records) {
  for (std::size_t i = 1; i < records.size(); ++i)
    if (sspc::engine::morton_code(records[i - 1].cell) >= sspc::engine::morton_code(records[i].cell))
      return false;
  return true;
}

inline bool decoding_code(ErrorCode c) {
  return c == ErrorCode::Truncated || c == ErrorCode::Corrupted || c == ErrorCode::LimitExceeded;
}

// Decodes a damaged payload: returns true when it decoded, false when it
// threw a decoding error; any other exception fails the test.
inline bool decodes(const std::vector<std::uint8_t>& payload, const CodecParameters& p) {
  try {
    require_in_range(decode_tile_streams(payload, p, "damaged tile").records, p);
    return true;
  } catch (const Error& e) {
    INFO("message: " << e.what());
    REQUIRE(decoding_code(e.code()));
    REQUIRE(std::string(e.what()).find("damaged tile") != std::string::npos);
    return false;
  }
}

// Seeds one cell apart are only possible when the seed step is the radius.
inline engine::CodecParameters coarse_step_parameters() {
  engine::CodecParameters p = test_parameters();
  p.seed_step = p.radius;
  return p;
}

}  // namespace sspc::test
