#include "streaming/decompressor.hpp"

#include "engine/codec/direct_lattice.hpp"

#include <algorithm>
#include <limits>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <tbb/parallel_pipeline.h>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/tile_decoder.hpp"
#include "error/error.hpp"
#include "io/container_reader.hpp"
#include "io/point_writer.hpp"
#include "io/source_metadata.hpp"
#include "streaming/free_memory.hpp"
#include "streaming/nearest_attributes.hpp"
#include "streaming/seed_chunks.hpp"
#include "streaming/tile_attributes.hpp"
#include "streaming/tile_reading.hpp"

namespace sspc::streaming {

namespace {

// Float output keeps the codec's accuracy unless coordinates are large
// (geo-referenced): then doubles. Half a float step on each axis is at most
// 1.2e-7 of the magnitude; the encoder leaves room for it in a bound.
bool needs_double(const io::ContainerHeader& h, double accuracy) {
  double magnitude = 0;
  for (int a = 0; a < 3; ++a)
    magnitude = std::max({magnitude, std::abs(h.bbox_min[a]), std::abs(h.bbox_max[a])});
  return magnitude * 1.2e-7 > engine::kFloatOutputShare * accuracy;
}

void keep_inside(const QueryBox& q, io::PointBlock& block) {  // in place
  const io::RegionBox box = q.region();
  if (!block.attributes.has_fields()) {
    std::vector<double>& xyz = block.xyz;
    std::size_t kept = 0;
    for (std::size_t p = 0; p < xyz.size(); p += 3) {
      if (!io::region_contains(box, &xyz[p])) continue;
      for (int a = 0; a < 3; ++a) xyz[kept + a] = xyz[p + a];
      kept += 3;
    }
    xyz.resize(kept);
    return;
  }
  io::PointBlock kept;
  kept.set_attribute_fields(block.attributes.fields());
  for (std::size_t i = 0; i < block.size(); ++i)
    if (io::region_contains(box, &block.xyz[3 * i])) kept.append(block, i);
  block = std::move(kept);
}

// Float output rounds each coordinate; near a tile border that can carry a
// point across into the neighbour's region. The nearest float inside keeps
// every point in its tile (a move of at most one float step).
void keep_in_region_as_float(const engine::TileHeader& region, std::vector<double>& xyz) {
  std::array<float, 3> lo{}, hi{};
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<float>(region.region_min[a]);
    if (lo[a] < region.region_min[a]) lo[a] = std::nextafter(lo[a], std::numeric_limits<float>::infinity());
    hi[a] = static_cast<float>(region.region_max[a]);
    if (hi[a] >= region.region_max[a]) hi[a] = std::nextafter(hi[a], -std::numeric_limits<float>::infinity());
  }
  for (std::size_t p = 0; p < xyz.size(); p += 3)
    for (int a = 0; a < 3; ++a) {
      const float f = static_cast<float>(xyz[p + a]);
      if (f > hi[a] && hi[a] >= lo[a]) xyz[p + a] = hi[a];
      else if (f < lo[a] && hi[a] >= lo[a]) xyz[p + a] = lo[a];
    }
}

struct DecodedTile {
  std::size_t tile = 0;
  std::vector<io::PointBlock> parts;
  std::size_t seeds = 0;
  std::uint64_t bytes = 0;
  std::string failure;  // set when the tile was skipped
};

// The attributes a decompression gives back: their place in the file and
// what they are.
struct WantedAttributes {
  std::vector<io::StoredAttribute> stored;  // all the file has
  std::vector<std::size_t> wanted;          // indices into stored, ascending
  std::vector<io::AttributeField> fields;   // of the wanted ones
};

// The tile's points in one block, with the wanted attributes decoded on
// exactly the points the encoder gave them to (before any rounding for the
// output): the decoder's at the stored density.
io::PointBlock attributed_block(const io::ContainerReader& reader, std::size_t t, engine::TileDecoder& decoder,
                                const WantedAttributes& attributes) {
  io::PointBlock all;
  std::vector<std::vector<double>> parts = decode_tile_points(decoder);
  std::size_t coordinates = 0;
  for (const auto& part : parts) coordinates += part.size();
  // Room for all at once, each part freed once copied: no copies of copies.
  all.xyz.reserve(coordinates);
  for (auto& part : parts) {
    all.xyz.insert(all.xyz.end(), part.begin(), part.end());
    std::vector<double>().swap(part);
  }
  all.set_attribute_fields(attributes.fields);
  decode_tile_attributes(attributes.stored, attributes.wanted, reader.read_tile_attribute_section(t), all.xyz,
                         all.attributes, reader.name() + ": tile " + std::to_string(t), decoder.in_input_order());
  return all;
}

// The tile's points from `decoder` (at the requested density, if any), with
// the wanted attributes.
std::vector<io::PointBlock> tile_blocks(const io::ContainerReader& reader, const DecodingContext& c, std::size_t t,
                                        engine::TileDecoder& decoder, const WantedAttributes& attributes,
                                        bool stored_density) {
  std::vector<io::PointBlock> blocks;
  if (attributes.wanted.empty()) {
    for (auto& part : decode_tile_points(decoder)) blocks.emplace_back().xyz = std::move(part);
    return blocks;
  }
  if (stored_density) {
    blocks.push_back(attributed_block(reader, t, decoder, attributes));
    return blocks;
  }
  // The attribute streams decode only on the stored-density points
  // (streaming/nearest_attributes.hpp): those first, then the points asked for.
  engine::TileDecoder stored = open_tile(reader, c, t);
  const io::PointBlock full = attributed_block(reader, t, stored, attributes);
  io::PointBlock& spaced = blocks.emplace_back();
  for (const auto& part : decode_tile_points(decoder)) spaced.xyz.insert(spaced.xyz.end(), part.begin(), part.end());
  take_nearest_attributes(full, spaced);
  return blocks;
}

DecodedTile decode_tile(const io::ContainerReader& reader, const DecodingContext& c, std::size_t t,
                        const DecompressOptions& options, bool float_output, const WantedAttributes& attributes) {
  DecodedTile d;
  d.tile = t;
  try {
    d.bytes = reader.tile(t).size;
    engine::TileDecoder decoder = open_tile(reader, c, t, output_sampling(c, options.density));
    d.seeds = decoder.seed_count();
    d.parts = tile_blocks(reader, c, t, decoder, attributes, !options.density.given());
    if (float_output)
      for (auto& part : d.parts) keep_in_region_as_float(decoder.header(), part.xyz);
  } catch (const Error& e) {
    if (!options.skip_corrupt || e.code() == ErrorCode::Io) throw;
    d.parts.clear();
    d.failure = e.what();
  }
  if (options.box)
    for (auto& part : d.parts) keep_inside(*options.box, part);
  return d;
}

WantedAttributes wanted_attributes(const io::ContainerReader& reader, const io::AttributeSelection& selection) {
  WantedAttributes w;
  if (reader.attributes().empty()) {
    if (selection && !selection->empty())
      throw Error(ErrorCode::InvalidArgument, reader.name() + ": the file holds no attributes");
    return w;
  }
  w.stored = io::parse_attribute_blob(reader.attributes(), reader.name());
  for (std::size_t i = 0; i < w.stored.size(); ++i) {
    const bool chosen = !selection || std::find(selection->begin(), selection->end(), w.stored[i].field.name) !=
                                          selection->end();
    if (!chosen) continue;
    w.wanted.push_back(i);
    w.fields.push_back(w.stored[i].field);
  }
  if (selection)
    for (const std::string& name : *selection)
      if (std::none_of(w.fields.begin(), w.fields.end(), [&](const io::AttributeField& f) { return f.name == name; }))
        throw Error(ErrorCode::InvalidArgument, reader.name() + ": the file holds no attribute " + name);
  return w;
}

// With skip_corrupt a file whose index is unusable is opened all the same,
// for a salvage.
io::ContainerReader open_input(const DecompressOptions& options) {
  return options.skip_corrupt ? io::ContainerReader::open_file_tolerating_index(options.input)
                              : io::ContainerReader::open_file(options.input);
}

// Scans the frames of a file whose index is unusable; with nothing
// recovered there is nothing to write: Corrupted, before any output.
SalvageReport salvage_or_refuse(io::ContainerReader& reader, const DecodingContext& context) {
  SalvageReport salvage = salvage_tiles(reader, context);
  if (salvage.tiles == 0) throw Error(ErrorCode::Corrupted, salvage_summary(reader.name(), salvage));
  return salvage;
}

// Tiles asked for that the salvage did not recover are lost: reported as
// skipped and left out of the query, which then reads the others.
std::vector<SkippedTile> drop_lost_tiles(DecompressOptions& query, const io::ContainerReader& reader) {
  std::vector<SkippedTile> lost;
  if (!query.tiles) return lost;
  std::erase_if(*query.tiles, [&](std::size_t t) {
    if (t < reader.tile_count()) return false;
    lost.push_back({t, reader.name() + ": tile " + std::to_string(t) + " was not recovered: the tile index is "
                                                                      "unusable and the scan found " +
                           std::to_string(reader.tile_count()) + " tiles"});
    return true;
  });
  return lost;
}

std::vector<std::array<double, 6>> tile_regions(const io::ContainerReader& reader) {
  std::vector<std::array<double, 6>> regions(reader.tile_count());
  for (std::size_t t = 0; t < reader.tile_count(); ++t) {
    const auto& e = reader.tile(t);
    regions[t] = {e.bbox_min[0], e.bbox_min[1], e.bbox_min[2], e.bbox_max[0], e.bbox_max[1], e.bbox_max[2]};
  }
  return regions;
}

}  // namespace

