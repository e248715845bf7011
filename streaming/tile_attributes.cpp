#include "streaming/tile_attributes.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <optional>

#include <tbb/parallel_invoke.h>

#include "engine/attributes/attribute_coder.hpp"
#include "engine/attributes/attribute_transfer.hpp"
#include "engine/attributes/coding_order.hpp"
#include "error/error.hpp"
#include "streaming/priority_jobs.hpp"
#include "streaming/seed_chunks.hpp"

namespace sspc::streaming {
namespace {

// The finest steps, which each tile coarsens to what its resampling holds:
// an integer field's own unit; a float's 2^16th of the power of two at or
// above its peak; a microsecond of GPS time.
constexpr double kLevelsBelowPeak = 65536;
constexpr double kGpsTimeStep = 1e-6;
constexpr double kQuantizationShare = 0.5;
// Kept points: a float's finest step is 2^-61 of the power of two at or
// above its peak, so every value down to 2^-8 of the peak (2^-37 for a
// float32) is a whole number of steps, under the coder's 2^61.
// Each tile then codes within the coarsest power-of-two multiple of that
// step which all its values are whole numbers of (integers stored times 256,
// such as 8-bit colour in 16-bit fields, within 256): exact either way.
constexpr int kExactStepBits = 61;

engine::AttributeCoding coding_of(const io::StoredAttribute& a) {
  engine::AttributeCoding c;
  c.kind = a.field.kind == io::AttributeKind::Categorical ? engine::AttributeKind::Categorical
                                                          : engine::AttributeKind::Continuous;
  c.step = a.field.kind == io::AttributeKind::Categorical ? 1.0 : a.step;
  return c;
}

}  // namespace

namespace {
double power_of_two_above(double peak) {
  return peak > 0 && std::isfinite(peak) ? std::exp2(std::ceil(std::log2(peak))) : 1.0;
}
}  // namespace

double default_attribute_step(const io::AttributeField& field, double peak) {
  if (field.name == "gps_time") return kGpsTimeStep;
  return io::is_integer(field.type) ? 1.0 : power_of_two_above(peak) / kLevelsBelowPeak;
}

double exact_attribute_step(const io::AttributeField& field, double peak) {
  return io::is_integer(field.type) ? 1.0 : std::ldexp(power_of_two_above(peak), -kExactStepBits);
}

std::vector<io::StoredAttribute> plan_attributes(const std::vector<io::AttributeField>& fields,
                                                 const std::vector<double>& peaks,
                                                 const std::map<std::string, double>& steps, bool kept) {
  std::map<std::string, double> given;
  for (const auto& [name, step] : steps) {
    if (!(std::isfinite(step) && step > 0))
      throw Error(ErrorCode::InvalidArgument, "--attribute-step " + name + ": the step must be finite and positive");
    if (name == "rgb") {
      for (const char* c : {"red", "green", "blue"}) given[c] = step;
    } else {
      given[io::canonical_attribute_name(name)] = step;
    }
  }
  std::vector<io::StoredAttribute> out;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    io::StoredAttribute a;
    a.field = fields[i];
    a.coder = static_cast<std::uint8_t>(io::AttributeCoder::Resampled);
    if (a.field.kind == io::AttributeKind::Continuous) {
      const auto g = given.find(a.field.name);
      const double peak = i < peaks.size() ? peaks[i] : 0;
      const double fallback = kept ? exact_attribute_step(a.field, peak) : default_attribute_step(a.field, peak);
      a.step = g != given.end() ? g->second : fallback;
      // A step the user gives is kept in every tile; the default is the
      // finest, each tile coarsening it to what its resampling can hold or,
      // for kept points, to the coarsest its values are whole multiples of.
      a.adaptive = g == given.end();
      if (g != given.end()) given.erase(g);
    }
    out.push_back(std::move(a));
  }
  for (const auto& [name, step] : given)
    throw Error(ErrorCode::InvalidArgument, "--attribute-step " + name +
                                                ": the input has no continuous attribute of that name");
  return out;
}

