#pragma once
// The journal of a resumable compression job (`--resume`): beside the
// output, the tiles already coded, each as it was finished, so that a job
// that died (killed, its node lost, stopped at a time limit) is run again
// and codes only the tiles it did not finish, giving the same bytes.
//
// A journal is one or more part files, "<output>.journal" and
// "<output>.journal-<k>": each process of a job appends to its own part
// (k is its rank; 0, the plain name, for a one-process job), so no two
// writers share a file, and a resumed job reads every part whatever the
// number of processes that wrote them. A part starts with the job's key
// (a hash of everything the tiles' bytes depend on: the container's header
// and blobs, the tile layout, the inputs' sizes and times); parts of
// another key are ignored and the process's own part is then started
// over. Every record carries the checksum of its header and of its bytes:
// a record cut short by a kill, or damaged, ends the part's usable records
// there (the tiles after it are coded again). Records are flushed to disk
// (fdatasync) before they count as written, so a lost node loses at most
// the tiles in flight. Independent of how the processes are started.
//
// Part layout (little-endian): "SSPCJRNL", u32 version 1, u32 0, u64 key,
// u64 XXH64 of those 24 bytes; then records: u64 tile, u64 size S, u64
// XXH64 of the S bytes, u64 XXH64 of these 24 header bytes, S bytes.
#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace sspc::streaming {

class JobJournal {
 public:
  // Reads every part of `output`'s journal whose key is `key` and opens part
  // `part` for appending (kept when its key matches, else started over).
  // Throws Io naming the part when it cannot be read or written.
  JobJournal(std::string output, std::uint64_t key, int part);
  ~JobJournal();
  JobJournal(const JobJournal&) = delete;
  JobJournal& operator=(const JobJournal&) = delete;

  // Whether a part holds a record of `tile` (layout number).
  bool holds(std::size_t tile) const { return found_.count(tile) != 0; }
  // Tiles held when the journal was opened.
  std::size_t held() const { return found_.size(); }
  // The bytes recorded for `tile`, checked again against their checksum;
  // nothing when they no longer check or cannot be read (the tile is then
  // coded again). Safe from several threads.
  std::optional<std::vector<std::uint8_t>> read(std::size_t tile) const;
  // Appends a record and flushes it to disk. Safe from several threads.
  // Throws Io naming the part.
  void record(std::size_t tile, std::span<const std::uint8_t> bytes);

  // This process's part.
  const std::string& path() const { return path_; }
  // What was found and not used: parts of another job, records cut short.
  const std::vector<std::string>& notes() const { return notes_; }

  static std::string part_path(const std::string& output, int part);
  // Every part of `output`'s journal, found by name in its directory.
  static std::vector<std::string> parts(const std::string& output);
  // Removes every part: the output is complete. Never throws; a part that
  // cannot be removed is left.
  static void remove_all(const std::string& output) noexcept;

 private:
  struct Location {
    std::size_t file = 0;  // in files_
    std::uint64_t offset = 0;
    std::uint64_t size = 0;
    std::uint64_t checksum = 0;
  };
  // Reads the records of an open part; returns where its usable records end
  // (0 when its header is not this job's).
  std::uint64_t scan(std::size_t file, const std::string& path);
  void start_over(int fd);

  std::string output_;
  std::uint64_t key_;
  std::string path_;
  std::vector<int> files_;  // parts read; the last is this process's own
  std::vector<std::string> file_paths_;
  int own_ = -1;
  std::map<std::size_t, Location> found_;
  std::vector<std::string> notes_;
  std::mutex append_;
};

}  // namespace sspc::streaming
