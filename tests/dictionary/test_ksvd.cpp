#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "engine/dictionary/atom_seeding.hpp"
#include "engine/dictionary/ksvd.hpp"
#include "error/error.hpp"
#include "tests/backwards_runner.hpp"
#include "tests/dictionary/dictionary_test_support.hpp"
#include "tests/error_test_support.hpp"

namespace {

using sspc::ErrorCode;
using sspc::engine::KsvdOptions;
using sspc::engine::KsvdResult;
using sspc::engine::SparseCode;
using sspc::engine::Xoshiro256;
namespace t = sspc::engine::testing;

using sspc::test::code_of;

// Bit-identical dictionaries, histories and codes.
void check_same_result(const KsvdResult& a, const KsvdResult& b) {
  CHECK(a.dictionary == b.dictionary);
  CHECK(a.rms_history == b.rms_history);
  REQUIRE(a.codes.size() == b.codes.size());
  for (std::size_t i = 0; i < a.codes.size(); ++i) {
    CHECK(a.codes[i].atoms == b.codes[i].atoms);
    CHECK(a.codes[i].values == b.codes[i].values);
  }
}

// Unit-norm, finite, pairwise distinct columns.
void check_valid_dictionary(const Eigen::MatrixXd& dictionary, Eigen::Index k, Eigen::Index d) {
  REQUIRE(dictionary.rows() == k);
  REQUIRE(dictionary.cols() == d);
  REQUIRE(dictionary.allFinite());
  for (Eigen::Index j = 0; j < d; ++j) CHECK(dictionary.col(j).norm() == Approx(1.0).epsilon(1e-12));
  if (k < 2) return;
  const Eigen::MatrixXd gram = dictionary.transpose() * dictionary;
  for (Eigen::Index a = 0; a < d; ++a) {
    for (Eigen::Index b = a + 1; b < d; ++b) CHECK(std::abs(gram(a, b)) <= sspc::engine::kParallelCosine);
  }
}

void check_codes_fit(const KsvdResult& result, const Eigen::MatrixXd& signals) {
  REQUIRE(result.codes.size() == static_cast<std::size_t>(signals.cols()));
  double sum = 0.0;
  for (Eigen::Index i = 0; i < signals.cols(); ++i) {
    sum += sspc::engine::residual_norm_sq(result.dictionary, result.codes[static_cast<std::size_t>(i)],
                                          signals.col(i));
  }
  const double rms = std::sqrt(sum / static_cast<double>(signals.size()));
  CHECK(result.rms == Approx(rms).epsilon(1e-9).margin(1e-15));
}

int recovered_atoms(const Eigen::MatrixXd& hidden, const Eigen::MatrixXd& learned) {
  int count = 0;
  for (Eigen::Index j = 0; j < hidden.cols(); ++j) {
    count += (learned.transpose() * hidden.col(j)).cwiseAbs().maxCoeff() > 0.99;
  }
  return count;
}

void check_non_increasing(const std::vector<double>& history) {
  for (std::size_t i = 1; i < history.size(); ++i) {
    INFO("iteration " << i);
    CHECK(history[i] <= history[i - 1] * (1.0 + 1e-12));
  }
}

struct Structured {
  Eigen::MatrixXd hidden;
  Eigen::MatrixXd signals;
};

// Signals of k = 48 samples, each 3-sparse in a hidden 32-atom dictionary.
Structured structured_problem(double sigma, Eigen::Index n) {
  Xoshiro256 rng(41);
  Structured p;
  p.hidden = t::random_unit_dictionary(48, 32, rng);
  p.signals = t::sparse_signals(p.hidden, n, 3, sigma, rng);
  return p;
}

}  // namespace

