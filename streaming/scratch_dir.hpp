#pragma once
// A uniquely named directory created under a given parent and removed, with
// everything in it, when its owner goes away, including during stack
// unwinding, so an aborted run leaves no bucket files behind. It is listed
// in io::TemporaryPaths, so a run stopped by SIGINT or SIGTERM removes it
// too; only SIGKILL (or a power cut) can leave "<parent>/<prefix><pid>-XXXXXX".
// Such leftovers are removed by the next run that makes a scratch
// directory under the same parent, once no process has their pid.
#include <string>

namespace sspc::streaming {

class ScratchDir {
 public:
  // Creates "<parent>/<prefix><pid>-XXXXXX" with a fresh unique suffix. Throws Io
  // naming the parent when it cannot.
  ScratchDir(const std::string& parent, const std::string& prefix);
  ~ScratchDir();
  ScratchDir(ScratchDir&& other) noexcept;
  ScratchDir& operator=(ScratchDir&& other) noexcept;
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::string& path() const { return path_; }
  // Leftovers of dead runs removed when this one was made.
  int stale_removed() const { return stale_removed_; }

 private:
  void remove() noexcept;

  std::string path_;  // empty once moved from
  int stale_removed_ = 0;
};

}  // namespace sspc::streaming
