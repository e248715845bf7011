#include "streaming/scratch_dir.hpp"

#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "error/error.hpp"
#include "io/temporary_paths.hpp"

namespace sspc::streaming {

namespace {

// The pid of "<prefix><pid>-XXXXXX", or 0 when the name is not of that form.
pid_t pid_in(const std::string& name, const std::string& prefix) {
  if (name.compare(0, prefix.size(), prefix) != 0) return 0;
  std::size_t at = prefix.size();
  pid_t pid = 0;
  for (; at < name.size() && name[at] >= '0' && name[at] <= '9' && at - prefix.size() < 9; ++at)
    pid = pid * 10 + (name[at] - '0');
  if (at == prefix.size() || name.size() != at + 7 || name[at] != '-') return 0;
  for (std::size_t k = at + 1; k < name.size(); ++k)
    if (!std::isalnum(static_cast<unsigned char>(name[k]))) return 0;
  return pid;
}

// Removes the scratch directories of runs that are gone: their pid names
// no process (kill reports ESRCH), and the directory is ours.
int remove_stale(const std::string& parent, const std::string& prefix) {
  int removed = 0;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(parent, ec)) {
    const pid_t pid = pid_in(entry.path().filename().string(), prefix);
    if (pid <= 0 || pid == ::getpid() || !entry.is_directory(ec)) continue;
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to probe
    struct stat st {};
    if (::stat(entry.path().c_str(), &st) != 0 || st.st_uid != ::geteuid()) continue;
    if (std::filesystem::remove_all(entry.path(), ec) > 0 && !ec) ++removed;
  }
  return removed;
}

}  // namespace

ScratchDir::ScratchDir(const std::string& parent, const std::string& prefix) {
  if (parent.empty())
    throw Error(ErrorCode::InvalidArgument, "temporary directory: no path given");
  // The pid in the name tells a user whether the run that made a directory
  // left behind (by SIGKILL) is still alive.
  const std::string name_pattern = prefix + std::to_string(::getpid()) + "-XXXXXX";
  std::string pattern = (std::filesystem::path(parent) / name_pattern).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  // mkdtemp picks the name and creates the directory in one step, so two
  // concurrent runs under the same parent cannot collide; listed at once,
  // so that an interrupted run removes it.
  path_ = io::TemporaryPaths::of_process().create([&] {
    if (::mkdtemp(name.data()) == nullptr)
      throw Error(ErrorCode::Io, parent + ": cannot create a temporary directory: " +
                                     std::strerror(errno));
    return std::string(name.data());
  });
  stale_removed_ = remove_stale(parent, prefix);
}

ScratchDir::~ScratchDir() { remove(); }

ScratchDir::ScratchDir(ScratchDir&& other) noexcept
    : path_(std::exchange(other.path_, {})), stale_removed_(other.stale_removed_) {}

ScratchDir& ScratchDir::operator=(ScratchDir&& other) noexcept {
  if (this != &other) {
    remove();
    path_ = std::exchange(other.path_, {});
    stale_removed_ = other.stale_removed_;
  }
  return *this;
}

void ScratchDir::remove() noexcept {
  if (path_.empty()) return;
  io::TemporaryPaths::of_process().remove(path_);  // best effort: a destructor cannot report
  path_.clear();
}

}  // namespace sspc::streaming