namespace {

// Red and blue are predicted from green's residuals when all three are
// there: colour channels move together.
struct ColourRoles {
  std::optional<std::size_t> green;
  std::vector<bool> follows_green;  // per attribute
};

ColourRoles colour_roles(const std::vector<io::StoredAttribute>& stored) {
  ColourRoles roles;
  roles.follows_green.assign(stored.size(), false);
  std::optional<std::size_t> red, green, blue;
  for (std::size_t a = 0; a < stored.size(); ++a) {
    if (stored[a].field.kind != io::AttributeKind::Continuous) continue;
    if (stored[a].field.name == "red") red = a;
    if (stored[a].field.name == "green") green = a;
    if (stored[a].field.name == "blue") blue = a;
  }
  if (!(red && green && blue)) return roles;
  roles.green = green;
  roles.follows_green[*red] = roles.follows_green[*blue] = true;
  return roles;
}

double tile_step(const io::StoredAttribute& a, std::uint8_t exponent) { return std::ldexp(a.step, exponent); }

// The exponent k of the coarsest step a.step * 2^k whose noise stays within
// half of what giving each decoded point its nearest input's value costs
// (engine::suggested_step): precision the resampled geometry cannot hold is
// not paid for. On autzen, half against an eighth: intensity 23.7 against
// 24.7 dB (the nearest value's 21.7 dB) for 25 KB against 35 KB, colour
// luma 38.8 against 40.1 dB (37.5 dB); a whole share put intensity 0.7 dB
// below the nearest value's (docs/results.md).
std::uint8_t adaptive_exponent(const io::StoredAttribute& a, const engine::AttributeTransfer& transfer,
                               std::span<const double> values) {
  if (!a.adaptive) return 0;
  const std::vector<double> nearest = transfer.categorical(values);
  const double mse = transfer.measure(nearest, values).mse();
  const double step = engine::suggested_step(a.step, mse, kQuantizationShare);
  const int k = static_cast<int>(std::lround(std::log2(step / a.step)));
  return static_cast<std::uint8_t>(std::clamp(k, 0, static_cast<int>(io::kMaxStepExponent)));
}

// How a tile's decoded points get each attribute's values, and the step
// exponent they are coded with.
struct TileValues {
  std::vector<double> values;  // one per decoded point
  std::uint8_t exponent = 0;
};
using ValuesOf = std::function<TileValues(std::size_t attribute)>;

// The coding orders a tile's streams may use: the spatial one of the
// decoded positions and, for kept points in input order, that order itself.
// Such a tile's streams then begin with a byte naming theirs (StreamOrder).
struct TileOrders {
  engine::CodingOrder spatial;
  std::optional<engine::CodingOrder> sequence;
};

enum class StreamOrder : std::uint8_t { Spatial = 0, Sequence = 1 };

TileOrders tile_orders(std::span<const double> decoded_xyz, bool in_sequence) {
  TileOrders orders{engine::CodingOrder(decoded_xyz, parallel_pieces()), std::nullopt};
  if (in_sequence) orders.sequence = engine::CodingOrder::in_sequence(decoded_xyz.size() / 3);
  return orders;
}

// The stream of one attribute: in the spatial order, or in the order that
// codes it smaller, prefixed with its name, when there are two.
// A reference's residuals, when it has them, are those of the spatial order.
std::vector<std::uint8_t> encode_stream(const engine::AttributeCoding& coding, const TileOrders& orders,
                                        std::span<const double> values, const engine::AttributeReference& reference) {
  std::vector<std::uint8_t> best = engine::encode_attribute(coding, orders.spatial, values, reference);
  if (!orders.sequence) return best;
  engine::AttributeReference own_order = reference;
  own_order.residuals = {};
  std::vector<std::uint8_t> in_sequence = engine::encode_attribute(coding, *orders.sequence, values, own_order);
  const bool sequence = in_sequence.size() < best.size();
  if (sequence) best.swap(in_sequence);
  best.insert(best.begin(), static_cast<std::uint8_t>(sequence ? StreamOrder::Sequence : StreamOrder::Spatial));
  return best;
}

// A section of an empty stream per attribute, for a tile of no points.
std::vector<std::uint8_t> empty_section(const std::vector<io::StoredAttribute>& stored) {
  std::vector<io::CodedAttributeStream> streams(stored.size());
  for (std::size_t a = 0; a < stored.size(); ++a) streams[a].attribute = a;
  return io::encode_attribute_section(streams);
}

// Green first, then the continuous attributes and the categorical ones,
// each kind in the file's order; red and blue wait for green, which then
// releases them. A continuous stream takes the longer (its trials code
// four schemes), a constant one almost no time.
PriorityJobs coding_jobs(const std::vector<io::StoredAttribute>& stored, const ColourRoles& roles,
                         const std::vector<bool>& constant) {
  PriorityJobs jobs;
  jobs.releases.resize(stored.size());
  const auto rank = [&](std::size_t a) {
    if (roles.green && a == *roles.green) return 0;
    if (constant[a]) return 3;
    return stored[a].field.kind == io::AttributeKind::Continuous ? 1 : 2;
  };
  for (std::size_t a = 0; a < stored.size(); ++a) {
    if (roles.follows_green[a])
      jobs.releases[*roles.green].push_back(a);
    else
      jobs.ready.push_back(a);
  }
  std::stable_sort(jobs.ready.begin(), jobs.ready.end(), [&](std::size_t a, std::size_t b) { return rank(a) < rank(b); });
  return jobs;
}

// One stream per attribute on the decoded points, in `orders` (built from
// them). `constant`: per attribute, whether every decoded point holds one
// value (what the jobs' order knows of their cost).
std::vector<std::uint8_t> code_section(const std::vector<io::StoredAttribute>& stored, const TileOrders& orders,
                                       const ValuesOf& values_of, const std::vector<bool>& constant) {
  std::vector<io::CodedAttributeStream> streams(stored.size());
  for (std::size_t a = 0; a < stored.size(); ++a) streams[a].attribute = a;
  const ColourRoles roles = colour_roles(stored);
  std::vector<std::vector<double>> given(stored.size());
  std::vector<engine::AttributeCoding> codings(stored.size());
  std::vector<std::int64_t> green_residuals;  // in the spatial order, red and blue's shared reference
  const auto code = [&](std::size_t a) {
    const bool categorical = stored[a].field.kind == io::AttributeKind::Categorical;
    codings[a] = coding_of(stored[a]);
    TileValues v = values_of(a);
    given[a] = std::move(v.values);
    streams[a].step_exponent = categorical ? 0 : v.exponent;
    codings[a].step = categorical ? 1.0 : tile_step(stored[a], streams[a].step_exponent);
    engine::AttributeReference reference;
    if (roles.follows_green[a]) reference = {codings[*roles.green], given[*roles.green], green_residuals};
    streams[a].bytes = encode_stream(codings[a], orders, given[a], reference);
    // Only green's values are read again (red and blue's reference): the
    // others go now, so a tile holds a few value arrays, not one per field.
    if (!(roles.green && a == *roles.green)) std::vector<double>().swap(given[a]);
  };
  // Green first: red and blue are predicted from it.
  run_priority_jobs(coding_jobs(stored, roles, constant), [&](std::size_t a) {
    code(a);
    if (roles.green && a == *roles.green)
      green_residuals = engine::reference_residuals(orders.spatial, {codings[a], given[a]});
  });
  for (std::size_t a = 0; a < stored.size(); ++a)
    if (streams[a].bytes.empty()) throw Error(ErrorCode::Internal, "tile attributes: coding was cancelled");
  return io::encode_attribute_section(streams);
}

void check_fields(const std::vector<io::StoredAttribute>& stored, const io::PointBlock& input, std::size_t own) {
  if (input.attributes.field_count() != stored.size() || own > input.size())
    throw Error(ErrorCode::Internal, "tile attributes: the points carry other attributes than the file");
}

// The exponent k (at most kMaxStepExponent) of the coarsest step
// a.step * 2^k of which every value is a whole multiple: the values then
// decode exactly. 0 when one is finer than a.step itself (it is rounded to
// it) or the attribute is not adaptive.
std::uint8_t exact_exponent(const io::StoredAttribute& a, std::span<const double> values) {
  if (!a.adaptive) return 0;
  int k = io::kMaxStepExponent;
  for (double v : values) {
    const double q = v / a.step;
    if (!(std::fabs(q) <= static_cast<double>(engine::kMaxQuantisedMagnitude)) || q != std::floor(q)) return 0;
    const auto whole = static_cast<std::uint64_t>(std::llabs(static_cast<long long>(q)));
    if (whole != 0) k = std::min(k, std::countr_zero(whole));
    if (k == 0) return 0;
  }
  return static_cast<std::uint8_t>(k);
}

// Per attribute, the value all `own` first points of `input` hold, if they
// hold one.
std::vector<std::optional<double>> shared_values(const io::PointBlock& input, std::size_t own) {
  std::vector<std::optional<double>> shared(input.attributes.field_count());
  for (std::size_t a = 0; a < shared.size() && own > 0; ++a) {
    // A folded column knows its value without a scan.
    if (const std::optional<double> folded = input.attributes.folded_value(a)) {
      shared[a] = folded;
      continue;
    }
    const std::vector<double> values = input.attributes.column_values(a, own);
    if (std::all_of(values.begin(), values.end(), [&](double v) { return v == values[0]; })) shared[a] = values[0];
  }
  return shared;
}

}  // namespace

