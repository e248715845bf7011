// The dictionary blob: the decoder rebuilds exactly the atoms the encoder
// reports, those are unit norm and within the quantization bound of the
// input, and damaged blobs raise decoding errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/codec/analytic_atoms.hpp"
#include "engine/codec/dictionary_codec.hpp"
#include "engine/coding/byte_stream.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::ErrorCode;
using sspc::engine::decode_dictionary;
using sspc::engine::encode_dictionary;
using sspc::engine::EncodedDictionary;
using sspc::test::CloudRng;

// Smooth unit-norm atoms over the radial grid (low-order ring and angle
// harmonics) plus a little roughness, like learned ones.
Eigen::MatrixXd smooth_atoms(int bins, int count, CloudRng& rng) {
  Eigen::MatrixXd d(bins * bins, count);
  for (int c = 0; c < count; ++c) {
    const double fr = rng.uniform(0, 3), fa = static_cast<double>(rng.below(4));
    const double phase = rng.uniform(0, 6.28);
    for (int i = 0; i < bins; ++i)
      for (int j = 0; j < bins; ++j) {
        const double r = (0.5 + i) / bins, t = j * 2 * std::numbers::pi / bins;
        d(i * bins + j, c) = std::cos(fr * r * 3.14 + phase) * std::cos(fa * t + phase) +
                             0.05 * rng.uniform(-1, 1);
      }
    d.col(c).normalize();
  }
  return d;
}

// Quantization step of one atom sample at `bits` (the blob's documented
// scale: RMS of a unit atom over k samples, 1/sqrt(k) = 1/bins, / 2^(bits-3)).
double sample_step(int bins, int bits) { return 1.0 / (bins * std::ldexp(1.0, bits - 3)); }

}  // namespace

TEST_CASE("decoding the blob gives exactly the encoder's atoms", "[codec][dictionary_codec]") {
  CloudRng rng(81);
  for (auto [bins, bits, count] : {std::tuple{16, 7, 32}, std::tuple{8, 4, 5}, std::tuple{16, 12, 64},
                                   std::tuple{4, 2, 1}, std::tuple{12, 16, 20}}) {
    INFO("bins " << bins << ", bits " << bits << ", atoms " << count);
    const Eigen::MatrixXd atoms = smooth_atoms(bins, count, rng);
    const EncodedDictionary enc = encode_dictionary(atoms, bins, bits);
    REQUIRE(enc.atoms.rows() == bins * bins);
    REQUIRE(enc.atoms.cols() == count);
    const Eigen::MatrixXd back = decode_dictionary(enc.bytes, bins, bits, count);
    REQUIRE(back.rows() == enc.atoms.rows());
    REQUIRE(back.cols() == enc.atoms.cols());
    CHECK((back.array() == enc.atoms.array()).all());  // bit for bit
    for (Eigen::Index c = 0; c < count; ++c) CHECK(back.col(c).norm() == Approx(1).epsilon(1e-12));
    // Rounding moves each sample by <= step/2; renormalising moves the
    // column by at most as much again: ||a - a'|| <= 2 * sqrt(k) * step/2.
    const double bound = bins * sample_step(bins, bits);
    for (Eigen::Index c = 0; c < count; ++c) CHECK((back.col(c) - atoms.col(c)).norm() <= bound);
  }
}

TEST_CASE("more bits give a closer dictionary", "[codec][dictionary_codec]") {
  CloudRng rng(82);
  const Eigen::MatrixXd atoms = smooth_atoms(16, 16, rng);
  double previous = 1e9;
  for (int bits : {3, 5, 7, 9, 11}) {
    const double err = (encode_dictionary(atoms, 16, bits).atoms - atoms).norm();
    // Two more bits quarter the step; ask for at least half the error.
    INFO("bits " << bits);
    CHECK(err < previous / 2);
    previous = err;
  }
}

TEST_CASE("the analytic atoms survive the dictionary codec", "[codec][dictionary_codec]") {
  const sspc::engine::RadialGrid grid(16, 1.0);
  const Eigen::MatrixXd atoms = sspc::engine::analytic_atoms(grid);
  const EncodedDictionary enc = encode_dictionary(atoms, 16, 7);
  const Eigen::MatrixXd back = decode_dictionary(enc.bytes, 16, 7, 6);
  CHECK((back.array() == enc.atoms.array()).all());
  CHECK((back - atoms).norm() < 0.05);
}

TEST_CASE("a blob with more atoms than allowed is rejected", "[codec][dictionary_codec]") {
  CloudRng rng(83);
  const EncodedDictionary enc = encode_dictionary(smooth_atoms(8, 10, rng), 8, 7);
  CHECK(sspc::test::code_of([&] { decode_dictionary(enc.bytes, 8, 7, 9); }) ==
        ErrorCode::LimitExceeded);
}

TEST_CASE("damaged dictionary blobs raise decoding errors", "[codec][dictionary_codec]") {
  CloudRng rng(84);
  const EncodedDictionary enc = encode_dictionary(smooth_atoms(8, 6, rng), 8, 7);
  auto code = [&](const std::vector<std::uint8_t>& bytes) {
    return sspc::test::code_of([&] { decode_dictionary(bytes, 8, 7, 64); });
  };
  CHECK(code({}) == ErrorCode::Truncated);
  CHECK(code({0x00}) == ErrorCode::Corrupted);  // zero atoms
  auto padded = enc.bytes;
  padded.push_back(0x5A);
  CHECK(code(padded) == ErrorCode::Corrupted);
  // Atom samples are unconstrained integers, so a cut stream may still
  // decode to some other dictionary; it must then be a well-formed one.
  std::size_t decoded = 0;
  for (std::size_t n = 1; n < enc.bytes.size(); ++n) {
    INFO("prefix of " << n << " bytes");
    try {
      const Eigen::MatrixXd d = decode_dictionary(
          {enc.bytes.data(), n}, 8, 7, 64);
      ++decoded;
      CHECK(d.cols() == enc.atoms.cols());
      CHECK_FALSE((d.array() == enc.atoms.array()).all());
    } catch (const sspc::Error& e) {
      CHECK((e.code() == ErrorCode::Truncated || e.code() == ErrorCode::Corrupted));
    }
  }
  INFO(decoded << " of " << enc.bytes.size() - 1 << " prefixes decoded");
  CHECK(decoded * 20 < enc.bytes.size());
  // Decoded with the wrong geometry, the content cannot match the length.
  const ErrorCode wrong_bins =
      sspc::test::code_of([&] { decode_dictionary(enc.bytes, 16, 7, 64); });
  CHECK((wrong_bins == ErrorCode::Truncated || wrong_bins == ErrorCode::Corrupted));
}

TEST_CASE("bit flips in a dictionary blob never crash", "[codec][dictionary_codec]") {
  CloudRng rng(85);
  const EncodedDictionary enc = encode_dictionary(smooth_atoms(8, 4, rng), 8, 7);
  for (std::size_t byte = 0; byte < enc.bytes.size(); ++byte)
    for (int bit = 0; bit < 8; ++bit) {
      auto damaged = enc.bytes;
      damaged[byte] ^= static_cast<std::uint8_t>(1u << bit);
      // A blob that decodes still holds unit (or zero) columns.
      sspc::test::check_damaged_dictionary(damaged, 8, 7, sspc::engine::DictionaryLayout::Planar);
    }
}
