#include "tools/synth/relief_scan.hpp"

namespace sspc::tools {
namespace {

RangeScanOptions scan_options(const ReliefScanOptions& options) {
  RangeScanOptions scan;
  scan.points = options.points;
  scan.seed = options.seed;
  scan.noise = options.noise;
  return scan;
}

}  // namespace

ReliefScanGenerator::ReliefScanGenerator(const ReliefScanOptions& options)
    : scan_(scene_, scan_options(options)) {}

}  // namespace sspc::tools
