#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/attributes/attribute_transfer.hpp"
#include "error/error.hpp"
#include "tests/attributes/attribute_test_support.hpp"
#include "tests/error_test_support.hpp"

using sspc::ErrorCode;
using sspc::engine::AttributeTransfer;
using sspc::engine::TransferError;
using sspc::test::code_of;

TEST_CASE("transfer pairs match brute force both ways", "[attributes][transfer]") {
  const auto input = sspc::test::generated_cloud(700, 1);
  const std::vector<double> decoded = sspc::test::simulated_decoding(input.xyz, 0.05, 0.2, 2);
  const AttributeTransfer transfer(decoded, input.xyz);
  REQUIRE(transfer.decoded_count() == decoded.size() / 3);
  REQUIRE(transfer.input_count() == input.size());
  const auto forward = sspc::test::brute_force_nearest(decoded, input.xyz);
  const auto backward = sspc::test::brute_force_nearest(input.xyz, decoded);
  for (std::size_t j = 0; j < forward.size(); ++j) {
    // Equal distances may pick either point: compare distances.
    CHECK(sspc::test::squared_distance(decoded, j, input.xyz, transfer.nearest_input()[j]) ==
          sspc::test::squared_distance(decoded, j, input.xyz, forward[j]));
  }
  for (std::size_t i = 0; i < backward.size(); ++i) {
    CHECK(sspc::test::squared_distance(input.xyz, i, decoded, transfer.nearest_decoded()[i]) ==
          sspc::test::squared_distance(input.xyz, i, decoded, backward[i]));
  }
}

TEST_CASE("categorical transfer never invents a value", "[attributes][transfer]") {
  const auto input = sspc::test::generated_cloud(2000, 3);
  const std::vector<double> decoded = sspc::test::simulated_decoding(input.xyz, 0.1, 0.1, 4);
  const AttributeTransfer transfer(decoded, input.xyz);
  const std::vector<double>& classes = input.attribute("class");
  const std::vector<double> out = transfer.categorical(classes);
  REQUIRE(out.size() == decoded.size() / 3);
  const auto forward = sspc::test::brute_force_nearest(decoded, input.xyz);
  for (std::size_t j = 0; j < out.size(); ++j) {
    // The value of an input point at the nearest distance.
    const double d = sspc::test::squared_distance(decoded, j, input.xyz, forward[j]);
    bool found = false;
    for (std::size_t i = 0; i < input.size() && !found; ++i) {
      found = classes[i] == out[j] && sspc::test::squared_distance(decoded, j, input.xyz, i) == d;
    }
    CHECK(found);
  }
  CHECK(transfer.measure(out, classes).forward_agreement == 1.0);
}

TEST_CASE("continuous transfer is no worse than nearest-neighbour transfer", "[attributes][transfer]") {
  const auto input = sspc::test::generated_cloud(5000, 5);
  for (const double drop : {0.0, 0.3, 0.6}) {
    const std::vector<double> decoded = sspc::test::simulated_decoding(input.xyz, 0.08, drop, 6);
    const AttributeTransfer transfer(decoded, input.xyz);
    const std::vector<double>& v = input.attribute("smooth");
    const TransferError nearest = transfer.measure(transfer.categorical(v), v);
    const TransferError blended = transfer.measure(transfer.continuous(v), v);
    INFO("drop " << drop << ": nearest " << nearest.psnr(255) << " dB, blended " << blended.psnr(255) << " dB");
    CHECK(blended.mse() <= nearest.mse());
    CHECK(blended.psnr(255) >= nearest.psnr(255));
  }
}

TEST_CASE("measure matches its definition", "[attributes][transfer]") {
  // Input 0 at x = 0, input 1 at x = 10; decoded points at x = 1 and x = 2.
  const std::vector<double> input = {0, 0, 0, 10, 0, 0};
  const std::vector<double> decoded = {1, 0, 0, 2, 0, 0};
  const AttributeTransfer transfer(decoded, input);
  CHECK(transfer.nearest_input()[0] == 0);
  CHECK(transfer.nearest_input()[1] == 0);
  CHECK(transfer.nearest_decoded()[0] == 0);
  CHECK(transfer.nearest_decoded()[1] == 1);
  const std::vector<double> v = {4, 8};
  const std::vector<double> c = {5, 6};
  const TransferError e = transfer.measure(c, v);
  CHECK(e.forward_mse == Approx((1.0 + 4.0) / 2));
  CHECK(e.backward_mse == Approx((1.0 + 4.0) / 2));
  CHECK(e.forward_agreement == 0.0);
  // The blend gives decoded point 1 the value of input 1, its only
  // backward match, at some weight: both errors fall.
  CHECK(transfer.measure(transfer.continuous(v), v).mse() < transfer.measure(transfer.categorical(v), v).mse());
}

TEST_CASE("transfer edge cases", "[attributes][transfer]") {
  const std::vector<double> input = {0, 0, 0, 1, 0, 0};
  SECTION("no decoded point") {
    const AttributeTransfer transfer(std::span<const double>{}, input);
    CHECK(transfer.decoded_count() == 0);
    CHECK(transfer.input_count() == 2);
    CHECK(transfer.continuous(std::vector<double>{1, 2}).empty());
    CHECK(transfer.categorical(std::vector<double>{1, 2}).empty());
  }
  SECTION("no input point") {
    const std::vector<double> one = {0, 0, 0};
    CHECK(code_of([&] { AttributeTransfer(one, std::span<const double>{}); }) == ErrorCode::InvalidArgument);
  }
  SECTION("wrong sizes") {
    const std::vector<double> two = {0, 0};
    CHECK(code_of([&] { AttributeTransfer(two, input); }) == ErrorCode::InvalidArgument);
    const AttributeTransfer transfer(std::vector<double>{0, 0, 0}, input);
    CHECK(code_of([&] { transfer.continuous(std::vector<double>{1}); }) == ErrorCode::InvalidArgument);
  }
}

TEST_CASE("balanced categorical transfer raises the smaller agreement", "[attributes][transfer]") {
  const auto input = sspc::test::generated_cloud(6000, 9);
  // A sparser decoded cloud: each decoded point gathers several input points.
  const std::vector<double> decoded = sspc::test::simulated_decoding(input.xyz, 0.1, 0.6, 10);
  const AttributeTransfer transfer(decoded, input.xyz);
  const std::vector<double>& classes = input.attribute("class");
  const std::vector<double> nearest = transfer.categorical(classes);
  const std::vector<double> balanced = transfer.categorical_balanced(classes);
  REQUIRE(balanced.size() == nearest.size());
  const TransferError a = transfer.measure(nearest, classes), b = transfer.measure(balanced, classes);
  INFO("agreement " << a.agreement() << " -> " << b.agreement());
  CHECK(b.agreement() >= a.agreement());
  CHECK(b.backward_agreement > a.backward_agreement);
  // Every value is the nearest input's or that of an input point whose
  // nearest decoded point this is.
  for (std::size_t j = 0; j < balanced.size(); ++j) {
    if (balanced[j] == nearest[j]) continue;
    bool found = false;
    for (std::size_t i = 0; i < input.size() && !found; ++i) {
      found = transfer.nearest_decoded()[i] == j && classes[i] == balanced[j];
    }
    REQUIRE(found);
  }
}
