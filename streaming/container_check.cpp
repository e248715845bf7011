#include "streaming/container_check.hpp"

#include <optional>

#include <tbb/parallel_for.h>

#include "error/error.hpp"
#include "io/attribute_blob.hpp"
#include "io/container_reader.hpp"
#include "io/source_metadata.hpp"
#include "streaming/salvage.hpp"
#include "streaming/seed_chunks.hpp"
#include "streaming/tile_reading.hpp"

namespace sspc::streaming {

namespace {

struct TileVerdict {
  std::uint64_t seeds = 0;
  std::string problem;
};

// The attribute section's checksum and stream table; its streams decode
// only on the decoded points, which a check does not make.
void check_attribute_section(const io::ContainerReader& reader, const std::vector<io::StoredAttribute>& stored,
                             std::size_t t) {
  if (stored.empty()) return;
  const std::vector<std::uint8_t> section = reader.read_tile_attribute_section(t);
  const auto streams = io::parse_attribute_section(section, stored, reader.name() + ": tile " + std::to_string(t));
  if (streams.size() != stored.size())
    throw Error(ErrorCode::Corrupted, reader.name() + ": tile " + std::to_string(t) + ": " +
                                          std::to_string(streams.size()) + " attribute streams, the file has " +
                                          std::to_string(stored.size()) + " attributes");
}

TileVerdict check_tile(const io::ContainerReader& reader, const DecodingContext& context,
                       const std::vector<io::StoredAttribute>& stored, std::size_t t) {
  TileVerdict v;
  try {
    check_attribute_section(reader, stored, t);
    const engine::TileDecoder decoder = open_tile(reader, context, t);
    const io::TileIndexEntry& entry = reader.tile(t);
    if (decoder.seed_count() != entry.seed_count)
      throw Error(ErrorCode::Corrupted, reader.name() + ": tile " + std::to_string(t) + ": " +
                                            std::to_string(decoder.seed_count()) +
                                            " seeds, the index says " + std::to_string(entry.seed_count));
    if (decoder.direct_point_count() != entry.direct_count)
      throw Error(ErrorCode::Corrupted, reader.name() + ": tile " + std::to_string(t) + ": " +
                                            std::to_string(decoder.direct_point_count()) +
                                            " direct points, the index says " + std::to_string(entry.direct_count));
    v.seeds = decoder.seed_count();
  } catch (const Error& e) {
    if (e.code() == ErrorCode::Io) throw;
    v.problem = e.what();
  }
  return v;
}

}  // namespace

ContainerCheck check_container(const std::string& path, int threads) {
  ContainerCheck check;
  std::optional<io::ContainerReader> reader;
  DecodingContext context;
  std::vector<io::StoredAttribute> stored;
  try {
    reader.emplace(io::ContainerReader::open_file_tolerating_index(path));
    context = decoding_context(*reader);
    if (!reader->metadata().empty()) io::parse_source_metadata(reader->metadata(), reader->name());
    if (!reader->attributes().empty()) stored = io::parse_attribute_blob(reader->attributes(), reader->name());
    if (!reader->index_problem().empty()) {
      check.salvage = salvage_tiles(*reader, context);
      check.file_problem = salvage_summary(reader->name(), *check.salvage);
    }
  } catch (const Error& e) {
    if (e.code() == ErrorCode::Io) throw;
    check.file_problem = e.what();
    return check;
  }
  check.tiles = reader->tile_count();
  if (context.params.error_bound) check.error_bound = context.params.direct_error;
  check.direct_distance = context.params.direct_error > 0 ? context.params.direct_error : context.params.target_error;
  for (std::size_t t = 0; t < check.tiles; ++t) check.direct_points += reader->tile(t).direct_count;
  std::vector<TileVerdict> verdicts(check.tiles);
  tbb::task_arena arena = worker_arena(threads);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, check.tiles,
                      [&](std::size_t t) { verdicts[t] = check_tile(*reader, context, stored, t); });
  });
  for (std::size_t t = 0; t < check.tiles; ++t) {
    check.seeds += verdicts[t].seeds;
    if (!verdicts[t].problem.empty()) check.bad_tiles.push_back({t, verdicts[t].problem});
  }
  return check;
}

}  // namespace sspc::streaming