std::optional<std::vector<std::uint8_t>> encode_uniform_tile_attributes(const std::vector<io::StoredAttribute>& stored,
                                                                        const io::PointBlock& input, std::size_t own) {
  check_fields(stored, input, own);
  const std::vector<std::optional<double>> shared = shared_values(input, own);
  std::vector<io::CodedAttributeStream> streams(stored.size());
  for (std::size_t a = 0; a < stored.size(); ++a) {
    if (!shared[a]) return std::nullopt;
    // The step exponent stays 0, as the transfer path leaves it for a
    // shared value: the same bytes either way.
    streams[a].attribute = a;
    streams[a].bytes = engine::encode_uniform_attribute(coding_of(stored[a]), *shared[a]);
  }
  return io::encode_attribute_section(streams);
}

std::vector<std::uint8_t> encode_tile_attributes(const std::vector<io::StoredAttribute>& stored,
                                                 std::span<const double> decoded_xyz, const io::PointBlock& input,
                                                 std::size_t own) {
  check_fields(stored, input, own);
  if (decoded_xyz.empty()) return empty_section(stored);
  // A value every input point shares is every decoded point's (LAS files
  // carry many such fields): no transfer to make, and none to build when
  // every attribute of the tile is so.
  const std::vector<std::optional<double>> shared = shared_values(input, own);
  std::vector<bool> constant(stored.size());
  for (std::size_t a = 0; a < stored.size(); ++a) constant[a] = shared[a].has_value();
  // The transfer and the coding order read the points alone: side by side.
  std::optional<engine::AttributeTransfer> transfer;
  std::optional<TileOrders> orders;
  tbb::parallel_invoke(
      [&] {
        if (std::any_of(shared.begin(), shared.end(), [](const auto& v) { return !v; }))
          transfer.emplace(decoded_xyz, std::span<const double>(input.xyz).first(3 * own), parallel_pieces());
      },
      [&] { orders.emplace(tile_orders(decoded_xyz, false)); });
  const std::size_t decoded_count = decoded_xyz.size() / 3;
  return code_section(stored, *orders, [&](std::size_t a) {
    TileValues v;
    if (shared[a]) {
      v.values.assign(decoded_count, *shared[a]);
      return v;
    }
    const std::vector<double> values = input.attributes.column_values(a, own);
    if (stored[a].field.kind == io::AttributeKind::Categorical) {
      v.values = transfer->categorical_balanced(values);
    } else {
      v.exponent = adaptive_exponent(stored[a], *transfer, values);
      v.values = transfer->continuous(values);
    }
    return v;
  }, constant);
}

