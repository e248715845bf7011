// Throughput figures, run by hand:  sspc_dictionary_tests "[.speed]"
// They print timings and assert nothing about them.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdio>
#include <ctime>

#include "engine/dictionary/batch_omp.hpp"
#include "engine/dictionary/ksvd.hpp"
#include "tests/dictionary/dictionary_test_support.hpp"

namespace {

using Clock = std::chrono::steady_clock;
namespace t = sspc::engine::testing;

// Wall and processor time: on a shared machine the second is the fairer one.
struct Stopwatch {
  Clock::time_point wall = Clock::now();
  std::clock_t cpu = std::clock();
  void print(const char* what) const {
    const double wall_s = std::chrono::duration<double>(Clock::now() - wall).count();
    const double cpu_s = static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
    std::printf("%s: %.3f s wall, %.3f s cpu\n", what, wall_s, cpu_s);
  }
};

}  // namespace

TEST_CASE("speed: batch OMP of 1e5 signals, k = 256, d = 64, T = 8", "[.speed]") {
  sspc::engine::Xoshiro256 rng(51);
  const Eigen::MatrixXd dictionary = t::random_unit_dictionary(256, 64, rng);
  const Eigen::MatrixXd signals = t::sparse_signals(dictionary, 100000, 8, 0.05, rng);
  const sspc::engine::BatchOmp omp(dictionary);
  std::vector<sspc::engine::SparseCode> codes;
  std::vector<double> residuals;
  sspc::engine::OmpWorkspace workspace;
  for (const double target : {0.0, 256 * 0.06 * 0.06}) {
    const Stopwatch watch;
    omp.encode_columns(signals, sspc::engine::OmpOptions{8, target}, codes, residuals, workspace);
    watch.print(target > 0.0 ? "batch OMP 1e5 x (256, 64), T = 8, error-driven"
                             : "batch OMP 1e5 x (256, 64), T = 8");
    double atoms = 0.0;
    for (const auto& code : codes) atoms += static_cast<double>(code.atoms.size());
    std::printf("  %.2f atoms per signal\n", atoms / 1e5);
    CHECK(codes.size() == 100000);
  }
}

TEST_CASE("speed: K-SVD n = 4000, k = 256, d = 64, T = 8, 10 iterations", "[.speed]") {
  sspc::engine::Xoshiro256 rng(52);
  const Eigen::MatrixXd hidden = t::random_unit_dictionary(256, 64, rng);
  const Eigen::MatrixXd signals = t::sparse_signals(hidden, 4000, 6, 0.05, rng);
  sspc::engine::KsvdOptions options;
  options.atoms = 64;
  options.sparsity = 8;
  options.iterations = 10;
  const Stopwatch watch;
  const sspc::engine::KsvdResult result = sspc::engine::learn_dictionary(signals, options);
  watch.print("K-SVD 4000 x 256, d = 64, T = 8, 10 iterations");
  std::printf("  rms %.4f -> %.4f\n", result.rms_history.front(), result.rms_history.back());
  CHECK(result.dictionary.cols() == 64);
}
