#include "engine/attributes/coding_order.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
// The window search in 256-bit vectors where the processor has them, chosen
// when the search runs: the build itself targets plain x86-64.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SSPC_WINDOW_AVX2 1
#include <immintrin.h>
#else
#define SSPC_WINDOW_AVX2 0
#endif

#include "engine/geometry/morton.hpp"
#include "error/error.hpp"

namespace sspc::engine {
namespace {

struct LatticePoint {
  std::uint32_t cell[3];
};

// Points of the order's loops that run in pieces.
constexpr std::size_t kPiecePoints = 16384;

// The lattice cell of each point: (x - min) scaled so the largest side spans
// 2^21 - 1 cells, rounded down, clamped (NaN to 0).
std::vector<LatticePoint> lattice_points(std::span<const double> xyz, const PieceRunner& run) {
  const std::size_t n = xyz.size() / 3;
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::numeric_limits<double>::infinity();
    hi[a] = -std::numeric_limits<double>::infinity();
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      const double v = xyz[3 * i + a];
      if (!std::isfinite(v)) continue;
      lo[a] = std::min(lo[a], v);
      hi[a] = std::max(hi[a], v);
    }
  }
  double side = 0;
  for (int a = 0; a < 3; ++a) {
    if (hi[a] >= lo[a]) side = std::max(side, hi[a] - lo[a]);
  }
  const double max_cell = static_cast<double>(kMortonMaxCell);
  const double scale = side > 0 && std::isfinite(side) ? max_cell / side : 0.0;
  std::vector<LatticePoint> cells(n);
  const ItemPieces pieces{n, kPiecePoints};
  run_pieces(run, pieces.count(), [&](std::size_t p) {
    for (std::size_t i = pieces.begin(p); i < pieces.end(p); ++i) {
      for (int a = 0; a < 3; ++a) {
        // Rounded down by the conversion, which truncates: the same as
        // std::floor at and above 0, where it is used, and far shorter where
        // the build targets plain x86-64. Written so that NaN fails the test.
        const double c = (xyz[3 * i + a] - lo[a]) * scale;
        cells[i].cell[a] = c >= 0 ? static_cast<std::uint32_t>(std::min(c, max_cell)) : 0u;
      }
    }
  });
  return cells;
}

// The lattice cells in coding order, one array per axis, for a distance
// loop that vectorises. The search computes in doubles: a cell is below
// 2^21, so every difference, square and sum of three squares is an exact
// integer under 2^53, compared exactly as the integers would be. The cells
// are held as doubles already: each is read by 128 searches, and converting
// it in every one took a fifth of the search's instructions.
struct OrderedLattice {
  std::vector<double> x, y, z;
};

OrderedLattice ordered_lattice(const std::vector<LatticePoint>& cells, std::span<const std::uint32_t> order,
                               const PieceRunner& run) {
  OrderedLattice lattice{std::vector<double>(order.size()), std::vector<double>(order.size()),
                         std::vector<double>(order.size())};
  const ItemPieces pieces{order.size(), kPiecePoints};
  run_pieces(run, pieces.count(), [&](std::size_t p) {
    for (std::size_t i = pieces.begin(p); i < pieces.end(p); ++i) {
      const LatticePoint& c = cells[order[i]];
      lattice.x[i] = static_cast<double>(c.cell[0]);
      lattice.y[i] = static_cast<double>(c.cell[1]);
      lattice.z[i] = static_cast<double>(c.cell[2]);
    }
  });
  return lattice;
}

// A candidate predictor j of point i as one number: its squared lattice
// distance times 256 plus its age i - j (1 to kWindow < 256). Ordering by it
// is ordering by distance, then by age, the rule of coding_order.hpp, and
// no two candidates share one, so the three smallest are found by minima
// alone, without a branch on the data. Exact: the distance is under 3 * 2^42,
// the key under 2^52.
constexpr int kAgeBits = 8;
constexpr std::uint64_t kAgeSlotCount = std::uint64_t{1} << kAgeBits;
constexpr double kAgeSlots = static_cast<double>(kAgeSlotCount);
static_assert(CodingOrder::kWindow < kAgeSlots);

// Lanes of the selection, each keeping the three smallest keys of its share
// of the window; a multiple of what a vector register holds.
constexpr std::size_t kLanes = 4;
static_assert(CodingOrder::kWindow % kLanes == 0);

// ages[k] = kWindow - k: the age of window slot k of a full window.
struct WindowAges {
  double age[CodingOrder::kWindow];
  constexpr WindowAges() : age() {
    for (std::size_t k = 0; k < CodingOrder::kWindow; ++k) age[k] = static_cast<double>(CodingOrder::kWindow - k);
  }
};
constexpr WindowAges kWindowAges;

