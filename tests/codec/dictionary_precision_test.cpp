// The dictionary's precision: coarse atoms where the file is too small to
// pay for fine ones, fine atoms where many patches use them, and a choice
// that moves only one way as the file grows or the error asked for widens.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/codec/analytic_atoms.hpp"
#include "engine/codec/dictionary_codec.hpp"
#include "engine/codec/dictionary_precision.hpp"
#include "engine/geometry/radial_grid.hpp"
#include "error/error.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace {

using sspc::ErrorCode;
using sspc::engine::choose_dictionary_bits;
using sspc::engine::DictionaryPrecisionInput;
using sspc::engine::kFewestDictionaryBits;
using sspc::engine::kMostDictionaryBits;
using sspc::engine::SparseCode;

constexpr int kBins = 16;

// The analytic atoms with some roughness, as K-SVD leaves them.
Eigen::MatrixXd learned_like_atoms(sspc::test::CloudRng& rng) {
  Eigen::MatrixXd atoms = sspc::engine::analytic_atoms(sspc::engine::RadialGrid(kBins, 1.0));
  for (Eigen::Index c = 0; c < atoms.cols(); ++c) {
    for (Eigen::Index s = 0; s < atoms.rows(); ++s) atoms(s, c) += 0.02 * rng.uniform(-1, 1);
    atoms.col(c).normalize();
  }
  return atoms;
}

// Codes of patches whose heights are about `height` per sample.
std::vector<SparseCode> codes_of_height(Eigen::Index atoms, double height, int count,
                                        sspc::test::CloudRng& rng) {
  std::vector<SparseCode> codes(static_cast<std::size_t>(count));
  for (SparseCode& c : codes)
    for (Eigen::Index a = 0; a < atoms; ++a)
      if (rng.below(2) == 0) {
        c.atoms.push_back(static_cast<std::uint16_t>(a));
        c.values.push_back(height * kBins * rng.uniform(-1, 1));
      }
  return codes;
}

// Per-sample RMS error the stored atoms add to the codes (held fixed).
double added_rms(const Eigen::MatrixXd& atoms, const std::vector<SparseCode>& codes, int bits) {
  const auto stored = sspc::engine::encode_dictionary(atoms, kBins, bits);
  double sum = 0;
  for (const SparseCode& c : codes) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(atoms.rows());
    for (std::size_t a = 0; a < c.atoms.size(); ++a) d += (stored.atoms - atoms).col(c.atoms[a]) * c.values[a];
    sum += d.squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(codes.size() * static_cast<std::size_t>(atoms.rows())));
}

// A large error by default: only the balance of bytes and error decides.
int choose(const Eigen::MatrixXd& atoms, const std::vector<SparseCode>& codes, double patches, double step,
           double error = 1e9) {
  return choose_dictionary_bits({.atoms = atoms,
                                 .codes = codes,
                                 .bins = kBins,
                                 .patches = patches,
                                 .coefficient_step = step,
                                 .target_error = error});
}

}  // namespace

TEST_CASE("a file of no patches stores the coarsest atoms, one of very many the finest",
          "[codec][dictionary_precision]") {
  sspc::test::CloudRng rng(5);
  const Eigen::MatrixXd atoms = learned_like_atoms(rng);
  const std::vector<SparseCode> codes = codes_of_height(atoms.cols(), 1.0, 300, rng);
  CHECK(choose(atoms, codes, 0, 0.1) == kFewestDictionaryBits);
  CHECK(choose(atoms, codes, 1e12, 0.1) == kMostDictionaryBits);
}

TEST_CASE("the precision never falls as the file grows, nor rises as the coefficient step widens",
          "[codec][dictionary_precision]") {
  sspc::test::CloudRng rng(6);
  const Eigen::MatrixXd atoms = learned_like_atoms(rng);
  const std::vector<SparseCode> codes = codes_of_height(atoms.cols(), 1.0, 300, rng);
  std::vector<int> by_size, by_step;
  for (double patches = 1; patches <= 1e9; patches *= 4) by_size.push_back(choose(atoms, codes, patches, 0.5));
  for (double step = 0.01; step <= 100; step *= 2) by_step.push_back(choose(atoms, codes, 5000, step));
  CAPTURE(by_size, by_step);
  CHECK(std::is_sorted(by_size.begin(), by_size.end()));
  CHECK(std::is_sorted(by_step.rbegin(), by_step.rend()));
  // Both sweeps pass through more than one precision: the choice is made.
  CHECK(by_size.front() < by_size.back());
  CHECK(by_step.front() > by_step.back());
}

