#pragma once
// The heat map of a comparison, as a PNG file.
#include <cstdint>
#include <string>

#include "render/view.hpp"
#include "tools/cloud_comparison.hpp"

namespace sspc::tools {

// `comparison` must have been made with MetricsOptions::keep_ref_distances.
// Returns the distance at the top of the colour bar.
double write_heatmap(const FileComparison& comparison, render::View view, std::uint32_t width,
                     const std::string& path);

}  // namespace sspc::tools