// The keys of the `count` points before point i, oldest first (keys[k] is
// that of point i - count + k), then infinities up to a whole number of
// lane groups; returns how many keys that makes.
std::size_t window_keys(const OrderedLattice& lattice, std::size_t i, std::size_t count, double* keys) {
  const double* x = lattice.x.data() + (i - count);
  const double* y = lattice.y.data() + (i - count);
  const double* z = lattice.z.data() + (i - count);
  const double* age = kWindowAges.age + (CodingOrder::kWindow - count);
  const double xi = lattice.x[i], yi = lattice.y[i], zi = lattice.z[i];
  for (std::size_t k = 0; k < count; ++k) {
    const double dx = x[k] - xi, dy = y[k] - yi, dz = z[k] - zi;
    keys[k] = (dx * dx + dy * dy + dz * dz) * kAgeSlots + age[k];
  }
  const std::size_t padded = (count + kLanes - 1) / kLanes * kLanes;
  for (std::size_t k = count; k < padded; ++k) keys[k] = std::numeric_limits<double>::infinity();
  return padded;
}

// Puts key among the ascending three smallest so far (first, second,
// third), dropping the largest of the four.
template <class Value, class Min, class Max>
inline void keep_smallest(Value key, Value& first, Value& second, Value& third, Min min, Max max) {
  const Value a = min(first, key);
  key = max(first, key);
  const Value b = min(second, key);
  key = max(second, key);
  first = a;
  second = b;
  third = min(third, key);
}

inline double min_of(double a, double b) { return b < a ? b : a; }
inline double max_of(double a, double b) { return a < b ? b : a; }

// The three smallest of keys[0, count) (count a multiple of kLanes),
// ascending. Each lane keeps the three smallest of its own keys; the lanes'
// twelve are then merged. No key is NaN, so the vector minima are exact.
std::array<double, 3> three_smallest(const double* keys, std::size_t count) {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  double first[kLanes], second[kLanes], third[kLanes];
#if defined(__SSE2__)
  static_assert(kLanes == 4);
  const auto min2 = [](__m128d a, __m128d b) { return _mm_min_pd(a, b); };
  const auto max2 = [](__m128d a, __m128d b) { return _mm_max_pd(a, b); };
  __m128d f0 = _mm_set1_pd(kNone), s0 = f0, t0 = f0, f1 = f0, s1 = f0, t1 = f0;
  for (std::size_t k = 0; k < count; k += kLanes) {
    keep_smallest(_mm_loadu_pd(keys + k), f0, s0, t0, min2, max2);
    keep_smallest(_mm_loadu_pd(keys + k + 2), f1, s1, t1, min2, max2);
  }
  _mm_storeu_pd(first, f0), _mm_storeu_pd(first + 2, f1);
  _mm_storeu_pd(second, s0), _mm_storeu_pd(second + 2, s1);
  _mm_storeu_pd(third, t0), _mm_storeu_pd(third + 2, t1);
#else
  for (std::size_t l = 0; l < kLanes; ++l) first[l] = second[l] = third[l] = kNone;
  for (std::size_t k = 0; k < count; k += kLanes)
    for (std::size_t l = 0; l < kLanes; ++l) keep_smallest(keys[k + l], first[l], second[l], third[l], min_of, max_of);
#endif
  double a = first[0], b = second[0], c = third[0];
  for (std::size_t l = 1; l < kLanes; ++l) {
    keep_smallest(first[l], a, b, c, min_of, max_of);
    keep_smallest(second[l], a, b, c, min_of, max_of);
    keep_smallest(third[l], a, b, c, min_of, max_of);
  }
  return {a, b, c};
}

#if SSPC_WINDOW_AVX2
#define SSPC_AVX2 __attribute__((target("avx2,fma")))

// keep_smallest() on four lanes.
SSPC_AVX2 inline void keep_smallest4(__m256d key, __m256d& first, __m256d& second, __m256d& third) {
  const __m256d a = _mm256_min_pd(first, key);
  key = _mm256_max_pd(first, key);
  const __m256d b = _mm256_min_pd(second, key);
  key = _mm256_max_pd(second, key);
  first = a;
  second = b;
  third = _mm256_min_pd(third, key);
}

// The keys of window slots k to k + 3 of point i's full window.
SSPC_AVX2 inline __m256d window_keys4(const double* x, const double* y, const double* z, __m256d xi, __m256d yi,
                                      __m256d zi, std::size_t k) {
  const __m256d dx = _mm256_sub_pd(_mm256_loadu_pd(x + k), xi);
  const __m256d dy = _mm256_sub_pd(_mm256_loadu_pd(y + k), yi);
  const __m256d dz = _mm256_sub_pd(_mm256_loadu_pd(z + k), zi);
  // Fused: every product and sum is an exact integer, so rounding once or
  // twice gives the same keys.
  const __m256d d = _mm256_fmadd_pd(dx, dx, _mm256_fmadd_pd(dy, dy, _mm256_mul_pd(dz, dz)));
  return _mm256_fmadd_pd(d, _mm256_set1_pd(kAgeSlots), _mm256_loadu_pd(kWindowAges.age + k));
}

