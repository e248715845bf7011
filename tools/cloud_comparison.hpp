#pragma once
// Distortion of one point file against a reference, shared by `compare` and
// `verify --reference`, printed as a table or one JSON object.
#include <string>

#include "engine/metrics/cloud_metrics.hpp"

namespace sspc::tools {

// Loads both files (dropping non-finite points with a warning naming the
// file) and measures TEST against REF; reference normals come from the file
// when all of them are usable, else from PCA.
engine::CloudMetrics compare_files(const std::string& ref_path, const std::string& test_path,
                                   const engine::MetricsOptions& options);

std::string metrics_json(const engine::CloudMetrics& m);
void print_metrics_table(const engine::CloudMetrics& m);

}  // namespace sspc::tools
