#include "engine/codec/dictionary_codec.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>

#include "engine/codec/analytic_atoms.hpp"
#include "engine/coding/bit_model.hpp"
#include "engine/coding/byte_stream.hpp"
#include "engine/coding/integer_models.hpp"
#include "engine/coding/range_coder.hpp"
#include "engine/geometry/radial_grid.hpp"
#include "error/error.hpp"

namespace sspc::engine {

namespace {

constexpr std::int64_t kMaxSample = 1 << 20;
// A fit's terms: far above what a least-squares fit of samples under 2^20
// on unit-norm atoms gives, far below what the integer models hold.
constexpr std::int64_t kMaxFitTerm = std::int64_t{1} << 30;
constexpr int kMostFitTerms = 6;

// Unit-norm atoms over k samples have entries of RMS 1/sqrt(k); the grid
// step is that RMS / 2^(bits-3).
double sample_scale(int bins, int bits) {
  return static_cast<double>(bins) * std::ldexp(1.0, bits - 3);
}

using Samples = std::vector<std::int64_t>;

std::int64_t predict(const Samples& a, int bins, int i, int j) {
  if (i == 0 && j == 0) return 0;
  if (i == 0) return a[j - 1];
  if (j == 0) return a[(i - 1) * bins];
  return a[(i - 1) * bins + j] + a[i * bins + j - 1] - a[(i - 1) * bins + j - 1];
}

int ring_context(int i) { return i == 0 ? 0 : (i < 4 ? 1 : (i < 8 ? 2 : 3)); }

void normalise_columns(Eigen::MatrixXd& d) {
  for (Eigen::Index c = 0; c < d.cols(); ++c) {
    const double n = d.col(c).norm();
    if (n > 0) d.col(c) /= n;
  }
}

// The analytic atoms of a grid of unit radius: they are in units of R, and
// both sides build them from the same numbers. The blob's models hold the
// terms of at most kMostFitTerms of them.
Eigen::MatrixXd fit_basis(int bins) {
  Eigen::MatrixXd basis = analytic_atoms(RadialGrid(bins, 1.0));
  if (basis.cols() > kMostFitTerms)
    throw Error(ErrorCode::Internal, "dictionary blob: " + std::to_string(basis.cols()) + " analytic atoms to fit, over " +
                                         std::to_string(kMostFitTerms));
  return basis;
}

// What every atom of one blob shares: the planar predictor's models, the
// mode's, and the fits' (their terms, their residuals).
struct BlobModels {
  std::array<SignedIntModel, 4> planar{};
  BitModel fitted;
  std::array<SignedIntModel, kMostFitTerms> term{};
  std::array<SignedIntModel, 4> residual{};
};

// The prediction of each sample from a fit's terms: the same sums, in the
// same order, on both sides.
Samples fit_prediction(const Eigen::MatrixXd& basis, std::span<const std::int64_t> terms) {
  Samples out(static_cast<std::size_t>(basis.rows()));
  for (Eigen::Index s = 0; s < basis.rows(); ++s) {
    double v = 0;
    for (Eigen::Index k = 0; k < basis.cols(); ++k) v += basis(s, k) * static_cast<double>(terms[static_cast<std::size_t>(k)]);
    out[static_cast<std::size_t>(s)] = std::llround(v);
  }
  return out;
}

// The encoder's fit: the basis and its normal equations, factored once a
// blob rather than once an atom.
struct FitSolver {
  explicit FitSolver(int bins) : basis(fit_basis(bins)), normal((basis.transpose() * basis).eval()) {}
  Eigen::MatrixXd basis;
  Eigen::LDLT<Eigen::MatrixXd> normal;
};

// The least-squares terms of q on the basis, rounded and held within bounds.
std::vector<std::int64_t> fit_terms(const FitSolver& fit, const Samples& q) {
  const Eigen::MatrixXd& basis = fit.basis;
  Eigen::VectorXd y(static_cast<Eigen::Index>(q.size()));
  for (std::size_t s = 0; s < q.size(); ++s) y[static_cast<Eigen::Index>(s)] = static_cast<double>(q[s]);
  const Eigen::VectorXd c = fit.normal.solve(basis.transpose() * y);
  std::vector<std::int64_t> terms(static_cast<std::size_t>(basis.cols()));
  for (Eigen::Index k = 0; k < c.size(); ++k) {
    const double t = std::isfinite(c[k]) ? std::round(c[k]) : 0.0;
    terms[static_cast<std::size_t>(k)] =
        static_cast<std::int64_t>(std::clamp(t, -static_cast<double>(kMaxFitTerm), static_cast<double>(kMaxFitTerm)));
  }
  return terms;
}

void encode_planar(RangeEncoder& enc, BlobModels& m, const Samples& q, int bins) {
  for (int i = 0; i < bins; ++i)
    for (int j = 0; j < bins; ++j)
      m.planar[ring_context(i)].encode(enc, q[i * bins + j] - predict(q, bins, i, j));
}

// False, coding nothing, where a residual would pass the samples' own range
// (a fit of terms held at their bound): the planar way is then the one.
bool encode_fitted(RangeEncoder& enc, BlobModels& m, const Samples& q, const FitSolver& fit, int bins) {
  const std::vector<std::int64_t> terms = fit_terms(fit, q);
  const Samples prediction = fit_prediction(fit.basis, terms);
  for (std::size_t s = 0; s < q.size(); ++s)
    if (std::abs(q[s] - prediction[s]) > 2 * kMaxSample) return false;
  for (std::size_t k = 0; k < terms.size(); ++k) m.term[k].encode(enc, terms[k]);
  for (int i = 0; i < bins; ++i)
    for (int j = 0; j < bins; ++j) {
      const int s = i * bins + j;
      m.residual[ring_context(i)].encode(enc, q[s] - prediction[s]);
    }
  return true;
}

// The atom's samples coded the shorter way, the mode bit first: each way
// from the same state, and the one that leaves the shorter stream kept.
void encode_either(RangeEncoder& enc, BlobModels& m, const Samples& q, const FitSolver& fit, int bins) {
  RangeEncoder planar_enc = enc, fitted_enc = enc;
  BlobModels planar_m = m, fitted_m = m;
  planar_enc.encode(false, planar_m.fitted);
  encode_planar(planar_enc, planar_m, q, bins);
  fitted_enc.encode(true, fitted_m.fitted);
  const bool fitted = encode_fitted(fitted_enc, fitted_m, q, fit, bins) &&
                      RangeEncoder(fitted_enc).finish().size() < RangeEncoder(planar_enc).finish().size();
  enc = fitted ? std::move(fitted_enc) : std::move(planar_enc);
  m = fitted ? fitted_m : planar_m;
}

// The range-coded samples of every atom: planar without a fit (the planar
// layout), each the shorter way with one, or planar behind a mode bit each
// (`greedy` false). Choosing atom by atom can leave the models of later
// atoms worse off, so the encoder keeps the greedy choice only where it
// beats planar throughout.
std::vector<std::uint8_t> code_samples(const std::vector<Samples>& atoms, int bins, const FitSolver* fit,
                                       bool greedy) {
  RangeEncoder enc;
  BlobModels models;
  for (const Samples& q : atoms) {
    if (!fit) {
      encode_planar(enc, models, q, bins);
    } else if (greedy) {
      encode_either(enc, models, q, *fit, bins);
    } else {
      enc.encode(false, models.fitted);
      encode_planar(enc, models, q, bins);
    }
  }
  return enc.finish();
}

}  // namespace

EncodedDictionary encode_dictionary(const Eigen::MatrixXd& atoms, int bins, int bits, DictionaryLayout layout) {
  const int k = bins * bins;
  const double scale = sample_scale(bins, bits);
  EncodedDictionary out;
  out.bits = bits;
  out.atoms.resize(k, atoms.cols());
  std::vector<Samples> q(static_cast<std::size_t>(atoms.cols()), Samples(k));
  for (Eigen::Index c = 0; c < atoms.cols(); ++c)
    for (int s = 0; s < k; ++s) {
      const double v = std::clamp(atoms(s, c) * scale, double(-kMaxSample), double(kMaxSample));
      q[static_cast<std::size_t>(c)][s] = std::llround(v);
      out.atoms(s, c) = static_cast<double>(q[static_cast<std::size_t>(c)][s]) / scale;
    }
  normalise_columns(out.atoms);
  std::optional<FitSolver> fit;
  if (layout == DictionaryLayout::WithFits) fit.emplace(bins);
  std::vector<std::uint8_t> samples = code_samples(q, bins, fit ? &*fit : nullptr, true);
  if (fit) {
    std::vector<std::uint8_t> planar = code_samples(q, bins, &*fit, false);
    if (planar.size() <= samples.size()) samples.swap(planar);
  }
  ByteWriter w;
  w.write_varint(static_cast<std::uint64_t>(atoms.cols()));
  w.write_bytes(samples);
  out.bytes = w.take();
  return out;
}

Eigen::MatrixXd decode_dictionary(std::span<const std::uint8_t> bytes, int bins, int bits, int max_atoms,
                                  DictionaryLayout layout) {
  ByteReader r(bytes, "dictionary blob");
  const auto count = static_cast<Eigen::Index>(r.read_count(static_cast<std::uint64_t>(max_atoms), "atom count"));
  if (count == 0) throw Error(ErrorCode::Corrupted, "dictionary blob: no atoms");
  RangeDecoder dec(r.read_bytes(r.remaining()), "dictionary blob");
  const int k = bins * bins;
  const double scale = sample_scale(bins, bits);
  const Eigen::MatrixXd basis = layout == DictionaryLayout::WithFits ? fit_basis(bins) : Eigen::MatrixXd();
  BlobModels models;
  Eigen::MatrixXd atoms(k, count);
  Samples q(k);
  std::vector<std::int64_t> terms(static_cast<std::size_t>(basis.cols()));
  for (Eigen::Index c = 0; c < count; ++c) {
    const bool fitted = layout == DictionaryLayout::WithFits && dec.decode(models.fitted);
    Samples prediction;
    if (fitted) {
      for (std::size_t t = 0; t < terms.size(); ++t) {
        terms[t] = models.term[t].decode(dec);
        if (terms[t] > kMaxFitTerm || terms[t] < -kMaxFitTerm) dec.fail("atom fit term out of range");
      }
      prediction = fit_prediction(basis, terms);
    }
    for (int i = 0; i < bins; ++i)
      for (int j = 0; j < bins; ++j) {
        const int s = i * bins + j;
        q[s] = fitted ? prediction[s] + models.residual[ring_context(i)].decode(dec)
                      : predict(q, bins, i, j) + models.planar[ring_context(i)].decode(dec);
        if (q[s] > kMaxSample || q[s] < -kMaxSample)
          dec.fail("atom sample out of range");
        atoms(s, c) = static_cast<double>(q[s]) / scale;
      }
    if (dec.overrun()) dec.fail("dictionary ends early");
  }
  if (!dec.at_exact_end()) dec.fail("dictionary length does not match its content");
  normalise_columns(atoms);
  return atoms;
}

}  // namespace sspc::engine
