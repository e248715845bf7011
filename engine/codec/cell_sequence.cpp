#include "engine/codec/cell_sequence.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <string>
#include <utility>

#include "engine/coding/residual_model.hpp"

namespace sspc::engine {
namespace {

// Cells in input order, each from the one before: along x and y, the step
// from the previous cell less the median of the last five steps; along z,
// below. Contexts: the
// width of the axis's last step; for y also that of x's residual, and for z
// that of x's and y's together (a scanner's steps move together).
class SequenceModels {
 public:
  static constexpr int kStepClasses = 11;
  static constexpr int kCrossClasses[3] = {5, 7, 9};

  explicit SequenceModels(ZPrediction z) : z_(z) {}

  // The predicted step along x or y: the median of the last kSteps (the
  // last one while fewer were seen).
  std::int64_t prediction(int axis) const {
    const auto& s = steps_[axis];
    if (seen_ < kSteps) return seen_ == 0 ? 0 : s[(seen_ - 1) % kSteps];
    std::array<std::int64_t, kSteps> sorted = s;
    std::nth_element(sorted.begin(), sorted.begin() + kSteps / 2, sorted.end());
    return sorted[kSteps / 2];
  }
  // The predicted z step, once x and y are known (ZPrediction).
  std::int64_t z_prediction(std::int64_t x, std::int64_t y) const {
    if (z_ == ZPrediction::Adaptive && median_error_ < nearest_error_) return prediction(2);
    return nearest_z_step(x, y);
  }
  // The step to the z of the nearest in x-y of the last kRecent cells.
  std::int64_t nearest_z_step(std::int64_t x, std::int64_t y) const {
    const std::size_t count = std::min(seen_ + 1, kRecent);
    std::size_t best = seen_ % kRecent;
    std::uint64_t best_d = UINT64_MAX;
    for (std::size_t back = 0; back < count; ++back) {
      const std::size_t slot = (seen_ + kRecent - back) % kRecent;
      const std::uint64_t dx = static_cast<std::uint64_t>(x - recent_[slot][0]);
      const std::uint64_t dy = static_cast<std::uint64_t>(y - recent_[slot][1]);
      const std::uint64_t d = dx * dx + dy * dy;  // wraps only for steps past 2^32, harmlessly
      if (d < best_d) {
        best_d = d;
        best = slot;
      }
    }
    return recent_[best][2] - recent_[seen_ % kRecent][2];
  }
  // The predicted step along `axis`, x and y of the point being known.
  std::int64_t predicted(int axis, std::uint64_t x, std::uint64_t y) const {
    return axis < 2 ? prediction(axis) : z_prediction(static_cast<std::int64_t>(x), static_cast<std::int64_t>(y));
  }
  void start(const DirectCell& first) {
    for (int a = 0; a < 3; ++a) recent_[0][a] = static_cast<std::int64_t>(first[a]);
  }
  // The model for `axis` at a point whose earlier axes had these residuals.
  ResidualModel& model(int axis, const std::array<std::int64_t, 3>& residuals) {
    const std::int64_t last = seen_ == 0 ? 0 : steps_[axis][(seen_ - 1) % kSteps];
    const int step_class = std::min(width(last), kStepClasses - 1);
    int cross = std::min(width(last_x_residual_), kCrossClasses[0] - 1);
    if (axis == 1) cross = std::min(width(residuals[0]), kCrossClasses[1] - 1);
    if (axis == 2) cross = std::min(width(residuals[0]) + width(residuals[1]), kCrossClasses[2] - 1);
    return models_[axis][static_cast<std::size_t>(step_class * kCrossClasses[axis] + cross)];
  }
  void record(const std::array<std::int64_t, 3>& step, std::int64_t x_residual) {
    last_x_residual_ = x_residual;
    const std::size_t last = seen_ % kRecent;
    if (z_ == ZPrediction::Adaptive) {
      const auto miss = [](std::int64_t e) { return e < 0 ? -e : e; };
      // Each predictor's misses, decayed by an eighth a point; saturating,
      // so no cell's step can overflow them.
      const std::int64_t nearest = nearest_z_step(recent_[last][0] + step[0], recent_[last][1] + step[1]);
      nearest_error_ = decayed(nearest_error_, miss(step[2] - nearest));
      median_error_ = decayed(median_error_, miss(step[2] - prediction(2)));
    }
    for (int a = 0; a < 3; ++a) steps_[a][seen_ % kSteps] = step[a];
    ++seen_;
    for (int a = 0; a < 3; ++a) recent_[seen_ % kRecent][a] = recent_[last][a] + step[a];
  }

 private:
  static int width(std::int64_t v) { return std::bit_width(static_cast<std::uint64_t>(v < 0 ? -v : v)); }
  static std::int64_t decayed(std::int64_t sum, std::int64_t miss) {
    constexpr std::int64_t kCap = std::int64_t{1} << 60;
    return std::min(sum - sum / 8 + std::min(miss, kCap), kCap);
  }

