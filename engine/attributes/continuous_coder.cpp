// Continuous attributes: quantised values predicted from the coding order's
// predictors (and, in scheme 3, from the residual of a reference attribute
// at the same point), residuals range-coded (layout: attribute_coder.hpp).
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "engine/attributes/attribute_coder.hpp"
#include "engine/attributes/attribute_streams.hpp"
#include "engine/attributes/recurring_residuals.hpp"
#include "engine/coding/residual_model.hpp"
#include "engine/coding/byte_stream.hpp"
#include "error/error.hpp"

namespace sspc::engine::attribute_streams {
namespace {

constexpr std::uint64_t kMaxSpan = std::uint64_t{1} << 62;
constexpr int kSpreadContexts = 15;  // 1..15; 0 is "no predictor"
constexpr std::size_t kSpreadSlots = 1 + kSpreadContexts;
constexpr int kReferenceClasses = 4;  // of |reference offset|, scheme 3 only
// Schemes are compared on this many points of the coding order, not all:
// the choice is the encoder's, and a prefix of 16384 points chose as the
// whole did on the shared scans' tiles but for a few bytes.
constexpr std::size_t kTrialPositions = 16384;

// std::llround (halves away from zero) for |x| < 2^63, without the call:
// x - trunc(x) is exact (Sterbenz), so the comparison with one half is.
inline std::int64_t rounded(double x) {
  const auto whole = static_cast<std::int64_t>(x);
  const double fraction = x - static_cast<double>(whole);
  return whole + (fraction >= 0.5) - (fraction <= -0.5);
}

std::int64_t quantised(double v, double step) {
  if (!std::isfinite(v)) {
    throw Error(ErrorCode::InvalidArgument, "attribute coder: non-finite continuous value");
  }
  const double ratio = v / step;
  const double limit = static_cast<double>(kMaxQuantisedMagnitude);
  if (!(std::fabs(ratio) <= limit)) {
    throw Error(ErrorCode::InvalidArgument,
                "attribute coder: value " + std::to_string(v) + " is over 2^61 steps of " + std::to_string(step));
  }
  return rounded(ratio);
}

// The rule of scheme 1 from the predictors' values v[k] (nearest first)
// and their weights, unclamped: the nearest one's value plus the inverse
// squared distance weighted mean of the others' offsets from it.
inline std::int64_t weighted_mean(std::span<const Predictor> preds, const PredictorWeights& w, const std::int64_t* v) {
  const std::int64_t base = v[0];
  if (preds.size() == 1) return base;
  // The nearest one's term, w_0 * 0, adds nothing.
  double sum = 0;
  for (std::size_t k = 1; k < preds.size(); ++k) sum += w.inverse_distance[k - 1] * static_cast<double>(v[k] - base);
  // The decoder waits for this value before the next point's: the product
  // by 1 / total, which does not wait for the values, is within 2^-51 of
  // the quotient, so where it lies further than 2^-40 of its magnitude from
  // a half-integer, the quotient rounds as it does (rounding jumps at
  // half-integers only). Elsewhere, the quotient itself.
  const double mean = sum * w.inverse_total;
  const auto whole = static_cast<double>(static_cast<std::int64_t>(mean));
  const double from_half = std::fabs(std::fabs(mean - whole) - 0.5);
  if (from_half > 0x1p-40 * (std::fabs(mean) + 1)) return base + rounded(mean);
  return base + rounded(sum / w.total);
}

// The weighted prediction of position p from the values of earlier
// positions in qs (the rule of scheme 1), unclamped.
std::int64_t weighted_prediction(const CodingOrder& order, std::size_t p, std::span<const std::int64_t> qs) {
  const std::span<const Predictor> preds = order.predictors(p);
  std::int64_t v[CodingOrder::kMaxNeighbours] = {};
  for (std::size_t k = 0; k < preds.size(); ++k) v[k] = qs[preds[k].position];
  return weighted_mean(preds, order.weights(p), v);
}

// reference_residuals() of a checked reference.
std::vector<std::int64_t> residuals_of_reference(const CodingOrder& order, const AttributeReference& reference) {
  const std::size_t n = order.size();
  std::vector<std::int64_t> ref(n);
  for (std::size_t p = 0; p < n; ++p) ref[p] = quantised(reference.values[order.point(p)], reference.coding.step);
  std::vector<std::int64_t> residuals(n, 0);
  for (std::size_t p = 1; p < n; ++p) residuals[p] = ref[p] - weighted_prediction(order, p, ref);
  return residuals;
}

void check_reference(const CodingOrder& order, const AttributeReference& reference, const std::string& context) {
  if (reference.coding.kind != AttributeKind::Continuous || reference.values.size() != order.size() ||
      !(reference.residuals.empty() || reference.residuals.size() == order.size())) {
    throw Error(ErrorCode::InvalidArgument,
                context + ": the reference attribute must be continuous and have a value per point");
  }
}

// Per position, the reference attribute's own prediction residual in steps
// of the coded attribute: what scheme 3 adds, times its gain, to the
// weighted prediction. Both sides compute it from the reference values
// alone (the values given to its encoder or the ones its decoder
// returned: both quantise to the same integers), or are given it.
std::vector<double> reference_offsets(const CodingOrder& order, const AttributeReference& reference, double step,
                                      const std::string& context) {
  check_reference(order, reference, context);
  std::vector<std::int64_t> computed;
  std::span<const std::int64_t> residuals = reference.residuals;
  if (residuals.empty()) residuals = computed = residuals_of_reference(order, reference);
  const double ratio = reference.coding.step / step;
  std::vector<double> offsets(order.size(), 0.0);
  for (std::size_t p = 1; p < offsets.size(); ++p) offsets[p] = static_cast<double>(residuals[p]) * ratio;
  return offsets;
}

// The prediction rule of a scheme over the quantised values in coding
// order; the encoder and the decoder call predict() and context() on the
// same earlier values.
class Predictions {
 public:
  Predictions(const CodingOrder& order, AttributeScheme scheme, std::int64_t q_min, std::uint64_t q_span,
              std::span<const double> offsets = {}, int gain_sixteenths = 0)
      : order_(order), scheme_(scheme), q_min_(q_min),
        q_max_(q_min + static_cast<std::int64_t>(q_span)),
        fallback_(q_min + static_cast<std::int64_t>(q_span >> 1)),
        offsets_(offsets), gain_(gain_sixteenths / 16.0) {}

