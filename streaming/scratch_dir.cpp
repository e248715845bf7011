#include "streaming/scratch_dir.hpp"

#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <utility>
#include <vector>

#include "error/error.hpp"

namespace sspc::streaming {

ScratchDir::ScratchDir(const std::string& parent, const std::string& prefix) {
  if (parent.empty())
    throw Error(ErrorCode::InvalidArgument, "temporary directory: no path given");
  std::string pattern = (std::filesystem::path(parent) / (prefix + "XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  // mkdtemp picks the name and creates the directory in one step, so two
  // concurrent runs under the same parent cannot collide.
  if (::mkdtemp(name.data()) == nullptr)
    throw Error(ErrorCode::Io, parent + ": cannot create a temporary directory: " +
                                   std::strerror(errno));
  path_ = name.data();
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
  std::error_code ignored;  // a destructor cannot report; best effort
  std::filesystem::remove_all(path_, ignored);
  path_.clear();
}

}  // namespace sspc::streaming
