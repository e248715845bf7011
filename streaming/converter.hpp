#pragma once
// Point file -> point file, block by block, every attribute and the frame
// kept: a LAS file's scale, offset, coordinate system and extra-bytes
// description go to a LAS output, so LAS to LAS gives the same point
// records. An optional box keeps the points inside it.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/attribute_selection.hpp"
#include "streaming/decompressor.hpp"

namespace sspc::streaming {

struct ConvertOptions {
  std::string input;
  std::string output;
  std::optional<QueryBox> box;        // only the points inside (closed)
  io::AttributeSelection attributes;  // all by default
  std::vector<std::size_t> xyz_columns;  // an XYZ input's x y z [nx ny nz] (io::PointReaderOptions)
  ProgressSink progress;
};

struct ConversionReport {
  std::uint64_t points_in = 0;
  std::uint64_t points_out = 0;
  std::vector<io::AttributeField> attributes;  // written
  std::vector<std::string> dropped_fields;     // what the input has that the output lacks
  std::vector<std::string> notes;              // how the input was read (PointReader::notes), what the output format changes (PointWriter::notes)
  double seconds = 0;
};

// Throws as the reader and the writer do; nothing is left under the output
// name on failure.
ConversionReport convert_file(const ConvertOptions& options);

}  // namespace sspc::streaming
