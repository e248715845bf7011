#pragma once
// Progress of a long job on stderr: stage, tiles done of total, points per
// second and the time left. On a terminal one line is redrawn in place; when
// asked for with --progress elsewhere (a log), a line every few seconds and
// one at every change of stage, so a log shows how long each stage took.
#include <chrono>
#include <cstdio>
#include <string>

#include "streaming/compressor.hpp"

namespace sspc::tools {

class ProgressMeter {
 public:
  enum class Mode { Off, Terminal, Log };
  // Terminal when stderr is one and not quiet; Log when `forced` elsewhere.
  static Mode mode_for(bool forced, bool quiet);

  explicit ProgressMeter(Mode mode, std::FILE* out = stderr);
  ~ProgressMeter();  // ends a redrawn line
  ProgressMeter(const ProgressMeter&) = delete;
  ProgressMeter& operator=(const ProgressMeter&) = delete;

  void update(const streaming::ProgressEvent& e);
  // An empty sink when off, so the job does not even call.
  streaming::ProgressSink sink();

 private:
  using Clock = std::chrono::steady_clock;
  Mode mode_;
  std::FILE* out_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_{};
  bool drawn_ = false;
  std::string stage_;
};

}  // namespace sspc::tools
