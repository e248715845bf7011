#pragma once
// Pass 1's reads as a pipeline: a serial stage reads the input a block at a
// time, a parallel stage does each block's per-point work (cells, tiles,
// halos) on the arena's threads, and a serial in-order stage takes the
// results in file order. Whatever the last stage writes or keeps is
// therefore the same on every thread count; the middle stage must only
// fill its block's own result.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include <tbb/parallel_pipeline.h>

#include "io/point_block.hpp"
#include "io/point_reader.hpp"

namespace sspc::streaming {

template <class Result>
struct PointBlockJob {
  io::PointBlock points;
  std::uint64_t first_index = 0;  // of points[0] in the file, for messages
  Result result;
};

// Jobs whose buffers are reused, so the pipeline allocates at most its
// token count of blocks however long the file.
template <class Result>
class PointBlockJobPool {
 public:
  std::shared_ptr<PointBlockJob<Result>> get() {
    std::lock_guard lock(mutex_);
    if (free_.empty()) return std::make_shared<PointBlockJob<Result>>();
    auto job = std::move(free_.back());
    free_.pop_back();
    return job;
  }
  void put(std::shared_ptr<PointBlockJob<Result>> job) {
    std::lock_guard lock(mutex_);
    free_.push_back(std::move(job));
  }

 private:
  std::mutex mutex_;
  std::vector<std::shared_ptr<PointBlockJob<Result>>> free_;
};

// Reads `reader` to its end in blocks of `block_points`; work(job) runs in
// parallel, take(job) in file order. Exceptions from any stage stop the
// pipeline and reach the caller; stages that want a deterministic error
// record it in the result and let take() throw it.
template <class Result, class Work, class Take>
void stream_point_blocks(io::PointReader& reader, std::size_t block_points, std::size_t tokens,
                         Work&& work, Take&& take) {
  using Job = PointBlockJob<Result>;
  PointBlockJobPool<Result> pool;
  std::uint64_t next_index = 0;
  // Jobs travel as shared pointers, so those in flight when a stage throws
  // are freed with the pipeline.
  using Item = std::shared_ptr<Job>;
  tbb::parallel_pipeline(
      tokens,
      tbb::make_filter<void, Item>(tbb::filter_mode::serial_in_order,
                                   [&](tbb::flow_control& fc) -> Item {
                                     Item job = pool.get();
                                     if (reader.read(job->points, block_points) == 0) {
                                       fc.stop();
                                       return nullptr;
                                     }
                                     job->first_index = next_index;
                                     next_index += job->points.size();
                                     return job;
                                   }) &
          tbb::make_filter<Item, Item>(tbb::filter_mode::parallel,
                                       [&](Item job) {
                                         work(*job);
                                         return job;
                                       }) &
          tbb::make_filter<Item, void>(tbb::filter_mode::serial_in_order, [&](Item job) {
            take(*job);
            pool.put(std::move(job));
          }));
}

}  // namespace sspc::streaming
