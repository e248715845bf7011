// The dictionary blob's fitted layout ("SPP8"): an atom may go as its fit
// of the analytic atoms plus residuals. The decoder rebuilds exactly the
// atoms of the planar layout, smooth atoms take fewer bytes than there,
// rough ones no more than a mode bit each, and damaged blobs raise decoding
// errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "engine/codec/analytic_atoms.hpp"
#include "engine/codec/dictionary_codec.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::ErrorCode;
using sspc::engine::decode_dictionary;
using sspc::engine::DictionaryLayout;
using sspc::engine::encode_dictionary;
using sspc::engine::EncodedDictionary;
using sspc::test::CloudRng;

// Learned-like atoms: a share of quadric shape over the radial grid (what
// K-SVD starts from) and a share of ring and angle harmonics, with a little
// roughness.
Eigen::MatrixXd mixed_atoms(int bins, int count, double quadric_share, CloudRng& rng) {
  const Eigen::MatrixXd analytic = sspc::engine::analytic_atoms(sspc::engine::RadialGrid(bins, 1.0));
  Eigen::MatrixXd d(bins * bins, count);
  for (int c = 0; c < count; ++c) {
    Eigen::VectorXd mix = Eigen::VectorXd::Zero(analytic.cols());
    for (Eigen::Index k = 0; k < mix.size(); ++k) mix[k] = rng.uniform(-1, 1);
    const Eigen::VectorXd quadric = (analytic * mix).normalized();
    const double fr = rng.uniform(0, 3), fa = static_cast<double>(rng.below(4)), phase = rng.uniform(0, 6.28);
    Eigen::VectorXd wave(bins * bins);
    for (int i = 0; i < bins; ++i)
      for (int j = 0; j < bins; ++j) {
        const double r = (0.5 + i) / bins, t = j * 2 * std::numbers::pi / bins;
        wave[i * bins + j] = std::cos(fr * r * 3.14 + phase) * std::cos(fa * t + phase) + 0.05 * rng.uniform(-1, 1);
      }
    d.col(c) = (quadric_share * quadric + (1 - quadric_share) * wave.normalized()).normalized();
  }
  return d;
}

}  // namespace

TEST_CASE("fitted blobs decode to the planar layout's atoms, bit for bit", "[codec][dictionary_codec]") {
  CloudRng rng(91);
  for (auto [bins, bits, count, share] : {std::tuple{16, 7, 12, 0.9}, std::tuple{16, 5, 32, 0.5},
                                          std::tuple{8, 4, 6, 1.0}, std::tuple{4, 2, 1, 0.7},
                                          std::tuple{12, 16, 20, 0.2}, std::tuple{32, 10, 8, 0.95}}) {
    INFO("bins " << bins << ", bits " << bits << ", atoms " << count << ", quadric share " << share);
    const Eigen::MatrixXd atoms = mixed_atoms(bins, count, share, rng);
    const EncodedDictionary planar = encode_dictionary(atoms, bins, bits);
    const EncodedDictionary fitted = encode_dictionary(atoms, bins, bits, DictionaryLayout::WithFits);
    CHECK((fitted.atoms.array() == planar.atoms.array()).all());
    const Eigen::MatrixXd back = decode_dictionary(fitted.bytes, bins, bits, count, DictionaryLayout::WithFits);
    REQUIRE(back.cols() == count);
    CHECK((back.array() == fitted.atoms.array()).all());
    // Each atom goes the shorter way, so the blob is at most the planar one
    // and a mode bit an atom (a byte of range coder slack).
    CHECK(fitted.bytes.size() <= planar.bytes.size() + static_cast<std::size_t>(count + 7) / 8 + 1);
  }
}

TEST_CASE("atoms near the analytic ones cost fewer bytes as fits", "[codec][dictionary_codec]") {
  CloudRng rng(92);
  const Eigen::MatrixXd atoms = mixed_atoms(16, 12, 0.97, rng);
  const std::size_t planar = encode_dictionary(atoms, 16, 7).bytes.size();
  const std::size_t fitted = encode_dictionary(atoms, 16, 7, DictionaryLayout::WithFits).bytes.size();
  INFO("planar " << planar << " bytes, fitted " << fitted);
  CHECK(fitted * 4 < planar * 3);
}

TEST_CASE("a planar blob read as fitted, or the other way, does not pass", "[codec][dictionary_codec]") {
  CloudRng rng(93);
  const Eigen::MatrixXd atoms = mixed_atoms(8, 6, 0.9, rng);
  const EncodedDictionary planar = encode_dictionary(atoms, 8, 7);
  const EncodedDictionary fitted = encode_dictionary(atoms, 8, 7, DictionaryLayout::WithFits);
  for (const auto& [bytes, layout] : {std::pair{planar.bytes, DictionaryLayout::WithFits},
                                      std::pair{fitted.bytes, DictionaryLayout::Planar}}) {
    try {
      const Eigen::MatrixXd d = decode_dictionary(bytes, 8, 7, 64, layout);
      CHECK_FALSE((d.array() == planar.atoms.array()).all());
    } catch (const sspc::Error& e) {
      CHECK((e.code() == ErrorCode::Truncated || e.code() == ErrorCode::Corrupted ||
             e.code() == ErrorCode::LimitExceeded));
    }
  }
}

TEST_CASE("bit flips and cuts in a fitted blob never crash", "[codec][dictionary_codec]") {
  CloudRng rng(94);
  const EncodedDictionary enc = encode_dictionary(mixed_atoms(8, 4, 0.9, rng), 8, 7, DictionaryLayout::WithFits);
  const auto check_damaged = [](const std::vector<std::uint8_t>& damaged) {
    sspc::test::check_damaged_dictionary(damaged, 8, 7, DictionaryLayout::WithFits);
  };
  for (std::size_t byte = 0; byte < enc.bytes.size(); ++byte)
    for (int bit = 0; bit < 8; ++bit) {
      auto damaged = enc.bytes;
      damaged[byte] ^= static_cast<std::uint8_t>(1u << bit);
      check_damaged(damaged);
    }
  for (std::size_t n = 0; n < enc.bytes.size(); ++n) check_damaged({enc.bytes.begin(), enc.bytes.begin() + n});
  auto padded = enc.bytes;
  padded.push_back(0x5A);
  CHECK(sspc::test::code_of([&] { decode_dictionary(padded, 8, 7, 64, DictionaryLayout::WithFits); }) ==
        ErrorCode::Corrupted);
}
