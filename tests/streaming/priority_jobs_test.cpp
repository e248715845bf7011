// Prioritised jobs on the arena's threads: each job once, released jobs
// only after the job that releases them and before the jobs still waiting,
// and a failure passed on.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <tbb/task_arena.h>

#include "streaming/priority_jobs.hpp"

namespace sspc::streaming {
namespace {

TEST_CASE("priority jobs: every job once, a released one after its releaser", "[streaming][jobs]") {
  for (const int threads : {1, 2}) {
    INFO(threads << " threads");
    tbb::task_arena arena(threads);
    PriorityJobs jobs;
    jobs.ready = {5, 0, 3, 4};
    jobs.releases.resize(8);
    jobs.releases[5] = {1, 2};
    jobs.releases[2] = {6, 7};
    std::mutex mutex;
    std::vector<std::size_t> started, ended;
    std::vector<std::atomic<int>> runs(8);
    arena.execute([&] {
      run_priority_jobs(jobs, [&](std::size_t job) {
        {
          const std::lock_guard<std::mutex> lock(mutex);
          started.push_back(job);
        }
        ++runs[job];
        const std::lock_guard<std::mutex> lock(mutex);
        ended.push_back(job);
      });
    });
    for (std::size_t job = 0; job < runs.size(); ++job) CHECK(runs[job] == 1);
    const auto at = [](const std::vector<std::size_t>& v, std::size_t job) {
      return std::find(v.begin(), v.end(), job) - v.begin();
    };
    // Released jobs begin once their releaser has ended.
    for (const std::size_t job : {1, 2}) CHECK(at(started, job) > at(ended, 5));
    for (const std::size_t job : {6, 7}) CHECK(at(started, job) > at(ended, 2));
    // On one thread, the order is the priority itself.
    if (threads == 1) CHECK(started == std::vector<std::size_t>{5, 1, 2, 6, 7, 0, 3, 4});
  }
}

TEST_CASE("priority jobs: nothing to do, and a failure passed on", "[streaming][jobs]") {
  run_priority_jobs({}, [](std::size_t) { FAIL("no job to run"); });
  PriorityJobs jobs;
  jobs.ready = {0, 1, 2};
  std::atomic<int> ran{0};
  CHECK_THROWS_WITH(run_priority_jobs(jobs,
                                      [&](std::size_t job) {
                                        ++ran;
                                        if (job == 1) throw std::runtime_error("job 1 failed");
                                      }),
                    "job 1 failed");
  CHECK(ran >= 2);
}

}  // namespace
}  // namespace sspc::streaming
