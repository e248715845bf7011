// `sspc synth`: writes a deterministic scan-like test cloud as PLY, streamed
// in blocks so a 10 M point cloud needs no more memory than a 1 K one.
#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <system_error>

#include "error/error.hpp"
#include "io/ply_writer.hpp"
#include "io/point_block.hpp"
#include "tools/command.hpp"
#include "tools/synth/city_scan.hpp"
#include "tools/synth/point_count.hpp"
#include "tools/synth/range_scan.hpp"
#include "tools/synth/relief_scan.hpp"
#include "tools/synth/spinning_scan.hpp"
#include "tools/synth/world_pose.hpp"

namespace sspc::tools {
namespace {

constexpr std::size_t kBlockPoints = 65536;
constexpr const char* kKinds = "relief, city, lidar";

struct SynthArguments {
  std::string output;
  std::string points;
  std::uint64_t seed = 1;
  std::string kind = "relief";
  double noise = -1;
  bool noise_given = false;
  bool ascii = false;
  bool force = false;
  bool quiet = false;
  // lidar only; the defaults are today's 64-laser frame in the sensor's own coordinates.
  int rings = kSpinningLasers;
  std::string elevations = "blocks";
  std::optional<double> mount_height;
  std::optional<WorldPose> pose;
  bool lidar_options_given = false;
};

LaserElevations parse_elevations(const std::string& name) {
  for (const LaserElevations e : {LaserElevations::Blocks, LaserElevations::Uniform, LaserElevations::Uneven})
    if (name == laser_elevations_name(e)) return e;
  throw Error(ErrorCode::InvalidArgument,
              "synth: unknown --elevations '" + name + "'; elevations: blocks, uniform, uneven");
}

class BoundingBox {
 public:
  void add(const io::PointBlock& block) {
    for (std::size_t i = 0; i < block.xyz.size(); ++i) {
      lo_[i % 3] = std::min(lo_[i % 3], block.xyz[i]);
      hi_[i % 3] = std::max(hi_[i % 3], block.xyz[i]);
    }
  }
  double lo(int axis) const { return lo_[axis]; }
  double hi(int axis) const { return hi_[axis]; }

