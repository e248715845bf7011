// lattice_rates: bits per point of the two modes of
// engine/coding/lattice_point_coder on generated sets and on the real scans
// of shared/data quantised at G-PCC's grid steps, beside G-PCC's octree
// rate from shared/peers/peers.csv, with single-thread speeds of the tree
// mode. Every set is decoded back and compared.
//
//   build/bench/lattice/sspc_lattice_rates [data_dir] [peers.csv]
//
// "tree" and "gaps" force one mode (bits per distinct cell); "best" is what
// the chooser keeps, per input point as peers.csv counts G-PCC's rate.
// Cells: floor((p - bbox min) / step), step = largest bbox side / 2^b for
// "depthb" (G-PCC's grid). Speeds: one core, process CPU time, fastest of 3
// runs, tree mode alone (the chooser adds the gap trial and the sort).
// Measured at the commit that last changed this table (Release, g++ 12,
// AMD EPYC, 2 cores shared with other work at a load of about 6: speeds
// are low by an unknown factor). G-PCC quantises on its own (origin,
// rounding), so its cell counts differ by up to 2 % at the coarsest steps
// (autzen depth8: 29,539 cells here, 30,113 points out of G-PCC).
//
// | set | input pts | cells | depth | tree b/cell | gaps b/cell | best b/input pt | G-PCC b/input pt | enc Mpt/s | dec Mpt/s |
// |---|---:|---:|---:|---:|---:|---:|---:|---:|---:|
// | uniform 10 in 2^10 | 10 | 10 | 10 | 32.000 | 29.600 | 29.600 |  | 0.1 | 0.1 |
// | uniform 1000 in 2^10 | 1000 | 1000 | 10 | 22.360 | 21.632 | 21.632 |  | 1.1 | 1.1 |
// | uniform 100000 in 2^10 | 100000 | 100000 | 10 | 15.012 | 14.872 | 14.872 |  | 1.0 | 1.2 |
// | uniform 10 in 2^16 | 10 | 10 | 16 | 49.600 | 48.000 | 48.000 |  | 0.1 | 0.1 |
// | uniform 1000 in 2^16 | 1000 | 1000 | 16 | 40.320 | 39.640 | 39.640 |  | 1.1 | 1.1 |
// | uniform 100000 in 2^16 | 100000 | 100000 | 16 | 33.012 | 32.871 | 32.871 |  | 1.1 | 1.2 |
// | uniform 10 in 2^21 | 10 | 10 | 21 | 64.000 | 63.200 | 63.200 |  | 0.1 | 0.1 |
// | uniform 1000 in 2^21 | 1000 | 1000 | 21 | 55.376 | 54.624 | 54.624 |  | 1.0 | 1.1 |
// | uniform 100000 in 2^21 | 100000 | 100000 | 21 | 48.015 | 47.872 | 47.872 |  | 1.1 | 1.2 |
// | plane 1M, noise step/4, step 2^-8 | 1000000 | 126727 | 9 | 0.586 | 1.988 | 0.074 |  | 7.0 | 10.4 |
// | sphere 1M, noise step/4, step 2^-8 | 1000000 | 674502 | 10 | 2.500 | 3.976 | 1.686 |  | 3.0 | 3.3 |
// | plane 1M, noise step/4, step 2^-10 | 1000000 | 737122 | 11 | 2.659 | 4.146 | 1.960 |  | 3.0 | 3.2 |
// | sphere 1M, noise step/4, step 2^-10 | 1000000 | 973210 | 12 | 7.336 | 9.010 | 7.139 |  | 1.0 | 1.0 |
// | plane 1M, noise step/4, step 2^-12 | 1000000 | 979677 | 13 | 7.608 | 9.386 | 7.453 |  | 0.9 | 1.0 |
// | sphere 1M, noise step/4, step 2^-12 | 1000000 | 998257 | 14 | 13.163 | 14.874 | 13.140 |  | 0.9 | 0.9 |
// | height field 1M (bench/micro surface) | 1000000 | 1000000 | 10 | 0.377 | 2.737 | 0.377 |  | 4.7 | 5.5 |
// | bunny-scans-merged depth8 | 362272 | 152395 | 8 | 1.375 | 2.920 | 0.579 | 0.534 | 3.9 | 4.8 |
// | bunny-scans-merged depth8.75 | 362272 | 276279 | 9 | 2.657 | 3.990 | 2.026 | 2.001 | 2.8 | 3.1 |
// | bunny-scans-merged depth9 | 362272 | 302643 | 9 | 3.284 | 4.592 | 2.744 | 2.726 | 2.3 | 2.5 |
// | bunny-scans-merged depth10 | 362272 | 351967 | 10 | 6.118 | 7.350 | 5.944 | 5.922 | 1.1 | 1.2 |
// | dragon-stand-merged depth8.5 | 469193 | 170888 | 9 | 1.422 | 2.878 | 0.518 | 0.490 | 5.0 | 6.0 |
// | dragon-stand-merged depth9 | 469193 | 279753 | 9 | 2.010 | 3.325 | 1.198 | 1.171 | 4.4 | 4.8 |
// | dragon-stand-merged depth10 | 469193 | 424947 | 10 | 4.417 | 5.565 | 4.000 | 4.098 | 2.0 | 2.3 |
// | lille-street depth8 | 170610 | 52055 | 8 | 1.235 | 2.796 | 0.377 | 0.389 | 5.9 | 6.2 |
// | lille-street depth9 | 170610 | 141212 | 9 | 2.339 | 3.657 | 1.936 | 1.965 | 4.4 | 4.6 |
// | lille-street depth10 | 170610 | 170604 | 10 | 5.217 | 6.475 | 5.217 | 5.209 | 1.7 | 1.8 |
// | lille-street depth11 | 170610 | 170610 | 11 | 8.166 | 9.503 | 8.166 | 8.087 | 1.2 | 1.3 |
// | kitti-000000 depth8 | 124668 | 8548 | 8 | 2.865 | 4.028 | 0.196 | 0.198 | 3.6 | 3.9 |
// | kitti-000000 depth9 | 124668 | 19995 | 9 | 3.146 | 4.455 | 0.505 | 0.510 | 3.2 | 3.5 |
// | kitti-000000 depth10 | 124668 | 41656 | 10 | 3.587 | 4.968 | 1.199 | 1.224 | 2.8 | 3.0 |
// | kitti-000000 depth11 | 124668 | 73052 | 11 | 4.308 | 5.792 | 2.525 | 2.590 | 2.2 | 2.4 |
// | kitti-000000 depth12 | 124668 | 102835 | 12 | 5.530 | 7.183 | 4.562 | 4.662 | 1.7 | 1.9 |
// | autzen depth8 | 110000 | 29539 | 8 | 1.610 | 2.661 | 0.432 | 0.453 | 5.8 | 6.2 |
// | autzen depth9 | 110000 | 78706 | 9 | 2.054 | 3.189 | 1.470 | 1.636 | 4.5 | 4.9 |
// | autzen depth10 | 110000 | 107529 | 10 | 4.271 | 5.680 | 4.175 | 4.007 | 2.2 | 2.3 |
// | autzen depth11 | 110000 | 109959 | 11 | 6.863 | 8.643 | 6.861 | 6.376 | 1.4 | 1.5 |
// | autzen depth12 | 110000 | 109999 | 12 | 9.847 | 11.666 | 9.847 | 9.171 | 1.3 | 1.4 |
#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bench/lattice/lattice_sets.hpp"
#include "engine/coding/lattice_point_coder.hpp"
#include "engine/coding/range_coder.hpp"
#include "error/error.hpp"
#include "io/point_format.hpp"
#include "io/point_reader.hpp"

