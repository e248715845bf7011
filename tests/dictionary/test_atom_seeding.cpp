#include <catch2/catch.hpp>

#include <cmath>

#include "engine/dictionary/atom_seeding.hpp"
#include "engine/dictionary/prng.hpp"
#include "tests/dictionary/dictionary_test_support.hpp"

namespace {

using sspc::engine::SparseCode;
using sspc::engine::Xoshiro256;
namespace t = sspc::engine::testing;

bool same_direction(const Eigen::VectorXd& atom, const Eigen::VectorXd& v) {
  return (atom - v.normalized()).cwiseAbs().maxCoeff() < 1e-14;
}

}  // namespace

TEST_CASE("xoshiro256** reproduces the reference stream", "[dictionary][prng]") {
  // Reference values: splitmix64 seeding from 0, then xoshiro256** as
  // published by Blackman and Vigna (computed independently).
  Xoshiro256 rng(0);
  CHECK(rng.next() == 0x99ec5f36cb75f2b4ULL);
  CHECK(rng.next() == 0xbf6e1f784956452aULL);
  CHECK(rng.next() == 0x1a5f849d4933e6e0ULL);
}

TEST_CASE("bounded and real draws stay in range and cover it", "[dictionary][prng]") {
  Xoshiro256 rng(5);
  std::vector<int> hits(7, 0);
  for (int i = 0; i < 7000; ++i) {
    const std::uint64_t v = rng.below(7);
    REQUIRE(v < 7);
    ++hits[v];
  }
  for (int h : hits) CHECK(h > 800);  // expected 1000 each
  double lo = 1.0, hi = -1.0;
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.symmetric();
    REQUIRE(u >= -1.0);
    REQUIRE(u < 1.0);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  CHECK(lo < -0.99);
  CHECK(hi > 0.99);
}

TEST_CASE("seeding skips zero and duplicate signals", "[dictionary][ksvd]") {
  Xoshiro256 data(61);
  const Eigen::MatrixXd base = t::random_matrix(5, 3, data);
  Eigen::MatrixXd signals(5, 7);
  signals.col(0) = base.col(0);
  signals.col(1).setZero();
  signals.col(2) = 2.0 * base.col(0);
  signals.col(3) = base.col(1);
  signals.col(4) = -0.5 * base.col(1);
  signals.col(5) = base.col(2);
  signals.col(6).setZero();
  Xoshiro256 rng(1);
  const Eigen::MatrixXd dictionary = sspc::engine::seed_dictionary(signals, nullptr, 3, rng);
  // Exactly one atom per distinct direction, each up to sign.
  for (Eigen::Index b = 0; b < 3; ++b) {
    int matches = 0;
    for (Eigen::Index j = 0; j < 3; ++j) {
      matches += same_direction(dictionary.col(j), base.col(b)) ||
                 same_direction(dictionary.col(j), -base.col(b));
    }
    CHECK(matches == 1);
  }
  // A fourth atom has no signal left and becomes a random unit direction.
  Xoshiro256 again(1);
  const Eigen::MatrixXd four = sspc::engine::seed_dictionary(signals, nullptr, 4, again);
  CHECK(four.col(3).norm() == Approx(1.0).epsilon(1e-14));
  for (Eigen::Index b = 0; b < 3; ++b) {
    CHECK(std::abs(four.col(3).dot(base.col(b).normalized())) < sspc::engine::kParallelCosine);
  }
}

TEST_CASE("unused atoms are replaced by the worst-represented signals", "[dictionary][ksvd]") {
  Xoshiro256 data(62);
  Eigen::MatrixXd dictionary = t::random_unit_dictionary(6, 4, data);
  Eigen::MatrixXd signals = t::random_matrix(6, 5, data);
  signals.col(2) = 3.0 * dictionary.col(0);  // worst, but already an atom
  const Eigen::MatrixXd before = dictionary;
  const std::vector<double> residual_sq{0.1, 0.4, 0.9, 0.2, 0.7};
  const std::vector<std::uint32_t> usage{5, 0, 3, 0};
  Xoshiro256 rng(3);
  CHECK(sspc::engine::replace_unused_atoms(signals, residual_sq, usage, dictionary, rng) == 2);
  CHECK(dictionary.col(0) == before.col(0));
  CHECK(dictionary.col(2) == before.col(2));
  CHECK(same_direction(dictionary.col(1), signals.col(4)));
  CHECK(same_direction(dictionary.col(3), signals.col(1)));
}

TEST_CASE("growth appends normalised residuals of the worst signals", "[dictionary][ksvd]") {
  Xoshiro256 data(63);
  Eigen::MatrixXd dictionary = t::random_unit_dictionary(7, 3, data);
  const Eigen::MatrixXd signals = t::random_matrix(7, 4, data);
  const std::vector<SparseCode> codes{{{0}, {0.3}}, {{1, 2}, {0.5, -0.2}}, {}, {{2}, {1.0}}};
  const std::vector<double> residual_sq{0.5, 2.0, 0.1, 1.0};
  const Eigen::MatrixXd before = dictionary;
  Xoshiro256 rng(4);
  sspc::engine::add_atoms_from_residuals(signals, codes, residual_sq, 2, dictionary, rng);
  REQUIRE(dictionary.cols() == 5);
  CHECK(dictionary.leftCols(3) == before);
  CHECK(same_direction(dictionary.col(3),
                       signals.col(1) - 0.5 * before.col(1) + 0.2 * before.col(2)));
  CHECK(same_direction(dictionary.col(4), signals.col(3) - before.col(2)));
}

TEST_CASE("worst_first orders by residual, then by index", "[dictionary][ksvd]") {
  const std::vector<std::uint32_t> order = sspc::engine::worst_first({1.0, 3.0, 1.0, 0.0, 3.0});
  CHECK(order == std::vector<std::uint32_t>{1, 4, 0, 2, 3});
}
