#pragma once
// The names a run makes only for itself while it works (a scratch
// directory, an output not yet complete), in the one list an interrupted
// process can reach: on SIGINT or SIGTERM the command line removes what is
// listed before it exits (tools/interrupt_cleanup.hpp). A name is listed
// from the moment it exists until its owner removes it or renames it to its
// final name, and each of these steps runs under the list's lock, so a
// cleanup never meets a rename or a removal half done.
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace sspc::io {

class TemporaryPaths {
 public:
  // The process's one list: a signal reaches a process, not an object.
  // Never destroyed, since a signal may arrive while the process exits.
  static TemporaryPaths& of_process();

  // Runs `create`, which makes a file or directory and returns its path,
  // and lists that path. Exceptions from `create` propagate; nothing is
  // listed then.
  std::string create(const std::function<std::string()>& create);
  // Runs `settle`, which removes `path` or renames it away, and then
  // forgets `path`. When `settle` throws, `path` stays listed. An unlisted
  // path (or an empty one) only runs `settle` under the lock.
  void settle(const std::string& path, const std::function<void()>& settle);
  // Removes `path` (with its contents when a directory) and forgets it; a
  // destructor's cleanup, so it never throws.
  void remove(const std::string& path) noexcept;

  // For a process about to exit on a signal: removes every listed path and
  // keeps the lock for good, so that nothing is created or published after
  // it.
  void remove_all_and_hold() noexcept;

 private:
  TemporaryPaths() = default;
  void forget(const std::string& path);

  std::mutex mutex_;
  std::vector<std::string> paths_;
};

}  // namespace sspc::io