namespace {

using sspc::bench::LatticeSet;
using sspc::engine::LatticeMode;
using sspc::engine::RangeDecoder;
using sspc::engine::RangeEncoder;

// Process CPU time: on a shared machine wall time also counts the others.
double seconds_since(std::clock_t start) {
  return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}

std::vector<std::uint8_t> encoded(const LatticeSet& set, LatticeMode mode) {
  RangeEncoder encoder;
  sspc::engine::encode_lattice_points(encoder, set.cells, set.depth, mode);
  return encoder.finish();
}

struct Measure {
  double tree_bits = 0, gap_bits = 0;
  double encode_mpts = 0, decode_mpts = 0;
  bool exact = false;
};

Measure measure(const LatticeSet& set) {
  constexpr int kRuns = 3;  // the fastest run: the machine is shared
  Measure m;
  std::vector<std::uint8_t> tree;
  double encode_s = 1e30, decode_s = 1e30;
  for (int run = 0; run < kRuns; ++run) {
    const std::clock_t start = std::clock();
    tree = encoded(set, LatticeMode::OccupancyTree);
    encode_s = std::min(encode_s, seconds_since(start));
  }
  const std::vector<std::uint8_t> gaps = encoded(set, LatticeMode::MortonGaps);
  m.tree_bits = 8.0 * static_cast<double>(tree.size());
  m.gap_bits = 8.0 * static_cast<double>(gaps.size());
  RangeDecoder decoder(tree, "lattice rates");
  std::vector<sspc::engine::LatticeCell> back;
  for (int run = 0; run < kRuns; ++run) {
    const std::clock_t start = std::clock();
    decoder = RangeDecoder(tree, "lattice rates");
    back = sspc::engine::decode_lattice_points(decoder, set.cells.size(), set.depth);
    decode_s = std::min(decode_s, seconds_since(start));
  }
  std::vector<sspc::engine::LatticeCell> expected = set.cells;
  std::sort(expected.begin(), expected.end());
  std::sort(back.begin(), back.end());
  m.exact = back == expected && decoder.at_exact_end();
  const double n = static_cast<double>(set.cells.size());
  m.encode_mpts = n / encode_s / 1e6;
  m.decode_mpts = n / decode_s / 1e6;
  return m;
}

// G-PCC octree bpp by "cloud,depthB".
std::map<std::string, double> gpcc_rates(const std::string& csv) {
  std::map<std::string, double> rates;
  std::ifstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    if (fields.size() > 6 && fields[1] == "gpcc_octree") rates[fields[0] + "," + fields[2]] = std::stod(fields[6]);
  }
  return rates;
}

