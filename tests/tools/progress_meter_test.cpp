#include "tools/progress_meter.hpp"

#include <catch2/catch.hpp>
#include <cstdio>
#include <memory>
#include <string>

namespace sspc::tools {
namespace {

std::string written(std::FILE* f) {
  std::string text;
  std::rewind(f);
  for (int c; (c = std::fgetc(f)) != EOF;) text.push_back(static_cast<char>(c));
  return text;
}

std::size_t lines(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

}  // namespace

TEST_CASE("progress log: a line at each change of stage, not at every event", "[tools][progress]") {
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> out(std::tmpfile(), &std::fclose);
  REQUIRE(out);
  {
    ProgressMeter meter(ProgressMeter::Mode::Log, out.get());
    meter.update(streaming::progress_of("bucketing", 0, 0, 0, 0));
    meter.update(streaming::progress_of("dictionary", 0, 4, 0, 100));
    // Within the log's few seconds of the last line, and not the last tile.
    meter.update(streaming::progress_of("coding", 1, 4, 25, 100));
    meter.update(streaming::progress_of("coding", 2, 4, 50, 100));
    meter.update(streaming::progress_of("coding", 4, 4, 100, 100));
  }
  const std::string text = written(out.get());
  CHECK(lines(text) == 4);
  CHECK(text.find("sspc: bucketing\n") == 0);
  CHECK(text.find("sspc: dictionary 0/4 tiles") != std::string::npos);
  CHECK(text.find("coding 1/4 tiles") != std::string::npos);
  CHECK(text.find("coding 2/4 tiles") == std::string::npos);
  CHECK(text.find("coding 4/4 tiles") != std::string::npos);
}

}  // namespace sspc::tools

namespace sspc::tools {

TEST_CASE("progress: bucketing several files shows the files read", "[tools][progress]") {
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> out(std::tmpfile(), &std::fclose);
  REQUIRE(out);
  {
    ProgressMeter meter(ProgressMeter::Mode::Log, out.get());
    streaming::ProgressEvent e = streaming::progress_of("bucketing", 0, 0, 10, 300);
    e.files_done = 2;
    e.files_total = 16;
    meter.update(e);
  }
  CHECK(written(out.get()).find("sspc: bucketing 2/16 files") == 0);
}

TEST_CASE("progress under mpirun: each rank's rate beside the job's", "[tools][progress][mpi]") {
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> out(std::tmpfile(), &std::fclose);
  REQUIRE(out);
  {
    ProgressMeter meter(ProgressMeter::Mode::Log, out.get());
    streaming::ProgressEvent e = streaming::progress_of("coding", 3, 8, 0, 800);
    e.rank_rates = {1.25e6, 0.5e6};
    meter.update(e);
  }
  CHECK(written(out.get()).find("sspc: coding 3/8 tiles, by rank 1.25 0.50") == 0);
}

}  // namespace sspc::tools
