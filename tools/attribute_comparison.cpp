#include "tools/attribute_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <span>

namespace sspc::tools {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// BT.709 luma weights.
constexpr double kLumaRed = 0.2126;
constexpr double kLumaGreen = 0.7152;
constexpr double kLumaBlue = 0.0722;

double psnr_db(double mse, double peak) {
  if (mse <= 0) return kInf;
  return 10.0 * std::log10(peak * peak / mse);
}

bool is_colour_channel(const std::string& name) {
  return name == "red" || name == "green" || name == "blue";
}

std::vector<double> column_values(const io::AttributeTable& table, std::size_t field) {
  std::vector<double> values(table.size());
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = table.get(field, i);
  return values;
}

double largest(std::span<const double> values) {
  double m = -kInf;
  for (const double v : values) m = std::max(m, v);
  return m;
}

// The three channels of a block, when it has all of them.
struct ColourColumns {
  std::size_t red, green, blue;
};

std::optional<ColourColumns> colour_columns(const io::AttributeTable& table) {
  const auto r = table.find("red"), g = table.find("green"), b = table.find("blue");
  if (!r || !g || !b) return std::nullopt;
  return ColourColumns{*r, *g, *b};
}

std::vector<double> luma(const io::AttributeTable& table, const ColourColumns& c) {
  std::vector<double> y(table.size());
  for (std::size_t i = 0; i < y.size(); ++i)
    y[i] = kLumaRed * table.get(c.red, i) + kLumaGreen * table.get(c.green, i) +
           kLumaBlue * table.get(c.blue, i);
  return y;
}

// 255 when every channel value of the reference fits 8 bits, else 65535.
double colour_peak(const io::AttributeTable& table, const ColourColumns& c) {
  for (const std::size_t f : {c.red, c.green, c.blue})
    for (std::size_t i = 0; i < table.size(); ++i)
      if (table.get(f, i) > 255) return 65535;
  return 255;
}

// Fills the achieved error of TEST's values against REF's, and the ceiling:
// the error when TEST holds its nearest REF values.
void measure_into(AttributeComparison& c, const engine::AttributeTransfer& transfer,
                  std::span<const double> ref_values, std::span<const double> test_values) {
  c.achieved = transfer.measure(test_values, ref_values);
  c.ceiling = transfer.measure(transfer.categorical(ref_values), ref_values);
}

AttributeComparison described(const io::AttributeField& field, AttributePresence presence) {
  AttributeComparison c;
  c.name = field.name;
  c.kind = field.kind;
  c.presence = presence;
  c.measure = field.kind == io::AttributeKind::Categorical ? AttributeMeasure::Agreement
                                                           : AttributeMeasure::Psnr;
  return c;
}

}  // namespace

double AttributeComparison::headline(const engine::TransferError& e) const {
  switch (measure) {
    case AttributeMeasure::Psnr: return psnr_db(e.mse(), peak);
    case AttributeMeasure::Agreement: return e.agreement();
    case AttributeMeasure::Rms: return std::sqrt(e.mse());
  }
  return 0;
}

double AttributeComparison::one_way(double mse, double agreement) const {
  switch (measure) {
    case AttributeMeasure::Psnr: return psnr_db(mse, peak);
    case AttributeMeasure::Agreement: return agreement;
    case AttributeMeasure::Rms: return std::sqrt(mse);
  }
  return 0;
}

// TEST is the transfer's decoded cloud: its forward direction is test->ref.
double AttributeComparison::ref_to_test() const {
  return one_way(achieved.backward_mse, achieved.backward_agreement);
}
double AttributeComparison::test_to_ref() const {
  return one_way(achieved.forward_mse, achieved.forward_agreement);
}

double AttributeComparison::gap() const {
  const double a = value(), c = ceiling_value();
  if (a == c) return 0;  // also when both are infinite
  return measure == AttributeMeasure::Rms ? a - c : c - a;
}

