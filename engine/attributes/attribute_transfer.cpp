#include "engine/attributes/attribute_transfer.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "engine/geometry/nearest_point_grid.hpp"
#include "engine/geometry/partial_kd_tree.hpp"
#include "engine/geometry/morton.hpp"
#include "error/error.hpp"

namespace sspc::engine {
namespace {

std::size_t point_count(std::span<const double> xyz, const char* what) {
  if (xyz.size() % 3 != 0) {
    throw Error(ErrorCode::InvalidArgument, std::string("attribute transfer: ") + what + " has " +
                                                std::to_string(xyz.size()) + " coordinates, not a multiple of 3");
  }
  return xyz.size() / 3;
}

// A copy of a cloud in Morton order, with the original index of each
// point. Trees over such copies, queried in such an order, read memory that
// is already cached: on a million points in random order the transfer took
// a third of the processor time it took on the clouds as given.
struct SortedCloud {
  std::vector<double> xyz;
  std::vector<std::uint32_t> original;
};

// Pairs (key under 2^30, i) made in the order of i, sorted as std::sort
// sorts them (by key, then i): a stable radix sort of the keys, three passes
// of 10 bits, in linear time.
void sort_by_key(std::vector<std::pair<std::uint32_t, std::uint32_t>>& keyed) {
  constexpr int kDigitBits = 10;
  constexpr std::uint32_t kDigitMask = (1u << kDigitBits) - 1;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> sorted(keyed.size());
  std::vector<std::uint32_t> start(std::size_t{1} << kDigitBits);
  for (int shift = 0; shift < 3 * kDigitBits; shift += kDigitBits) {
    std::fill(start.begin(), start.end(), 0u);
    for (const auto& e : keyed) ++start[(e.first >> shift) & kDigitMask];
    std::uint32_t sum = 0;
    for (std::uint32_t& s : start) sum += std::exchange(s, sum);
    for (const auto& e : keyed) sorted[start[(e.first >> shift) & kDigitMask]++] = e;
    keyed.swap(sorted);
  }
}

SortedCloud morton_sorted(std::span<const double> xyz) {
  const std::size_t n = xyz.size() / 3;
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = std::numeric_limits<double>::infinity(), hi[a] = -lo[a];
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      const double v = xyz[3 * i + a];
      if (v < lo[a]) lo[a] = v;
      if (v > hi[a]) hi[a] = v;
    }
  }
  double side = 0;
  for (int a = 0; a < 3; ++a) side = std::max(side, hi[a] - lo[a]);
  // 10 bits per axis order the points well enough for caching.
  const double scale = side > 0 && std::isfinite(side) ? 1023.0 / side : 0.0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> keyed(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t c[3];
    for (int a = 0; a < 3; ++a) {
      const double v = (xyz[3 * i + a] - lo[a]) * scale;
      c[a] = v >= 0 ? static_cast<std::uint32_t>(std::min(v, 1023.0)) : 0u;
    }
    keyed[i] = {static_cast<std::uint32_t>(morton_encode(c[0], c[1], c[2])), static_cast<std::uint32_t>(i)};
  }
  sort_by_key(keyed);
  SortedCloud out{std::vector<double>(3 * n), std::vector<std::uint32_t>(n)};
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = keyed[k].second;
    out.original[k] = i;
    for (int a = 0; a < 3; ++a) out.xyz[3 * k + a] = xyz[3 * std::size_t{i} + a];
  }
  return out;
}