 private:
  double lo_[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::infinity()};
  double hi_[3] = {-std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()};
};

void check_arguments(const SynthArguments& args) {
  if (args.kind != "relief" && args.kind != "city" && args.kind != "lidar")
    throw Error(ErrorCode::InvalidArgument,
                "synth: unknown --kind '" + args.kind + "'; kinds: " + kKinds);
  if (args.noise_given && !(args.noise >= 0.0))
    throw Error(ErrorCode::InvalidArgument,
                "synth: --noise " + std::to_string(args.noise) + " must be >= 0 (file units)");
  if (args.lidar_options_given && args.kind != "lidar")
    throw Error(ErrorCode::InvalidArgument,
                "synth: --rings, --elevations, --mount-height and --pose are for --kind lidar only");
  std::error_code ignored;  // an unreadable path is left for the writer to report
  if (!args.force && std::filesystem::exists(args.output, ignored))
    throw Error(ErrorCode::InvalidArgument,
                "synth: " + args.output + ": already exists (use -f to overwrite)");
}

void print_summary(const SynthArguments& args, const ReliefScanGenerator& generator,
                   const BoundingBox& box) {
  std::fprintf(stderr,
               "synth: %s: %" PRIu64 " points (%s, seed %" PRIu64
               "), bbox [%.6g, %.6g] x [%.6g, %.6g] x [%.6g, %.6g] m, spacing %.4g m, "
               "noise %.4g m\n",
               args.output.c_str(), generator.points(), args.kind.c_str(), args.seed, box.lo(0),
               box.hi(0), box.lo(1), box.hi(1), box.lo(2), box.hi(2), generator.spacing(),
               generator.noise());
}

void print_summary(const SynthArguments& args, const CityScanGenerator& generator,
                   const BoundingBox& box) {
  const PlaneRect extent = generator.extent();
  std::fprintf(stderr,
               "synth: %s: %" PRIu64 " points (city, seed %" PRIu64 "), %" PRIu64 " x %" PRIu64
               " lots, extent %.6g x %.6g m about a local origin at the city centre "
               "(z = 0 on the roadway), bbox [%.6g, %.6g] x [%.6g, %.6g] x [%.6g, %.6g] m, "
               "surface %.6g m2, spacing %.4g m, noise %.4g m\n",
               args.output.c_str(), generator.points(), args.seed,
               generator.scene().lots_per_side(), generator.scene().lots_per_side(),
               extent.width(), extent.height(), box.lo(0), box.hi(0), box.lo(1), box.hi(1),
               box.lo(2), box.hi(2), generator.surface_area(), generator.spacing(),
               generator.noise());
}

// Where the frame's coordinates put the sensor, in words.
std::string frame_words(const SynthArguments& args, const SpinningScanGenerator& generator) {
  char text[320];
  if (args.pose) {
    const WorldPose& p = *args.pose;
    std::snprintf(text, sizeof text,
                  "in world coordinates (the frame with the sensor at z = %.4g and the road at z = %.4g, "
                  "turned by yaw %.4g, pitch %.4g, roll %.4g rad and moved by (%.10g, %.10g, %.10g))",
                  generator.sensor_z(), generator.ground_z(), p.yaw(), p.pitch(), p.roll(), p.offset()[0],
                  p.offset()[1], p.offset()[2]);
  } else {
    std::snprintf(text, sizeof text,
                  "in the sensor's frame (x forward, y left, z up; sensor at z = %.4g, ground at z = %.4g)",
                  generator.sensor_z(), generator.ground_z());
  }
  return text;
}

void print_summary(const SynthArguments& args, const SpinningScanGenerator& generator,
                   const BoundingBox& box) {
  constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
  std::fprintf(stderr,
               "synth: %s: %" PRIu64 " points (lidar, seed %" PRIu64 "), %d lasers (%s) x %" PRIu64
               " columns (azimuth pitch %.4g deg), max range %.4g m, %s, "
               "bbox [%.10g, %.10g] x [%.10g, %.10g] x [%.6g, %.6g] m, spacing %.4g m at %.4g m, "
               "range noise %.4g m\n",
               args.output.c_str(), generator.points(), args.seed, generator.lasers().size(),
               args.elevations.c_str(), generator.columns(), generator.azimuth_pitch() * kDegreesPerRadian,
               generator.max_range(), frame_words(args, generator).c_str(), box.lo(0), box.hi(0), box.lo(1),
               box.hi(1), box.lo(2), box.hi(2), generator.spacing(), kSpacingReference, generator.noise());
}

template <class Generator>
int write_cloud(const SynthArguments& args, Generator& generator) {
  io::PlyWriterOptions format;
  format.encoding = args.ascii ? io::PlyEncoding::Ascii : io::PlyEncoding::BinaryLittleEndian;
  // World coordinates are far from 0: floats would round them by centimetres.
  format.double_precision = args.pose.has_value();
  io::PlyWriter writer(args.output, generator.points(), format);
  io::PointBlock block;
  BoundingBox box;
  while (generator.next(block, kBlockPoints) > 0) {
    if (args.pose) args.pose->apply(block);
    box.add(block);
    writer.write(block);
  }
  writer.commit();
  if (!args.quiet) print_summary(args, generator, box);
  return 0;
}

// Every kind takes the same count, seed and noise (negative: its own default).
template <class Generator, class Options>
int write_kind(const SynthArguments& args, std::uint64_t points, double noise) {
  Options options;
  options.points = points;
  options.seed = args.seed;
  options.noise = noise;
  Generator generator(options);
  return write_cloud(args, generator);
}

int run_synth(const SynthArguments& args) {
  check_arguments(args);
  std::uint64_t points = 0;
  try {
    points = parse_point_count(args.points, kMaxScanPoints);
  } catch (const Error& e) {
    throw Error(e.code(), std::string("synth: --points: ") + e.what());
  }
  const double noise = args.noise_given ? args.noise : -1.0;
  if (args.kind == "city") return write_kind<CityScanGenerator, CityScanOptions>(args, points, noise);
  if (args.kind == "lidar") {
    SpinningScanOptions options;
    options.points = points;
    options.seed = args.seed;
    options.noise = noise;
    options.lasers = args.rings;
    options.elevations = parse_elevations(args.elevations);
    options.mount_height = args.mount_height;
    SpinningScanGenerator generator(options);
    return write_cloud(args, generator);
  }
  return write_kind<ReliefScanGenerator, ReliefScanOptions>(args, points, noise);
}

}  // namespace

CommandRunner add_synth_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "synth",
      "Write a deterministic scan-like test cloud (a carved relief, a city or a LiDAR frame) "
      "as PLY");
  auto args = std::make_shared<SynthArguments>();
  sub->add_option("-o,--output", args->output, "Output PLY file")->required();
  sub->add_option("--points", args->points, "Number of points; K, M, G suffixes (1M = 1000000)")
      ->required();
  sub->add_option("--seed", args->seed, "Seed of the scan's randomness (default 1)");
  sub->add_option("--kind", args->kind, std::string("Scene to scan: ") + kKinds);
  CLI::Option* noise =
      sub->add_option("--noise", args->noise,
                      "Noise sigma along the view direction, file units (default 0.2 x "
                      "sample spacing; lidar: range noise, default 0.02 m)");
  sub->add_flag("--ascii", args->ascii, "Write ASCII PLY instead of binary little-endian");
  sub->add_flag("-f,--force", args->force, "Overwrite OUT if it exists");
  sub->add_flag("-q,--quiet", args->quiet, "No summary on stderr");
  CLI::Option* rings = sub->add_option("--rings", args->rings, "lidar: lasers, 16, 32, 64 or 128 (default 64)");
  CLI::Option* elevations = sub->add_option(
      "--elevations", args->elevations,
      "lidar: the lasers' elevations: blocks (default: the HDL-64E's two blocks, +2..-24.8 deg), "
      "uniform (evenly over the sensor's field of view) or uneven (three times denser within -8..+2 deg)");
  auto mount_height = std::make_shared<double>(0.0);
  CLI::Option* mount = sub->add_option(
      "--mount-height", *mount_height,
      "lidar: the sensor this many metres over the road, the origin on the road below it "
      "(default: the origin at the sensor, the road at z = -1.73)");
  auto pose_text = std::make_shared<std::string>();
  CLI::Option* pose = sub->add_option(
      "--pose", *pose_text,
      "lidar: x,y,z[,yaw,pitch,roll] (metres, radians): the frame, once generated, turned by yaw about z, "
      "pitch about y and roll about x (roll first) and moved by (x, y, z) into world coordinates; the PLY "
      "then holds doubles");
  return [args, noise, rings, elevations, mount, mount_height, pose, pose_text] {
    args->noise_given = noise->count() > 0;
    args->lidar_options_given = rings->count() + elevations->count() + mount->count() + pose->count() > 0;
    if (mount->count() > 0) args->mount_height = *mount_height;
    if (pose->count() > 0) args->pose = WorldPose::parse(*pose_text, "synth: --pose");
    return run_synth(*args);
  };
}

}  // namespace sspc::tools
