#include "tools/synth/city_scan.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "error/error.hpp"
#include "tools/synth/range_scan.hpp"
#include "tools/synth/sample_random.hpp"

namespace sspc::tools {
namespace {

__extension__ using Wide = unsigned __int128;

constexpr std::uint64_t kCitySalt = 0x6369747973616D70ull;  // "citysamp"
constexpr double kDefaultNoiseRatio = 0.1;                  // sigma / spacing
constexpr double kJitter = 0.35;  // of a cell, each way, on each axis
constexpr double kOutlierNearest = 0.05, kOutlierFarthest = 0.5;  // metres off the surface
constexpr double kMaxNoise = 1.0;
constexpr double kMaxOutlierShare = 0.5;

// floor(total * part / whole) without overflow; part <= whole.
std::uint64_t share(std::uint64_t total, std::uint64_t part, std::uint64_t whole) {
  return static_cast<std::uint64_t>(Wide{total} * part / whole);
}

void check_options(const CityScanOptions& o) {
  const std::string where = "city scan: ";
  if (o.points < 1 || o.points > kMaxScanPoints)
    throw Error(ErrorCode::InvalidArgument, where + "point count " + std::to_string(o.points) +
                                                " outside [1, " + std::to_string(kMaxScanPoints) +
                                                "]");
  if (!(o.spacing >= kMinCitySpacing && o.spacing <= kMaxCitySpacing))
    throw Error(ErrorCode::InvalidArgument,
                where + "spacing " + std::to_string(o.spacing) + " m outside [0.01, 1]");
  if (!std::isfinite(o.noise) || o.noise > kMaxNoise)
    throw Error(ErrorCode::InvalidArgument,
                where + "noise " + std::to_string(o.noise) + " m is not finite or exceeds 1 m");
  if (!(o.outlier_share >= 0.0 && o.outlier_share <= kMaxOutlierShare))
    throw Error(ErrorCode::InvalidArgument,
                where + "outlier share " + std::to_string(o.outlier_share) + " outside [0, 0.5]");
}

std::uint64_t lot_weight(const std::array<CitySheet, kLotSheets>& sheets) {
  std::uint64_t w = 0;
  for (const CitySheet& s : sheets) w += s.weight();
  return w;
}

}  // namespace

std::uint64_t city_lots_per_side(std::uint64_t points, double spacing) {
  const double lots = static_cast<double>(points) * spacing * spacing / kNominalLotArea;
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(std::sqrt(lots))));
}

// The options are checked before they size the city.
CityScanGenerator::CityScanGenerator(const CityScanOptions& options)
    : scene_(options.seed, (check_options(options),
                            city_lots_per_side(options.points, options.spacing))),
      points_(options.points),
      key_(stream_key(options.seed, kCitySalt)),
      noise_(options.noise < 0.0 ? kDefaultNoiseRatio * options.spacing : options.noise),
      outlier_share_(options.outlier_share) {
  // One pass over the lots' layouts (a few draws each, no points) gives the
  // total area that the lots' shares divide.
  for (std::uint64_t i = 0; i < scene_.lot_count(); ++i)
    total_weight_ += lot_weight(lot_sheets(scene_.lot(i)));
  sheets_.reserve(kLotSheets);
  budgets_.reserve(kLotSheets);
  enter_lot(0);
}

double CityScanGenerator::spacing() const {
  return std::sqrt(surface_area() / static_cast<double>(points_));
}

void CityScanGenerator::enter_lot(std::uint64_t index) {
  if (index >= scene_.lot_count())
    throw Error(ErrorCode::Internal, "city scan: lots exhausted after " +
                                         std::to_string(emitted_) + " points");
  lot_index_ = index;
  lot_ = scene_.lot(index);
  const std::array<CitySheet, kLotSheets> sheets = lot_sheets(lot_);
  sheets_.assign(sheets.begin(), sheets.end());
  const std::uint64_t weight = lot_weight(sheets);
  const std::uint64_t lot_points = share(points_, weight_before_ + weight, total_weight_) -
                                   share(points_, weight_before_, total_weight_);
  weight_before_ += weight;
  budgets_.clear();
  std::uint64_t before = 0;
  for (const CitySheet& s : sheets_) {
    budgets_.push_back(share(lot_points, before + s.weight(), weight) -
                       share(lot_points, before, weight));
    before += s.weight();
  }
  enter_sheet(0);
}

// A near-square grid of at least k cells over the sheet.
void CityScanGenerator::enter_sheet(std::size_t sheet) {
  sheet_ = sheet;
  in_sheet_ = 0;
  if (sheet_ >= sheets_.size()) return;
  const std::uint64_t k = std::max<std::uint64_t>(1, budgets_[sheet_]);
  const CitySheet& s = sheets_[sheet_];
  const double cell = std::sqrt(s.u_length * s.v_length / static_cast<double>(k));
  const double cols = std::clamp(std::round(s.u_length / cell), 1.0, static_cast<double>(k));
  grid_cols_ = static_cast<std::uint64_t>(cols);
  grid_cells_ = grid_cols_ * ((k + grid_cols_ - 1) / grid_cols_);
}

void CityScanGenerator::emit(io::PointBlock& block) {
  const CitySheet& s = sheets_[sheet_];
  const std::uint64_t k = budgets_[sheet_];
  const std::uint64_t cell = share(in_sheet_, grid_cells_, k);  // in_sheet_ < k
  const std::uint64_t col = cell % grid_cols_, row = cell / grid_cols_;
  const double rows = static_cast<double>(grid_cells_ / grid_cols_);
  SplitMix64 rng(sample_key(key_, lot_index_ * kLotSheets + sheet_, in_sheet_));
  const double ju = kJitter * (2.0 * rng.uniform() - 1.0);
  const double jv = kJitter * (2.0 * rng.uniform() - 1.0);
  const double u = (static_cast<double>(col) + 0.5 + ju) * s.u_length /
                   static_cast<double>(grid_cols_);
  const double v = (static_cast<double>(row) + 0.5 + jv) * s.v_length / rows;
  const SurfacePoint p = sheet_point(lot_, s, u, v);
  double off = 0.0;
  if (rng.uniform() < outlier_share_) {
    off = rng.uniform(kOutlierNearest, kOutlierFarthest);
    if (rng.uniform() < 0.5) off = -off;
  } else {
    off = noise_ * rng.normal();
  }
  block.xyz.insert(block.xyz.end(), {lot_.origin_x + p.x + off * p.nx,
                                     lot_.origin_y + p.y + off * p.ny, p.z + off * p.nz});
}

std::size_t CityScanGenerator::next(io::PointBlock& block, std::size_t max_points) {
  if (max_points == 0)
    throw Error(ErrorCode::InvalidArgument, "city scan: block of 0 points requested");
  block.clear();
  const std::uint64_t want = std::min<std::uint64_t>(max_points, points_ - emitted_);
  constexpr std::uint64_t kReserveLimit = 65536;
  block.xyz.reserve(3 * std::min(want, kReserveLimit));
  std::uint64_t produced = 0;
  while (produced < want) {
    if (sheet_ >= sheets_.size()) {
      enter_lot(lot_index_ + 1);
      continue;
    }
    if (in_sheet_ >= budgets_[sheet_]) {
      enter_sheet(sheet_ + 1);
      continue;
    }
    emit(block);
    ++in_sheet_;
    ++produced;
    ++emitted_;
  }
  return static_cast<std::size_t>(produced);
}

}  // namespace sspc::tools