TEST_CASE("K-SVD recovers a hidden dictionary down to the noise level", "[dictionary][ksvd]") {
  const double sigma = 0.02;
  const Structured p = structured_problem(sigma, 3000);
  KsvdOptions options;
  options.atoms = 32;
  options.sparsity = 3;
  options.iterations = 30;
  const KsvdResult result = sspc::engine::learn_dictionary(p.signals, options);

  check_valid_dictionary(result.dictionary, 48, 32);
  check_codes_fit(result, p.signals);
  REQUIRE(result.rms_history.size() == 30);
  CHECK(result.atom_history == std::vector<int>(30, 32));
  check_non_increasing(result.rms_history);
  CHECK(result.rms == result.rms_history.back());
  // A 3-term fit of k = 48 noisy samples leaves about sigma * sqrt(45/48).
  CHECK(result.rms <= 1.03 * sigma);
  CHECK(result.rms >= 0.9 * sigma);
  CHECK(recovered_atoms(p.hidden, result.dictionary) >= 30);
  for (const SparseCode& code : result.codes) CHECK(code.atoms.size() <= 3);
}

TEST_CASE("K-SVD is deterministic and driven by its seed", "[dictionary][ksvd]") {
  const Structured p = structured_problem(0.05, 600);
  KsvdOptions options;
  options.atoms = 20;
  options.sparsity = 3;
  options.iterations = 5;
  const KsvdResult a = sspc::engine::learn_dictionary(p.signals, options);
  const KsvdResult b = sspc::engine::learn_dictionary(p.signals, options);
  check_same_result(a, b);
  options.seed = 2;
  const KsvdResult c = sspc::engine::learn_dictionary(p.signals, options);
  CHECK(c.dictionary != a.dictionary);
}

TEST_CASE("K-SVD gives the same result however its pieces run", "[dictionary][ksvd]") {
  // 600 signals are several pieces; running them backwards, each on its own
  // thread, must change nothing.
  const Structured p = structured_problem(0.05, 600);
  KsvdOptions options;
  options.atoms = 20;
  options.sparsity = 3;
  options.iterations = 4;
  options.grow = true;
  options.max_atoms = 30;
  options.grow_target_rms = 0.01;
  std::size_t runs = 0;
  const KsvdResult serial = sspc::engine::learn_dictionary(p.signals, options);
  const KsvdResult parallel =
      sspc::engine::learn_dictionary(p.signals, options, nullptr, sspc::test::backwards_on_threads(runs));
  CHECK(runs > 0);
  check_same_result(parallel, serial);
}

TEST_CASE("error-driven OMP inside K-SVD stops at the target accuracy", "[dictionary][ksvd]") {
  // Warm-started from the hidden atoms, about three atoms per signal reach
  // 1.5 sigma; the sparsity budget of 8 is only a ceiling.
  const double sigma = 0.02;
  const Structured p = structured_problem(sigma, 1000);
  KsvdOptions options;
  options.atoms = 32;
  options.sparsity = 8;
  options.iterations = 5;
  options.target_rms = 1.5 * sigma;
  const KsvdResult result = sspc::engine::learn_dictionary(p.signals, options, &p.hidden);
  check_valid_dictionary(result.dictionary, 48, 32);
  check_codes_fit(result, p.signals);
  CHECK(result.rms <= options.target_rms);
  const auto mean_atoms = [](const KsvdResult& r) {
    double atoms = 0.0;
    for (const SparseCode& code : r.codes) atoms += static_cast<double>(code.atoms.size());
    return atoms / static_cast<double>(r.codes.size());
  };
  CHECK(mean_atoms(result) < 3.5);
  CHECK(recovered_atoms(p.hidden, result.dictionary) == 32);

  options.target_rms = 0.0;
  const KsvdResult dense = sspc::engine::learn_dictionary(p.signals, options, &p.hidden);
  CHECK(mean_atoms(dense) == Approx(8.0));
  CHECK(dense.rms < result.rms);
}

