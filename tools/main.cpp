// sspc: self-similarity point cloud compression, command line.
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#endif
#include <exception>
#include <utility>
#include <vector>

#include "error/error.hpp"
#include "tools/command.hpp"
#include "tools/interrupt_cleanup.hpp"
#include "tools/usage_errors.hpp"

namespace {

// Allocator settings for a process that codes tile after tile. Tiles
// allocate and free tens of megabytes each on whichever worker codes them:
// - one arena: with an arena per worker glibc keeps every arena's
//   high-water mark, and peak memory grew with the number of tiles
//   (164 MiB at 5 M points, 237 MiB at 500 M); with one it stays flat;
// - large blocks from the heap, kept when freed: mapping and unmapping them
//   per tile cost a tenth of the run in page faults. The streaming layer
//   trims the heap every few tiles instead.
void tune_allocator() {
#if defined(__GLIBC__)
  constexpr int kLargeBlock = 512 << 20;
  mallopt(M_ARENA_MAX, 1);
  mallopt(M_MMAP_THRESHOLD, kLargeBlock);
  mallopt(M_TRIM_THRESHOLD, kLargeBlock);
#endif
}

// Every block then comes from the one heap, and its pages are first
// touched soon after they are allocated: on 4 KiB pages that cost the
// bunny's encode 19,000 page faults, more than a quarter of its time.
// Growing the heap once by a stretch advised for transparent huge pages,
// and giving it back to the allocator (the trim threshold keeps it), puts
// the first blocks on 2 MiB pages: 600 faults. Nothing is resident until
// touched, and where the kernel has no such pages the advice is ignored.
// The stretch is kept to what one tile's coding reuses: over 256 MiB, a
// 50 M point city run, whose tiles free and reuse the stretch, peaked 47
// MiB higher (freed pieces of huge pages stay resident); over 128 MiB, as
// without the advice.
void back_heap_with_huge_pages() {
#if defined(__GLIBC__) && defined(MADV_HUGEPAGE)
  constexpr std::size_t kStretch = std::size_t{128} << 20;
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  void* block = std::malloc(kStretch);
  if (!block) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(block);
  const std::uintptr_t first = (begin + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t last = (begin + kStretch) & ~(kHugePage - 1);
  madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
  std::free(block);
#endif
}

int exit_status_for(sspc::ErrorCode code) {
  return code == sspc::ErrorCode::InvalidArgument ? 2 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  sspc::tools::remove_temporaries_on_interrupt();
  tune_allocator();
  back_heap_with_huge_pages();
  // Named, so usage lines say "sspc" rather than the path it was run by.
  CLI::App app{"sspc: compress dense 3D point clouds by the self-similarity of their surfaces", "sspc"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "sspc 0.1.0");
  std::vector<std::pair<CLI::App*, sspc::tools::CommandRunner>> commands;
  auto add = [&](sspc::tools::CommandRunner (*adder)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    sspc::tools::CommandRunner runner = adder(app);
    commands.emplace_back(app.get_subcommands({})[before], std::move(runner));
  };
  add(sspc::tools::add_compress_command);
  add(sspc::tools::add_decompress_command);
  add(sspc::tools::add_convert_command);
  add(sspc::tools::add_compare_command);
  add(sspc::tools::add_info_command);
  add(sspc::tools::add_verify_command);
  add(sspc::tools::add_synth_command);
  add(sspc::tools::add_demo_command);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with status 0; every real usage
    // error exits 2 whatever CLI11's own numbering.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fputs(sspc::tools::usage_error_message(app, e, argc, argv).c_str(), stderr);
    return 2;
  }
  try {
    for (auto& [sub, run] : commands)
      if (sub->parsed()) return run();
  } catch (const sspc::Error& e) {
    std::fprintf(stderr, "sspc: error: %s\n", e.what());
    return exit_status_for(e.code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sspc: internal error: %s\n", e.what());
    return 1;
  }
  return 2;
}
