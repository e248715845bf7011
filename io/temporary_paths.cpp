#include "io/temporary_paths.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <system_error>

namespace sspc::io {

namespace {

void remove_path(const std::string& path) noexcept {
  std::error_code ignored;  // best effort: the caller is cleaning up
  std::filesystem::remove_all(path, ignored);
}

}  // namespace

TemporaryPaths& TemporaryPaths::of_process() {
  static TemporaryPaths* const paths = new TemporaryPaths();
  return *paths;
}

std::string TemporaryPaths::create(const std::function<std::string()>& create) {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::string path = create();
  paths_.push_back(path);
  return path;
}

void TemporaryPaths::settle(const std::string& path, const std::function<void()>& settle) {
  const std::lock_guard<std::mutex> lock(mutex_);
  settle();
  forget(path);
}

void TemporaryPaths::remove(const std::string& path) noexcept {
  const std::lock_guard<std::mutex> lock(mutex_);
  remove_path(path);
  forget(path);
}

void TemporaryPaths::forget(const std::string& path) {
  const auto it = std::find(paths_.begin(), paths_.end(), path);
  if (it != paths_.end()) paths_.erase(it);
}

void TemporaryPaths::remove_all_and_hold() noexcept {
  mutex_.lock();  // never unlocked: the process exits next
  for (const std::string& path : paths_) {
    // Renamed first, so that a thread still writing cannot create a new
    // file under the old name while the directory is being emptied.
    const std::string doomed = path + ".removing-" + std::to_string(::getpid());
    remove_path(std::rename(path.c_str(), doomed.c_str()) == 0 ? doomed : path);
  }
}

}  // namespace sspc::io
