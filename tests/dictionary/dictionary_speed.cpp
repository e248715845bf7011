// Throughput figures, run by hand:  sspc_dictionary_tests "[.speed]"
// They print timings and assert nothing about them.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdio>

#include "engine/dictionary/batch_omp.hpp"
#include "engine/dictionary/ksvd.hpp"
#include "tests/dictionary/dictionary_test_support.hpp"

namespace {

using Clock = std::chrono::steady_clock;
namespace t = sspc::engine::testing;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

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
    const auto start = Clock::now();
    omp.encode_columns(signals, sspc::engine::OmpOptions{8, target}, codes, residuals, workspace);
    const double elapsed = seconds_since(start);
    double atoms = 0.0;
    for (const auto& code : codes) atoms += static_cast<double>(code.atoms.size());
    std::printf("batch OMP 1e5 x (256, 64), T = 8, target %.4f: %.3f s, %.2f atoms/signal\n",
                target, elapsed, atoms / 1e5);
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
  const auto start = Clock::now();
  const sspc::engine::KsvdResult result = sspc::engine::learn_dictionary(signals, options);
  const double elapsed = seconds_since(start);
  std::printf("K-SVD 4000 x 256, d = 64, T = 8, 10 iterations: %.3f s, rms %.4f -> %.4f\n",
              elapsed, result.rms_history.front(), result.rms_history.back());
  CHECK(result.dictionary.cols() == 64);
}
