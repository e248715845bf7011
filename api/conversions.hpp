#pragma once
// Between the public types (include/sspc) and the streaming layer's.
#include <optional>
#include <string>
#include <vector>

#include "io/attribute_selection.hpp"
#include "io/point_attributes.hpp"
#include "sspc/points.hpp"
#include "sspc/progress.hpp"
#include "streaming/compressor.hpp"
#include "streaming/decompressor.hpp"

namespace sspc::api {

io::ScalarType scalar_type(ValueType type);
ValueType value_type(io::ScalarType type);

inline io::AttributeSelection attribute_selection(const std::optional<std::vector<std::string>>& names) {
  return names;
}

inline Box box_of(const std::array<double, 3>& min, const std::array<double, 3>& max) { return {min, max}; }

// A sink that hands each event to `callback` and throws sspc::Cancelled
// when it returns false; the TBB pipelines cancel on an exception from a
// stage and rethrow it to their caller. Empty when `callback` is.
streaming::ProgressSink progress_relay(const ProgressCallback& callback);

// $TMPDIR, else /tmp: where spools of bytes go when no directory is given.
std::string default_temp_parent();

}  // namespace sspc::api
