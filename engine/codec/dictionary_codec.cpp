#include "engine/codec/dictionary_codec.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "engine/coding/byte_stream.hpp"
#include "engine/coding/integer_models.hpp"
#include "engine/coding/range_coder.hpp"
#include "error/error.hpp"

namespace sspc::engine {

namespace {

constexpr std::int64_t kMaxSample = 1 << 20;

// Unit-norm atoms over k samples have entries of RMS 1/sqrt(k); the grid
// step is that RMS / 2^(bits-3).
double sample_scale(int bins, int bits) {
  return static_cast<double>(bins) * std::ldexp(1.0, bits - 3);
}

std::int64_t predict(const std::vector<std::int64_t>& a, int bins, int i, int j) {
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

}  // namespace

EncodedDictionary encode_dictionary(const Eigen::MatrixXd& atoms, int bins, int bits) {
  const int k = bins * bins;
  const double scale = sample_scale(bins, bits);
  RangeEncoder enc;
  std::array<SignedIntModel, 4> models{};
  EncodedDictionary out;
  out.bits = bits;
  out.atoms.resize(k, atoms.cols());
  std::vector<std::int64_t> q(k);
  for (Eigen::Index c = 0; c < atoms.cols(); ++c) {
    for (int i = 0; i < bins; ++i)
      for (int j = 0; j < bins; ++j) {
        const int s = i * bins + j;
        const double v = std::clamp(atoms(s, c) * scale, double(-kMaxSample), double(kMaxSample));
        q[s] = std::llround(v);
        models[ring_context(i)].encode(enc, q[s] - predict(q, bins, i, j));
        out.atoms(s, c) = static_cast<double>(q[s]) / scale;
      }
  }
  normalise_columns(out.atoms);
  ByteWriter w;
  w.write_varint(static_cast<std::uint64_t>(atoms.cols()));
  w.write_bytes(enc.finish());
  out.bytes = w.take();
  return out;
}

Eigen::MatrixXd decode_dictionary(std::span<const std::uint8_t> bytes, int bins,
                                  int bits, int max_atoms) {
  ByteReader r(bytes, "dictionary blob");
  const auto count = static_cast<Eigen::Index>(r.read_count(static_cast<std::uint64_t>(max_atoms), "atom count"));
  if (count == 0) throw Error(ErrorCode::Corrupted, "dictionary blob: no atoms");
  RangeDecoder dec(r.read_bytes(r.remaining()), "dictionary blob");
  const int k = bins * bins;
  const double scale = sample_scale(bins, bits);
  std::array<SignedIntModel, 4> models{};
  Eigen::MatrixXd atoms(k, count);
  std::vector<std::int64_t> q(k);
  for (Eigen::Index c = 0; c < count; ++c) {
    for (int i = 0; i < bins; ++i)
      for (int j = 0; j < bins; ++j) {
        const int s = i * bins + j;
        q[s] = predict(q, bins, i, j) + models[ring_context(i)].decode(dec);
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
