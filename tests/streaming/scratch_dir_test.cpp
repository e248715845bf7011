// The scratch directory of the bucketing pass: made fresh, gone with its
// owner, and the leftovers of runs killed outright (SIGKILL) cleared by the
// next run, while anything that is not such a leftover stays.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "streaming/scratch_dir.hpp"
#include "tests/codec/codec_test_support.hpp"

namespace fs = std::filesystem;

namespace {

// Above Linux's largest pid (2^22), so no process has it.
const std::string kDeadPid = "4194305";

void make_dir_with_file(const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream(dir / "tile-0.bucket") << "bucket bytes";
}

}  // namespace

TEST_CASE("a scratch directory is made fresh and removed with its owner", "[streaming][scratch]") {
  sspc::test::ScratchDir parent("scratch-own");
  std::string path;
  {
    const sspc::streaming::ScratchDir dir(parent.file(""), "sspc-buckets-");
    path = dir.path();
    CHECK(fs::is_directory(path));
    CHECK(fs::path(path).filename().string().rfind("sspc-buckets-" + std::to_string(::getpid()) + "-", 0) == 0);
    std::ofstream(fs::path(path) / "b") << "x";
  }
  CHECK_FALSE(fs::exists(path));
}

TEST_CASE("leftovers of dead runs go, everything else stays", "[streaming][scratch]") {
  sspc::test::ScratchDir parent("scratch-stale");
  const fs::path root = parent.file("");
  const fs::path dead = root / ("sspc-buckets-" + kDeadPid + "-Ab12Cd");
  const fs::path alive = root / ("sspc-buckets-" + std::to_string(::getppid()) + "-Ab12Cd");
  const fs::path not_ours = root / ("sspc-buckets-" + kDeadPid + "-sevench");
  const fs::path other_prefix = root / ("sspc-other-" + kDeadPid + "-Ab12Cd");
  const fs::path a_file = root / ("sspc-buckets-" + kDeadPid + "-Zz99Yy");
  for (const fs::path& d : {dead, alive, not_ours, other_prefix}) make_dir_with_file(d);
  std::ofstream(a_file) << "a user's file";

  const sspc::streaming::ScratchDir dir(root.string(), "sspc-buckets-");
  CHECK(dir.stale_removed() == 1);
  CHECK_FALSE(fs::exists(dead));
  CHECK(fs::exists(alive / "tile-0.bucket"));
  CHECK(fs::exists(not_ours / "tile-0.bucket"));
  CHECK(fs::exists(other_prefix / "tile-0.bucket"));
  CHECK(fs::exists(a_file));
  CHECK(fs::is_directory(dir.path()));
}
