#pragma once
// Distortion of a test cloud against a reference cloud, defined as MPEG
// pc_error defines it: D1 point-to-point, D2 point-to-plane on the reference
// normals, PSNR against the reference bounding box, Hausdorff distances.
// Nearest neighbours are exact; on equidistant neighbours one of them is
// used (errors are not averaged over ties).
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace sspc::engine {

// The trimmed Hausdorff distance leaves out the n / kTrimmedHausdorffDivisor
// (integer division) worst points of each direction: the worst 0.1 %.
inline constexpr std::size_t kTrimmedHausdorffDivisor = 1000;

struct MetricsOptions {
  // PSNR peak; default: the largest side of the reference bounding box.
  std::optional<double> peak;
  // Distance above which a reference point counts as badly reproduced;
  // default: the median nearest-neighbour spacing of the reference.
  std::optional<double> threshold;
  // Also hand back each reference point's D1 distance (CloudMetrics::
  // ref_distances), for a picture of where the error is.
  bool keep_ref_distances = false;
};

// One direction: every point of the source cloud against its nearest point
// of the target cloud.
struct DirectionMetrics {
  double d1_mse = 0;   // mean squared point-to-point distance
  double d2_mse = 0;   // mean squared distance projected on the reference normal
  double d1_rmse = 0;
  double d2_rmse = 0;
  double hausdorff = 0;          // largest point-to-point distance
  // Largest distance once the n / kTrimmedHausdorffDivisor worst are dropped.
  double hausdorff_trimmed = 0;
};

struct CloudMetrics {
  std::size_t points_ref = 0;
  std::size_t points_test = 0;
  double peak = 0;
  double threshold = 0;
  DirectionMetrics ref_to_test;
  DirectionMetrics test_to_ref;
  // Symmetric values: the worse of the two directions.
  double d1_mse = 0;
  double d2_mse = 0;
  double d1_rmse = 0;
  double d2_rmse = 0;
  double d1_psnr = 0;  // dB; +infinity when the MSE is 0
  double d2_psnr = 0;
  double hausdorff = 0;
  double hausdorff_trimmed = 0;
  // Shares (0..1) of reference points whose distance to the test cloud is
  // strictly above the threshold, point-to-point and point-to-plane.
  double share_d1_above_threshold = 0;
  double share_d2_above_threshold = 0;
  // With MetricsOptions::keep_ref_distances: the distance of each reference
  // point (in the order given) to its nearest test point; else empty.
  std::vector<double> ref_distances;
};

// 10 log10(3 peak^2 / mse); +infinity when mse == 0.
double psnr_db(double mse, double peak);

// ref_xyz, test_xyz: 3*N interleaved coordinates, all finite. ref_normals:
// empty (then estimated by 16-NN PCA) or 3*N finite, non-zero vectors, which
// are normalised. Throws InvalidArgument naming the cloud on empty input,
// mismatched sizes, non-finite values or an unusable peak or threshold.
CloudMetrics compare_clouds(std::span<const double> ref_xyz,
                            std::span<const double> test_xyz,
                            const MetricsOptions& options = {},
                            std::span<const float> ref_normals = {});

}  // namespace sspc::engine
