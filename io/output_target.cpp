#include "io/output_target.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include "error/error.hpp"

namespace sspc::io {

namespace {

// Linux's own limit (ELOOP) on links followed in one lookup.
constexpr int kMaxLinks = 40;

std::optional<int> parse_descriptor(const std::string& digits) {
  if (digits.empty() || digits.size() > 9) return std::nullopt;
  int fd = 0;
  for (const char c : digits) {
    if (c < '0' || c > '9') return std::nullopt;
    fd = fd * 10 + (c - '0');
  }
  return fd;
}

// The descriptor a name stands for: /dev/stdout, /dev/fd/N and
// /proc/self/fd/N are the process's own descriptors, and writing to the
// descriptor itself keeps what the shell set up (an append, an offset)
// where opening the name again would not.
std::optional<int> descriptor_of(const std::string& path) {
  if (path == "/dev/stdout") return 1;
  if (path == "/dev/stderr") return 2;
  for (const std::string prefix : {"/dev/fd/", "/proc/self/fd/"})
    if (path.compare(0, prefix.size(), prefix) == 0) return parse_descriptor(path.substr(prefix.size()));
  return std::nullopt;
}

OutputTarget stream_descriptor(int fd) {
  OutputTarget t;
  t.kind = OutputKind::stream;
  t.descriptor = fd;
  t.terminal = ::isatty(fd) == 1;
  return t;
}

OutputTarget stream_path(const std::string& path) {
  OutputTarget t;
  t.kind = OutputKind::stream;
  t.path = path;
  return t;
}

OutputTarget file_at(const std::string& path, bool exists) {
  OutputTarget t;
  t.path = path;
  t.exists = exists;
  return t;
}

// Where the link at `link` points, relative to the link's own directory.
std::string link_target(const std::string& link) {
  std::error_code ec;
  const std::filesystem::path to = std::filesystem::read_symlink(link, ec);
  if (ec) throw Error(ErrorCode::Io, link + ": cannot read the symbolic link: " + ec.message());
  if (to.is_absolute()) return to.string();
  return (std::filesystem::path(link).parent_path() / to).string();
}

[[noreturn]] void refuse(const std::string& name, const std::string& what) {
  throw Error(ErrorCode::InvalidArgument, name + ": " + what);
}

}  // namespace

bool is_stdout_name(const std::string& name) {
  return name == "-" || (name.size() > 2 && name[0] == '-' && name[1] == '.' && name.find('/') == std::string::npos);
}

std::string stdout_name(const std::string& extension) { return "-" + extension; }

std::string user_output_name(const std::string& typed) {
  return typed != "-" && is_stdout_name(typed) ? "./" + typed : typed;
}

std::string output_label(const std::string& name) { return is_stdout_name(name) ? "stdout" : name; }

OutputTarget resolve_output(const std::string& name) {
  if (is_stdout_name(name)) return stream_descriptor(STDOUT_FILENO);
  std::string path = name;
  for (int links = 0; links <= kMaxLinks; ++links) {
    if (const std::optional<int> fd = descriptor_of(path)) return stream_descriptor(*fd);
    struct stat st {};
    // Not there (or not reachable: the writer then says why): a new file.
    if (::lstat(path.c_str(), &st) != 0) return file_at(path, false);
    if (S_ISLNK(st.st_mode)) {
      // A link in /proc names an open file, not a path ("pipe:[123]"):
      // opening the link itself reaches it.
      if (path.compare(0, 6, "/proc/") == 0) return stream_path(path);
      path = link_target(path);
      continue;
    }
    if (S_ISREG(st.st_mode)) return file_at(path, true);
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) return stream_path(path);
    if (S_ISDIR(st.st_mode)) refuse(name, "is a directory; give a file name for the output");
    if (S_ISBLK(st.st_mode))
      refuse(name, "is a block device; sspc writes files, pipes and character devices, not disks");
    refuse(name, "is a socket or other special file that cannot be written as an output");
  }
  refuse(name, "too many levels of symbolic links");
}

}  // namespace sspc::io
