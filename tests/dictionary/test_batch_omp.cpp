#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "engine/dictionary/batch_omp.hpp"
#include "error/error.hpp"
#include "tests/dictionary/dictionary_test_support.hpp"
#include "tests/error_test_support.hpp"

namespace {

using sspc::ErrorCode;
using sspc::engine::BatchOmp;
using sspc::engine::OmpOptions;
using sspc::engine::SparseCode;
using sspc::engine::Xoshiro256;
namespace t = sspc::engine::testing;

using sspc::test::code_of;

// Textbook OMP with explicit residual vectors and a QR refit at each step.
std::vector<int> naive_omp_support(const Eigen::MatrixXd& dictionary, const Eigen::VectorXd& y,
                                   int max_atoms) {
  std::vector<int> support;
  Eigen::VectorXd r = y;
  for (int s = 0; s < max_atoms; ++s) {
    Eigen::VectorXd corr = (dictionary.transpose() * r).cwiseAbs();
    for (int j : support) corr(j) = -1.0;
    Eigen::Index best = 0;
    corr.maxCoeff(&best);
    support.push_back(static_cast<int>(best));
    const Eigen::VectorXd x = t::least_squares(dictionary, support, y);
    r = y;
    for (std::size_t u = 0; u < support.size(); ++u) {
      r -= x(static_cast<Eigen::Index>(u)) * dictionary.col(support[u]);
    }
  }
  return support;
}

std::vector<int> sorted(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

TEST_CASE("OMP coefficients are the least-squares solution on the chosen support",
          "[dictionary][omp]") {
  Xoshiro256 rng(11);
  int checked = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const int k = 4 + static_cast<int>(rng.below(5));  // 4..8
    const int d = 3 + static_cast<int>(rng.below(4));  // 3..6
    const int max_atoms = 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(std::min(k, d))));
    const Eigen::MatrixXd dictionary = t::random_unit_dictionary(k, d, rng);
    const Eigen::VectorXd y = t::random_matrix(k, 1, rng).col(0);

    // Exhaustive table: least squares and residual of every support.
    double best_of_size[7];
    std::fill(std::begin(best_of_size), std::end(best_of_size),
              std::numeric_limits<double>::infinity());
    std::map<std::vector<int>, Eigen::VectorXd> solutions;
    t::for_each_support(d, max_atoms, [&](const std::vector<int>& support) {
      const Eigen::VectorXd x = t::least_squares(dictionary, support, y);
      solutions[support] = x;
      const double r = t::dense_residual_sq(dictionary, support, x, y);
      best_of_size[support.size()] = std::min(best_of_size[support.size()], r);
    });

    const BatchOmp omp(dictionary);
    SparseCode code;
    const double residual = omp.encode(y, OmpOptions{max_atoms, 0.0}, code);
    REQUIRE(static_cast<int>(code.atoms.size()) == max_atoms);
    CHECK(t::support_of(code) == naive_omp_support(dictionary, y, max_atoms));

    // Values: map OMP's (selection-ordered) coefficients onto the sorted support.
    const std::vector<int> support = sorted(t::support_of(code));
    const Eigen::VectorXd& expected = solutions.at(support);
    for (std::size_t u = 0; u < code.atoms.size(); ++u) {
      const auto at = std::find(support.begin(), support.end(), code.atoms[u]) - support.begin();
      CHECK(std::abs(code.values[u] - expected(at)) <= 1e-9);
    }
    const double exact = sspc::engine::residual_norm_sq(dictionary, code, y);
    CHECK(std::abs(residual - exact) <= 1e-10 * y.squaredNorm());
    // Greedy can be beaten by exhaustive search, never the reverse; with one
    // atom the greedy choice is the optimum.
    CHECK(residual >= best_of_size[max_atoms] - 1e-10 * y.squaredNorm());
    if (max_atoms == 1) CHECK(residual == Approx(best_of_size[1]).margin(1e-12));
    ++checked;
  }
  CHECK(checked == 120);
}

TEST_CASE("exact-sparse signals in an incoherent dictionary recover the true support",
          "[dictionary][omp]") {
  Xoshiro256 rng(12);
  const int k = 64, d = 96, sparsity = 3;
  const Eigen::MatrixXd dictionary = t::random_unit_dictionary(k, d, rng);
  const BatchOmp omp(dictionary);
  SparseCode code;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<int> truth;
    while (static_cast<int>(truth.size()) < sparsity) {
      const int j = static_cast<int>(rng.below(d));
      if (std::find(truth.begin(), truth.end(), j) == truth.end()) truth.push_back(j);
    }
    Eigen::VectorXd y = Eigen::VectorXd::Zero(k);
    for (int j : truth) y += (rng.uniform() < 0.5 ? -1.0 : 1.0) * (0.5 + rng.uniform()) * dictionary.col(j);
    // A budget above the true sparsity: OMP must stop on its own once the
    // residual is rounding noise.
    const double residual = omp.encode(y, OmpOptions{sparsity + 3, 0.0}, code);
    CHECK(sorted(t::support_of(code)) == sorted(truth));
    CHECK(residual <= 1e-12 * y.squaredNorm());
  }
}