// Per point of `queries` (by original index), the original index of its
// nearest point of `points`: the answer of a k-d tree over `points`
// (PointKdTree::knn_search with k = 1), on which the bytes rest.
// Queries in pieces of fixed size: each answer depends on its query and the
// cloud alone, so the result is the same however the pieces run. A grid
// answers where one point is strictly nearest, which is then the tree's
// answer too. The queries it leaves (equal distances above all: on autzen
// about ten of 220,000) go afterwards, one by one, to a tree built only
// where they search, which chooses among equals as the whole tree does
// (engine/geometry/partial_kd_tree.hpp).
std::vector<std::uint32_t> nearest_of_each(const SortedCloud& points, const SortedCloud& queries,
                                           const PieceRunner& run) {
  constexpr std::size_t kPieceQueries = 16384;
  const NearestPointGrid grid(points.xyz);
  std::vector<std::uint32_t> nearest(queries.original.size());
  const ItemPieces pieces{nearest.size(), kPieceQueries};
  std::vector<std::vector<std::uint32_t>> unsettled(pieces.count());  // per piece, positions in `queries`
  run_pieces(run, pieces.count(), [&](std::size_t p) {
    for (std::size_t k = pieces.begin(p); k < pieces.end(p); ++k) {
      const std::optional<std::uint32_t> index = grid.sole_nearest(&queries.xyz[3 * k]);
      if (index)
        nearest[queries.original[k]] = points.original[*index];
      else
        unsettled[p].push_back(static_cast<std::uint32_t>(k));
    }
  });
  std::optional<PartialKdTree> tree;
  for (const std::vector<std::uint32_t>& left : unsettled) {
    for (const std::uint32_t k : left) {
      if (!tree) tree.emplace(points.xyz);
      nearest[queries.original[k]] = points.original[tree->nearest(&queries.xyz[3 * std::size_t{k}])];
    }
  }
  return nearest;
}

// What continuous() needs of each decoded point j, relative to the value a_j
// of its nearest input point: of the input points whose nearest decoded
// point is j, their count, the sum of (v_i - a_j) and of its square.
// Offsets from a_j keep large values (GPS time, ~1e9) from cancelling.
struct BackwardMoments {
  std::vector<double> sum;
  std::vector<double> square_sum;
};

// Golden section steps after the coarse scan of t.
constexpr int kRefineSteps = 6;
constexpr int kCoarseSteps = 4;  // t = 0, 1/4, ..., 1

}  // namespace

