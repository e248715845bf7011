// sspc_example OUT.sspc: compresses a generated surface from memory into
// OUT.sspc, lists its tiles, decodes one corner of it and checks that the
// corner holds exactly the full decode's points there. Prints "ok" last.
#include <cmath>
#include <cstdio>
#include <vector>

#include <sspc/sspc.hpp>

namespace {

// A gently waved sheet, 2 m by 1 m, sampled every 5 mm with a little jitter.
std::vector<double> waved_sheet() {
  std::vector<double> xyz;
  for (int i = 0; i < 400; ++i)
    for (int j = 0; j < 200; ++j) {
      const double x = 0.005 * i + 0.001 * std::sin(7.0 * j), y = 0.005 * j + 0.001 * std::cos(5.0 * i);
      xyz.insert(xyz.end(), {x, y, 0.05 * std::sin(3 * x) * std::cos(4 * y)});
    }
  return xyz;
}

bool inside(const sspc::Box& box, const double* p) {
  for (int a = 0; a < 3; ++a)
    if (p[a] < box.min[a] || p[a] > box.max[a]) return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: sspc_example OUT.sspc\n");
    return 2;
  }
  sspc::tune_process_allocator();  // this program does little else
  try {
    const std::vector<double> xyz = waved_sheet();
    sspc::CompressSettings settings;
    settings.tile_points = 20000;  // a few tiles
    settings.progress = [](const sspc::Progress& p) {
      if (p.stage == "coding" && p.tiles_done == p.tiles_total) std::printf("coded %llu tiles\n", static_cast<unsigned long long>(p.tiles_done));
      return true;
    };
    const sspc::CompressSummary summary = sspc::compress({xyz.data(), xyz.size() / 3, {}}, argv[1], settings);
    std::printf("sspc %s: %llu points in %llu bytes\n", sspc::version(),
                static_cast<unsigned long long>(summary.points_in), static_cast<unsigned long long>(summary.bytes));

    const sspc::Container container(argv[1]);
    for (const sspc::TileInfo& t : container.tiles())
      std::printf("tile %zu: %llu points, %llu bytes\n", t.index, static_cast<unsigned long long>(t.points),
                  static_cast<unsigned long long>(t.bytes));
    const sspc::PointCloud all = container.decode();
    const sspc::Box corner{{0, 0, -1}, {0.5, 0.5, 1}};
    const sspc::PointCloud part = container.query(corner);
    std::size_t expected = 0;
    for (std::size_t i = 0; i < all.size(); ++i) expected += inside(corner, &all.xyz[3 * i]);
    std::printf("%zu of %zu decoded points in the corner\n", part.size(), all.size());
    if (part.size() != expected || part.size() == 0 || container.tiles().size() < 2) {
      std::printf("failed: the corner should hold %zu points\n", expected);
      return 1;
    }
  } catch (const sspc::Error& e) {
    std::fprintf(stderr, "sspc_example: %s (%s)\n", e.what(), sspc::error_code_name(e.code()));
    return 1;
  }
  std::printf("ok\n");
  return 0;
}
