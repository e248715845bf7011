#include "streaming/converter.hpp"

#include <array>
#include <chrono>
#include <memory>
#include <optional>

#include "io/point_format.hpp"
#include "io/point_writer.hpp"

namespace sspc::streaming {
namespace {

constexpr std::size_t kBlockPoints = std::size_t{1} << 16;

// The box as a region hint: a COPC input then reads only the octree nodes
// that meet it; the points outside are dropped below all the same.
io::PointReaderOptions reader_options(const ConvertOptions& options) {
  io::PointReaderOptions o;
  if (options.box) o.region = options.box->region();
  o.xyz_columns = options.xyz_columns;
  return o;
}

}  // namespace

ConversionReport convert_file(const ConvertOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<io::PointReader> reader =
      io::select_attributes(io::open_point_reader(options.input, reader_options(options)), options.attributes);
  const std::optional<io::RegionBox> reader_region =
      options.box ? std::optional<io::RegionBox>(options.box->region()) : std::nullopt;
  ConversionReport report;
  report.attributes = reader->attribute_fields();
  report.dropped_fields = reader->dropped_fields();
  io::PointWriterOptions out;
  out.metadata = &reader->metadata();
  out.attributes = report.attributes;
  out.write_normals = reader->has_normals() && io::point_format_for_path(options.output) != io::PointFormat::Las;
  // A conversion keeps what the input holds: floats as floats, anything
  // else (doubles, LAS integers on a scale) as doubles.
  out.double_precision = !reader->float_coordinates();
  if (!options.box) out.point_count = reader->point_count();
  const std::unique_ptr<io::PointWriter> writer = io::open_point_writer(options.output, out);
  report.notes = reader->notes();
  const std::vector<std::string> writer_notes = writer->notes();
  report.notes.insert(report.notes.end(), writer_notes.begin(), writer_notes.end());
  io::PointBlock block;
  io::PointBlock kept;
  while (reader->read(block, kBlockPoints) > 0) {
    report.points_in += block.size();
    if (!out.write_normals) block.normals.clear();
    if (options.box) {
      kept.clear();
      kept.set_attribute_fields(block.attributes.fields());
      for (std::size_t i = 0; i < block.size(); ++i)
        if (io::region_contains(*reader_region, &block.xyz[3 * i])) kept.append(block, i);
      writer->write(kept);
      report.points_out += kept.size();
    } else {
      writer->write(block);
      report.points_out += block.size();
    }
    if (options.progress) options.progress(progress_of("converting", 0, 0, report.points_in, reader->point_count()));
  }
  writer->commit();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace sspc::streaming