void header() {
  std::printf("| set | input pts | cells | depth | tree b/cell | gaps b/cell | best b/input pt | G-PCC b/input pt | enc Mpt/s | dec Mpt/s |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
}

template <class Make>
void row(const std::string& name, Make&& make, double gpcc) {
  if (const char* only = std::getenv("LATTICE_ONLY")) {
    bool hit = false;
    std::stringstream ss(only);
    for (std::string f; std::getline(ss, f, '|');) hit |= (name + " ").find(f + " ") != std::string::npos;
    if (!hit) return;
  }
  const LatticeSet set = make();
  const Measure m = measure(set);
  const double cells = static_cast<double>(set.cells.size());
  const double best = std::min(m.tree_bits, m.gap_bits) / static_cast<double>(set.input_points);
  char reference[32] = "";
  if (gpcc > 0) std::snprintf(reference, sizeof reference, "%.3f", gpcc);
  std::printf("| %s | %llu | %zu | %d | %.3f | %.3f | %.3f | %s | %.1f | %.1f |%s\n", name.c_str(),
              static_cast<unsigned long long>(set.input_points), set.cells.size(), set.depth,
              m.tree_bits / cells, m.gap_bits / cells, best, reference, m.encode_mpts, m.decode_mpts,
              m.exact ? "" : " ROUND TRIP FAILED");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  // The heap settings of the sspc tool (tools/main.cpp): large blocks stay
  // mapped between calls, as they do between tiles.
  mallopt(M_MMAP_THRESHOLD, 512 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
  const std::string data = argc > 1 ? argv[1] : SSPC_SHARED_DATA;
  const std::string peers = argc > 2 ? argv[2] : data + "/../peers/peers.csv";
  try {
    header();
    for (const int depth : {10, 16, 21}) {
      for (const std::uint64_t n : {10, 1000, 100000}) {
        row("uniform " + std::to_string(n) + " in 2^" + std::to_string(depth), [&] { return sspc::bench::uniform_cells(n, depth, 7); }, 0);
      }
    }
    for (const double step : {1.0 / 256, 1.0 / 1024, 1.0 / 4096}) {
      char name[64];
      std::snprintf(name, sizeof name, "plane 1M, noise step/4, step 2^%.0f", std::log2(step));
      row(name, [&] { return sspc::bench::noisy_plane(1000000, step / 4, step, 3); }, 0);
      std::snprintf(name, sizeof name, "sphere 1M, noise step/4, step 2^%.0f", std::log2(step));
      row(name, [&] { return sspc::bench::noisy_sphere(1000000, step / 4, step, 5); }, 0);
    }
    row("height field 1M (bench/micro surface)", [] { return sspc::bench::height_field_cells(1000000); }, 0);
    const std::map<std::string, double> gpcc = gpcc_rates(peers);
    const struct {
      const char* cloud;
      std::vector<double> bits;
    } clouds[] = {{"bunny-scans-merged", {8, 8.75, 9, 10}},
                  {"dragon-stand-merged", {8.5, 9, 10}},
                  {"lille-street", {8, 9, 10, 11}},
                  {"kitti-000000", {8, 9, 10, 11, 12}},
                  {"autzen", {8, 9, 10, 11, 12}}};
    for (const auto& cloud : clouds) {
      const std::string path = data + "/" + cloud.cloud + ".ply";
      if (!std::ifstream(path)) {
        std::fprintf(stderr, "lattice_rates: %s absent, skipped\n", path.c_str());
        continue;
      }
      const auto reader = sspc::io::open_point_reader(path);
      const sspc::io::PointBlock points = sspc::io::read_all(*reader);
      for (const double b : cloud.bits) {
        char setting[32];
        std::snprintf(setting, sizeof setting, "depth%g", b);
        const auto it = gpcc.find(std::string(cloud.cloud) + "," + setting);
        row(std::string(cloud.cloud) + " " + setting, [&] { return sspc::bench::quantised_cloud(points, b); },
            it == gpcc.end() ? 0 : it->second);
      }
    }
  } catch (const sspc::Error& e) {
    std::fprintf(stderr, "lattice_rates: %s\n", e.what());
    return 1;
  }
  return 0;
}