std::vector<std::size_t> select_tiles(const std::string& file, std::size_t tile_count,
                                      const std::vector<std::array<double, 6>>& regions,
                                      const DecompressOptions& options) {
  std::vector<std::size_t> chosen;
  if (options.tiles) {
    for (std::size_t t : *options.tiles)
      if (t >= tile_count)
        throw Error(ErrorCode::InvalidArgument, file + ": tile " + std::to_string(t) + " does not exist (" +
                                                    std::to_string(tile_count) + " tiles)");
    chosen = *options.tiles;
    std::sort(chosen.begin(), chosen.end());
    chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  } else {
    for (std::size_t t = 0; t < tile_count; ++t) chosen.push_back(t);
  }
  if (!options.box) return chosen;
  const QueryBox& q = *options.box;
  for (int a = 0; a < 3; ++a)
    if (!(q.min[a] <= q.max[a]))
      throw Error(ErrorCode::InvalidArgument, file + ": query box is inverted or not finite on axis " +
                                                  std::string(1, "xyz"[a]));
  std::erase_if(chosen, [&](std::size_t t) {
    const auto& r = regions[t];
    for (int a = 0; a < 3; ++a)  // region [min, max) against the closed box
      if (!(r[a] <= q.max[a] && r[3 + a] > q.min[a])) return true;
    return false;
  });
  return chosen;
}