TEST_CASE("exact-sparse recovery returns the generating atoms and coefficients",
          "[dictionary][omp]") {
  Xoshiro256 rng(13);
  const Eigen::MatrixXd dictionary = t::random_unit_dictionary(48, 64, rng);
  const BatchOmp omp(dictionary);
  const std::vector<int> truth{5, 17, 40, 63};
  const std::vector<double> values{1.5, -0.75, 1.0, -1.25};
  Eigen::VectorXd y = Eigen::VectorXd::Zero(48);
  for (std::size_t u = 0; u < truth.size(); ++u) y += values[u] * dictionary.col(truth[u]);
  SparseCode code;
  omp.encode(y, OmpOptions{10, 0.0}, code);
  REQUIRE(sorted(t::support_of(code)) == truth);
  for (std::size_t u = 0; u < code.atoms.size(); ++u) {
    const auto at = std::find(truth.begin(), truth.end(), code.atoms[u]) - truth.begin();
    CHECK(code.values[u] == Approx(values[static_cast<std::size_t>(at)]).margin(1e-12));
  }
}

TEST_CASE("the error-driven stop meets the threshold with the fewest atoms",
          "[dictionary][omp]") {
  // Orthonormal atoms: the optimal m-term approximation keeps the m largest
  // coefficients, so the fewest atoms for a target is known exactly.
  Xoshiro256 rng(14);
  const Eigen::MatrixXd q =
      t::random_matrix(8, 6, rng).householderQr().householderQ() * Eigen::MatrixXd::Identity(8, 6);
  const std::vector<double> c{0.25, -3.0, 1.0, 2.0, -0.5, 1.5};
  Eigen::VectorXd y = Eigen::VectorXd::Zero(8);
  for (int j = 0; j < 6; ++j) y += c[static_cast<std::size_t>(j)] * q.col(j);
  const double tail_after_3 = 1.0 * 1.0 + 0.5 * 0.5 + 0.25 * 0.25;  // drop 1, -0.5, 0.25
  const double target = tail_after_3 + 0.1;

  const BatchOmp omp(q);
  SparseCode code;
  const double residual = omp.encode(y, OmpOptions{6, target}, code);
  CHECK(residual <= target);
  CHECK(residual == Approx(tail_after_3).epsilon(1e-12));
  CHECK(sorted(t::support_of(code)) == std::vector<int>{1, 3, 5});
  // Exhaustively, no support of two atoms meets the target.
  double best_two = std::numeric_limits<double>::infinity();
  t::for_each_support(6, 2, [&](const std::vector<int>& support) {
    const Eigen::VectorXd x = t::least_squares(q, support, y);
    best_two = std::min(best_two, t::dense_residual_sq(q, support, x, y));
  });
  CHECK(best_two > target);
  // A target the signal already meets selects nothing.
  CHECK(omp.encode(y, OmpOptions{6, y.squaredNorm()}, code) == Approx(y.squaredNorm()));
  CHECK(code.atoms.empty());
}

TEST_CASE("the reported residual equals ||y - Dx||^2 at codec sizes", "[dictionary][omp]") {
  Xoshiro256 rng(15);
  const Eigen::MatrixXd dictionary = t::random_unit_dictionary(256, 64, rng);
  const Eigen::MatrixXd signals = t::sparse_signals(dictionary, 40, 6, 0.05, rng);
  const BatchOmp omp(dictionary);
  SparseCode code;
  for (Eigen::Index i = 0; i < signals.cols(); ++i) {
    const double target = (i % 2 == 0) ? 0.0 : 256 * 0.06 * 0.06;
    const double residual = omp.encode(signals.col(i), OmpOptions{8, target}, code);
    const double exact = sspc::engine::residual_norm_sq(dictionary, code, signals.col(i));
    CHECK(std::abs(residual - exact) <= 1e-12 * signals.col(i).squaredNorm());
    if (target > 0.0 && code.atoms.size() < 8) CHECK(residual <= target);
  }
}

