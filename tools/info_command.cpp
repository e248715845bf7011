// sspc info FILE [--json]: what an .sspc file holds and where its bytes go.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/tile_header.hpp"
#include "engine/codec/tile_streams.hpp"
#include "io/container_format.hpp"
#include "io/container_reader.hpp"
#include "streaming/tile_reading.hpp"
#include "tools/command.hpp"
#include "tools/json_writer.hpp"
#include "tools/rate_floor.hpp"
#include "tools/run_summary.hpp"

#include "io/attribute_blob.hpp"
#include "io/point_format.hpp"
#include "io/source_metadata.hpp"

namespace sspc::tools {

namespace {

struct InfoArgs {
  std::string path;
  bool json = false;
  bool tiles = false;
};

// How a tile's points are coded, for the tile list: the form of its direct
// points, or the order of its kept points.
std::string tile_coding(const engine::CodecParameters& params, const io::TileIndexEntry& entry,
                        const engine::TileStreamHead& head) {
  if (params.kept_points) return head.in_input_order ? "kept in sequence" : "kept in lattice";
  return entry.direct_count > 0 ? engine::direct_form_name(head.direct.form) : "-";
}

JsonObjectWriter tile_json(std::size_t t, const io::TileIndexEntry& e, double radius, const std::string& coding) {
  JsonObjectWriter j;
  j.add_unsigned("tile", t)
      .add_numbers("bbox_min", e.bbox_min)
      .add_numbers("bbox_max", e.bbox_max)
      .add_unsigned("points", e.point_count)
      .add_unsigned("seeds", e.seed_count)
      .add_number("radius", radius)
      .add_string("direct_form", coding)
      .add_unsigned("offset", e.offset)
      .add_unsigned("bytes", e.size);
  return j;
}

void print_tile_table(const io::ContainerReader& reader, const std::vector<double>& radii,
                      const std::vector<std::string>& codings) {
  std::printf("  %6s %10s %8s %10s %-16s %10s  region\n", "tile", "points", "seeds", "R", "direct", "bytes");
  for (std::size_t t = 0; t < reader.tile_count(); ++t) {
    const auto& e = reader.tile(t);
    std::printf("  %6zu %10llu %8u %10.4g %-16s %10llu  (%.6g, %.6g, %.6g) .. (%.6g, %.6g, %.6g)\n", t,
                static_cast<unsigned long long>(e.point_count), e.seed_count, radii[t],
                codings[t].c_str(),
                static_cast<unsigned long long>(e.size), e.bbox_min[0], e.bbox_min[1], e.bbox_min[2],
                e.bbox_max[0], e.bbox_max[1], e.bbox_max[2]);
  }
}

struct ByteBudget {
  std::uint64_t container = 0;  // header, frame headers, payload heads, index, footer
  std::uint64_t parameters = 0;
  std::uint64_t dictionary = 0;
  std::array<std::uint64_t, engine::kTileStreamCount> streams{};
  std::uint64_t seeds = 0;
  std::uint64_t direct_points = 0;
  std::uint64_t swept_points = 0;     // of the direct points, those coded as sensor sweeps
  std::uint64_t filled_points = 0;    // what the direct points stand for beyond themselves
  std::vector<double> tile_radius;    // each tile's patch radius, from its head
  std::vector<std::string> tile_coding;  // how its points are coded (tile_coding)
  std::vector<io::StoredAttribute> attributes;
  std::vector<std::uint64_t> attribute_bytes;  // per attribute, over every tile
  std::vector<std::uint8_t> least_exponent, most_exponent;  // of the tiles' steps
};

// Every tile's attribute section, stream by stream, from the heads of the
// sections alone (their streams are neither read nor checked).
void measure_attributes(const io::ContainerReader& reader, ByteBudget& b) {
  if (reader.attributes().empty()) return;
  b.attributes = io::parse_attribute_blob(reader.attributes(), reader.name());
  b.attribute_bytes.assign(b.attributes.size(), 0);
  b.least_exponent.assign(b.attributes.size(), io::kMaxStepExponent);
  b.most_exponent.assign(b.attributes.size(), 0);
  for (std::size_t t = 0; t < reader.tile_count(); ++t) {
    std::uint64_t size = 0;
    const std::vector<std::uint8_t> head = reader.read_tile_attribute_section_head(t, io::kMaxAttributeSectionHead, size);
    for (const io::AttributeStreamEntry& s :
         io::parse_attribute_section_head(head, size, b.attributes, reader.name() + ": tile " + std::to_string(t))) {
      b.attribute_bytes[s.attribute] += s.size;
      b.least_exponent[s.attribute] = std::min(b.least_exponent[s.attribute], s.step_exponent);
      b.most_exponent[s.attribute] = std::max(b.most_exponent[s.attribute], s.step_exponent);
    }
  }
}

// Tile header (with its radius scale), then at most 15 varints of at most 10 bytes: seed and direct
// counts, the filled count, the direct form and cell count, the direct window (offset and depth), six
// stream sizes.
constexpr std::size_t kPayloadHeadBytes =
    engine::tile_header_size(engine::TileHeaderLayout::WithRadiusScale) + 15 * 10;

// Reads the index and the head of every tile, not the tiles.
ByteBudget measure(const io::ContainerReader& reader, const engine::CodecParameters& params) {
  ByteBudget b;
  b.parameters = reader.parameters().size();
  b.dictionary = reader.dictionary().size();
  std::uint64_t in_streams = 0;
  for (std::size_t t = 0; t < reader.tile_count(); ++t) {
    const std::string context = reader.name() + ": tile " + std::to_string(t);
    const std::vector<std::uint8_t> head = reader.read_tile_payload_head(t, kPayloadHeadBytes);
    const engine::TileHeaderLayout layout = engine::tile_header_layout(params);
    const auto streams = engine::tile_stream_head(engine::tile_streams_part(head, layout, context), params, context);
    const auto& sizes = streams.sizes;
    b.tile_coding.push_back(tile_coding(params, reader.tile(t), streams));
    b.swept_points += streams.direct.swept();
    b.filled_points += streams.direct.filled;
    b.tile_radius.push_back(
        engine::tile_parameters(params, engine::read_tile_header(head, layout, context).radius_scale).radius);
    for (int s = 0; s < engine::kTileStreamCount; ++s) {
      b.streams[s] += sizes[s];
      in_streams += sizes[s];
    }
    b.seeds += reader.tile(t).seed_count;
    b.direct_points += reader.tile(t).direct_count;
  }
  measure_attributes(reader, b);
  for (std::uint64_t bytes : b.attribute_bytes) in_streams += bytes;
  b.container = reader.file_size() - b.parameters - b.dictionary - in_streams;
  return b;
}

// The stream bytes the rate floor is judged on.
CodedBytes coded_bytes(const ByteBudget& b, std::uint64_t file_bytes) {
  CodedBytes c;
  c.streams = b.streams;
  c.file = file_bytes;
  c.direct_points = b.direct_points;
  return c;
}

int run_info(const InfoArgs& a) {
  const io::ContainerReader reader = io::ContainerReader::open_file(a.path);
  const engine::CodecParameters p = streaming::file_parameters(reader);
  const ByteBudget b = measure(reader, p);
  // The input files and their points (none listed by files before the
  // source list existed).
  std::vector<io::SourceFile> sources;
  std::vector<std::string> not_kept;
  std::string source_format = "unknown", crs;
  if (!reader.metadata().empty()) {
    const io::SourceMetadata metadata = io::parse_source_metadata(reader.metadata(), reader.name());
    sources = metadata.sources;
    not_kept = metadata.not_kept;
    source_format = io::point_format_name(metadata.format);
    if (metadata.las) crs = io::crs_description(*metadata.las);
  }
  const auto& h = reader.header();
  const double direct_share = h.input_point_count ? static_cast<double>(b.direct_points) /
                                                        static_cast<double>(h.input_point_count) : 0;
  const double bpp = bits_per_point(reader.file_size(), h.input_point_count);
  const CodedBytes coded = coded_bytes(b, reader.file_size());
  const ErrorReach reach = error_reach(p, coded);
  if (a.json) {
    JsonObjectWriter streams;
    streams.add_unsigned("container", b.container)
        .add_unsigned("parameters", b.parameters)
        .add_unsigned("dictionary", b.dictionary);
    for (int s = 0; s < engine::kTileStreamCount; ++s)
      streams.add_unsigned(engine::tile_stream_name(static_cast<engine::TileStream>(s)), b.streams[s]);
    JsonObjectWriter out;
    out.add_string("file", a.path)
        .add_unsigned("file_bytes", reader.file_size())
        .add_unsigned("format_version", reader.version())
        .add_unsigned("points_in", h.input_point_count)
        .add_numbers("bbox_min", h.bbox_min)
        .add_numbers("bbox_max", h.bbox_max)
        .add_string("source_format", source_format);
    if (crs.empty())
      out.add_null("crs");
    else
      out.add_string("crs", crs);
    out
        .add_number("bpp", bpp)
        .add_unsigned("tiles", reader.tile_count())
        .add_unsigned("seeds", b.seeds)
        .add_unsigned("direct_points", b.direct_points)
        .add_unsigned("swept_points", b.swept_points)
        .add_unsigned("filled_points", b.filled_points)
        .add_number("direct_share", direct_share)
        .add_string("points", p.kept_points ? "kept" : "resampled")
        .add_number("direct_error", p.direct_error)
        .add_bool("error_bound", p.error_bound)
        .add_number("radius", p.radius);
    if (p.input_spacing > 0)
      out.add_number("input_spacing", p.input_spacing);
    else
      out.add_null("input_spacing");
    out
        .add_integer("bins", p.bins)
        .add_integer("atoms", p.atoms)
        .add_integer("dictionary_bits", p.dictionary_bits)
        .add_integer("sparsity", p.sparsity)
        .add_number("error", p.target_error)
        .add_number("seed_step", p.seed_step)
        .add_number("coefficient_step", p.coefficient_step)
        .add_unsigned("bytes_following_error", reach.bytes)
        .add_bool("rate_floor", reach.floor);
    if (std::isfinite(reach.moving))
      out.add_number("error_moving_direct_points", reach.moving);
    else
      out.add_null("error_moving_direct_points");
    out
        .add_object("stream_bytes", streams);
    std::vector<JsonObjectWriter> attributes;
    for (std::size_t i = 0; i < b.attributes.size(); ++i) {
      const io::StoredAttribute& s = b.attributes[i];
      JsonObjectWriter j;
      j.add_string("name", s.field.name)
          .add_string("type", io::scalar_type_name(s.field.type))
          .add_string("kind", io::attribute_kind_name(s.field.kind))
          .add_unsigned("bytes", b.attribute_bytes[i]);
      if (s.field.kind == io::AttributeKind::Continuous) {
        const bool any = b.least_exponent[i] <= b.most_exponent[i];
        j.add_number("step", std::ldexp(s.step, any ? b.least_exponent[i] : 0))
            .add_number("step_max", std::ldexp(s.step, any ? b.most_exponent[i] : 0))
            .add_bool("adaptive", s.adaptive);
      }
      attributes.push_back(std::move(j));
    }
    out.add_objects("attributes", attributes);
    std::vector<JsonObjectWriter> source_list;
    for (const io::SourceFile& f : sources) {
      JsonObjectWriter j;
      j.add_string("name", f.name).add_unsigned("points", f.points);
      source_list.push_back(std::move(j));
    }
    out.add_objects("sources", source_list);
    out.add_strings("not_kept", not_kept);
    if (a.tiles) {
      std::vector<JsonObjectWriter> list;
      for (std::size_t t = 0; t < reader.tile_count(); ++t)
        list.push_back(tile_json(t, reader.tile(t), b.tile_radius[t], b.tile_coding[t]));
      out.add_objects("tile_list", list);
    }
    std::printf("%s\n", out.str().c_str());
    return 0;
  }
  std::printf("%s: sspc format %u, %llu bytes, %llu input points, %.4f bpp\n", a.path.c_str(),
              reader.version(), static_cast<unsigned long long>(reader.file_size()),
              static_cast<unsigned long long>(h.input_point_count), bpp);
  std::printf("  bounds      (%.6g, %.6g, %.6g) .. (%.6g, %.6g, %.6g)\n", h.bbox_min[0], h.bbox_min[1],
              h.bbox_min[2], h.bbox_max[0], h.bbox_max[1], h.bbox_max[2]);
  std::printf("  from        %s%s%s\n", source_format.c_str(), crs.empty() ? "" : ", CRS ",
              crs.size() > 60 ? (crs.substr(0, 57) + "...").c_str() : crs.c_str());
  if (!sources.empty()) std::printf("  sources     %zu file%s\n", sources.size(), sources.size() == 1 ? "" : "s");
  for (const io::SourceFile& f : sources)
    std::printf("    %-32s %12llu points\n", f.name.c_str(), static_cast<unsigned long long>(f.points));
  for (const std::string& d : not_kept) std::printf("  not kept    %s\n", d.c_str());
  if (p.kept_points)
    std::printf("  tiles %zu, every input point kept once, within %.6g of itself, on a lattice of %.6g\n",
                reader.tile_count(), p.direct_error, p.direct_step);
  else if (b.seeds == 0)
    // The dictionary of such a file is one zero atom that no tile reads.
    std::printf("  tiles %zu, no patches (the points are coded directly), R %.6g, error %.6g\n", reader.tile_count(),
                p.radius, p.target_error);
  else
    std::printf("  tiles %zu, seeds %llu, R %.6g, bins %d, atoms %d of %d-bit samples, sparsity %d, error %.6g\n",
              reader.tile_count(), static_cast<unsigned long long>(b.seeds), p.radius, p.bins, p.atoms,
              p.dictionary_bits, p.sparsity, p.target_error);
  if (!b.tile_radius.empty()) {
    const auto [least, most] = std::minmax_element(b.tile_radius.begin(), b.tile_radius.end());
    if (*least != *most) std::printf("  tile radii %.6g to %.6g, by their density\n", *least, *most);
  }
  if (p.input_spacing > 0)
    std::printf("  input spacing %.6g (median nearest-neighbour distance, the unit of decompress --spacing)\n",
                p.input_spacing);
  if (p.direct_step > 0 && !p.kept_points)
    std::printf("  coded directly %llu points (%.2f %% of the input, %s %.6g)%s\n",
                static_cast<unsigned long long>(b.direct_points), 100 * direct_share,
                p.error_bound ? "every input point within" : "where patches miss by over", p.direct_error,
                b.seeds > 0 ? ", the rest by patches" : "");
  if (b.swept_points > 0)
    std::printf("  of them %llu as a spinning sensor's sweeps, the rest as lattice cells\n",
                static_cast<unsigned long long>(b.swept_points));
  if (b.filled_points > 0)
    std::printf("  standing for %llu more input points, which the decoder puts back beside them\n",
                static_cast<unsigned long long>(b.filled_points));
  auto line = [&](const char* name, std::uint64_t bytes) {
    std::printf("  %-13s %10llu bytes  %6.2f %%\n", name, static_cast<unsigned long long>(bytes),
                100.0 * static_cast<double>(bytes) / static_cast<double>(reader.file_size()));
  };
  line("container", b.container);
  line("parameters", b.parameters);
  line("dictionary", b.dictionary);
  for (int s = 0; s < engine::kTileStreamCount; ++s)
    if (!p.kept_points || s == static_cast<int>(engine::TileStream::Direct))
      line(p.kept_points ? "points" : engine::tile_stream_name(static_cast<engine::TileStream>(s)), b.streams[s]);
  for (std::size_t i = 0; i < b.attributes.size(); ++i) {
    const io::StoredAttribute& s = b.attributes[i];
    const std::string label = "attr " + s.field.name;
    line(label.c_str(), b.attribute_bytes[i]);
    if (s.field.kind == io::AttributeKind::Continuous && b.least_exponent[i] < b.most_exponent[i])
      std::printf("  %-13s %s, continuous, within half a step of %.6g to %.6g by tile\n", "",
                  io::scalar_type_name(s.field.type), std::ldexp(s.step, b.least_exponent[i]),
                  std::ldexp(s.step, b.most_exponent[i]));
    else if (s.field.kind == io::AttributeKind::Continuous)
      std::printf("  %-13s %s, continuous, within half a step of %.6g\n", "", io::scalar_type_name(s.field.type),
                  std::ldexp(s.step, std::min(b.least_exponent[i], b.most_exponent[i])));
    else
      std::printf("  %-13s %s, categorical, exact values of %s\n", "", io::scalar_type_name(s.field.type),
                  p.kept_points ? "their own input points" : "nearby input points");
  }
  // A file's parameters say how R followed the error from "SPP6" on
  // (engine::RadiusGrowth); an older file's line says what holds with R held.
  const std::string floor = rate_floor_text(p, coded, reach);
  if (!floor.empty()) std::printf("  rate floor    %s\n", floor.c_str());
  if (a.tiles) print_tile_table(reader, b.tile_radius, b.tile_coding);
  return 0;
}

}  // namespace

CommandRunner add_info_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("info", "Show what an .sspc file holds and the bytes of each stream");
  auto a = std::make_shared<InfoArgs>();
  sub->add_option("FILE", a->path, "An .sspc file")->required();
  sub->add_flag("--json", a->json, "Print one JSON object");
  sub->add_flag("--tiles", a->tiles, "Also list every tile: region, points, seeds, radius, direct form, bytes");
  return [a] { return run_info(*a); };
}

}  // namespace sspc::tools
