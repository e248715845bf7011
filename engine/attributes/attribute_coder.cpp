#include "engine/attributes/attribute_coder.hpp"

#include <cmath>
#include <string>

#include "engine/attributes/attribute_streams.hpp"
#include "error/error.hpp"

namespace sspc::engine {
namespace {

void check_coding(const AttributeCoding& coding) {
  if (coding.kind != AttributeKind::Continuous && coding.kind != AttributeKind::Categorical) {
    throw Error(ErrorCode::InvalidArgument, "attribute coder: unknown attribute kind " +
                                                std::to_string(static_cast<unsigned>(coding.kind)));
  }
  if (coding.kind == AttributeKind::Continuous && !(std::isfinite(coding.step) && coding.step > 0)) {
    throw Error(ErrorCode::InvalidArgument,
                "attribute coder: quantisation step " + std::to_string(coding.step) + ", expected finite and > 0");
  }
}

}  // namespace

std::vector<std::uint8_t> encode_attribute(const AttributeCoding& coding, const CodingOrder& order,
                                           std::span<const double> values, const AttributeReference& reference) {
  check_coding(coding);
  if (values.size() != order.size()) {
    throw Error(ErrorCode::InvalidArgument, "attribute coder: " + std::to_string(values.size()) +
                                                " values for a coding order of " + std::to_string(order.size()) +
                                                " points");
  }
  if (values.empty()) return {};
  return coding.kind == AttributeKind::Continuous
             ? attribute_streams::encode_continuous(coding.step, order, values, reference)
             : attribute_streams::encode_categorical(order, values);
}

std::vector<double> decode_attribute(const AttributeCoding& coding, const CodingOrder& order,
                                     std::span<const std::uint8_t> bytes, std::size_t point_count,
                                     const std::string& context, const AttributeReference& reference) {
  check_coding(coding);
  if (point_count != order.size()) {
    throw Error(ErrorCode::InvalidArgument, context + ": " + std::to_string(point_count) +
                                                " points for a coding order of " + std::to_string(order.size()));
  }
  if (point_count == 0) {
    if (!bytes.empty()) {
      throw Error(ErrorCode::Corrupted, context + ": " + std::to_string(bytes.size()) + " bytes for no point");
    }
    return {};
  }
  if (bytes.empty()) throw Error(ErrorCode::Truncated, context + ": empty attribute stream");
  return coding.kind == AttributeKind::Continuous
             ? attribute_streams::decode_continuous(coding.step, order, bytes, context, reference)
             : attribute_streams::decode_categorical(order, bytes, context);
}

std::vector<std::int64_t> reference_residuals(const CodingOrder& order, const AttributeReference& reference) {
  check_coding(reference.coding);
  return attribute_streams::reference_residuals(order, reference);
}

std::vector<std::uint8_t> encode_uniform_attribute(const AttributeCoding& coding, double value) {
  // One point codes as every point does when all hold one value.
  return encode_attribute(coding, CodingOrder::in_sequence(1), std::span<const double>(&value, 1));
}

std::optional<double> uniform_attribute_value(const AttributeCoding& coding, std::span<const std::uint8_t> bytes,
                                              const std::string& context) {
  check_coding(coding);
  const auto constant = static_cast<std::uint8_t>(coding.kind == AttributeKind::Continuous
                                                      ? AttributeScheme::ContinuousConstant
                                                      : AttributeScheme::CategoricalConstant);
  if (bytes.empty() || bytes[0] != constant) return std::nullopt;
  return decode_attribute(coding, CodingOrder::in_sequence(1), bytes, 1, context)[0];
}

double suggested_step(double base_step, double transfer_mse, double share) {
  if (!(std::isfinite(base_step) && base_step > 0 && std::isfinite(share) && share > 0)) {
    throw Error(ErrorCode::InvalidArgument, "attribute coder: suggested step needs a finite base step and share > 0");
  }
  double step = base_step;
  if (!(transfer_mse > 0)) return step;
  const double limit = 12 * share * transfer_mse;  // on step^2
  for (int k = 0; k < 20 && (2 * step) * (2 * step) <= limit; ++k) step *= 2;
  return step;
}

const char* attribute_scheme_name(std::uint8_t scheme) {
  switch (static_cast<AttributeScheme>(scheme)) {
    case AttributeScheme::ContinuousConstant: return "continuous constant";
    case AttributeScheme::ContinuousWeighted: return "continuous weighted";
    case AttributeScheme::ContinuousNearest: return "continuous nearest";
    case AttributeScheme::ContinuousReferenced: return "continuous referenced";
    case AttributeScheme::ContinuousRecurring: return "continuous recurring";
    case AttributeScheme::CategoricalConstant: return "categorical constant";
    case AttributeScheme::CategoricalPalette: return "categorical palette";
  }
  return "unknown";
}

}  // namespace sspc::engine