TEST_CASE("encode_columns equals column-by-column encode bit for bit", "[dictionary][omp]") {
  Xoshiro256 rng(16);
  const Eigen::MatrixXd dictionary = t::random_unit_dictionary(30, 20, rng);
  const Eigen::MatrixXd signals = t::sparse_signals(dictionary, 11, 4, 0.01, rng);
  const BatchOmp omp(dictionary);
  const OmpOptions options{5, 30 * 0.005 * 0.005};
  std::vector<SparseCode> codes;
  std::vector<double> residuals;
  sspc::engine::OmpWorkspace workspace;
  omp.encode_columns(signals, options, codes, residuals, workspace);
  REQUIRE(codes.size() == 11);
  for (Eigen::Index i = 0; i < 11; ++i) {
    SparseCode single;
    const double r = omp.encode(signals.col(i), options, single);
    CHECK(single.atoms == codes[static_cast<std::size_t>(i)].atoms);
    CHECK(single.values == codes[static_cast<std::size_t>(i)].values);
    CHECK(r == residuals[static_cast<std::size_t>(i)]);
  }
}

TEST_CASE("encode_with_support solves least squares on a given support", "[dictionary][omp]") {
  Xoshiro256 rng(17);
  const Eigen::MatrixXd dictionary = t::random_unit_dictionary(12, 9, rng);
  const Eigen::VectorXd y = t::random_matrix(12, 1, rng).col(0);
  const BatchOmp omp(dictionary);

  SparseCode from_omp;
  const double omp_residual = omp.encode(y, OmpOptions{4, 0.0}, from_omp);
  SparseCode refit;
  const double refit_residual = omp.encode_with_support(y, from_omp.atoms, refit);
  CHECK(refit.atoms == from_omp.atoms);
  CHECK(refit.values == from_omp.values);
  CHECK(refit_residual == omp_residual);

  const std::vector<std::uint16_t> atoms{8, 2, 5};
  const double residual = omp.encode_with_support(y, atoms, refit);
  const Eigen::VectorXd x = t::least_squares(dictionary, {8, 2, 5}, y);
  REQUIRE(refit.atoms == atoms);
  for (Eigen::Index u = 0; u < 3; ++u) {
    CHECK(std::abs(refit.values[static_cast<std::size_t>(u)] - x(u)) <= 1e-9);
  }
  CHECK(residual == Approx(t::dense_residual_sq(dictionary, {8, 2, 5}, x, y)).epsilon(1e-9));

  // In place: the support may be the output code's own atom list.
  SparseCode perturbed = from_omp;
  for (double& v : perturbed.values) v *= 1.5;
  CHECK(omp.encode_with_support(y, perturbed.atoms, perturbed) == omp_residual);
  CHECK(perturbed.atoms == from_omp.atoms);
  CHECK(perturbed.values == from_omp.values);

  const std::vector<std::uint16_t> none;
  CHECK(omp.encode_with_support(y, none, refit) == Approx(y.squaredNorm()));
  CHECK(refit.atoms.empty());
}

TEST_CASE("encode_with_support rejects unusable supports", "[dictionary][omp]") {
  Xoshiro256 rng(18);
  Eigen::MatrixXd dictionary = t::random_unit_dictionary(6, 8, rng);
  dictionary.col(7) = -dictionary.col(3);  // parallel pair
  const Eigen::VectorXd y = t::random_matrix(6, 1, rng).col(0);
  const BatchOmp omp(dictionary);
  SparseCode out;
  const auto rejects = [&](std::vector<std::uint16_t> atoms) {
    return code_of([&] { omp.encode_with_support(y, atoms, out); });
  };
  CHECK(rejects({1, 1}) == ErrorCode::InvalidArgument);
  CHECK(rejects({0, 8}) == ErrorCode::InvalidArgument);
  CHECK(rejects({3, 7}) == ErrorCode::InvalidArgument);
  CHECK(rejects({0, 1, 2, 3, 4, 5, 6}) == ErrorCode::InvalidArgument);  // more than k
  // The workspace is clean after a rejection: a valid support still works.
  CHECK_NOTHROW(omp.encode_with_support(y, std::vector<std::uint16_t>{1, 3}, out));
}

TEST_CASE("OMP never selects an atom twice nor a dependent one", "[dictionary][omp]") {
  Xoshiro256 rng(19);
  SECTION("duplicated atom") {
    Eigen::MatrixXd dictionary = t::random_unit_dictionary(10, 5, rng);
    dictionary.col(4) = dictionary.col(1);
    const BatchOmp omp(dictionary);
    SparseCode code;
    const double r = omp.encode(dictionary.col(1) * 2.0, OmpOptions{5, 0.0}, code);
    REQUIRE(code.atoms.size() == 1);
    CHECK(code.values[0] == Approx(2.0).epsilon(1e-12));
    CHECK(r <= 1e-24);
  }
  SECTION("more atoms requested than the rank of D") {
    const Eigen::MatrixXd dictionary = t::random_unit_dictionary(3, 6, rng);
    const Eigen::VectorXd y = t::random_matrix(3, 1, rng).col(0);
    const BatchOmp omp(dictionary);
    SparseCode code;
    const double r = omp.encode(y, OmpOptions{6, 0.0}, code);
    CHECK(code.atoms.size() <= 3);
    std::vector<int> support = sorted(t::support_of(code));
    CHECK(std::adjacent_find(support.begin(), support.end()) == support.end());
    CHECK(r <= 1e-20 * y.squaredNorm());
  }
  SECTION("zero signal and zero budget") {
    const Eigen::MatrixXd dictionary = t::random_unit_dictionary(4, 4, rng);
    const BatchOmp omp(dictionary);
    SparseCode code{{1}, {3.0}};
    CHECK(omp.encode(Eigen::VectorXd::Zero(4), OmpOptions{4, 0.0}, code) == 0.0);
    CHECK(code.atoms.empty());
    CHECK(code.values.empty());
    const Eigen::VectorXd y = Eigen::VectorXd::Ones(4);
    CHECK(omp.encode(y, OmpOptions{0, 0.0}, code) == 4.0);
    CHECK(code.atoms.empty());
  }
}

