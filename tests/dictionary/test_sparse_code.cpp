#include <catch2/catch.hpp>

#include "engine/dictionary/sparse_code.hpp"
#include "error/error.hpp"
#include "tests/dictionary/dictionary_test_support.hpp"
#include "tests/error_test_support.hpp"

namespace {

using sspc::ErrorCode;
using sspc::engine::SparseCode;
using sspc::engine::Xoshiro256;
namespace t = sspc::engine::testing;

using sspc::test::code_of;

}  // namespace

TEST_CASE("reconstruct equals the dense product D x", "[dictionary][sparse_code]") {
  Xoshiro256 rng(7);
  const Eigen::MatrixXd dictionary = t::random_unit_dictionary(10, 6, rng);
  const SparseCode code{{4, 0, 2}, {0.5, -1.25, 2.0}};
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  x(4) = 0.5;
  x(0) = -1.25;
  x(2) = 2.0;
  const Eigen::VectorXd expected = dictionary * x;
  const Eigen::VectorXd got = sspc::engine::reconstruct(dictionary, code);
  REQUIRE(got.size() == 10);
  CHECK((got - expected).cwiseAbs().maxCoeff() < 1e-14);

  const Eigen::VectorXd y = t::random_matrix(10, 1, rng).col(0);
  CHECK(sspc::engine::residual_norm_sq(dictionary, code, y) ==
        Approx((y - expected).squaredNorm()).epsilon(1e-13));
  Eigen::VectorXd r;
  sspc::engine::residual(dictionary, code, y, r);
  CHECK((r - (y - expected)).cwiseAbs().maxCoeff() < 1e-14);
}

TEST_CASE("an empty code reconstructs zero and leaves y as the residual",
          "[dictionary][sparse_code]") {
  Xoshiro256 rng(8);
  const Eigen::MatrixXd dictionary = t::random_unit_dictionary(5, 3, rng);
  const Eigen::VectorXd y = t::random_matrix(5, 1, rng).col(0);
  CHECK(sspc::engine::reconstruct(dictionary, SparseCode{}).isZero(0.0));
  CHECK(sspc::engine::residual_norm_sq(dictionary, SparseCode{}, y) ==
        Approx(y.squaredNorm()).epsilon(1e-15));
}

TEST_CASE("malformed codes are rejected as invalid arguments", "[dictionary][sparse_code]") {
  Xoshiro256 rng(9);
  const Eigen::MatrixXd dictionary = t::random_unit_dictionary(5, 3, rng);
  CHECK(code_of([&] { sspc::engine::reconstruct(dictionary, SparseCode{{3}, {1.0}}); }) ==
        ErrorCode::InvalidArgument);
  CHECK(code_of([&] { sspc::engine::reconstruct(dictionary, SparseCode{{0, 1}, {1.0}}); }) ==
        ErrorCode::InvalidArgument);
  const Eigen::VectorXd short_signal = Eigen::VectorXd::Zero(4);
  CHECK(code_of([&] {
          sspc::engine::residual_norm_sq(dictionary, SparseCode{{0}, {1.0}}, short_signal);
        }) == ErrorCode::InvalidArgument);
}