TEST_CASE("grow mode adds atoms until the target RMS is reached", "[dictionary][ksvd]") {
  const double sigma = 0.02;
  const Structured p = structured_problem(sigma, 3000);
  KsvdOptions options;
  options.atoms = 8;
  options.sparsity = 3;
  options.iterations = 10;
  options.grow = true;
  options.max_atoms = 128;
  options.grow_target_rms = 1.05 * sigma;
  const KsvdResult result = sspc::engine::learn_dictionary(p.signals, options);
  const auto d = result.dictionary.cols();
  check_valid_dictionary(result.dictionary, 48, d);
  check_codes_fit(result, p.signals);
  CHECK(result.rms <= options.grow_target_rms);
  CHECK(d > 32);
  CHECK(d < 128);
  check_non_increasing(result.rms_history);
  REQUIRE(result.atom_history.size() == result.rms_history.size());
  CHECK(result.atom_history.front() == 8);
  CHECK(result.atom_history.back() == d);
  // Each round is 10 iterations and grows by a quarter (rounded up); the
  // round before the last ended above the target.
  int expected = 8;
  for (std::size_t i = 0; i < result.atom_history.size(); ++i) {
    if (i > 0 && i % 10 == 0) {
      CHECK(result.rms_history[i - 1] > options.grow_target_rms);
      expected += (expected + 3) / 4;
    }
    CHECK(result.atom_history[i] == expected);
  }
  CHECK(recovered_atoms(p.hidden, result.dictionary) >= 30);
}

TEST_CASE("grow mode stops at max_atoms", "[dictionary][ksvd]") {
  const Structured p = structured_problem(0.02, 500);
  KsvdOptions options;
  options.atoms = 6;
  options.sparsity = 2;
  options.iterations = 2;
  options.grow = true;
  options.max_atoms = 10;
  options.grow_target_rms = 0.0;
  const KsvdResult result = sspc::engine::learn_dictionary(p.signals, options);
  check_valid_dictionary(result.dictionary, 48, 10);
  CHECK(result.atom_history == std::vector<int>{6, 6, 8, 8, 10, 10});
}

TEST_CASE("K-SVD survives degenerate training sets", "[dictionary][ksvd]") {
  KsvdOptions options;
  options.atoms = 16;
  options.sparsity = 2;
  options.iterations = 4;
  Xoshiro256 rng(42);
  SECTION("fewer signals than atoms") {
    const Eigen::MatrixXd signals = t::random_matrix(12, 3, rng);
    const KsvdResult result = sspc::engine::learn_dictionary(signals, options);
    check_valid_dictionary(result.dictionary, 12, 16);
    check_codes_fit(result, signals);
    CHECK(result.rms <= 1e-12);
  }
  SECTION("all-zero signals") {
    const Eigen::MatrixXd signals = Eigen::MatrixXd::Zero(12, 40);
    const KsvdResult result = sspc::engine::learn_dictionary(signals, options);
    check_valid_dictionary(result.dictionary, 12, 16);
    CHECK(result.rms == 0.0);
    for (const SparseCode& code : result.codes) CHECK(code.atoms.empty());
  }
  SECTION("duplicate signals") {
    const Eigen::MatrixXd two = t::random_matrix(12, 2, rng);
    Eigen::MatrixXd signals(12, 60);
    for (Eigen::Index i = 0; i < 60; ++i) signals.col(i) = two.col(i % 2) * (1.0 + static_cast<double>(i % 3));
    const KsvdResult result = sspc::engine::learn_dictionary(signals, options);
    check_valid_dictionary(result.dictionary, 12, 16);
    check_codes_fit(result, signals);
    CHECK(result.rms <= 1e-12);
  }
  SECTION("one-sample signals") {
    options.atoms = 3;
    const Eigen::MatrixXd signals = t::random_matrix(1, 10, rng);
    const KsvdResult result = sspc::engine::learn_dictionary(signals, options);
    check_valid_dictionary(result.dictionary, 1, 3);
    CHECK(result.rms <= 1e-12);
  }
  SECTION("no iterations") {
    options.iterations = 0;
    const Eigen::MatrixXd signals = t::random_matrix(12, 30, rng);
    const KsvdResult result = sspc::engine::learn_dictionary(signals, options);
    check_valid_dictionary(result.dictionary, 12, 16);
    check_codes_fit(result, signals);
    CHECK(result.rms_history.empty());
  }
}

