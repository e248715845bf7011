#include "tools/progress_meter.hpp"

#include <unistd.h>

#include <cstring>
#include <string>

namespace sspc::tools {

namespace {

std::string duration_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else if (s >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%lds", s);
  return buf;
}

}  // namespace

ProgressMeter::Mode ProgressMeter::mode_for(bool forced, bool quiet) {
  if (quiet && !forced) return Mode::Off;
  if (::isatty(STDERR_FILENO)) return Mode::Terminal;
  return forced ? Mode::Log : Mode::Off;
}

ProgressMeter::ProgressMeter(Mode mode, std::FILE* out) : mode_(mode), out_(out) {}

ProgressMeter::~ProgressMeter() {
  if (mode_ == Mode::Terminal && drawn_) std::fputc('\n', out_);
}

streaming::ProgressSink ProgressMeter::sink() {
  if (mode_ == Mode::Off) return {};
  return [this](const streaming::ProgressEvent& e) { update(e); };
}

void ProgressMeter::update(const streaming::ProgressEvent& e) {
  const Clock::time_point now = Clock::now();
  const bool last = e.tiles_total > 0 && e.tiles_done == e.tiles_total;
  const auto gap = mode_ == Mode::Terminal ? std::chrono::milliseconds(200) : std::chrono::seconds(5);
  const bool new_stage = e.stage != stage_;
  if (!last && !new_stage && drawn_ && now - last_ < gap) return;
  last_ = now;
  stage_ = e.stage;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::string line = "sspc: ";
  line += e.stage;
  if (e.tiles_total > 0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " %llu/%llu tiles", static_cast<unsigned long long>(e.tiles_done),
                  static_cast<unsigned long long>(e.tiles_total));
    line += buf;
  }
  if (e.files_total > 0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " %llu/%llu files", static_cast<unsigned long long>(e.files_done),
                  static_cast<unsigned long long>(e.files_total));
    line += buf;
  }
  if (e.points_done > 0 && elapsed > 0) {
    char buf[48];
    std::snprintf(buf, sizeof buf, ", %.2f M points/s", static_cast<double>(e.points_done) / elapsed / 1e6);
    line += buf;
  }
  if (!e.rank_rates.empty()) {
    line += ", by rank";
    for (double rate : e.rank_rates) {
      char buf[24];
      std::snprintf(buf, sizeof buf, " %.2f", rate / 1e6);
      line += buf;
    }
  }
  // A total below the points done is not known (a share of a text file,
  // whose points are counted as it is read): no ETA.
  if (e.points_total > e.points_done && e.points_done > 0 && !last) {
    const double rate = static_cast<double>(e.points_done) / elapsed;
    line += ", ETA " + duration_text(static_cast<double>(e.points_total - e.points_done) / rate);
  }
  if (mode_ == Mode::Terminal) {
    std::fprintf(out_, "\r%-72s", line.c_str());
    std::fflush(out_);
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  drawn_ = true;
}

}  // namespace sspc::tools
