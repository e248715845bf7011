#include "tools/input_spool.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "io/output_target.hpp"

namespace sspc::tools {

namespace {

constexpr std::size_t kCopyBytes = std::size_t{1} << 20;

// Only what can be read once and in order needs a copy; a name that is not
// there is left to the reader, whose message says so.
bool needs_copy(const std::string& name) {
  if (name == "-") return true;
  if (name.size() > 1 && name[0] == '@') return false;
  struct stat st {};
  if (::stat(name.c_str(), &st) != 0) return false;
  return !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

// The copy's file name: the input's, so that the container's source list
// shows it ("stdin" for "-").
std::string copy_name(const std::string& name, std::size_t index) {
  std::string base = name == "-" ? "stdin" : std::filesystem::path(name).filename().string();
  if (base.empty() || base == "." || base == "..") base = "input";
  return index == 0 ? base : std::to_string(index) + "-" + base;
}

[[noreturn]] void copy_failed(const std::string& label, const std::string& what, int error = errno) {
  throw Error(ErrorCode::Io, label + ": " + what + ": " + std::strerror(error));
}

void copy_stream(int from, int to, const std::string& label, const std::string& copy) {
  std::vector<char> buffer(kCopyBytes);
  for (;;) {
    const ssize_t n = ::read(from, buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) copy_failed(label, "cannot read");
    if (n == 0) return;
    for (ssize_t done = 0; done < n;) {
      const ssize_t w = ::write(to, buffer.data() + done, static_cast<std::size_t>(n - done));
      if (w < 0 && errno == EINTR) continue;
      if (w < 0) copy_failed(label, "cannot copy it to " + copy);
      done += w;
    }
  }
}

}  // namespace

InputSpool::InputSpool(std::string directory) : directory_(std::move(directory)) {}

std::string InputSpool::readable(const std::string& name) {
  if (!needs_copy(name)) return name;
  if (name == "-") {
    for (const auto& c : copies_)
      if (c.second == "stdin") throw Error(ErrorCode::InvalidArgument, "-: stdin given twice");
    if (::isatty(STDIN_FILENO) == 1)
      throw Error(ErrorCode::InvalidArgument, "-: stdin is a terminal; give the input by name, or pipe it in (< FILE, COMMAND |)");
    // A file given as stdin (< scan.ply) can be opened again by name.
    struct stat st {};
    if (::fstat(STDIN_FILENO, &st) == 0 && S_ISREG(st.st_mode)) {
      copies_.emplace_back("/dev/stdin", "stdin");
      return "/dev/stdin";
    }
  }
  return copy_of(name);
}

std::string InputSpool::copy_of(const std::string& name) {
  if (!scratch_) scratch_.emplace(directory_, "sspc-stdin-");
  const std::string label = name == "-" ? "stdin" : name;
  const std::string copy = (std::filesystem::path(scratch_->path()) / copy_name(name, copies_.size())).string();
  const int from = name == "-" ? STDIN_FILENO : ::open(name.c_str(), O_RDONLY | O_CLOEXEC);
  if (from < 0) copy_failed(label, "cannot open");
  const int to = ::open(copy.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (to < 0) {
    const int error = errno;
    if (from != STDIN_FILENO) ::close(from);
    copy_failed(label, "cannot create its copy " + copy, error);
  }
  try {
    copy_stream(from, to, label, copy);
  } catch (...) {
    ::close(to);
    if (from != STDIN_FILENO) ::close(from);
    throw;
  }
  if (from != STDIN_FILENO) ::close(from);
  if (::close(to) != 0) copy_failed(label, "cannot copy it to " + copy);
  copies_.emplace_back(copy, label);
  return copy;
}

std::string InputSpool::user_name(const std::string& path) const {
  for (const auto& [copy, user] : copies_)
    if (copy == path) return user;
  return path;
}

std::string InputSpool::user_names(std::string message) const {
  for (const auto& [copy, user] : copies_) {
    for (std::size_t at = message.find(copy); at != std::string::npos; at = message.find(copy, at + user.size()))
      message.replace(at, copy.size(), user);
  }
  // The io layer's names for stdout ("-", "-.las") at the head of a message.
  const std::size_t colon = message.find(": ");
  if (colon != std::string::npos && io::is_stdout_name(message.substr(0, colon)))
    message.replace(0, colon, "stdout");
  return message;
}

std::string scratch_directory(const std::string& tmp, const std::string& output) {
  if (!tmp.empty()) return tmp;
  if (io::resolve_output(output).kind == io::OutputKind::file) {
    const std::filesystem::path parent = std::filesystem::path(output).parent_path();
    return parent.empty() ? std::string(".") : parent.string();
  }
  const char* dir = std::getenv("TMPDIR");
  return dir && *dir ? std::string(dir) : std::string("/tmp");
}

}  // namespace sspc::tools
