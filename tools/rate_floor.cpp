#include "tools/rate_floor.hpp"

#include <cmath>
#include <cstdio>

namespace sspc::tools {

namespace {

// Below this share of a file's bytes following --error, a larger --error
// cannot lower its rate much: the line says where the rest goes.
constexpr double kRateFloorShare = 0.2;
// An --error as it is written, to six digits (as the line prints the cap's),
// that rounds below the cap leaves R under a hundred-thousandth short of
// it: that is the cap.
constexpr double kWrittenErrorPrecision = 1e-5;

std::uint64_t stream(const CodedBytes& b, engine::TileStream s) { return b.streams[static_cast<int>(s)]; }

RadiusReach radius_reach(const engine::CodecParameters& p) {
  const engine::RadiusGrowth& g = p.radius_growth;
  if (!g.stop_known) return RadiusReach::Unknown;
  if (g.stop_error <= 0) return RadiusReach::Given;
  return p.target_error >= g.stop_error * (1 - kWrittenErrorPrecision) ? RadiusReach::AtCap : RadiusReach::Growing;
}

template <typename... Values>
std::string printed(const char* format, Values... values) {
  char text[512];
  std::snprintf(text, sizeof text, format, values...);
  return text;
}

double percent(std::uint64_t bytes, const CodedBytes& b) {
  return 100.0 * static_cast<double>(bytes) / static_cast<double>(b.file);
}

// What a larger --error can still save with R held.
std::string saving_with_radius_held(const engine::CodecParameters& p, const CodedBytes& b, const ErrorReach& r) {
  const double following = percent(r.coefficient_bytes, b);
  const double direct = percent(stream(b, engine::TileStream::Direct), b);
  if (r.direct || b.direct_points == 0)
    return printed("a larger --error can save at most %.1f %% of these bytes%s", following,
                   r.direct ? " (coefficients and direct points)" : " (the coefficients)");
  if (std::isfinite(r.moving))
    return printed("a larger --error can save at most %.1f %% of these bytes (the coefficients) until it reaches "
                   "%.6g: the direct points (%.1f %%) are coded past R/8 = %.6g, not 4 x the error; --max-error "
                   "above that or a larger --radius codes fewer",
                   following, r.moving, direct, p.direct_error);
  return printed("a larger --error can save at most %.1f %% of these bytes (the coefficients): the direct points "
                 "(%.1f %%) are coded past the bound %.6g, which only --max-error moves",
                 following, direct, p.direct_error);
}

}  // namespace

ErrorReach error_reach(const engine::CodecParameters& p, const CodedBytes& b) {
  ErrorReach r;
  r.radius = radius_reach(p);
  r.moving = engine::error_moving_direct_points(p);
  r.direct = p.target_error >= r.moving;
  r.coefficient_bytes =
      stream(b, engine::TileStream::Coefficients) + (r.direct ? stream(b, engine::TileStream::Direct) : 0);
  r.patch_bytes = stream(b, engine::TileStream::Seeds) + stream(b, engine::TileStream::Frames) +
                  stream(b, engine::TileStream::Supports) + stream(b, engine::TileStream::Densities);
  r.bytes = r.coefficient_bytes + (r.radius == RadiusReach::Growing ? r.patch_bytes : 0);
  r.few_coefficients = !p.kept_points && b.file > 0 &&
                       static_cast<double>(r.coefficient_bytes) < kRateFloorShare * static_cast<double>(b.file);
  r.floor = r.few_coefficients && r.radius != RadiusReach::Growing;
  return r;
}

std::string rate_floor_text(const engine::CodecParameters& p, const CodedBytes& b, const ErrorReach& r) {
  if (!r.few_coefficients) return "";
  const engine::RadiusGrowth& g = p.radius_growth;
  const double cap = engine::most_radius_growth();
  switch (r.radius) {
    case RadiusReach::Growing:
      return printed("not reached: a larger --error still widens R (now %.3g x the density's radius, %g x from "
                     "--error %.6g), which lowers the seeds, frames, supports and densities (%.1f %% of these "
                     "bytes), not only the coefficients (%.1f %%)",
                     g.factor, cap, g.stop_error, percent(r.patch_bytes, b), percent(r.coefficient_bytes, b));
    case RadiusReach::AtCap:
      return printed("R is at its cap (%g x the density's radius from --error %.6g): ", cap, g.stop_error) +
             saving_with_radius_held(p, b, r);
    case RadiusReach::Given:
      return "R does not follow --error (--radius): " + saving_with_radius_held(p, b, r);
    case RadiusReach::Unknown:
      break;
  }
  return printed("with R held (--radius, or a default R at its cap of %g x the density's radius, from --error "
                 "%g x the measured noise), ",
                 cap, engine::noise_multiple_stopping_radius_growth()) +
         saving_with_radius_held(p, b, r) +
         printed("; below its cap a default R widens with --error and lowers the seeds, frames, supports and "
                 "densities (%.1f %%) too, and the parameters do not record where it stops",
                 percent(r.patch_bytes, b));
}

}  // namespace sspc::tools
