// lattice_rates: bits per point of the two modes of
// engine/coding/lattice_point_coder on generated sets and on the real scans
// of shared/data quantised at G-PCC's grid steps, beside G-PCC's octree
// rate from shared/peers/peers.csv, with single-thread speeds of the tree
// mode. Every set is decoded back and compared.
//
//   build/bench/lattice/sspc_lattice_rates [data_dir] [peers.csv]
//
// (table filled in below once measured)
#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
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
