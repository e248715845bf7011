#include "streaming/mpi_container_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <mpi.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "error/error.hpp"
#include "io/temporary_paths.hpp"

namespace sspc::streaming {

namespace {

// MPI counts are ints: larger buffers go in pieces of this many bytes.
constexpr std::uint64_t kMaxPiece = std::uint64_t{1} << 30;

std::string mpi_error_text(int code) {
  char text[MPI_MAX_ERROR_STRING] = {};
  int length = 0;
  MPI_Error_string(code, text, &length);
  return std::string(text, static_cast<std::size_t>(length));
}

}  // namespace

PartialOutput::PartialOutput(std::string output) : output_(std::move(output)) {
  remove_stale();
  path_ = io::TemporaryPaths::of_process().create([&] {
    const std::string p = output_ + ".partial-" + std::to_string(::getpid());
    const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) throw Error(ErrorCode::Io, p + ": cannot create the output: " + std::strerror(errno));
    ::close(fd);
    return p;
  });
}

PartialOutput::~PartialOutput() {
  if (!published_) io::TemporaryPaths::of_process().remove(path_);
}

void PartialOutput::publish() {
  io::TemporaryPaths::of_process().settle(path_, [&] {
    if (std::rename(path_.c_str(), output_.c_str()) != 0)
      throw Error(ErrorCode::Io, output_ + ": cannot rename " + path_ + " onto it: " + std::strerror(errno));
  });
  published_ = true;
}

// The partial outputs of runs killed outright (the launcher follows its
// SIGTERM with SIGKILL, which may come before a rank's cleanup is done),
// once no process has their pid.
void PartialOutput::remove_stale() const {
  const std::filesystem::path out(output_);
  const std::string prefix = out.filename().string() + ".partial-";
  const std::filesystem::path dir = out.parent_path().empty() ? std::filesystem::path(".") : out.parent_path();
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string pid = name.substr(prefix.size());
    if (pid.empty() || pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (::kill(static_cast<pid_t>(std::stol(pid)), 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      std::filesystem::remove(it->path(), ignored);
    }
  }
}

std::optional<std::string> write_collectively(const std::string& path, const RankFrames& mine, std::uint64_t offset,
                                              const std::vector<std::uint8_t>& head,
                                              const std::vector<std::uint8_t>& tail, std::uint64_t tail_offset) {
  std::optional<std::string> failure;
  const auto note = [&](int rc, const std::string& what) {
    if (rc != MPI_SUCCESS && !failure) failure = path + ": " + what + ": " + mpi_error_text(rc);
  };
  MPI_File file = MPI_FILE_NULL;
  note(MPI_File_open(MPI_COMM_WORLD, path.c_str(), MPI_MODE_WRONLY, MPI_INFO_NULL, &file), "cannot open with MPI-IO");
  int opened = file != MPI_FILE_NULL ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &opened, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (!opened) {
    if (file != MPI_FILE_NULL) MPI_File_close(&file);
    return failure ? failure : std::optional<std::string>(path + ": not opened on every rank");
  }
  // Every rank takes part in as many collective writes as the largest share needs.
  std::uint64_t rounds = (mine.bytes.size() + kMaxPiece - 1) / kMaxPiece;
  MPI_Allreduce(MPI_IN_PLACE, &rounds, 1, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
  for (std::uint64_t r = 0; r < rounds; ++r) {
    const std::uint64_t at = std::min<std::uint64_t>(r * kMaxPiece, mine.bytes.size());
    const std::uint64_t n = std::min<std::uint64_t>(kMaxPiece, mine.bytes.size() - at);
    MPI_Status status;
    note(MPI_File_write_at_all(file, static_cast<MPI_Offset>(offset + at), mine.bytes.data() + at, static_cast<int>(n),
                               MPI_BYTE, &status),
         "cannot write tile frames at byte " + std::to_string(offset + at));
  }
  if (!head.empty()) {
    MPI_Status status;
    note(MPI_File_write_at(file, 0, head.data(), static_cast<int>(head.size()), MPI_BYTE, &status),
         "cannot write the header");
    for (std::uint64_t at = 0; at < tail.size(); at += kMaxPiece)
      note(MPI_File_write_at(file, static_cast<MPI_Offset>(tail_offset + at), tail.data() + at,
                             static_cast<int>(std::min<std::uint64_t>(kMaxPiece, tail.size() - at)), MPI_BYTE, &status),
           "cannot write the index");
  }
  note(MPI_File_sync(file), "cannot flush");  // collective, as the close
  note(MPI_File_close(&file), "cannot close");
  return failure;
}

}  // namespace sspc::streaming