  static constexpr std::size_t kSteps = 5;
  static constexpr std::size_t kRecent = 4;
  std::array<std::array<std::int64_t, kSteps>, 3> steps_{};  // per axis, the last at (seen_ - 1) % kSteps
  std::array<std::array<std::int64_t, 3>, kRecent> recent_{};  // cells, the last at seen_ % kRecent
  ZPrediction z_;
  std::int64_t nearest_error_ = 0, median_error_ = 0;  // Adaptive only
  std::size_t seen_ = 0;
  std::int64_t last_x_residual_ = 0;
  std::array<std::vector<ResidualModel>, 3> models_{std::vector<ResidualModel>(kStepClasses * kCrossClasses[0]),
                                                    std::vector<ResidualModel>(kStepClasses * kCrossClasses[1]),
                                                    std::vector<ResidualModel>(kStepClasses * kCrossClasses[2])};
};

// How many cells go between looks at the budget.
constexpr std::size_t kBudgetCheck = 1024;

}  // namespace

std::vector<DirectCell> cells_in_order(std::span<const DirectCell> point_cells, std::span<const std::uint32_t> places,
                                       std::span<const DirectCell> canonical, const DirectWindow& window) {
  const std::size_t n = std::min(point_cells.size(), places.size());
  if (n == 0 || canonical.empty()) return {};
  // The points in place order, through a table as long as the places reach.
  constexpr std::uint32_t kNone = UINT32_MAX;
  const std::uint32_t last_place = *std::max_element(places.begin(), places.begin() + static_cast<std::ptrdiff_t>(n));
  std::vector<std::uint32_t> at_place(std::size_t{last_place} + 1, kNone);
  for (std::size_t j = 0; j < n; ++j) at_place[places[j]] = static_cast<std::uint32_t>(j);
  std::vector<std::uint32_t> in_order;
  in_order.reserve(n);
  for (const std::uint32_t j : at_place)
    if (j != kNone) in_order.push_back(j);
  if (in_order.size() != n) return {};  // places repeat
  // Each point's window code and rank in place order; per distinct code,
  // the first rank, which places that cell.
  struct Key {
    std::uint64_t code;
    std::uint32_t rank;
    bool operator<(const Key& o) const { return code != o.code ? code < o.code : rank < o.rank; }
  };
  std::vector<Key> keys(n);
  for (std::size_t t = 0; t < n; ++t) keys[t] = {window_code(point_cells[in_order[t]], window), static_cast<std::uint32_t>(t)};
  std::sort(keys.begin(), keys.end());
  std::vector<std::uint8_t> first_at_rank(n, 0);  // a cell is met first at this rank
  std::size_t distinct = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (k == 0 || keys[k].code != keys[k - 1].code) {
      first_at_rank[keys[k].rank] = 1;
      ++distinct;
    }
  if (distinct != canonical.size()) return {};
  std::vector<DirectCell> out;
  out.reserve(distinct);
  for (std::size_t t = 0; t < n; ++t)
    if (first_at_rank[t]) out.push_back(point_cells[in_order[t]]);
  return out;
}

bool encode_cell_steps(RangeEncoder& coder, std::span<const DirectCell> cells, ZPrediction z, std::size_t budget) {
  if (cells.empty()) return true;
  SequenceModels models(z);
  models.start(cells[0]);
  for (std::size_t i = 1; i < cells.size(); ++i) {
    if (i % kBudgetCheck == 0 && coder.emitted_bytes() > budget) return false;
    std::array<std::int64_t, 3> step{}, residual{};
    for (int a = 0; a < 3; ++a) {
      step[a] = static_cast<std::int64_t>(cells[i][a]) - static_cast<std::int64_t>(cells[i - 1][a]);
      residual[a] = step[a] - models.predicted(a, cells[i][0], cells[i][1]);
      models.model(a, residual).encode(coder, residual[a]);
    }
    models.record(step, residual[0]);
  }
  return coder.emitted_bytes() <= budget;
}

std::vector<DirectCell> decode_cell_steps(RangeDecoder& decoder, const DirectCell& first, std::size_t count,
                                          std::uint64_t largest, ZPrediction z) {
  std::vector<DirectCell> out;
  if (count == 0) return out;
  SequenceModels models(z);
  models.start(first);
  out.reserve(count);
  out.push_back(first);
  constexpr auto kLargest = static_cast<std::int64_t>(kMaxDirectCell);
  const auto limit = static_cast<std::int64_t>(std::min<std::uint64_t>(largest, kMaxDirectCell));
  for (std::size_t i = 1; i < count; ++i) {
    if (i % 4096 == 0 && decoder.overrun()) decoder.fail("stream ends early");
    std::array<std::int64_t, 3> step{}, residual{};
    DirectCell cell{};
    for (int a = 0; a < 3; ++a) {
      residual[a] = models.model(a, residual).decode(decoder);
      // Every step and prediction lies within +-2^52: a residual past 2^54
      // cannot come from an encoder, and refusing it keeps the sums exact.
      if (residual[a] > 4 * kLargest || residual[a] < -4 * kLargest) decoder.fail("cell step out of range");
      step[a] = models.predicted(a, cell[0], cell[1]) + residual[a];
      const std::int64_t c = static_cast<std::int64_t>(out.back()[a]) + step[a];
      if (c < 0 || c > limit) decoder.fail("cell out of range at point " + std::to_string(i));
      cell[a] = static_cast<std::uint64_t>(c);
    }
    models.record(step, residual[0]);
    out.push_back(cell);
  }
  return out;
}

}  // namespace sspc::engine
