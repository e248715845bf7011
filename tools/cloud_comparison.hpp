#pragma once
// Distortion of one point file against a reference, shared by `compare` and
// `verify --reference`, printed as tables or one JSON object.
#include <string>
#include <vector>

#include "engine/metrics/cloud_metrics.hpp"
#include "tools/attribute_comparison.hpp"

namespace sspc::tools {

struct FileComparison {
  engine::CloudMetrics geometry;
  AttributeReport attributes;
  // With MetricsOptions::keep_ref_distances: the reference's coordinates,
  // matching geometry.ref_distances; else empty.
  std::vector<double> ref_xyz;
};

// Loads both files (dropping non-finite points with a warning naming the
// file) and measures TEST against REF, geometry and attributes; reference
// normals come from the file when all of them are usable, else from PCA.
FileComparison compare_files(const std::string& ref_path, const std::string& test_path,
                             const engine::MetricsOptions& options);

// The geometry fields, then "attributes" (an array, empty when neither file
// has any) and, with colour in both files, "colour".
std::string comparison_json(const FileComparison& c);
// The geometry table, then the attribute table when there are attributes.
void print_comparison(const FileComparison& c);

}  // namespace sspc::tools
