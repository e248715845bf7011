#include "streaming/tile_attributes.hpp"

#include <cmath>

#include <tbb/parallel_for.h>

#include "engine/attributes/attribute_coder.hpp"
#include "engine/attributes/attribute_transfer.hpp"
#include "engine/attributes/coding_order.hpp"
#include "error/error.hpp"

namespace sspc::streaming {
namespace {

// 64 levels below the peak's power of two: the quantization error stays
// far below the error of giving a resampled point its neighbour's value
// (docs/results.md), at a few bits per point.
constexpr double kLevelsBelowPeak = 64;
constexpr double kGpsTimeStep = 1e-5;

engine::AttributeCoding coding_of(const io::StoredAttribute& a) {
  engine::AttributeCoding c;
  c.kind = a.field.kind == io::AttributeKind::Categorical ? engine::AttributeKind::Categorical
                                                          : engine::AttributeKind::Continuous;
  c.step = a.field.kind == io::AttributeKind::Categorical ? 1.0 : a.step;
  return c;
}

}  // namespace

double default_attribute_step(const io::AttributeField& field, double peak) {
  if (field.name == "gps_time") return kGpsTimeStep;
  if (field.name == "scan_angle") return 1;
  const double top = peak > 0 && std::isfinite(peak) ? std::exp2(std::ceil(std::log2(peak))) : 1.0;
  const double step = top / kLevelsBelowPeak;
  return io::is_integer(field.type) ? std::max(1.0, step) : step;
}

std::vector<io::StoredAttribute> plan_attributes(const std::vector<io::AttributeField>& fields,
                                                 const std::vector<double>& peaks,
                                                 const std::map<std::string, double>& steps) {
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
      a.step = g != given.end() ? g->second : default_attribute_step(a.field, i < peaks.size() ? peaks[i] : 0);
      if (g != given.end()) given.erase(g);
    }
    out.push_back(std::move(a));
  }
  for (const auto& [name, step] : given)
    throw Error(ErrorCode::InvalidArgument, "--attribute-step " + name +
                                                ": the input has no continuous attribute of that name");
  return out;
}

std::vector<std::uint8_t> encode_tile_attributes(const std::vector<io::StoredAttribute>& stored,
                                                 std::span<const double> decoded_xyz, const io::PointBlock& input) {
  if (input.attributes.field_count() != stored.size())
    throw Error(ErrorCode::Internal, "tile attributes: the points carry other attributes than the file");
  std::vector<std::pair<std::size_t, std::vector<std::uint8_t>>> streams(stored.size());
  if (decoded_xyz.empty()) {
    for (std::size_t a = 0; a < stored.size(); ++a) streams[a].first = a;
    return io::encode_attribute_section(streams);
  }
  const engine::AttributeTransfer transfer(decoded_xyz, input.xyz);
  const engine::CodingOrder order(decoded_xyz);
  tbb::parallel_for(std::size_t{0}, stored.size(), [&](std::size_t a) {
    std::vector<double> values(input.size());
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = input.attributes.get(a, i);
    const bool categorical = stored[a].field.kind == io::AttributeKind::Categorical;
    const std::vector<double> given = categorical ? transfer.categorical(values) : transfer.continuous(values);
    streams[a] = {a, engine::encode_attribute(coding_of(stored[a]), order, given)};
  });
  return io::encode_attribute_section(streams);
}

void decode_tile_attributes(const std::vector<io::StoredAttribute>& stored, const std::vector<std::size_t>& wanted,
                            std::span<const std::uint8_t> section, std::span<const double> decoded_xyz,
                            io::AttributeTable& out, const std::string& context) {
  const std::size_t n = decoded_xyz.size() / 3;
  out.resize(n);
  if (wanted.empty()) return;
  for (std::size_t w : wanted)
    if (stored[w].coder != static_cast<std::uint8_t>(io::AttributeCoder::Resampled))
      throw Error(ErrorCode::VersionUnsupported, context + ": attribute " + stored[w].field.name +
                                                     " is coded with coder " + std::to_string(stored[w].coder) +
                                                     ", which this build does not know");
  const std::vector<io::AttributeStream> streams = io::parse_attribute_section(section, stored.size(), context);
  std::vector<const io::AttributeStream*> of(stored.size(), nullptr);
  for (const io::AttributeStream& s : streams) of[s.attribute] = &s;
  for (std::size_t w : wanted)
    if (of[w] == nullptr) throw Error(ErrorCode::Corrupted, context + ": no stream for attribute " + stored[w].field.name);
  if (n == 0) return;
  const engine::CodingOrder order(decoded_xyz);
  tbb::parallel_for(std::size_t{0}, wanted.size(), [&](std::size_t k) {
    const io::StoredAttribute& a = stored[wanted[k]];
    const std::vector<double> values =
        engine::decode_attribute(coding_of(a), order, of[wanted[k]]->bytes, n, context + ": attribute " + a.field.name);
    for (std::size_t i = 0; i < n; ++i) out.set(k, i, values[i]);
  });
}

}  // namespace sspc::streaming