AttributeReport compare_attributes(const io::PointBlock& ref, const io::PointBlock& test) {
  AttributeReport report;
  const io::AttributeTable& ref_table = ref.attributes;
  const io::AttributeTable& test_table = test.attributes;
  if (!ref_table.has_fields() && !test_table.has_fields()) return report;

  // Built only when something is measured: it holds both nearest maps.
  std::optional<engine::AttributeTransfer> transfer;
  const auto shared_transfer = [&]() -> const engine::AttributeTransfer& {
    if (!transfer) transfer.emplace(test.xyz, ref.xyz);
    return *transfer;
  };
  const std::optional<ColourColumns> ref_colour = colour_columns(ref_table);
  const bool shared_colour = ref_colour && colour_columns(test_table);
  const double peak_of_colour = ref_colour ? colour_peak(ref_table, *ref_colour) : 255;

  for (std::size_t f = 0; f < ref_table.field_count(); ++f) {
    const io::AttributeField& field = ref_table.fields()[f];
    const std::optional<std::size_t> t = test_table.find(field.name);
    if (!t) {
      report.attributes.push_back(described(field, AttributePresence::RefOnly));
      continue;
    }
    AttributeComparison c = described(field, AttributePresence::Both);
    const std::vector<double> ref_values = column_values(ref_table, f);
    if (field.kind == io::AttributeKind::Continuous) {
      if (field.name == "gps_time") {
        c.measure = AttributeMeasure::Rms;
      } else {
        c.peak = shared_colour && is_colour_channel(field.name) ? peak_of_colour : largest(ref_values);
        if (!(c.peak > 0)) c.measure = AttributeMeasure::Rms;
      }
    }
    measure_into(c, shared_transfer(), ref_values, column_values(test_table, *t));
    report.attributes.push_back(std::move(c));
  }
  for (const io::AttributeField& field : test_table.fields())
    if (!ref_table.find(field.name)) report.attributes.push_back(described(field, AttributePresence::TestOnly));

  if (shared_colour) {
    AttributeComparison c;
    c.name = "colour";
    c.peak = peak_of_colour;
    measure_into(c, shared_transfer(), luma(ref_table, *ref_colour),
                 luma(test_table, *colour_columns(test_table)));
    report.colour = std::move(c);
  }
  return report;
}

namespace {

// The keys of one measure (see attributes_json).
void add_measures(JsonObjectWriter& json, const AttributeComparison& c) {
  const char* key = c.measure == AttributeMeasure::Psnr        ? "psnr"
                    : c.measure == AttributeMeasure::Agreement ? "agreement"
                                                               : "rms";
  const std::string k(key);
  if (c.measure == AttributeMeasure::Psnr) json.add_number("peak", c.peak);
  json.add_number(k, c.value())
      .add_number(k + "_ceiling", c.ceiling_value())
      .add_number(k + "_ref_to_test", c.ref_to_test())
      .add_number(k + "_test_to_ref", c.test_to_ref())
      .add_number("gap", c.gap());
}

}  // namespace

std::vector<JsonObjectWriter> attributes_json(const AttributeReport& report) {
  std::vector<JsonObjectWriter> out;
  for (const AttributeComparison& c : report.attributes) {
    JsonObjectWriter json;
    json.add_string("name", c.name).add_string("kind", io::attribute_kind_name(c.kind));
    if (c.presence == AttributePresence::Both)
      add_measures(json, c);
    else
      json.add_string("only_in", c.presence == AttributePresence::RefOnly ? "ref" : "test");
    out.push_back(std::move(json));
  }
  return out;
}

JsonObjectWriter colour_json(const AttributeComparison& colour) {
  JsonObjectWriter json;
  json.add_string("name", "luma").add_string("kind", "continuous");
  add_measures(json, colour);
  return json;
}

namespace {

// One measure as table text, with its unit.
std::string format_value(const AttributeComparison& c, double v, bool is_gap = false) {
  char text[48];
  switch (c.measure) {
    case AttributeMeasure::Psnr:
      if (std::isinf(v)) return v > 0 ? "inf dB" : "-inf dB";
      std::snprintf(text, sizeof text, "%.2f dB", v);
      break;
    case AttributeMeasure::Agreement:
      std::snprintf(text, sizeof text, is_gap ? "%.3f pp" : "%.3f %%", 100 * v);
      break;
    case AttributeMeasure::Rms:
      std::snprintf(text, sizeof text, c.name == "gps_time" ? "%.4g s" : "%.4g", v);
      break;
  }
  return text;
}

void print_row(const AttributeComparison& c, const char* label) {
  if (c.presence != AttributePresence::Both) {
    std::printf("%-20s %-12s %14s\n", label, io::attribute_kind_name(c.kind),
                c.presence == AttributePresence::RefOnly ? "only in REF" : "only in TEST");
    return;
  }
  std::printf("%-20s %-12s %14s %14s %14s %14s %14s\n", label, io::attribute_kind_name(c.kind),
              format_value(c, c.value()).c_str(), format_value(c, c.ceiling_value()).c_str(),
              format_value(c, c.gap(), true).c_str(), format_value(c, c.ref_to_test()).c_str(),
              format_value(c, c.test_to_ref()).c_str());
}

}  // namespace

void print_attribute_table(const AttributeReport& report) {
  if (report.empty()) return;
  std::printf("\n%-20s %-12s %14s %14s %14s %14s %14s\n", "attribute", "kind", "achieved", "ceiling",
              "gap", "ref->test", "test->ref");
  for (const AttributeComparison& c : report.attributes) print_row(c, c.name.c_str());
  if (report.colour) print_row(*report.colour, "colour (luma)");
}

}  // namespace sspc::tools
