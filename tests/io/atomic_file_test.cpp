// AtomicFile: nothing under the target name before commit, bytes exactly
// as written (buffered or not, overwritten or not), an existing file
// replaced in one step; TemporaryPaths: what is listed is removed by a
// cleanup, what was settled is not.
#include <filesystem>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/temporary_paths.hpp"
#include "io_test_support.hpp"

namespace sspc::io {
namespace {

using test::TempDir;

std::vector<std::uint8_t> pattern(std::size_t n) {
  std::vector<std::uint8_t> bytes(n);
  for (std::size_t i = 0; i < n; ++i) bytes[i] = static_cast<std::uint8_t>(i * 131 + (i >> 9));
  return bytes;
}

}  // namespace

TEST_CASE("an atomic file has no visible name until commit", "[io][atomic]") {
  TempDir dir("atomic-unnamed");
  const std::string path = dir.file("out.bin");
  AtomicFile file(path);
  file.write(pattern(1000));
  // The temporary is unnamed where the file system allows it (Linux tmpfs,
  // ext4, xfs, btrfs); otherwise it is the one named temporary.
  if (file.temp_path().empty()) {
    CHECK(dir.entries().empty());
  } else {
    CHECK(dir.entries() ==
          std::vector<std::string>{std::filesystem::path(file.temp_path()).filename().string()});
  }
  file.commit();
  CHECK(dir.entries() == std::vector<std::string>{"out.bin"});
  CHECK(test::read_bytes(path) == pattern(1000));
}

TEST_CASE("an atomic file keeps every byte across its buffer and overwrites", "[io][atomic]") {
  TempDir dir("atomic-bytes");
  const std::string path = dir.file("big.bin");
  const std::vector<std::uint8_t> bytes = pattern(3 * 1024 * 1024 + 17);
  std::vector<std::uint8_t> expected = bytes;
  {
    AtomicFile file(path);
    // Small writes, then one larger than the buffer, then small again.
    file.write(std::span(bytes).first(100));
    file.write(std::span(bytes).subspan(100, 2 * 1024 * 1024));
    for (std::size_t at = 100 + 2 * 1024 * 1024; at < bytes.size(); at += 4096)
      file.write(std::span(bytes).subspan(at, std::min<std::size_t>(4096, bytes.size() - at)));
    const char patch[] = "PATCH";
    for (std::uint64_t at : {std::uint64_t{3}, std::uint64_t{bytes.size() - 5}}) {
      file.overwrite(at, patch, 5);
      std::copy(patch, patch + 5, expected.begin() + static_cast<std::ptrdiff_t>(at));
    }
    CHECK(file.bytes_written() == bytes.size());
    CHECK_THROWS_AS(file.overwrite(bytes.size() - 2, patch, 5), Error);
    file.commit();
  }
  CHECK(test::read_bytes(path) == expected);
}

TEST_CASE("an atomic file replaces an existing file only at commit", "[io][atomic]") {
  TempDir dir("atomic-replace");
  const std::string path = dir.file("t.bin");
  test::write_bytes(path, {1, 2, 3});
  {
    AtomicFile abandoned(path);
    abandoned.write(pattern(10));
  }
  CHECK(test::read_bytes(path) == std::vector<std::uint8_t>{1, 2, 3});
  AtomicFile file(path);
  file.write(pattern(10));
  CHECK(test::read_bytes(path) == std::vector<std::uint8_t>{1, 2, 3});
  file.commit();
  CHECK(test::read_bytes(path) == pattern(10));
  CHECK(dir.entries() == std::vector<std::string>{"t.bin"});
}

TEST_CASE("an atomic file in a missing directory is an Io error naming it", "[io][atomic]") {
  try {
    AtomicFile file("/nonexistent-dir/x.bin");
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.code() == ErrorCode::Io);
    CHECK(std::string(e.what()).find("/nonexistent-dir/x.bin") != std::string::npos);
  }
}

TEST_CASE("temporary paths are removed by remove and kept once settled", "[io][atomic]") {
  TempDir dir("temporary-paths");
  TemporaryPaths& paths = TemporaryPaths::of_process();
  const std::string scratch = paths.create([&] {
    std::filesystem::create_directories(dir.file("scratch/sub"));
    test::write_bytes(dir.file("scratch/sub/f.bin"), {7});
    return dir.file("scratch");
  });
  paths.remove(scratch);
  CHECK_FALSE(std::filesystem::exists(scratch));

  const std::string kept = paths.create([&] {
    test::write_bytes(dir.file("kept.partial"), {1});
    return dir.file("kept.partial");
  });
  paths.settle(kept, [&] { std::filesystem::rename(kept, dir.file("kept")); });
  CHECK(dir.entries() == std::vector<std::string>{"kept"});
  // A settle that throws leaves the path listed, for its owner to remove.
  const std::string failed = paths.create([&] {
    test::write_bytes(dir.file("failed.partial"), {1});
    return dir.file("failed.partial");
  });
  CHECK_THROWS(paths.settle(failed, [] { throw Error(ErrorCode::Io, "refused"); }));
  paths.remove(failed);
  CHECK(dir.entries() == std::vector<std::string>{"kept"});
}

}  // namespace sspc::io
