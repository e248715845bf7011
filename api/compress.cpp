// The public compression calls over streaming::compress_file.
#include "sspc/compress.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

#include "api/conversions.hpp"
#include "api/point_spool.hpp"
#include "io/multi_file_reader.hpp"
#include "streaming/compressor.hpp"

namespace sspc {

namespace {

streaming::CompressOptions compress_options(const CompressSettings& s) {
  streaming::CompressOptions o;
  o.codec.error = s.error;
  o.codec.max_error = s.max_error;
  o.codec.radius = s.radius;
  o.codec.bins = s.bins;
  o.codec.atoms = s.atoms;
  o.codec.sparsity = s.sparsity;
  o.codec.dictionary_bits = s.dictionary_bits;
  o.codec.min_neighbors = s.min_neighbors;
  o.flat_radius = s.flat_radius;
  o.surface_radius = s.surface_radius;
  o.grow_dictionary = s.grow_dictionary;
  o.keep_points = s.keep_points;
  o.attributes = api::attribute_selection(s.attributes);
  o.attribute_steps = s.attribute_steps;
  if (s.crop) o.crop = streaming::QueryBox{s.crop->min, s.crop->max}.region();
  o.threads = s.threads;
  if (s.memory_budget) o.memory_budget = s.memory_budget;
  o.tile_points = s.tile_points;
  o.temp_dir = s.temp_dir;
  o.progress = api::progress_relay(s.progress);
  return o;
}

CompressSummary summary_of(const streaming::CompressionReport& r) {
  CompressSummary s;
  s.points_in = r.points_in;
  s.bytes = r.bytes;
  s.tiles = r.tiles;
  s.seeds = r.seeds;
  s.direct_points = r.direct_points;
  s.dropped_non_finite = r.dropped_non_finite;
  s.radius = r.params.radius;
  s.target_error = r.params.target_error;
  for (const io::StoredAttribute& a : r.attributes) s.attributes.push_back(a.field.name);
  s.dropped_fields = r.dropped_fields;
  s.seconds = r.seconds;
  return s;
}

std::string spool_parent(const CompressSettings& s, const std::string& output) {
  if (!s.temp_dir.empty()) return s.temp_dir;
  if (output.empty()) return api::default_temp_parent();
  const std::filesystem::path parent = std::filesystem::path(output).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

std::vector<std::uint8_t> read_whole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.eof() && in.fail()) throw Error(ErrorCode::Io, path + ": cannot read the compressed file");
  return bytes;
}

}  // namespace

CompressSummary compress_file(const std::vector<std::string>& inputs, const std::string& output,
                              const CompressSettings& settings) {
  streaming::CompressOptions o = compress_options(settings);
  o.inputs = io::expand_point_inputs(inputs);
  o.output = output;
  return summary_of(streaming::compress_file(o));
}

CompressSummary compress(const PointsView& points, const std::string& output, const CompressSettings& settings) {
  const api::PointSpool spool(points, spool_parent(settings, output));
  streaming::CompressOptions o = compress_options(settings);
  o.inputs = {spool.path()};
  o.output = output;
  if (o.temp_dir.empty()) o.temp_dir = std::filesystem::path(spool.path()).parent_path().string();
  return summary_of(streaming::compress_file(o));
}

std::vector<std::uint8_t> compress(const PointsView& points, const CompressSettings& settings,
                                   CompressSummary* summary) {
  const api::PointSpool spool(points, spool_parent(settings, ""));
  streaming::CompressOptions o = compress_options(settings);
  o.inputs = {spool.path()};
  o.output = spool.file("points.sspc");
  const CompressSummary s = summary_of(streaming::compress_file(o));
  if (summary) *summary = s;
  return read_whole(o.output);
}

}  // namespace sspc
