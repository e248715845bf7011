// The public decompression calls over streaming::decompress_file.
#include "sspc/decompress.hpp"

#include <fstream>
#include <memory>

#include "api/conversions.hpp"
#include "api/memory_point_writer.hpp"
#include "streaming/decompressor.hpp"
#include "streaming/scratch_dir.hpp"

namespace sspc {

namespace {

streaming::DecompressOptions decompress_options(const std::string& input, const DecodeRequest& r) {
  streaming::DecompressOptions o;
  o.input = input;
  o.threads = r.threads;
  o.tiles = r.tiles;
  if (r.box) o.box = streaming::QueryBox{r.box->min, r.box->max};
  o.skip_corrupt = r.skip_corrupt;
  o.density = streaming::checked_density(r.spacing, r.points_per_unit_area);
  o.attributes = api::attribute_selection(r.attributes);
  o.progress = api::progress_relay(r.progress);
  return o;
}

DecodeSummary summary_of(const streaming::DecompressionReport& r) {
  DecodeSummary s;
  s.points = r.points_out;
  s.tiles = r.tiles;
  s.tiles_in_file = r.tiles_in_file;
  s.bytes_read = r.bytes_read;
  for (const streaming::SkippedTile& t : r.skipped) s.skipped_tiles.push_back(t.tile);
  s.seconds = r.seconds;
  return s;
}

}  // namespace

DecodeSummary decompress_file(const std::string& input, const std::string& output, const DecodeRequest& request) {
  streaming::DecompressOptions o = decompress_options(input, request);
  o.output = output;
  return summary_of(streaming::decompress_file(o));
}

PointCloud decompress(const std::string& input, const DecodeRequest& request, DecodeSummary* summary) {
  PointCloud cloud;
  streaming::DecompressOptions o = decompress_options(input, request);
  o.output = input + " (decoded to memory)";
  o.open_writer = [&](const io::PointWriterOptions& w) -> std::unique_ptr<io::PointWriter> {
    return std::make_unique<api::MemoryPointWriter>(cloud, w.attributes, o.output);
  };
  const streaming::DecompressionReport r = streaming::decompress_file(o);
  if (summary) *summary = summary_of(r);
  return cloud;
}

PointCloud decompress(std::span<const std::uint8_t> container, const DecodeRequest& request,
                      DecodeSummary* summary) {
  const streaming::ScratchDir dir(api::default_temp_parent(), "sspc-bytes-");
  const std::string path = dir.path() + "/container.sspc";
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(container.data()), static_cast<std::streamsize>(container.size()));
    if (!out.flush()) throw Error(ErrorCode::Io, path + ": cannot write the container's bytes");
  }
  try {
    return decompress(path, request, summary);
  } catch (const Error& e) {
    // The scratch file is no name the caller knows.
    std::string message = e.what();
    for (std::size_t at = message.find(path); at != std::string::npos; at = message.find(path, at))
      message.replace(at, path.size(), "<bytes>");
    throw Error(e.code(), message);
  }
}

}  // namespace sspc