TEST_CASE("the chosen precision is the least cost computed with the whole code matrix",
          "[codec][dictionary_precision]") {
  sspc::test::CloudRng rng(7);
  const Eigen::MatrixXd atoms = learned_like_atoms(rng);
  const std::vector<SparseCode> codes = codes_of_height(atoms.cols(), 0.3, 200, rng);
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(atoms.cols(), static_cast<Eigen::Index>(codes.size()));
  for (std::size_t c = 0; c < codes.size(); ++c)
    for (std::size_t a = 0; a < codes[c].atoms.size(); ++a)
      x(codes[c].atoms[a], static_cast<Eigen::Index>(c)) = codes[c].values[a];
  const double step = 0.2;
  const double lambda = 2 * std::numbers::ln2 * step * step / 12;
  for (const double patches : {10.0, 1e3, 1e5}) {
    int best = 0;
    double best_cost = 0;
    std::vector<double> costs;
    for (int bits = kMostDictionaryBits; bits >= kFewestDictionaryBits; --bits) {
      const auto stored = sspc::engine::encode_dictionary(atoms, kBins, bits);
      const double added = ((stored.atoms - atoms) * x).squaredNorm() / static_cast<double>(codes.size());
      // The documented weights: a quarter of the fixed-code bound, lambda per blob bit.
      const double cost = 0.25 * patches * added + lambda * 8.0 * static_cast<double>(stored.bytes.size());
      costs.push_back(cost);
      if (best == 0 || cost < best_cost) {
        best = bits;
        best_cost = cost;
      }
    }
    CAPTURE(patches, costs);
    CHECK(choose(atoms, codes, patches, step) == best);  // E large: the cap does not bind
  }
}

TEST_CASE("however few the patches, the atoms add at most half the error asked for",
          "[codec][dictionary_precision]") {
  sspc::test::CloudRng rng(9);
  const Eigen::MatrixXd atoms = learned_like_atoms(rng);
  const std::vector<SparseCode> codes = codes_of_height(atoms.cols(), 1.0, 200, rng);
  // Errors between what 3 bits and 6 bits add: the cap decides.
  for (const double error : {2 * added_rms(atoms, codes, 6), 2 * added_rms(atoms, codes, 5),
                             2 * added_rms(atoms, codes, 4), 2.01 * added_rms(atoms, codes, 3)}) {
    const int bits = choose(atoms, codes, 0, 0.1, error);
    CAPTURE(error, bits);
    CHECK(added_rms(atoms, codes, bits) <= 0.5 * error);
    if (bits > kFewestDictionaryBits) CHECK(added_rms(atoms, codes, bits - 1) > 0.5 * error);
  }
  // An error no precision meets keeps the precision of files before the choice.
  CHECK(choose(atoms, codes, 0, 0.1, 1e-9) == kMostDictionaryBits);
}

TEST_CASE("an inconsistent training set is refused", "[codec][dictionary_precision]") {
  sspc::test::CloudRng rng(8);
  const Eigen::MatrixXd atoms = learned_like_atoms(rng);
  const std::vector<SparseCode> codes = codes_of_height(atoms.cols(), 1.0, 10, rng);
  std::vector<SparseCode> beyond = codes;
  beyond[3].atoms.push_back(static_cast<std::uint16_t>(atoms.cols()));
  beyond[3].values.push_back(1.0);
  auto refused = [&](const DictionaryPrecisionInput& in) {
    try {
      choose_dictionary_bits(in);
    } catch (const sspc::Error& e) {
      return e.code() == ErrorCode::InvalidArgument;
    }
    return false;
  };
  CHECK(refused({.atoms = atoms, .codes = {}, .bins = kBins, .patches = 1, .coefficient_step = 1, .target_error = 1}));
  CHECK(refused({.atoms = atoms, .codes = codes, .bins = 8, .patches = 1, .coefficient_step = 1, .target_error = 1}));
  CHECK(refused({.atoms = atoms, .codes = codes, .bins = kBins, .patches = 1, .coefficient_step = 0, .target_error = 1}));
  CHECK(refused({.atoms = atoms, .codes = codes, .bins = kBins, .patches = -1, .coefficient_step = 1, .target_error = 1}));
  CHECK(refused({.atoms = atoms, .codes = codes, .bins = kBins, .patches = 1, .coefficient_step = 1, .target_error = 0}));
  CHECK(refused({.atoms = atoms, .codes = beyond, .bins = kBins, .patches = 1, .coefficient_step = 1, .target_error = 1}));
}
