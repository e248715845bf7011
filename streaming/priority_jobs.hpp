#pragma once
// Jobs of uneven length on the arena's threads, longest first, where a job
// may release others when it is done (a tile's attribute streams: red and
// blue wait for green). A barrier between the released jobs and the rest
// left one thread idle while the other ended a long stream; here every
// thread takes the next ready job until none is left.
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

namespace sspc::streaming {

struct PriorityJobs {
  // The jobs ready from the start, in the order to take them.
  std::vector<std::size_t> ready;
  // Per job (indexed by job), the jobs it releases when done: taken before
  // any job still waiting in `ready`. A released job is in no `ready` list.
  std::vector<std::vector<std::size_t>> releases;
};

// Runs every job of `jobs` once with `run` on the calling arena's threads,
// and returns when all are done. The first exception is rethrown once the
// jobs running then have ended; jobs not yet begun are not begun.
void run_priority_jobs(const PriorityJobs& jobs, const std::function<void(std::size_t)>& run);

}  // namespace sspc::streaming
