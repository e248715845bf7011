#pragma once
// One compression job over the ranks of an MPI job:
//   mpirun -np N sspc compress INPUTS -o OUT.sspc
// gives the bytes `sspc compress` gives in one process, for any N.
//
//   all       run pass 1, each on its share of the input (by file and
//             record range, io/scene_share.hpp; streaming/tile_bucketer.hpp
//             with an MpiBucketingGroup): counts and bounds reduced, the
//             probe gathered in rank order; each rank writes its part of
//             every bucket to the bucket directory, under --tmp (by default
//             beside the output), which every rank must see: the shared
//             file system carries them, since a part is written once and
//             read once, by the rank that codes its tile, with no rank
//             holding another's points.
//   rank 0    runs the sample from the buckets (streaming/compression_job.hpp);
//             the parameters, the dictionary and the layout are broadcast.
//   all       code contiguous runs of the container's tiles, cut where the
//             running sum of the tiles' points (own and halo) crosses
//             rank x total / N, each with its own TBB threads (-T); the
//             frames wait in memory, compressed.
//   write     one file, collectively through MPI-IO: an exclusive scan of
//             the ranks' frame bytes gives each rank its offset; rank 0
//             writes the header and blobs first and the index (gathered)
//             and the footer last, to "OUT.partial-<pid>", renamed onto
//             OUT once every rank has closed it.
//
// Every stage ends with the ranks agreeing on its outcome: a rank that
// fails makes every rank throw that rank's error (rank 0's message names
// it), and no output is left; with --resume the journal parts stay. A
// rank killed outright ends the job through the launcher, and the journal
// parts stay as well.
//
// `mpirun -np N sspc decompress IN.sspc -o OUT.ext --split` cuts the tiles
// the same way (by their point counts) and each rank writes its run to
// OUT.<rank>.ext: the files in rank order hold the points of a whole decode,
// in its order.
//
// Only in builds with SSPC_MPI; the rest of sspc knows nothing of MPI.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "streaming/compressor.hpp"

namespace sspc::streaming {

// Whether an MPI launcher (mpirun, srun with PMIx) started this process.
bool started_by_mpi_launcher();

// MPI_Init_thread (MPI calls from the main thread only) for its lifetime,
// MPI_Finalize at its end.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  // Runs `step` on every rank, then agrees: when it threw on any rank,
  // every rank throws the error of the lowest such rank (sspc::Error with
  // its code; anything else as Internal). Collective.
  void agree(const std::function<void()>& step) const;
  // Returns once every rank has called it, asleep meanwhile. Collective.
  void wait_for_all() const;

 private:
  int rank_ = 0;
  int size_ = 1;
};

// The positions [first, last) of rank `rank` of `ranks` in a list of work
// items of the given weights (points): contiguous runs cut where the
// running sum crosses rank x total / ranks, each item going to the rank its
// middle falls in. Empty ({n, n}) for a rank with nothing to do.
std::pair<std::size_t, std::size_t> contiguous_share(const std::vector<std::uint64_t>& weights, int rank, int ranks);

// Collective: the sum of every rank's `value`.
std::uint64_t sum_over_ranks(std::uint64_t value);
// Collective: rank `root`'s `text` on every rank.
std::string text_from_rank(const std::string& text, int root);

// Collective. Throws sspc::Error on every rank when any rank fails.
// The report is complete on rank 0 (its seconds, the job's wall time);
// other ranks get theirs with the counts of their own tiles.
CompressionReport compress_file_mpi(const CompressOptions& options, const MpiSession& session);

}  // namespace sspc::streaming
