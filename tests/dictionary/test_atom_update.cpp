#include <catch2/catch.hpp>

#include <cmath>

#include "engine/dictionary/atom_update.hpp"
#include "error/error.hpp"
#include "tests/backwards_runner.hpp"
#include "tests/dictionary/dictionary_test_support.hpp"
#include "tests/error_test_support.hpp"

namespace {

using sspc::ErrorCode;
using sspc::engine::SparseCode;
using sspc::engine::Xoshiro256;
namespace t = sspc::engine::testing;

using sspc::test::code_of;

// Random codes with 1..max_support distinct atoms and values in [-1, 1).
std::vector<SparseCode> random_codes(Eigen::Index n, int d, int max_support, Xoshiro256& rng) {
  std::vector<SparseCode> codes(static_cast<std::size_t>(n));
  for (SparseCode& code : codes) {
    const int size = 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(max_support)));
    while (static_cast<int>(code.atoms.size()) < size) {
      const auto atom = static_cast<std::uint16_t>(rng.below(static_cast<std::uint64_t>(d)));
      if (std::find(code.atoms.begin(), code.atoms.end(), atom) != code.atoms.end()) continue;
      code.atoms.push_back(atom);
      code.values.push_back(rng.symmetric());
    }
  }
  return codes;
}

Eigen::MatrixXd dense_codes(const std::vector<SparseCode>& codes, Eigen::Index d) {
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(d, static_cast<Eigen::Index>(codes.size()));
  for (std::size_t i = 0; i < codes.size(); ++i) {
    for (std::size_t u = 0; u < codes[i].atoms.size(); ++u) {
      x(codes[i].atoms[u], static_cast<Eigen::Index>(i)) = codes[i].values[u];
    }
  }
  return x;
}

double total_error(const Eigen::MatrixXd& y, const Eigen::MatrixXd& dictionary,
                   const std::vector<SparseCode>& codes) {
  return (y - dictionary * dense_codes(codes, dictionary.cols())).squaredNorm();
}

}  // namespace