double TransferError::psnr(double peak) const {
  const double e = mse();
  if (e <= 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(peak * peak / e);
}

AttributeTransfer::AttributeTransfer(std::span<const double> decoded_xyz, std::span<const double> input_xyz,
                                     const PieceRunner& run) {
  const std::size_t d = point_count(decoded_xyz, "decoded cloud");
  const std::size_t n = point_count(input_xyz, "input cloud");
  if (d > 0 && n == 0) {
    throw Error(ErrorCode::InvalidArgument, "attribute transfer: " + std::to_string(d) +
                                                " decoded points and no input point to take values from");
  }
  if (d >= std::numeric_limits<std::uint32_t>::max() || n >= std::numeric_limits<std::uint32_t>::max()) {
    throw Error(ErrorCode::InvalidArgument, "attribute transfer: over 2^32 - 1 points");
  }
  input_count_ = n;
  if (d == 0) return;
  const SortedCloud decoded = morton_sorted(decoded_xyz);
  const SortedCloud input = morton_sorted(input_xyz);
  // The two directions, each with a tree of its own to build, side by side.
  run_pieces(run, 2, [&](std::size_t direction) {
    if (direction == 0)
      nearest_input_ = nearest_of_each(input, decoded, run);
    else
      nearest_decoded_ = nearest_of_each(decoded, input, run);
  });
  backward_start_.assign(d + 1, 0);
  for (const std::uint32_t j : nearest_decoded_) ++backward_start_[j + 1];
  for (std::size_t j = 0; j < d; ++j) backward_start_[j + 1] += backward_start_[j];
  backward_inputs_.resize(n);
  std::vector<std::uint32_t> fill(backward_start_.begin(), backward_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) backward_inputs_[fill[nearest_decoded_[i]]++] = static_cast<std::uint32_t>(i);
}

void AttributeTransfer::check_input_values(std::span<const double> input_values) const {
  if (input_values.size() != input_count()) {
    throw Error(ErrorCode::InvalidArgument, "attribute transfer: " + std::to_string(input_values.size()) +
                                                " values for " + std::to_string(input_count()) + " input points");
  }
}

std::vector<double> AttributeTransfer::categorical(std::span<const double> input_values) const {
  check_input_values(input_values);
  std::vector<double> out(decoded_count());
  for (std::size_t j = 0; j < out.size(); ++j) out[j] = input_values[nearest_input_[j]];
  return out;
}

std::vector<double> AttributeTransfer::categorical_balanced(std::span<const double> input_values) const {
  std::vector<double> out = categorical(input_values);
  const std::size_t d_count = decoded_count();
  if (d_count == 0) return out;
  struct Switch {
    std::uint32_t gain;  // backward matches won
    std::uint32_t decoded;
    double value;
  };
  std::vector<Switch> switches;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> votes;  // value bits, count
  std::size_t backward_matches = 0;
  for (std::size_t j = 0; j < d_count; ++j) {
    const std::uint64_t current = std::bit_cast<std::uint64_t>(out[j]);
    votes.clear();
    for (std::uint32_t k = backward_start_[j]; k < backward_start_[j + 1]; ++k) {
      const std::uint64_t v = std::bit_cast<std::uint64_t>(input_values[backward_inputs_[k]]);
      auto it = std::find_if(votes.begin(), votes.end(), [&](const auto& e) { return e.first == v; });
      if (it == votes.end()) {
        votes.emplace_back(v, 1);
      } else {
        ++it->second;
      }
    }
    std::uint32_t current_votes = 0;
    const std::pair<std::uint64_t, std::uint32_t>* best = nullptr;
    for (const auto& e : votes) {
      if (e.first == current) current_votes = e.second;
      // Most votes, then the smaller bit pattern: the same on every run.
      if (best == nullptr || e.second > best->second || (e.second == best->second && e.first < best->first)) best = &e;
    }
    backward_matches += current_votes;
    if (best != nullptr && best->second > current_votes) {
      switches.push_back({best->second - current_votes, static_cast<std::uint32_t>(j), std::bit_cast<double>(best->first)});
    }
  }
  std::sort(switches.begin(), switches.end(), [](const Switch& a, const Switch& b) {
    return a.gain != b.gain ? a.gain > b.gain : a.decoded < b.decoded;
  });
  // Agreements as counts over D and N; exact comparisons in integers
  // scaled by the other count.
  const std::uint64_t d = d_count, n = input_count();
  std::uint64_t forward_matches = d;
  const auto smaller = [&](std::uint64_t f, std::uint64_t b) { return std::min(f * n, b * d); };
  for (const Switch& s : switches) {
    const std::uint64_t f = forward_matches - 1, b = backward_matches + s.gain;
    if (smaller(f, b) <= smaller(forward_matches, backward_matches)) break;
    forward_matches = f, backward_matches = b;
    out[s.decoded] = s.value;
  }
  return out;
}

std::vector<double> AttributeTransfer::continuous(std::span<const double> input_values) const {
  check_input_values(input_values);
  std::vector<double> out = categorical(input_values);
  const std::size_t d_count = decoded_count();
  if (d_count == 0) return out;
  BackwardMoments m{std::vector<double>(d_count, 0.0), std::vector<double>(d_count, 0.0)};
  for (std::size_t i = 0; i < input_values.size(); ++i) {
    const std::uint32_t j = nearest_decoded_[i];
    const double offset = input_values[i] - out[j];
    m.sum[j] += offset;
    m.square_sum[j] += offset * offset;
  }
  // The larger of both errors at weight t. With o_j = S_j g(|B_j|, t) for S_j
  // the sum of offsets at j, both errors depend on the points only through
  // A_c = sum of S_j^2 over the points j with |B_j| = c, and the sum Q of
  // the squared offsets:
  //   D forward  = sum_c g(c, t)^2 A_c,
  //   N backward = Q - 2 sum_c g(c, t) A_c + sum_c c g(c, t)^2 A_c,
  // so each t of the search costs one pass over the counts, not the points.
  std::vector<double> square_sums_by_count;
  double offset_squares = 0;
  for (std::size_t j = 0; j < d_count; ++j) {
    const std::uint32_t count = backward_size(j);
    if (count >= square_sums_by_count.size()) square_sums_by_count.resize(count + 1, 0.0);
    square_sums_by_count[count] += m.sum[j] * m.sum[j];
    offset_squares += m.square_sum[j];
  }
  const double d = static_cast<double>(d_count);
  const double n = static_cast<double>(input_count());
  // The factor g that turns S_j into point j's offset from a_j at weight t.
  const auto gain_at = [&](double t, std::uint32_t count) {
    if (count == 0 || t <= 0) return 0.0;
    return (t / n) / ((1 - t) / d + t * count / n);
  };
  const auto error_at = [&](double t) {
    double forward = 0, backward = offset_squares;
    for (std::uint32_t c = 1; c < square_sums_by_count.size(); ++c) {
      const double g = gain_at(t, c), a = square_sums_by_count[c];
      forward += g * g * a;
      backward += (c * g * g - 2 * g) * a;
    }
    forward /= d;
    backward /= n;
    return forward > backward ? forward : backward;
  };
  // Coarse scan, then a golden section search in the bracket of the best.
  int best_step = 0;
  double best_error = error_at(0);
  for (int s = 1; s <= kCoarseSteps; ++s) {
    const double e = error_at(static_cast<double>(s) / kCoarseSteps);
    if (e < best_error) best_error = e, best_step = s;
  }
  double best_t = static_cast<double>(best_step) / kCoarseSteps;
  double lo = std::max(0, best_step - 1) / static_cast<double>(kCoarseSteps);
  double hi = std::min(kCoarseSteps, best_step + 1) / static_cast<double>(kCoarseSteps);
  const double ratio = (std::sqrt(5.0) - 1) / 2;
  double x1 = hi - ratio * (hi - lo), x2 = lo + ratio * (hi - lo);
  double e1 = error_at(x1), e2 = error_at(x2);
  for (int k = 0; k < kRefineSteps; ++k) {
    if (e1 < e2) {
      hi = x2, x2 = x1, e2 = e1;
      x1 = hi - ratio * (hi - lo);
      e1 = error_at(x1);
    } else {
      lo = x1, x1 = x2, e1 = e2;
      x2 = lo + ratio * (hi - lo);
      e2 = error_at(x2);
    }
  }
  const double x = e1 < e2 ? x1 : x2;
  if (std::min(e1, e2) < best_error) best_t = x;
  if (best_t <= 0) return out;
  for (std::size_t j = 0; j < d_count; ++j) out[j] += m.sum[j] * gain_at(best_t, backward_size(j));
  return out;
}

TransferError AttributeTransfer::measure(std::span<const double> decoded_values,
                                         std::span<const double> input_values) const {
  check_input_values(input_values);
  if (decoded_values.size() != decoded_count()) {
    throw Error(ErrorCode::InvalidArgument, "attribute transfer: " + std::to_string(decoded_values.size()) +
                                                " values for " + std::to_string(decoded_count()) + " decoded points");
  }
  TransferError e;
  if (decoded_count() == 0) return e;
  std::size_t equal = 0;
  for (std::size_t j = 0; j < decoded_count(); ++j) {
    const double a = input_values[nearest_input_[j]];
    const double diff = decoded_values[j] - a;
    e.forward_mse += diff * diff;
    equal += decoded_values[j] == a;
  }
  e.forward_mse /= static_cast<double>(decoded_count());
  e.forward_agreement = static_cast<double>(equal) / static_cast<double>(decoded_count());
  equal = 0;
  for (std::size_t i = 0; i < input_count(); ++i) {
    const double c = decoded_values[nearest_decoded_[i]];
    const double diff = input_values[i] - c;
    e.backward_mse += diff * diff;
    equal += input_values[i] == c;
  }
  if (input_count() > 0) {
    e.backward_mse /= static_cast<double>(input_count());
    e.backward_agreement = static_cast<double>(equal) / static_cast<double>(input_count());
  }
  return e;
}

}  // namespace sspc::engine
