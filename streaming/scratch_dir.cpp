#include "streaming/scratch_dir.hpp"

#include <stdlib.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "error/error.hpp"
#include "io/temporary_paths.hpp"

namespace sspc::streaming {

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
}

ScratchDir::~ScratchDir() { remove(); }

ScratchDir::ScratchDir(ScratchDir&& other) noexcept : path_(std::exchange(other.path_, {})) {}

ScratchDir& ScratchDir::operator=(ScratchDir&& other) noexcept {
  if (this != &other) {
    remove();
    path_ = std::exchange(other.path_, {});
  }
  return *this;
}

void ScratchDir::remove() noexcept {
  if (path_.empty()) return;
  io::TemporaryPaths::of_process().remove(path_);  // best effort: a destructor cannot report
  path_.clear();
}

}  // namespace sspc::streaming