std::vector<std::uint8_t> encode_kept_attributes(const std::vector<io::StoredAttribute>& stored,
                                                 std::span<const double> decoded_xyz, const io::PointBlock& input,
                                                 std::span<const std::uint32_t> order, bool in_sequence) {
  check_fields(stored, input, order.size());
  if (decoded_xyz.size() != 3 * order.size())
    throw Error(ErrorCode::Internal, "tile attributes: a kept tile decodes to other points than its own");
  if (decoded_xyz.empty()) return empty_section(stored);
  return code_section(stored, tile_orders(decoded_xyz, in_sequence), [&](std::size_t a) {
    TileValues v;
    v.values.resize(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) v.values[i] = input.attributes.get(a, order[i]);
    if (stored[a].field.kind == io::AttributeKind::Continuous) v.exponent = exact_exponent(stored[a], v.values);
    return v;
  }, std::vector<bool>(stored.size(), false));
}

void decode_tile_attributes(const std::vector<io::StoredAttribute>& stored, const std::vector<std::size_t>& wanted,
                            std::span<const std::uint8_t> section, std::span<const double> decoded_xyz,
                            io::AttributeTable& out, const std::string& context, bool in_sequence) {
  const std::size_t n = decoded_xyz.size() / 3;
  out.resize(n);
  if (wanted.empty()) return;
  for (std::size_t w : wanted)
    if (stored[w].coder != static_cast<std::uint8_t>(io::AttributeCoder::Resampled))
      throw Error(ErrorCode::VersionUnsupported, context + ": attribute " + stored[w].field.name +
                                                     " is coded with coder " + std::to_string(stored[w].coder) +
                                                     ", which this build does not know");
  const std::vector<io::AttributeStream> streams = io::parse_attribute_section(section, stored, context);
  std::vector<const io::AttributeStream*> of(stored.size(), nullptr);
  for (const io::AttributeStream& s : streams) of[s.attribute] = &s;
  const ColourRoles roles = colour_roles(stored);
  // Red or blue asked for alone still needs green's values.
  std::vector<bool> needed(stored.size(), false);
  for (std::size_t w : wanted) {
    needed[w] = true;
    if (roles.follows_green[w]) needed[*roles.green] = true;
  }
  for (std::size_t a = 0; a < stored.size(); ++a)
    if (needed[a] && of[a] == nullptr) throw Error(ErrorCode::Corrupted, context + ": no stream for attribute " + stored[a].field.name);
  if (n == 0) return;
  // Each needed stream's coding, order and bytes, and its value when it
  // holds one for every point: a tile whose needed streams all do (constant
  // fields, as LAS files carry many) builds no coding order.
  std::vector<engine::AttributeCoding> codings(stored.size());
  std::vector<StreamOrder> stream_orders(stored.size(), StreamOrder::Spatial);
  std::vector<std::span<const std::uint8_t>> payloads(stored.size());
  std::vector<std::optional<double>> uniform(stored.size());
  bool ordered = false;
  for (std::size_t a = 0; a < stored.size(); ++a) {
    if (!needed[a]) continue;
    const bool categorical = stored[a].field.kind == io::AttributeKind::Categorical;
    codings[a] = coding_of(stored[a]);
    codings[a].step = categorical ? 1.0 : tile_step(stored[a], of[a]->step_exponent);
    const std::string where = context + ": attribute " + stored[a].field.name;
    std::span<const std::uint8_t> bytes = of[a]->bytes;
    if (in_sequence) {
      if (bytes.empty()) throw Error(ErrorCode::Truncated, where + ": no order byte");
      if (bytes[0] > static_cast<std::uint8_t>(StreamOrder::Sequence))
        throw Error(ErrorCode::Corrupted, where + ": unknown coding order " + std::to_string(bytes[0]));
      stream_orders[a] = static_cast<StreamOrder>(bytes[0]);
      bytes = bytes.subspan(1);
    }
    payloads[a] = bytes;
    uniform[a] = engine::uniform_attribute_value(codings[a], bytes, where);
    ordered = ordered || !uniform[a];
  }
  const std::optional<TileOrders> orders =
      ordered ? std::optional<TileOrders>(tile_orders(decoded_xyz, in_sequence)) : std::nullopt;
  // Each attribute goes to its column as soon as it is decoded, so a tile
  // holds one value array per stream in flight, not one per field; green's
  // stays until red and blue, which it predicts, are done.
  std::vector<std::optional<std::size_t>> column_of(stored.size());
  for (std::size_t k = 0; k < wanted.size(); ++k) column_of[wanted[k]] = k;
  std::vector<std::vector<double>> kept_values(stored.size());
  std::vector<std::uint8_t> done(stored.size(), 0);  // bytes: set from several threads
  std::vector<std::int64_t> green_residuals;  // in the spatial order, red and blue's shared reference
  const auto decode = [&](std::size_t a) {
    if (uniform[a]) {
      if (column_of[a]) out.fill(*column_of[a], *uniform[a]);
      if (roles.green && a == *roles.green) kept_values[a].assign(n, *uniform[a]);
      done[a] = 1;
      return;
    }
    engine::AttributeReference reference;
    const bool spatial = stream_orders[a] == StreamOrder::Spatial;
    if (roles.follows_green[a])
      reference = {codings[*roles.green], kept_values[*roles.green],
                   spatial ? std::span<const std::int64_t>(green_residuals) : std::span<const std::int64_t>{}};
    const std::string where = context + ": attribute " + stored[a].field.name;
    const engine::CodingOrder& order = spatial ? orders->spatial : *orders->sequence;
    std::vector<double> values = engine::decode_attribute(codings[a], order, payloads[a], n, where, reference);
    if (column_of[a]) out.set_column(*column_of[a], values);
    if (roles.green && a == *roles.green) kept_values[a] = std::move(values);
    done[a] = 1;
  };
  // Worked out once for red and blue, when one of them needs a coding order.
  bool shared_reference = false;
  for (std::size_t a = 0; a < stored.size(); ++a)
    shared_reference = shared_reference ||
                       (needed[a] && roles.follows_green[a] && !uniform[a] && stream_orders[a] == StreamOrder::Spatial);
  // Green first, ending with red and blue's reference, which it then
  // releases; the others by their bytes, most first (a stream's time goes
  // with its points and its bytes).
  PriorityJobs jobs;
  jobs.releases.resize(stored.size());
  for (std::size_t a = 0; a < stored.size(); ++a) {
    if (!needed[a]) continue;
    if (roles.follows_green[a])
      jobs.releases[*roles.green].push_back(a);
    else
      jobs.ready.push_back(a);
  }
  const auto rank = [&](std::size_t a) {
    return std::pair{!(roles.green && a == *roles.green), uniform[a] ? 0 : payloads[a].size()};
  };
  std::stable_sort(jobs.ready.begin(), jobs.ready.end(), [&](std::size_t a, std::size_t b) {
    const auto ra = rank(a), rb = rank(b);
    return ra.first != rb.first ? ra.first < rb.first : ra.second > rb.second;
  });
  run_priority_jobs(jobs, [&](std::size_t a) {
    decode(a);
    if (shared_reference && roles.green && a == *roles.green)
      green_residuals = engine::reference_residuals(orders->spatial, {codings[a], kept_values[a]});
  });
  // A job that fails elsewhere cancels the loops above, which then skip
  // what they had not begun: say so rather than read what was not made.
  for (std::size_t w : wanted)
    if (!done[w]) throw Error(ErrorCode::Internal, context + ": attribute decoding was cancelled");
}

}  // namespace sspc::streaming