DecompressionReport decompress_file(const DecompressOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  // Checked before the file is opened: a bad request writes nothing.
  try {
    checked_density(options.density.spacing, options.density.points_per_unit_area);
  } catch (const Error& e) {
    throw Error(e.code(), options.input + ": " + e.what());
  }
  tbb::task_arena arena = worker_arena(options.threads);
  io::ContainerReader reader = open_input(options);
  const DecodingContext context = decoding_context(reader);
  DecompressionReport report;
  DecompressOptions query = options;
  if (!reader.index_problem().empty()) {
    report.salvage = salvage_or_refuse(reader, context);
    report.skipped = drop_lost_tiles(query, reader);
  }
  const std::vector<std::size_t> tiles =
      select_tiles(options.input, reader.tile_count(), tile_regions(reader), query);
  report.tiles_in_file = reader.tile_count();

  // The input's frame, so that a LAS comes back with its scale, offset and
  // coordinate system.
  std::optional<io::SourceMetadata> source;
  if (!reader.metadata().empty()) source = io::parse_source_metadata(reader.metadata(), reader.name());
  const WantedAttributes attributes = wanted_attributes(reader, options.attributes);
  io::PointWriterOptions out;
  out.attributes = attributes.fields;
  out.double_precision = needs_double(reader.header(), context.params.direct_error > 0
                                                               ? std::min(context.params.target_error, context.params.direct_error)
                                                               : context.params.target_error);
  out.metadata = source ? &*source : nullptr;
  const std::unique_ptr<io::PointWriter> writer =
      options.open_writer ? options.open_writer(out) : io::open_point_writer(options.output, out);
  report.notes = writer->notes();
  // One tile per worker in flight; each tile's seeds are parallel too.
  const std::size_t tokens = static_cast<std::size_t>(arena.max_concurrency());
  std::size_t next = 0;
  arena.execute([&] {
    tbb::parallel_pipeline(
        tokens,
        tbb::make_filter<void, std::size_t>(tbb::filter_mode::serial_in_order,
                                            [&](tbb::flow_control& fc) -> std::size_t {
                                              if (next == tiles.size()) fc.stop();
                                              return next < tiles.size() ? tiles[next++] : 0;
                                            }) &
            tbb::make_filter<std::size_t, std::shared_ptr<DecodedTile>>(
                tbb::filter_mode::parallel,
                [&](std::size_t t) {
                  return std::make_shared<DecodedTile>(
                      decode_tile(reader, context, t, options, !out.double_precision, attributes));
                }) &
            tbb::make_filter<std::shared_ptr<DecodedTile>, void>(
                tbb::filter_mode::serial_in_order, [&](const std::shared_ptr<DecodedTile>& d) {
                  if (!d->failure.empty()) {
                    report.skipped.push_back({d->tile, d->failure});
                  } else {
                    ++report.tiles;
                  }
                  for (io::PointBlock& block : d->parts) {
                    if (!block.attributes.has_fields()) block.set_attribute_fields(attributes.fields);
                    writer->write(block);
                    report.points_out += block.size();
                    block = {};
                  }
                  report.seeds += d->seeds;
                  report.bytes_read += d->bytes;
                  d->parts = {};
                  return_free_memory(report.tiles + report.skipped.size());
                  if (options.progress)
                    options.progress(progress_of("decoding", report.tiles + report.skipped.size(), tiles.size(),
                                                 report.points_out, 0));
                }));
  });
  writer->commit();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report.salvage && options.fail_after_salvage)
    throw Error(ErrorCode::Corrupted, salvage_summary(reader.name(), *report.salvage) + "; " +
                                          std::to_string(report.points_out) + " points of " +
                                          std::to_string(report.tiles) + " recovered tiles written to " +
                                          options.output);
  return report;
}

}  // namespace sspc::streaming
