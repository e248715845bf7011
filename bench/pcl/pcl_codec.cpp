// sspc_pcl_codec: PCL's octree point cloud compression as a two-step codec
// for the benchmark, so that it is timed and measured like sspc and Draco.
//
//   sspc_pcl_codec encode IN.ply OUT.pcloct (--qp N | --resolution R)
//   sspc_pcl_codec decode IN.pcloct OUT.ply
//
// Geometry only, one frame, voxel-grid mode: every occupied leaf of the
// octree becomes one point at its centre, so --qp N quantizes on the same
// grid as `draco_encoder -qp N` (the largest bounding-box side / 2^N). PLY
// files are read and written with sspc's own io, so the output is read back
// exactly as every other codec's output is.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <CLI/CLI.hpp>
#include <pcl/compression/octree_pointcloud_compression.h>
#include <pcl/point_types.h>

#include "error/error.hpp"
#include "io/ply_reader.hpp"
#include "io/ply_writer.hpp"

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using OctreeCodec = pcl::io::OctreePointCloudCompression<pcl::PointXYZ>;

struct Arguments {
  std::string input;
  std::string output;
  int qp = 0;
  double resolution = 0;
};

Cloud::Ptr read_cloud(const std::string& path) {
  const auto reader = sspc::io::open_ply_reader(path);
  const sspc::io::PointBlock block = sspc::io::read_all(*reader);
  Cloud::Ptr cloud(new Cloud);
  cloud->points.reserve(block.size());
  for (std::size_t i = 0; i < block.size(); ++i) {
    const double* p = &block.xyz[3 * i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
    cloud->points.emplace_back(static_cast<float>(p[0]), static_cast<float>(p[1]),
                               static_cast<float>(p[2]));
  }
  if (cloud->points.empty())
    throw sspc::Error(sspc::ErrorCode::InvalidArgument, path + ": no finite point to compress");
  cloud->width = static_cast<std::uint32_t>(cloud->points.size());
  cloud->height = 1;
  cloud->is_dense = true;
  return cloud;
}

void write_cloud(const Cloud& cloud, const std::string& path) {
  sspc::io::PointBlock block;
  block.xyz.reserve(3 * cloud.points.size());
  for (const pcl::PointXYZ& p : cloud.points) block.xyz.insert(block.xyz.end(), {p.x, p.y, p.z});
  sspc::io::PlyWriter writer(path, block.size());
  writer.write(block);
  writer.commit();
}

double largest_side(const Cloud& cloud) {
  pcl::PointXYZ lo = cloud.points.front(), hi = lo;
  for (const pcl::PointXYZ& p : cloud.points) {
    lo.x = std::min(lo.x, p.x), lo.y = std::min(lo.y, p.y), lo.z = std::min(lo.z, p.z);
    hi.x = std::max(hi.x, p.x), hi.y = std::max(hi.y, p.y), hi.z = std::max(hi.z, p.z);
  }
  return std::max({double(hi.x) - lo.x, double(hi.y) - lo.y, double(hi.z) - lo.z});
}

// The grid step: given, or the largest side over 2^qp as Draco quantizes.
double resolution_for(const Arguments& a, const Cloud& cloud) {
  const double step = a.resolution > 0 ? a.resolution : largest_side(cloud) / std::ldexp(1.0, a.qp);
  if (!(step > 0) || !std::isfinite(step))
    throw sspc::Error(sspc::ErrorCode::InvalidArgument,
                      a.input + ": grid step " + std::to_string(step) + " is unusable (a flat or single-point cloud?)");
  return step;
}

int encode(const Arguments& a) {
  const Cloud::Ptr cloud = read_cloud(a.input);
  const double step = resolution_for(a, *cloud);
  // Point precision equal to the octree step switches PCL to voxel centres.
  OctreeCodec codec(pcl::io::MANUAL_CONFIGURATION, false, step, step, true, 1, false);
  std::ofstream out(a.output, std::ios::binary | std::ios::trunc);
  if (!out) throw sspc::Error(sspc::ErrorCode::Io, a.output + ": cannot create");
  codec.encodePointCloud(cloud, out);
  out.close();
  if (!out) throw sspc::Error(sspc::ErrorCode::Io, a.output + ": write failed");
  std::printf("points %zu resolution %.9g\n", cloud->points.size(), step);
  return 0;
}

int decode(const Arguments& a) {
  std::ifstream in(a.input, std::ios::binary);
  if (!in) throw sspc::Error(sspc::ErrorCode::Io, a.input + ": cannot open");
  OctreeCodec codec(pcl::io::MANUAL_CONFIGURATION, false);
  Cloud::Ptr cloud(new Cloud);
  codec.decodePointCloud(in, cloud);
  if (cloud->points.empty())
    throw sspc::Error(sspc::ErrorCode::Corrupted, a.input + ": decoded no point");
  write_cloud(*cloud, a.output);
  std::printf("points %zu\n", cloud->points.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"PCL octree compression of a PLY cloud, for the sspc benchmark"};
  app.require_subcommand(1);
  Arguments args;
  CLI::App* enc = app.add_subcommand("encode", "PLY -> PCL octree stream");
  enc->add_option("IN", args.input, "Input cloud (PLY)")->required();
  enc->add_option("OUT", args.output, "Compressed output")->required();
  auto* grid = enc->add_option_group("grid", "The octree step")->require_option(1);
  grid->add_option("--qp", args.qp, "Step = largest bounding-box side / 2^qp")->check(CLI::Range(1, 24));
  grid->add_option("--resolution", args.resolution, "Step in file units")->check(CLI::PositiveNumber);
  CLI::App* dec = app.add_subcommand("decode", "PCL octree stream -> PLY");
  dec->add_option("IN", args.input, "Compressed input")->required();
  dec->add_option("OUT", args.output, "Output cloud (PLY)")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return enc->parsed() ? encode(args) : decode(args);
  } catch (const sspc::Error& e) {
    std::fprintf(stderr, "sspc_pcl_codec: error: %s\n", e.what());
    return e.code() == sspc::ErrorCode::InvalidArgument ? 2 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sspc_pcl_codec: %s\n", e.what());
    return 1;
  }
}