  std::int64_t q_min() const { return q_min_; }
  std::int64_t q_max() const { return q_max_; }
  std::size_t context_count() const {
    return scheme_ == AttributeScheme::ContinuousReferenced ? kSpreadSlots * kReferenceClasses : kSpreadSlots;
  }

  // What a point is coded against: its prediction and the context of its
  // residual.
  struct Coded {
    std::int64_t prediction;
    std::size_t context;
  };

  // Position p's, from the values of the earlier positions in qs. One look
  // at its predictors serves both.
  Coded at(std::span<const std::int64_t> qs, std::size_t p) const {
    const std::span<const Predictor> preds = order_.predictors(p);
    if (preds.empty()) return {fallback_, 0};
    std::int64_t v[CodingOrder::kMaxNeighbours];
    std::int64_t lo = qs[preds[0].position], hi = lo;
    for (std::size_t k = 0; k < preds.size(); ++k) {
      v[k] = qs[preds[k].position];
      lo = std::min(lo, v[k]);
      hi = std::max(hi, v[k]);
    }
    const int width = std::bit_width(static_cast<std::uint64_t>(hi - lo));
    const std::size_t spread = 1 + static_cast<std::size_t>(std::min(width, kSpreadContexts - 1));
    if (scheme_ == AttributeScheme::ContinuousNearest || scheme_ == AttributeScheme::ContinuousRecurring)
      return {v[0], spread};
    const std::int64_t prediction = std::clamp(weighted_mean(preds, order_.weights(p), v), q_min_, q_max_);
    if (scheme_ != AttributeScheme::ContinuousReferenced) return {prediction, spread};
    // Clamped first: the offset is at most 2^62 steps of the reference.
    const double shift = std::clamp(gain_ * offsets_[p], -0x1p62, 0x1p62);
    const double magnitude = std::min(std::fabs(gain_ * offsets_[p]), 1e6);
    const int klass =
        std::min(static_cast<int>(std::bit_width(static_cast<std::uint64_t>(magnitude + 0.5))), kReferenceClasses - 1);
    return {std::clamp<std::int64_t>(prediction + rounded(shift), q_min_, q_max_),
            spread + kSpreadSlots * static_cast<std::size_t>(klass)};
  }

 private:
  const CodingOrder& order_;
  AttributeScheme scheme_;
  std::int64_t q_min_, q_max_, fallback_;
  std::span<const double> offsets_;
  double gain_;
};

// One scheme's stream being written: its head, then the residuals of the
// positions in coding order, which may stop and go on. The trials code a
// prefix of the order with each scheme, and the chosen one goes on from
// where its trial stopped: the coder is sequential, so its bytes are those
// of coding every position at once.
class ResidualStream {
 public:
  ResidualStream(const Predictions& rule, AttributeScheme scheme, int gain_sixteenths) : rule_(rule) {
    head_.write_u8(static_cast<std::uint8_t>(scheme));
    head_.write_signed_varint(rule.q_min());
    head_.write_varint(static_cast<std::uint64_t>(rule.q_max() - rule.q_min()));
    if (scheme == AttributeScheme::ContinuousReferenced) head_.write_u8(static_cast<std::uint8_t>(gain_sixteenths));
    if (scheme == AttributeScheme::ContinuousRecurring)
      recurring_.emplace(rule.context_count());
    else
      models_.resize(rule.context_count());
  }