TEST_CASE("the atom update matches the explicit residual-matrix formulation",
          "[dictionary][ksvd]") {
  Xoshiro256 rng(31);
  const Eigen::Index k = 6, n = 25, d = 5;
  const Eigen::MatrixXd y = t::random_matrix(k, n, rng);
  Eigen::MatrixXd dictionary = t::random_unit_dictionary(k, d, rng);
  std::vector<SparseCode> codes = random_codes(n, static_cast<int>(d), 3, rng);

  // Oracle: form E_j = Y_I - D X_I + d_j X_{j,I} explicitly, atom by atom.
  Eigen::MatrixXd oracle_d = dictionary;
  Eigen::MatrixXd oracle_x = dense_codes(codes, d);
  for (Eigen::Index j = 0; j < d; ++j) {
    std::vector<Eigen::Index> users;
    for (Eigen::Index i = 0; i < n; ++i) {
      for (std::uint16_t a : codes[static_cast<std::size_t>(i)].atoms) {
        if (a == j) users.push_back(i);
      }
    }
    if (users.empty()) continue;
    const auto m = static_cast<Eigen::Index>(users.size());
    Eigen::MatrixXd e(k, m);
    Eigen::VectorXd g(m);
    for (Eigen::Index u = 0; u < m; ++u) {
      e.col(u) = y.col(users[static_cast<std::size_t>(u)]) -
                 oracle_d * oracle_x.col(users[static_cast<std::size_t>(u)]) +
                 oracle_d.col(j) * oracle_x(j, users[static_cast<std::size_t>(u)]);
      g(u) = oracle_x(j, users[static_cast<std::size_t>(u)]);
    }
    const Eigen::VectorXd atom = (e * g).normalized();
    const Eigen::VectorXd coefficients = e.transpose() * atom;
    oracle_d.col(j) = atom;
    for (Eigen::Index u = 0; u < m; ++u) oracle_x(j, users[static_cast<std::size_t>(u)]) = coefficients(u);
  }

  sspc::engine::update_atoms(y, dictionary, codes);
  CHECK((dictionary - oracle_d).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((dense_codes(codes, d) - oracle_x).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("the atom update gives the same atoms and codes however its pieces run", "[dictionary][ksvd]") {
  // 3000 signals over 4 atoms: each atom has over a thousand users, which
  // it gathers and refits in several pieces.
  Xoshiro256 rng(35);
  const Eigen::Index k = 16, n = 3000, d = 4;
  const Eigen::MatrixXd y = t::random_matrix(k, n, rng);
  const Eigen::MatrixXd start = t::random_unit_dictionary(k, d, rng);
  const std::vector<SparseCode> codes = random_codes(n, static_cast<int>(d), 2, rng);

  Eigen::MatrixXd serial_d = start, parallel_d = start;
  std::vector<SparseCode> serial_x = codes, parallel_x = codes;
  std::size_t runs = 0;
  sspc::engine::update_atoms(y, serial_d, serial_x);
  sspc::engine::update_atoms(y, parallel_d, parallel_x, sspc::test::backwards_on_threads(runs));
  CHECK(runs >= static_cast<std::size_t>(d));
  CHECK(parallel_d == serial_d);
  CHECK(dense_codes(parallel_x, d) == dense_codes(serial_x, d));
  CHECK(total_error(y, serial_d, serial_x) < total_error(y, start, codes));
}

TEST_CASE("the atom update never increases the error for fixed supports",
          "[dictionary][ksvd]") {
  Xoshiro256 rng(32);
  const Eigen::Index k = 32, n = 500, d = 24;
  const Eigen::MatrixXd hidden = t::random_unit_dictionary(k, d, rng);
  const Eigen::MatrixXd y = t::sparse_signals(hidden, n, 3, 0.05, rng);
  Eigen::MatrixXd dictionary = t::random_unit_dictionary(k, d, rng);
  std::vector<SparseCode> codes = random_codes(n, static_cast<int>(d), 4, rng);
  const std::vector<SparseCode> before = codes;
  double error = total_error(y, dictionary, codes);
  const double initial = error;
  for (int sweep = 0; sweep < 6; ++sweep) {
    sspc::engine::update_atoms(y, dictionary, codes);
    const double next = total_error(y, dictionary, codes);
    CHECK(next <= error * (1.0 + 1e-12));
    error = next;
  }
  CHECK(error < 0.9 * initial);  // the sweeps do real work
  for (std::size_t i = 0; i < codes.size(); ++i) CHECK(codes[i].atoms == before[i].atoms);
  for (Eigen::Index j = 0; j < d; ++j) CHECK(dictionary.col(j).norm() == Approx(1.0).epsilon(1e-14));
}

TEST_CASE("an atom without users is left untouched", "[dictionary][ksvd]") {
  Xoshiro256 rng(33);
  const Eigen::MatrixXd y = t::random_matrix(8, 10, rng);
  Eigen::MatrixXd dictionary = t::random_unit_dictionary(8, 4, rng);
  dictionary.col(2) *= 3.0;  // not unit: proves it is not even renormalised
  const Eigen::VectorXd unused = dictionary.col(2);
  std::vector<SparseCode> codes(10, SparseCode{{0, 3}, {0.5, -0.5}});
  sspc::engine::update_atoms(y, dictionary, codes);
  CHECK(dictionary.col(2) == unused);
  const std::vector<std::uint32_t> usage = sspc::engine::atom_usage(codes, 4);
  CHECK(usage == std::vector<std::uint32_t>{10, 0, 0, 10});
}

TEST_CASE("residual_norms_sq agrees with the dense residual", "[dictionary][ksvd]") {
  Xoshiro256 rng(34);
  const Eigen::MatrixXd y = t::random_matrix(9, 13, rng);
  const Eigen::MatrixXd dictionary = t::random_unit_dictionary(9, 7, rng);
  const std::vector<SparseCode> codes = random_codes(13, 7, 3, rng);
  const std::vector<double> r = sspc::engine::residual_norms_sq(y, dictionary, codes);
  const Eigen::MatrixXd dense = y - dictionary * dense_codes(codes, 7);
  REQUIRE(r.size() == 13);
  for (Eigen::Index i = 0; i < 13; ++i) {
    CHECK(r[static_cast<std::size_t>(i)] == Approx(dense.col(i).squaredNorm()).epsilon(1e-13));
  }
}

TEST_CASE("the atom update rejects inconsistent codes", "[dictionary][ksvd]") {
  Xoshiro256 rng(35);
  const Eigen::MatrixXd y = t::random_matrix(4, 2, rng);
  Eigen::MatrixXd dictionary = t::random_unit_dictionary(4, 3, rng);
  std::vector<SparseCode> twice{{{1, 1}, {1.0, 2.0}}, {{0}, {1.0}}};
  std::vector<SparseCode> out_of_range{{{3}, {1.0}}, {{0}, {1.0}}};
  std::vector<SparseCode> too_few{{{0}, {1.0}}};
  CHECK(code_of([&] { sspc::engine::update_atoms(y, dictionary, twice); }) ==
        ErrorCode::InvalidArgument);
  CHECK(code_of([&] { sspc::engine::update_atoms(y, dictionary, out_of_range); }) ==
        ErrorCode::InvalidArgument);
  CHECK(code_of([&] { sspc::engine::update_atoms(y, dictionary, too_few); }) ==
        ErrorCode::InvalidArgument);
  CHECK(code_of([&] {
          std::vector<SparseCode> codes{{{0}, {1.0}}, {{0}, {1.0}}};
          sspc::engine::update_atoms(Eigen::MatrixXd::Ones(5, 2), dictionary, codes);
        }) == ErrorCode::InvalidArgument);
}