// The three smallest keys of the full window before point i (i >= kWindow),
// ascending: window_keys() and three_smallest() in one pass, four keys to a
// vector and two vectors to a step, the keys never stored. The same exact
// integers in doubles, so the same keys and the same three.
SSPC_AVX2 std::array<double, 3> three_nearest_avx2(const OrderedLattice& lattice, std::size_t i) {
  constexpr std::size_t kWindow = CodingOrder::kWindow;
  const double* x = lattice.x.data() + (i - kWindow);
  const double* y = lattice.y.data() + (i - kWindow);
  const double* z = lattice.z.data() + (i - kWindow);
  const __m256d xi = _mm256_set1_pd(lattice.x[i]), yi = _mm256_set1_pd(lattice.y[i]), zi = _mm256_set1_pd(lattice.z[i]);
  const __m256d none = _mm256_set1_pd(std::numeric_limits<double>::infinity());
  __m256d f0 = none, s0 = none, t0 = none, f1 = none, s1 = none, t1 = none;
  for (std::size_t k = 0; k < kWindow; k += 8) {
    keep_smallest4(window_keys4(x, y, z, xi, yi, zi, k), f0, s0, t0);
    keep_smallest4(window_keys4(x, y, z, xi, yi, zi, k + 4), f1, s1, t1);
  }
  // The second set's three into the first's, lane by lane.
  keep_smallest4(f1, f0, s0, t0);
  keep_smallest4(s1, f0, s0, t0);
  keep_smallest4(t1, f0, s0, t0);
  double first[4], second[4], third[4];
  _mm256_storeu_pd(first, f0), _mm256_storeu_pd(second, s0), _mm256_storeu_pd(third, t0);
  double a = first[0], b = second[0], c = third[0];
  for (std::size_t l = 1; l < 4; ++l) {
    keep_smallest(first[l], a, b, c, min_of, max_of);
    keep_smallest(second[l], a, b, c, min_of, max_of);
    keep_smallest(third[l], a, b, c, min_of, max_of);
  }
  return {a, b, c};
}

bool has_avx2() { return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"); }
#endif

// The three smallest keys of the window before point i, ascending (fewer
// than three only while i < 3, the rest infinite).
std::array<double, 3> three_nearest(const OrderedLattice& lattice, std::size_t i, bool avx2, double* keys) {
  constexpr std::size_t kWindow = CodingOrder::kWindow;
#if SSPC_WINDOW_AVX2
  if (avx2 && i >= kWindow) return three_nearest_avx2(lattice, i);
#else
  (void)avx2;
#endif
  const std::size_t window = i > kWindow ? kWindow : i;
  return three_smallest(keys, window_keys(lattice, i, window, keys));
}

// The weights of predictors at these squared distances, nearest first.
PredictorWeights weights_of(std::span<const std::uint64_t> distances) {
  PredictorWeights w;
  for (std::size_t k = 0; k < distances.size(); ++k) {
    const double weight = predictor_weight(distances[k]);
    if (k > 0) w.inverse_distance[k - 1] = weight;
    w.total += weight;
  }
  if (!distances.empty()) w.inverse_total = 1.0 / w.total;
  return w;
}

// The predictors of points [begin, end) in coding order: up to
// kMaxNeighbours of the kWindow points before each.
void search_predictors(const OrderedLattice& lattice, std::size_t begin, std::size_t end, Predictor* predictors,
                       std::uint8_t* counts, PredictorWeights* weights) {
  constexpr std::size_t kMaxNeighbours = CodingOrder::kMaxNeighbours;
  constexpr std::size_t kWindow = CodingOrder::kWindow;
  static_assert(kMaxNeighbours == 3);
#if SSPC_WINDOW_AVX2
  const bool avx2 = has_avx2();
#else
  const bool avx2 = false;
#endif
  double keys[kWindow];
  for (std::size_t i = begin > 1 ? begin : 1; i < end; ++i) {
    const std::size_t window = i > kWindow ? kWindow : i;
    const std::array<double, 3> smallest = three_nearest(lattice, i, avx2, keys);
    const std::size_t count = std::min(window, kMaxNeighbours);
    Predictor* best = &predictors[kMaxNeighbours * i];
    // A key is a whole number under 2^52, so its integer holds the distance
    // above its eight bits of age (std::floor takes a long sequence where
    // the build targets plain x86-64).
    std::uint64_t distances[kMaxNeighbours];
    for (std::size_t s = 0; s < count; ++s) {
      const auto key = static_cast<std::uint64_t>(smallest[s]);
      best[s] = {static_cast<std::uint32_t>(i - (key & (kAgeSlotCount - 1)))};
      distances[s] = key >> kAgeBits;
    }
    counts[i] = static_cast<std::uint8_t>(count);
    weights[i] = weights_of({distances, count});
  }
}

using KeyedPoint = std::pair<std::uint64_t, std::uint32_t>;

// Pairs (Morton code, i) made in the order of i, sorted as std::sort sorts
// them (by code, then i): a stable radix sort of the codes, six passes of
// 11 bits (the codes have 63), in linear time; a pass whose digit every code
// shares is skipped. It took a fifth of the std::sort's time on a tile.
void sort_by_code(std::vector<KeyedPoint>& keyed) {
  constexpr int kDigitBits = 11;
  constexpr int kPasses = (3 * CodingOrder::kLatticeBits + kDigitBits - 1) / kDigitBits;
  constexpr std::size_t kDigits = std::size_t{1} << kDigitBits;
  std::vector<std::uint32_t> start(kPasses * kDigits, 0);
  for (const KeyedPoint& e : keyed)
    for (int pass = 0; pass < kPasses; ++pass) ++start[pass * kDigits + ((e.first >> (pass * kDigitBits)) & (kDigits - 1))];
  std::vector<KeyedPoint> sorted(keyed.size());
  for (int pass = 0; pass < kPasses; ++pass) {
    std::uint32_t* first = &start[pass * kDigits];
    if (std::find(first, first + kDigits, static_cast<std::uint32_t>(keyed.size())) != first + kDigits) continue;
    std::uint32_t sum = 0;
    for (std::size_t d = 0; d < kDigits; ++d) sum += std::exchange(first[d], sum);
    const int shift = pass * kDigitBits;
    for (const KeyedPoint& e : keyed) sorted[first[(e.first >> shift) & (kDigits - 1)]++] = e;
    keyed.swap(sorted);
  }
}

}  // namespace