  // Codes positions from the next one up to `end`. Stops early, returning
  // false, once the bytes settled already reach `limit`: the stream can then
  // no longer come out smaller than a stream of `limit` bytes.
  bool code_until(std::span<const std::int64_t> qs, std::size_t end,
                  std::size_t limit = std::numeric_limits<std::size_t>::max()) {
    constexpr std::size_t kLimitCheckPeriod = 512;
    while (next_ < end) {
      const std::size_t stop = std::min(end, next_ + kLimitCheckPeriod);
      if (recurring_) {
        for (; next_ < stop; ++next_) {
          const Predictions::Coded c = rule_.at(qs, next_);
          recurring_->encode(enc_, qs[next_] - c.prediction, c.context);
        }
      } else {
        for (; next_ < stop; ++next_) {
          const Predictions::Coded c = rule_.at(qs, next_);
          models_[c.context].encode(enc_, qs[next_] - c.prediction);
        }
      }
      if (head_.size() + enc_.emitted_bytes() >= limit) return false;
    }
    return true;
  }

  // The stream of the positions coded so far; coding may go on after.
  std::vector<std::uint8_t> bytes() const {
    std::vector<std::uint8_t> out = head_.bytes();
    const std::vector<std::uint8_t> range_part = RangeEncoder(enc_).finish();
    out.insert(out.end(), range_part.begin(), range_part.end());
    return out;
  }