TEST_CASE("atoms of any nonzero norm are selected by normalised correlation",
          "[dictionary][omp]") {
  Xoshiro256 rng(20);
  const Eigen::MatrixXd unit = t::random_unit_dictionary(16, 10, rng);
  Eigen::MatrixXd scaled = unit;
  for (Eigen::Index j = 0; j < 10; ++j) scaled.col(j) *= 0.25 + 0.5 * static_cast<double>(j);
  scaled.col(9).setZero();  // never selectable
  Eigen::MatrixXd unit_without_9 = unit;
  unit_without_9.col(9).setZero();
  const Eigen::VectorXd y = t::random_matrix(16, 1, rng).col(0);
  SparseCode a, b;
  const double ra = BatchOmp(unit_without_9).encode(y, OmpOptions{5, 0.0}, a);
  const double rb = BatchOmp(scaled).encode(y, OmpOptions{5, 0.0}, b);
  REQUIRE(a.atoms == b.atoms);
  CHECK(std::find(b.atoms.begin(), b.atoms.end(), 9) == b.atoms.end());
  for (std::size_t u = 0; u < a.atoms.size(); ++u) {
    const double scale = 0.25 + 0.5 * static_cast<double>(a.atoms[u]);
    CHECK(b.values[u] * scale == Approx(a.values[u]).epsilon(1e-10));
  }
  CHECK(rb == Approx(ra).epsilon(1e-10));
}

TEST_CASE("bad dictionaries, signals and options are rejected with exact codes",
          "[dictionary][omp]") {
  Xoshiro256 rng(21);
  const Eigen::MatrixXd dictionary = t::random_unit_dictionary(5, 4, rng);
  const BatchOmp omp(dictionary);
  SparseCode code;
  CHECK(code_of([] { BatchOmp(Eigen::MatrixXd(0, 3)); }) == ErrorCode::InvalidArgument);
  CHECK(code_of([] { BatchOmp(Eigen::MatrixXd(3, 0)); }) == ErrorCode::InvalidArgument);
  CHECK(code_of([&] {
          Eigen::MatrixXd bad = dictionary;
          bad(2, 1) = std::numeric_limits<double>::quiet_NaN();
          BatchOmp{bad};
        }) == ErrorCode::InvalidArgument);
  CHECK(code_of([] { BatchOmp(Eigen::MatrixXd::Ones(1, BatchOmp::kMaxAtoms + 1)); }) ==
        ErrorCode::LimitExceeded);
  CHECK(code_of([&] { omp.encode(Eigen::VectorXd::Ones(4), OmpOptions{2, 0.0}, code); }) ==
        ErrorCode::InvalidArgument);
  CHECK(code_of([&] { omp.encode(Eigen::VectorXd::Ones(5), OmpOptions{-1, 0.0}, code); }) ==
        ErrorCode::InvalidArgument);
  CHECK(code_of([&] { omp.encode(Eigen::VectorXd::Ones(5), OmpOptions{2, -1.0}, code); }) ==
        ErrorCode::InvalidArgument);
  CHECK(code_of([&] {
          omp.encode(Eigen::VectorXd::Ones(5),
                     OmpOptions{2, std::numeric_limits<double>::quiet_NaN()}, code);
        }) == ErrorCode::InvalidArgument);
  CHECK(code_of([&] {
          Eigen::VectorXd y = Eigen::VectorXd::Ones(5);
          y(3) = std::numeric_limits<double>::infinity();
          omp.encode(y, OmpOptions{2, 0.0}, code);
        }) == ErrorCode::InvalidArgument);
  CHECK(code_of([&] {
          std::vector<SparseCode> codes;
          std::vector<double> residuals;
          sspc::engine::OmpWorkspace workspace;
          omp.encode_columns(Eigen::MatrixXd::Ones(6, 3), OmpOptions{2, 0.0}, codes, residuals,
                             workspace);
        }) == ErrorCode::InvalidArgument);
}
