// The attribute path on the real scans of the shared data: a simulated
// decoding (points jittered and 10 % dropped), transfer, coding, decoding,
// and the error reached against the transfer ceiling (each decoded point
// given its nearest input's value, at zero bits). Figures go to the log as
// warnings; skipped when the shared data directory is absent.
#include <catch2/catch.hpp>

#include <algorithm>
#include <ctime>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "engine/attributes/attribute_coder.hpp"
#include "engine/attributes/attribute_transfer.hpp"
#include "tests/attributes/attribute_test_support.hpp"

using sspc::engine::AttributeCoding;
using sspc::engine::AttributeKind;
using sspc::engine::AttributeTransfer;
using sspc::engine::CodingOrder;
using sspc::engine::TransferError;

namespace {

struct AttributeFigures {
  double bits_per_input_point = 0;
  double bits_per_decoded_point = 0;
  TransferError ceiling;   // nearest input's value, uncoded
  TransferError transfer;  // the transfer of the kind, uncoded
  TransferError coded;     // after encode and decode
  std::vector<double> decoded_values;
};

AttributeFigures measure(const AttributeTransfer& transfer, const CodingOrder& order, const AttributeCoding& coding,
                         const std::vector<double>& input_values) {
  AttributeFigures f;
  const std::vector<double> nearest = transfer.categorical(input_values);
  const std::vector<double> moved =
      coding.kind == AttributeKind::Continuous ? transfer.continuous(input_values) : nearest;
  const std::vector<std::uint8_t> bytes = sspc::engine::encode_attribute(coding, order, moved);
  f.decoded_values = sspc::engine::decode_attribute(coding, order, bytes, order.size(), "real data");
  f.bits_per_input_point = 8.0 * bytes.size() / transfer.input_count();
  f.bits_per_decoded_point = 8.0 * bytes.size() / transfer.decoded_count();
  f.ceiling = transfer.measure(nearest, input_values);
  f.transfer = transfer.measure(moved, input_values);
  f.coded = transfer.measure(f.decoded_values, input_values);
  return f;
}

std::string describe(const std::string& name, double step, const AttributeFigures& f, double peak, bool categorical) {
  std::ostringstream s;
  s.precision(4);
  s << name << " (step " << step << "): " << f.bits_per_input_point << " bits per input point ("
    << f.bits_per_decoded_point << " per decoded); ";
  if (categorical) {
    s << "agreement " << 100 * f.coded.agreement() << " %, ceiling " << 100 * f.ceiling.agreement() << " %";
  } else {
    s << "PSNR " << f.coded.psnr(peak) << " dB (transfer " << f.transfer.psnr(peak) << ", ceiling "
      << f.ceiling.psnr(peak) << ", peak " << peak << ")";
  }
  return s.str();
}

double peak_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

// Processor time, so that other work on the machine does not count.
double seconds_since(std::clock_t start) { return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC; }

}  // namespace

TEST_CASE("KITTI intensity on a simulated decoding", "[attributes][real_data]") {
  const std::string path = std::string(SSPC_SHARED_DATA) + "/las/kitti-000000-intensity.ply";
  if (!std::filesystem::exists(path)) {
    WARN("skipped: " << path << " is absent");
    return;
  }
  const auto input = sspc::test::read_xyz_intensity_ply(path);
  REQUIRE(input.size() == 124668);
  const std::vector<double>& intensity = input.attribute("intensity");
  for (const double jitter : {0.01, 0.03}) {
    const std::vector<double> decoded = sspc::test::simulated_decoding(input.xyz, jitter, 0.1, 21);
    const AttributeTransfer transfer(decoded, input.xyz);
    const CodingOrder order(decoded);
    const double peak = peak_of(intensity);
    for (const double step : {1.0 / 256, 1.0 / 64, 1.0 / 16}) {
      const AttributeFigures f = measure(transfer, order, {AttributeKind::Continuous, step}, intensity);
      WARN("kitti, jitter " << jitter << " m: " << describe("intensity", step, f, peak, false));
      for (std::size_t j = 0; j < decoded.size() / 3; ++j) {
        REQUIRE(std::fabs(f.decoded_values[j] - transfer.continuous(intensity)[j]) <= step / 2 + 1e-12);
        if (j > 50) break;
      }
      CHECK(f.transfer.psnr(peak) >= f.ceiling.psnr(peak));
      if (step == 1.0 / 256) CHECK(f.coded.psnr(peak) >= f.ceiling.psnr(peak) - 1.0);
    }
    const double ceiling_mse = transfer.measure(transfer.categorical(intensity), intensity).mse();
    const double step = sspc::engine::suggested_step(1.0 / 256, ceiling_mse);
    const AttributeFigures f = measure(transfer, order, {AttributeKind::Continuous, step}, intensity);
    WARN("kitti, jitter " << jitter << " m, suggested step: " << describe("intensity", step, f, peak, false));
    CHECK(f.coded.psnr(peak) >= f.ceiling.psnr(peak));
  }
}

