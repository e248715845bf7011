#pragma once
// Choosing which of an input's attributes to keep ("all", "none" or a list
// of names), as a reader that hands on the chosen columns only, so every
// stage after it sees just those.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/point_reader.hpp"

namespace sspc::io {

// Empty optional: every attribute; an empty list: none; else these
// canonical names, in the input's order.
using AttributeSelection = std::optional<std::vector<std::string>>;

// "all", "none" or "intensity,rgb,classification" ("rgb" stands for red,
// green and blue). Throws InvalidArgument for an empty name.
AttributeSelection parse_attribute_selection(const std::string& text);

// The reader as it is when the selection keeps everything it has; else a
// reader of the chosen columns. Throws InvalidArgument naming the file and
// the names it lacks (and those it has) when a chosen name is not there.
std::unique_ptr<PointReader> select_attributes(std::unique_ptr<PointReader> reader,
                                               const AttributeSelection& selection);

}  // namespace sspc::io