TEST_CASE("initial atoms start the dictionary", "[dictionary][ksvd]") {
  Xoshiro256 rng(43);
  const Eigen::MatrixXd signals = t::random_matrix(9, 50, rng);
  Eigen::MatrixXd initial(9, 2);
  initial.col(0).setConstant(2.0);
  for (Eigen::Index i = 0; i < 9; ++i) initial(i, 1) = static_cast<double>(i) - 4.0;
  KsvdOptions options;
  options.atoms = 6;
  options.iterations = 0;
  const KsvdResult result = sspc::engine::learn_dictionary(signals, options, &initial);
  check_valid_dictionary(result.dictionary, 9, 6);
  CHECK((result.dictionary.col(0) - initial.col(0).normalized()).cwiseAbs().maxCoeff() < 1e-15);
  CHECK((result.dictionary.col(1) - initial.col(1).normalized()).cwiseAbs().maxCoeff() < 1e-15);
  // The other atoms are normalised training signals.
  for (Eigen::Index j = 2; j < 6; ++j) {
    double best = 0.0;
    for (Eigen::Index i = 0; i < 50; ++i) {
      best = std::max(best, std::abs(result.dictionary.col(j).dot(signals.col(i).normalized())));
    }
    CHECK(best == Approx(1.0).epsilon(1e-14));
  }

  Eigen::MatrixXd zero = initial;
  zero.col(1).setZero();
  CHECK(code_of([&] { sspc::engine::learn_dictionary(signals, options, &zero); }) ==
        ErrorCode::InvalidArgument);
  Eigen::MatrixXd parallel = initial;
  parallel.col(1) = -3.0 * initial.col(0);
  CHECK(code_of([&] { sspc::engine::learn_dictionary(signals, options, &parallel); }) ==
        ErrorCode::InvalidArgument);
  const Eigen::MatrixXd wrong_rows = Eigen::MatrixXd::Ones(8, 1);
  CHECK(code_of([&] { sspc::engine::learn_dictionary(signals, options, &wrong_rows); }) ==
        ErrorCode::InvalidArgument);
  const Eigen::MatrixXd too_many = t::random_matrix(9, 7, rng);
  CHECK(code_of([&] { sspc::engine::learn_dictionary(signals, options, &too_many); }) ==
        ErrorCode::InvalidArgument);
}

TEST_CASE("K-SVD rejects bad options and inputs with exact codes", "[dictionary][ksvd]") {
  Xoshiro256 rng(44);
  const Eigen::MatrixXd signals = t::random_matrix(6, 20, rng);
  const auto rejects = [&](const KsvdOptions& options) {
    return code_of([&] { sspc::engine::learn_dictionary(signals, options); });
  };
  KsvdOptions o;
  o.atoms = 0;
  CHECK(rejects(o) == ErrorCode::InvalidArgument);
  o = KsvdOptions{};
  o.atoms = 5000;
  CHECK(rejects(o) == ErrorCode::LimitExceeded);
  o = KsvdOptions{};
  o.sparsity = 0;
  CHECK(rejects(o) == ErrorCode::InvalidArgument);
  o = KsvdOptions{};
  o.iterations = -1;
  CHECK(rejects(o) == ErrorCode::InvalidArgument);
  o = KsvdOptions{};
  o.target_rms = std::numeric_limits<double>::quiet_NaN();
  CHECK(rejects(o) == ErrorCode::InvalidArgument);
  o = KsvdOptions{};
  o.grow = true;
  o.max_atoms = 32;
  CHECK(rejects(o) == ErrorCode::InvalidArgument);
  o.max_atoms = 5000;
  CHECK(rejects(o) == ErrorCode::LimitExceeded);
  o.max_atoms = 128;
  o.grow_target_rms = -1.0;
  CHECK(rejects(o) == ErrorCode::InvalidArgument);
  o.grow_target_rms = 0.0;
  o.iterations = 0;
  CHECK(rejects(o) == ErrorCode::InvalidArgument);

  CHECK(code_of([] { sspc::engine::learn_dictionary(Eigen::MatrixXd(6, 0), KsvdOptions{}); }) ==
        ErrorCode::InvalidArgument);
  Eigen::MatrixXd bad = signals;
  bad(3, 7) = std::numeric_limits<double>::infinity();
  CHECK(code_of([&] { sspc::engine::learn_dictionary(bad, KsvdOptions{}); }) ==
        ErrorCode::InvalidArgument);
}