TEST_CASE("autzen attributes on a simulated decoding", "[attributes][real_data]") {
  const std::string path = std::string(SSPC_SHARED_DATA) + "/las/autzen_trim.las";
  if (!std::filesystem::exists(path)) {
    WARN("skipped: " << path << " is absent");
    return;
  }
  const auto input = sspc::test::read_las_format3(path);
  REQUIRE(input.size() == 110000);
  // 0.5 ft: about sspc's default geometry error on this scan (feet).
  for (const double jitter : {0.1, 0.5, 1.5}) {
    const std::vector<double> decoded = sspc::test::simulated_decoding(input.xyz, jitter, 0.1, 22);
    const AttributeTransfer transfer(decoded, input.xyz);
    const CodingOrder order(decoded);
    std::ostringstream label;
    label << "autzen, jitter " << jitter << " ft: ";
    const std::string where = label.str();
    {
      const auto& v = input.attribute("intensity");
      const AttributeFigures f = measure(transfer, order, {AttributeKind::Continuous, 1}, v);
      WARN(where << describe("intensity", 1, f, peak_of(v), false));
      CHECK(f.coded.psnr(peak_of(v)) >= f.ceiling.psnr(peak_of(v)) - 1.0);
      for (const double step : {2.0, 4.0, 8.0, 16.0, 32.0}) {
        const AttributeFigures g = measure(transfer, order, {AttributeKind::Continuous, step}, v);
        WARN(where << describe("intensity", step, g, peak_of(v), false));
      }
      const double step = sspc::engine::suggested_step(1, f.ceiling.mse());
      const AttributeFigures g = measure(transfer, order, {AttributeKind::Continuous, step}, v);
      WARN(where << "suggested step: " << describe("intensity", step, g, peak_of(v), false));
      CHECK(g.coded.psnr(peak_of(v)) >= g.ceiling.psnr(peak_of(v)));
    }
    for (const char* name : {"classification", "return number"}) {
      const auto& v = input.attribute(name);
      const AttributeFigures f = measure(transfer, order, {AttributeKind::Categorical, 1}, v);
      WARN(where << describe(name, 1, f, 0, true));
      CHECK(f.coded.agreement() >= f.ceiling.agreement() - 0.01);
      const std::vector<double> balanced = transfer.categorical_balanced(v);
      const auto bytes = sspc::engine::encode_attribute({AttributeKind::Categorical, 1}, order, balanced);
      const TransferError e = transfer.measure(balanced, v);
      WARN(where << name << ", balanced transfer: " << 8.0 * bytes.size() / input.size()
                 << " bits per input point; agreement " << 100 * e.agreement() << " % (forward "
                 << 100 * e.forward_agreement << ", backward " << 100 * e.backward_agreement << ")");
      CHECK(e.agreement() >= f.ceiling.agreement());
    }
    {
      const auto& v = input.attribute("gps time");
      for (const double step : {1e-5, 1e-3}) {
        const AttributeCoding coding{AttributeKind::Continuous, step};
        const std::vector<double> nearest = transfer.categorical(v);
        const auto bytes = sspc::engine::encode_attribute(coding, order, nearest);
        WARN(where << "gps time (step " << step << ", nearest input's time): "
                   << 8.0 * bytes.size() / input.size() << " bits per input point, scheme "
                   << sspc::engine::attribute_scheme_name(bytes[0]));
      }
    }
    for (const double step : {1.0, 4.0, 8.0, 16.0}) {
      // Colour as 8-bit channels (the 16-bit fields hold 0..255 here), and
      // its luma (BT.709) as G-PCC reports it.
      std::vector<double> luma_in(input.size(), 0.0), luma_out(decoded.size() / 3, 0.0),
          luma_ceiling(decoded.size() / 3, 0.0);
      const double weights[3] = {0.2126, 0.7152, 0.0722};
      const char* channels[3] = {"red", "green", "blue"};
      // Green first: it carries most of the luma and predicts the others.
      const auto& green = input.attribute("green");
      const AttributeCoding coding{AttributeKind::Continuous, step};
      const std::vector<double> green_moved = transfer.continuous(green);
      const sspc::engine::AttributeReference reference{coding, green_moved};
      double bits = 0, bits_alone = 0;
      for (const int c : {1, 0, 2}) {
        const auto& v = input.attribute(channels[c]);
        const std::vector<double> moved = c == 1 ? green_moved : transfer.continuous(v);
        const auto alone = sspc::engine::encode_attribute(coding, order, moved);
        const auto bytes = c == 1 ? alone : sspc::engine::encode_attribute(coding, order, moved, reference);
        const std::vector<double> out = sspc::engine::decode_attribute(coding, order, bytes, order.size(), "rgb",
                                                                       c == 1 ? sspc::engine::AttributeReference{} : reference);
        bits += 8.0 * bytes.size() / input.size();
        bits_alone += 8.0 * alone.size() / input.size();
        const std::vector<double> nearest = transfer.categorical(v);
        for (std::size_t i = 0; i < v.size(); ++i) luma_in[i] += weights[c] * v[i];
        for (std::size_t j = 0; j < luma_out.size(); ++j) {
          REQUIRE(std::fabs(out[j] - moved[j]) <= step / 2);
          luma_out[j] += weights[c] * out[j];
          luma_ceiling[j] += weights[c] * nearest[j];
        }
      }
      WARN(where << "rgb (step " << step << "): " << bits << " bits per input point (" << bits_alone
                 << " with each channel alone); luma PSNR "
                 << transfer.measure(luma_out, luma_in).psnr(255) << " dB, ceiling "
                 << transfer.measure(luma_ceiling, luma_in).psnr(255) << " dB");
    }
  }
}

