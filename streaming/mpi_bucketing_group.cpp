#include "streaming/mpi_bucketing_group.hpp"

#include <mpi.h>

#include <algorithm>
#include <climits>

#include "error/error.hpp"

namespace sspc::streaming {

namespace {

// MPI counts are ints: longer vectors go in pieces of this many values.
constexpr std::size_t kPiece = std::size_t{1} << 26;

template <class T>
void reduce_in_place(std::vector<T>& values, MPI_Datatype type, MPI_Op op) {
  for (std::size_t at = 0; at < values.size(); at += kPiece)
    MPI_Allreduce(MPI_IN_PLACE, values.data() + at, static_cast<int>(std::min(kPiece, values.size() - at)), type, op,
                  MPI_COMM_WORLD);
}

}  // namespace

void MpiBucketingGroup::sum(std::vector<std::uint64_t>& values) const {
  reduce_in_place(values, MPI_UINT64_T, MPI_SUM);
}

void MpiBucketingGroup::least(std::vector<double>& values) const { reduce_in_place(values, MPI_DOUBLE, MPI_MIN); }

void MpiBucketingGroup::largest(std::vector<double>& values) const { reduce_in_place(values, MPI_DOUBLE, MPI_MAX); }

std::uint64_t MpiBucketingGroup::sum_before(std::uint64_t value) const {
  std::uint64_t before = 0;
  MPI_Exscan(&value, &before, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  return session_.rank() == 0 ? 0 : before;  // MPI_Exscan leaves rank 0's undefined
}

void MpiBucketingGroup::broadcast(std::vector<std::uint8_t>& bytes) const {
  std::uint64_t size = bytes.size();
  MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  bytes.resize(static_cast<std::size_t>(size));
  for (std::uint64_t at = 0; at < size; at += kPiece)
    MPI_Bcast(bytes.data() + at, static_cast<int>(std::min<std::uint64_t>(kPiece, size - at)), MPI_BYTE, 0,
              MPI_COMM_WORLD);
}

std::vector<std::uint8_t> MpiBucketingGroup::gather(const std::vector<std::uint8_t>& mine) const {
  // What is gathered is at most one tile's points: ints count its bytes.
  const std::uint64_t size = mine.size();
  std::vector<std::uint64_t> sizes(static_cast<std::size_t>(session_.size()));
  MPI_Gather(&size, 1, MPI_UINT64_T, sizes.data(), 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  std::vector<int> counts(sizes.size()), starts(sizes.size());
  std::uint64_t total = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    counts[r] = static_cast<int>(std::min<std::uint64_t>(sizes[r], INT_MAX));
    starts[r] = static_cast<int>(std::min<std::uint64_t>(total, INT_MAX));
    total += sizes[r];
  }
  const bool fits = total <= INT_MAX;
  int all_fit = fits ? 1 : 0;
  MPI_Bcast(&all_fit, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!all_fit) throw Error(ErrorCode::LimitExceeded, "pass 1: the points gathered from the ranks exceed 2 GB");
  std::vector<std::uint8_t> all(session_.rank() == 0 ? static_cast<std::size_t>(total) : 0);
  MPI_Gatherv(mine.data(), static_cast<int>(size), MPI_BYTE, all.data(), counts.data(), starts.data(), MPI_BYTE, 0,
              MPI_COMM_WORLD);
  return all;
}

}  // namespace sspc::streaming
