#include "streaming/priority_jobs.hpp"

#include <algorithm>
#include <deque>
#include <mutex>
#include <optional>

#include <tbb/task_arena.h>
#include <tbb/task_group.h>

namespace sspc::streaming {

void run_priority_jobs(const PriorityJobs& jobs, const std::function<void(std::size_t)>& run) {
  std::mutex mutex;
  std::deque<std::size_t> queue(jobs.ready.begin(), jobs.ready.end());
  const auto take = [&]() -> std::optional<std::size_t> {
    const std::lock_guard<std::mutex> lock(mutex);
    if (queue.empty()) return std::nullopt;
    const std::size_t job = queue.front();
    queue.pop_front();
    return job;
  };
  tbb::task_group group;
  // A worker takes jobs until none is ready. A job that releases others puts
  // them first and starts a worker more, so that a thread which found the
  // queue empty before has them too.
  std::function<void()> worker = [&] {
    while (const std::optional<std::size_t> job = take()) {
      if (tbb::is_current_task_group_canceling()) return;
      run(*job);
      if (*job >= jobs.releases.size() || jobs.releases[*job].empty()) continue;
      {
        const std::lock_guard<std::mutex> lock(mutex);
        const std::vector<std::size_t>& released = jobs.releases[*job];
        queue.insert(queue.begin(), released.begin(), released.end());
      }
      group.run(worker);
    }
  };
  const auto threads = static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency()));
  for (std::size_t k = 0; k < std::min(threads, std::max<std::size_t>(jobs.ready.size(), 1)); ++k) group.run(worker);
  group.wait();
}

}  // namespace sspc::streaming
