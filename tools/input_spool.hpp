#pragma once
// Inputs that can be read only once and in order: "-" (stdin), a pipe, a
// FIFO, /dev/stdin, a process substitution. The compressor reads its input
// three times and the container reader needs random access, so such an
// input is first copied whole into a scratch directory,
// "<dir>/sspc-stdin-<pid>-XXXXXX" (streaming::ScratchDir: listed in
// io::TemporaryPaths from its creation, so an interrupted run removes it;
// the next run in the same directory removes one a killed run left), and
// the copy is read instead. The copy is named after the input ("stdin" for
// "-"), the name the container records as the source, and messages that
// name the copy are given back the user's name (user_names).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "error/error.hpp"
#include "streaming/scratch_dir.hpp"

namespace sspc::tools {

class InputSpool {
 public:
  // `directory`: where the copies go (scratch_directory).
  explicit InputSpool(std::string directory);

  // A name the readers can open as often as they like: `name` itself for a
  // regular file, a directory, an @list or a name that does not exist (the
  // reader then says so), /dev/stdin for "-" when stdin is a regular file
  // (< scan.ply), a copy for stdin and pipes otherwise. Throws Io naming the
  // input when it cannot be read or copied, InvalidArgument for "-" twice.
  std::string readable(const std::string& name);
  // `message` with each copy's path replaced by the name the user gave.
  std::string user_names(std::string message) const;
  // The name the user gave for `path` (a copy's), else `path`.
  std::string user_name(const std::string& path) const;

 private:
  std::string copy_of(const std::string& name);

  std::string directory_;
  std::optional<streaming::ScratchDir> scratch_;
  std::vector<std::pair<std::string, std::string>> copies_;  // copy (or /dev/stdin), the user's name
};

// Where an input's copy and other scratch files go: `tmp` (--tmp) when
// given, else the output's directory when the output is a file, else
// $TMPDIR or /tmp (a stream has no directory: /dev is no place for them).
std::string scratch_directory(const std::string& tmp, const std::string& output);

// Runs `run`; an sspc::Error from it comes out with the spool's copies
// and the io layer's stdout names ("-.las") called as the user knows them.
template <class Run>
auto with_user_names(const InputSpool& spool, Run&& run) {
  try {
    return run();
  } catch (const Error& e) {
    throw Error(e.code(), spool.user_names(e.what()));
  }
}

}  // namespace sspc::tools