CodingOrder::CodingOrder(std::span<const double> xyz, const PieceRunner& run) {
  if (xyz.size() % 3 != 0 || xyz.size() / 3 >= std::numeric_limits<std::uint32_t>::max()) {
    throw Error(ErrorCode::InvalidArgument,
                "attribute coding order: " + std::to_string(xyz.size()) + " coordinates");
  }
  const std::size_t n = xyz.size() / 3;
  // The lattice in coding order, its other forms freed before the
  // predictors take their room: a tile's peak memory is paid in page faults.
  OrderedLattice ordered;
  {
    const std::vector<LatticePoint> cells = lattice_points(xyz, run);
    std::vector<KeyedPoint> keyed(n);
    const ItemPieces pieces{n, kPiecePoints};
    run_pieces(run, pieces.count(), [&](std::size_t p) {
      for (std::size_t i = pieces.begin(p); i < pieces.end(p); ++i) {
        const LatticePoint& c = cells[i];
        keyed[i] = {morton_encode(c.cell[0], c.cell[1], c.cell[2]), static_cast<std::uint32_t>(i)};
      }
    });
    sort_by_code(keyed);
    order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) order_[i] = keyed[i].second;
    std::vector<KeyedPoint>().swap(keyed);
    ordered = ordered_lattice(cells, order_, run);
  }
  predictor_count_.assign(n, 0);
  predictors_.assign(kMaxNeighbours * n, Predictor{});
  weights_.assign(n, PredictorWeights{});
  // Each point's search reads the ordered points only: pieces are independent.
  const ItemPieces pieces{n, kPiecePoints};
  run_pieces(run, pieces.count(), [&](std::size_t p) {
    search_predictors(ordered, pieces.begin(p), pieces.end(p), predictors_.data(), predictor_count_.data(),
                      weights_.data());
  });
}

CodingOrder CodingOrder::in_sequence(std::size_t n) {
  if (n >= std::numeric_limits<std::uint32_t>::max())
    throw Error(ErrorCode::InvalidArgument, "attribute coding order: " + std::to_string(n) + " points");
  CodingOrder c;
  c.order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) c.order_[i] = static_cast<std::uint32_t>(i);
  c.predictor_count_.assign(n, 0);
  c.predictors_.assign(kMaxNeighbours * n, Predictor{});
  c.weights_.assign(n, PredictorWeights{});
  constexpr std::uint64_t kDistances[kMaxNeighbours] = {1, 4, 9};
  for (std::size_t i = 1; i < n; ++i) {
    const std::size_t count = std::min(i, kMaxNeighbours);
    for (std::size_t k = 0; k < count; ++k) c.predictors_[kMaxNeighbours * i + k] = {static_cast<std::uint32_t>(i - 1 - k)};
    c.predictor_count_[i] = static_cast<std::uint8_t>(count);
    c.weights_[i] = weights_of({kDistances, count});
  }
  return c;
}

}  // namespace sspc::engine