TEST_CASE("attribute path speed on a million points", "[attributes][speed][.]") {
  const auto input = sspc::test::generated_cloud(1000000, 31);
  const std::vector<double> decoded = sspc::test::simulated_decoding(input.xyz, 0.003, 0.1, 32);
  auto start = std::clock();
  const AttributeTransfer transfer(decoded, input.xyz);
  const double t_transfer = seconds_since(start);
  start = std::clock();
  const std::vector<double> moved = transfer.continuous(input.attribute("smooth"));
  const double t_continuous = seconds_since(start);
  start = std::clock();
  const CodingOrder order(decoded);
  const double t_order = seconds_since(start);
  start = std::clock();
  const AttributeCoding coding{AttributeKind::Continuous, 0.25};
  const auto bytes = sspc::engine::encode_attribute(coding, order, moved);
  const double t_encode = seconds_since(start);
  start = std::clock();
  const auto out = sspc::engine::decode_attribute(coding, order, bytes, order.size(), "speed");
  const double t_decode = seconds_since(start);
  WARN("processor time, 1M input points in random order, " << order.size() << " decoded points: transfer build " << t_transfer << " s, continuous "
                    << t_continuous << " s, coding order " << t_order << " s, encode " << t_encode
                    << " s (both schemes), decode " << t_decode << " s");
}
