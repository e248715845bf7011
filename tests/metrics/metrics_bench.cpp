// Wall time of compare_clouds on two synthetic scan-like clouds of N points
// each (default 500000): a noisy curved surface and a jittered copy of it,
// as a lossy codec would return it. Usage: sspc_metrics_bench [N] [repeats]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "engine/metrics/cloud_metrics.hpp"
#include "tests/metrics/test_clouds.hpp"

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 500000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  sspc::test::SplitMix64 rng(2024);
  // Spacing about that of the merged Stanford scans relative to their size.
  const std::vector<double> ref = sspc::test::wavy_surface(n, 0.3, 0.03, 0.0001, rng);
  const std::vector<double> test = sspc::test::jittered(ref, 0.0001, rng);
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const sspc::engine::CloudMetrics m = sspc::engine::compare_clouds(ref, test);
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    std::printf("n=%zu  %.3f s  d1_rmse=%.6g d2_rmse=%.6g hausdorff=%.6g threshold=%.6g\n", n,
                elapsed.count(), m.d1_rmse, m.d2_rmse, m.hausdorff, m.threshold);
  }
  return 0;
}
