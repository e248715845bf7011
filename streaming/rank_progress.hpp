#pragma once
// How far each rank of an MPI job has come with its tiles, passed through
// the bucket directory every rank already shares: a rank rewrites its own
// small file as its tiles finish, and rank 0 reads them all when it
// reports. Files rather than messages because tiles finish on coding
// threads, and the job asks MPI only for MPI_THREAD_FUNNELED (the main
// thread alone calls it). A file a rank has not written yet, or one caught
// half renamed on a slow shared file system, reads as nothing done.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "streaming/compressor.hpp"

namespace sspc::streaming {

struct RankCoding {
  std::uint64_t tiles_done = 0;
  std::uint64_t tiles_total = 0;
  std::uint64_t points_done = 0;   // own points of the tiles done
  std::uint64_t points_total = 0;  // own points of the rank's share
  double seconds = 0;              // since the rank began coding
  double points_per_second() const { return seconds > 0 ? static_cast<double>(points_done) / seconds : 0; }
};

class RankProgressBoard {
 public:
  RankProgressBoard(std::string directory, int rank, int ranks,
                    std::chrono::steady_clock::duration gap = std::chrono::milliseconds(500));
  // Writes this rank's state; between the first and the last tile at most
  // every `gap`, so a job of small tiles does not flood the file system.
  void post(const RankCoding& state);
  // Every rank's last posted state, in rank order.
  std::vector<RankCoding> read() const;
  std::string path_of(int rank) const;
  // Rank 0's report: `own` with the other ranks' last posted states,
  // summed, and each rank's rate. The others' files are read again at most
  // every `gap`.
  ProgressEvent coding_event(const RankCoding& own);

 private:
  std::string directory_;
  int rank_;
  int ranks_;
  std::chrono::steady_clock::duration gap_;
  std::chrono::steady_clock::time_point last_{};
  std::chrono::steady_clock::time_point last_read_{};
  std::vector<RankCoding> others_;
};

}  // namespace sspc::streaming