 private:
  const Predictions& rule_;
  ByteWriter head_;
  RangeEncoder enc_;
  std::vector<ResidualModel> models_;
  std::optional<RecurringResiduals> recurring_;
  std::size_t next_ = 0;
};

// The least-squares gain of the reference offsets on the residuals of the
// weighted prediction, in sixteenths within [-128, 127].
int fitted_gain(const CodingOrder& order, std::span<const std::int64_t> qs, std::span<const double> offsets) {
  double cross = 0, square = 0;
  for (std::size_t p = 1; p < qs.size(); ++p) {
    const double residual = static_cast<double>(qs[p] - weighted_prediction(order, p, qs));
    cross += residual * offsets[p];
    square += offsets[p] * offsets[p];
  }
  if (!(square > 0)) return 0;
  return static_cast<int>(std::clamp(std::round(16 * cross / square), -128.0, 127.0));
}

}  // namespace

std::vector<std::uint8_t> encode_continuous(double step, const CodingOrder& order, std::span<const double> values,
                                            const AttributeReference& reference) {
  const std::size_t n = order.size();
  std::vector<std::int64_t> qs(n);
  for (std::size_t p = 0; p < n; ++p) qs[p] = quantised(values[order.point(p)], step);
  const auto [lo, hi] = std::minmax_element(qs.begin(), qs.end());
  const std::int64_t q_min = *lo;
  const auto q_span = static_cast<std::uint64_t>(*hi - *lo);
  if (q_span == 0) {
    ByteWriter w;
    w.write_u8(static_cast<std::uint8_t>(AttributeScheme::ContinuousConstant));
    w.write_signed_varint(q_min);
    return w.take();
  }
  // Every scheme on the first kTrialPositions of the order (a prefix codes
  // alone: predictors come before), then the smallest on them all.
  const std::span<const std::int64_t> trial = std::span<const std::int64_t>(qs).first(std::min(n, kTrialPositions));
  std::vector<double> offsets;
  int gain = 0;
  if (!reference.values.empty()) {
    offsets = reference_offsets(order, reference, step, "attribute coder");
    gain = fitted_gain(order, qs, offsets);
  }
  const auto rule_of = [&](AttributeScheme scheme) {
    const bool referenced = scheme == AttributeScheme::ContinuousReferenced;
    return Predictions(order, scheme, q_min, q_span, referenced ? std::span<const double>(offsets) : std::span<const double>{},
                       referenced ? gain : 0);
  };
  // A trial stops once it is as large as the smallest so far: it cannot be
  // chosen, and the choice (the first smallest) is the same.
  // Reserved for every scheme: each stream holds a reference to its rule.
  std::vector<Predictions> rules;
  rules.reserve(4);
  std::optional<ResidualStream> chosen;
  std::vector<std::uint8_t> best;  // the chosen one's trial bytes
  for (const AttributeScheme scheme : {AttributeScheme::ContinuousWeighted, AttributeScheme::ContinuousNearest,
                                       AttributeScheme::ContinuousRecurring, AttributeScheme::ContinuousReferenced}) {
    if (scheme == AttributeScheme::ContinuousReferenced && gain == 0) continue;
    const Predictions& rule = rules.emplace_back(rule_of(scheme));
    ResidualStream stream(rule, scheme, scheme == AttributeScheme::ContinuousReferenced ? gain : 0);
    const std::size_t limit = best.empty() ? std::numeric_limits<std::size_t>::max() : best.size();
    if (!stream.code_until(trial, trial.size(), limit)) continue;
    std::vector<std::uint8_t> bytes = stream.bytes();
    if (best.empty() || bytes.size() < best.size()) {
      best = std::move(bytes);
      chosen.emplace(std::move(stream));
    }
  }
  if (trial.size() == n) return best;
  chosen->code_until(qs, n);
  return chosen->bytes();
}

std::vector<double> decode_continuous(double step, const CodingOrder& order, std::span<const std::uint8_t> bytes,
                                      const std::string& context, const AttributeReference& reference) {
  ByteReader r(bytes, context);
  const auto scheme = static_cast<AttributeScheme>(r.read_u8());
  const std::size_t n = order.size();
  std::vector<double> values(n);
  if (scheme == AttributeScheme::ContinuousConstant) {
    const std::int64_t q = r.read_signed_varint();
    if (q < -kMaxQuantisedMagnitude || q > kMaxQuantisedMagnitude) {
      throw Error(ErrorCode::LimitExceeded, context + ": constant value past 2^61 steps");
    }
    r.expect_end();
    std::fill(values.begin(), values.end(), static_cast<double>(q) * step);
    return values;
  }
  if (scheme != AttributeScheme::ContinuousWeighted && scheme != AttributeScheme::ContinuousNearest &&
      scheme != AttributeScheme::ContinuousReferenced && scheme != AttributeScheme::ContinuousRecurring) {
    throw Error(ErrorCode::Corrupted, context + ": unknown continuous attribute scheme " +
                                          std::to_string(static_cast<unsigned>(scheme)));
  }
  const std::int64_t q_min = r.read_signed_varint();
  const std::uint64_t q_span = r.read_varint();
  if (q_span == 0) throw Error(ErrorCode::Corrupted, context + ": value range of zero width outside the constant scheme");
  if (q_span > kMaxSpan || q_min < -kMaxQuantisedMagnitude ||
      q_min > kMaxQuantisedMagnitude - static_cast<std::int64_t>(q_span)) {
    throw Error(ErrorCode::LimitExceeded, context + ": value range past 2^61 steps");
  }
  std::vector<double> offsets;
  int gain = 0;
  if (scheme == AttributeScheme::ContinuousReferenced) {
    gain = static_cast<std::int8_t>(r.read_u8());
    if (gain == 0) throw Error(ErrorCode::Corrupted, context + ": reference gain of zero");
    if (reference.values.empty()) {
      throw Error(ErrorCode::Corrupted, context + ": the stream predicts from a reference attribute and none is given");
    }
    offsets = reference_offsets(order, reference, step, context);
  }
  const Predictions rule(order, scheme, q_min, q_span, offsets, gain);
  std::vector<ResidualModel> models(rule.context_count());
  RecurringResiduals recurring(scheme == AttributeScheme::ContinuousRecurring ? rule.context_count() : 0);
  std::vector<std::int64_t> qs(n);
  RangeDecoder dec(r.read_bytes(r.remaining()), context);
  decode_range_part(dec, [&] {
    for (std::size_t p = 0; p < n; ++p) {
      if (p % kOverrunCheckPeriod == 0 && dec.overrun()) fail_range_part(dec, "stream ends early");
      const Predictions::Coded c = rule.at(qs, p);
      const std::int64_t prediction = c.prediction;
      const std::int64_t residual =
          scheme == AttributeScheme::ContinuousRecurring ? recurring.decode(dec, c.context) : models[c.context].decode(dec);
      if (residual < rule.q_min() - prediction || residual > rule.q_max() - prediction) {
        fail_range_part(dec, "value outside its declared range at point " + std::to_string(p));
      }
      qs[p] = prediction + residual;
    }
  });
  for (std::size_t p = 0; p < n; ++p) values[order.point(p)] = static_cast<double>(qs[p]) * step;
  return values;
}

std::vector<std::int64_t> reference_residuals(const CodingOrder& order, const AttributeReference& reference) {
  check_reference(order, reference, "attribute coder");
  return residuals_of_reference(order, reference);
}

void fail_range_part(const RangeDecoder& decoder, const std::string& what) {
  if (decoder.overrun()) {
    throw Error(ErrorCode::Truncated, decoder.context() + ": stream ends early (" + what + ")");
  }
  decoder.fail(what);
}

}  // namespace sspc::engine::attribute_streams
