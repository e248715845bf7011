// Outputs that are not regular files: what io::resolve_output makes of a
// name, and AtomicFile writing through to a pipe (in order, or spooled for
// a writer that rewrites its header), following a symbolic link, never
// replacing what is not a regular file.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/output_target.hpp"
#include "io/point_writer.hpp"
#include "io_test_support.hpp"

namespace sspc::io {
namespace {

using test::TempDir;

std::vector<std::uint8_t> bytes_of(const std::string& text) { return {text.begin(), text.end()}; }

// A pipe whose write end is reached as /dev/fd/N.
struct Pipe {
  int read_end = -1, write_end = -1;
  Pipe() {
    int fds[2];
    REQUIRE(::pipe2(fds, O_CLOEXEC) == 0);
    read_end = fds[0];
    write_end = fds[1];
    ::fcntl(read_end, F_SETFL, O_NONBLOCK);
  }
  ~Pipe() {
    ::close(read_end);
    if (write_end >= 0) ::close(write_end);
  }
  std::string name() const { return "/dev/fd/" + std::to_string(write_end); }
  std::string drain() const {
    std::string got;
    char buffer[4096];
    for (ssize_t n; (n = ::read(read_end, buffer, sizeof buffer)) > 0;) got.append(buffer, static_cast<std::size_t>(n));
    return got;
  }
};

}  // namespace

TEST_CASE("output names resolve to files, streams and refusals", "[io][output]") {
  TempDir dir("output-resolve");
  CHECK(resolve_output("-").kind == OutputKind::stream);
  CHECK(resolve_output("-").descriptor == 1);
  CHECK(resolve_output("-.las").descriptor == 1);
  CHECK(resolve_output("/dev/stdout").descriptor == 1);
  CHECK(resolve_output("/dev/fd/7").descriptor == 7);
  const OutputTarget null = resolve_output("/dev/null");
  CHECK(null.kind == OutputKind::stream);
  CHECK(null.path == "/dev/null");

  const std::string plain = dir.file("a.sspc");
  CHECK(resolve_output(plain).kind == OutputKind::file);
  CHECK_FALSE(resolve_output(plain).exists);
  test::write_bytes(plain, {1});
  CHECK(resolve_output(plain).exists);

  std::filesystem::create_symlink("a.sspc", dir.file("link.sspc"));
  const OutputTarget link = resolve_output(dir.file("link.sspc"));
  CHECK(link.kind == OutputKind::file);
  CHECK(std::filesystem::equivalent(link.path, plain));
  CHECK(link.exists);
  std::filesystem::create_symlink("sub/none.sspc", dir.file("dangling.sspc"));
  CHECK(resolve_output(dir.file("dangling.sspc")).path == dir.file("sub/none.sspc"));

  std::filesystem::create_symlink("loop-b", dir.file("loop-a"));
  std::filesystem::create_symlink("loop-a", dir.file("loop-b"));
  test::require_error([&] { resolve_output(dir.file("loop-a")); }, ErrorCode::InvalidArgument, "symbolic links");
  test::require_error([&] { resolve_output(dir.file("")); }, ErrorCode::InvalidArgument, "is a directory");
}

TEST_CASE("stdout names carry a point format", "[io][output]") {
  CHECK(point_format_for_path("-") == PointFormat::Ply);
  CHECK(point_format_for_path("-.las") == PointFormat::Las);
  CHECK(point_format_for_path("-.xyz") == PointFormat::Xyz);
  CHECK(point_format_for_path("/dev/null") == PointFormat::Ply);
  CHECK(user_output_name("-") == "-");
  CHECK(user_output_name("-.las") == "./-.las");
  CHECK(output_label("-.laz") == "stdout");
}

TEST_CASE("an atomic file writes through to a pipe in order", "[io][output]") {
  Pipe pipe;
  AtomicFile file(pipe.name());
  CHECK(file.streams());
  file.write(bytes_of("header;"));
  file.write(bytes_of("body"));
  file.commit();
  CHECK(pipe.drain() == "header;body");
}

TEST_CASE("an atomic file that rewrites its header reaches a pipe only at commit", "[io][output]") {
  Pipe pipe;
  {
    AtomicFile abandoned(pipe.name(), WriteOrder::rewrites);
    abandoned.write(bytes_of("never sent"));
  }
  CHECK(pipe.drain().empty());
  AtomicFile file(pipe.name(), WriteOrder::rewrites);
  file.write(bytes_of("count 000;"));
  // Past the buffer, so the spool holds bytes before the header is patched.
  const std::string body(3 << 20, 'b');
  file.write(body.data(), body.size());
  file.overwrite(6, "123", 3);
  CHECK(pipe.drain().empty());
  // Drained while it is copied: a pipe holds 64 KiB.
  std::string got;
  std::thread reader([&] {
    ::fcntl(pipe.read_end, F_SETFL, 0);
    char buffer[65536];
    for (ssize_t n; (n = ::read(pipe.read_end, buffer, sizeof buffer)) > 0;) got.append(buffer, static_cast<std::size_t>(n));
  });
  file.commit();
  ::close(pipe.write_end);
  pipe.write_end = -1;
  reader.join();
  CHECK(got == "count 123;" + body);
}

TEST_CASE("an atomic file follows a symbolic link and keeps it", "[io][output]") {
  TempDir dir("output-link");
  std::filesystem::create_directories(dir.file("real"));
  test::write_bytes(dir.file("real/t.bin"), {1, 2, 3});
  std::filesystem::create_symlink("real/t.bin", dir.file("link.bin"));
  AtomicFile file(dir.file("link.bin"));
  file.write(bytes_of("new"));
  file.commit();
  CHECK(std::filesystem::is_symlink(dir.file("link.bin")));
  CHECK(test::read_bytes(dir.file("real/t.bin")) == bytes_of("new"));
  CHECK(dir.entries() == std::vector<std::string>{"link.bin", "real"});
}

TEST_CASE("an atomic file writes through to /dev/null and leaves it a device", "[io][output]") {
  AtomicFile file("/dev/null", WriteOrder::rewrites);
  file.write(bytes_of("0000 and more"));
  file.overwrite(0, "1234", 4);
  file.commit();
  struct stat st {};
  REQUIRE(::stat("/dev/null", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));
}

}  // namespace sspc::io
