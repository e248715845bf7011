#pragma once
// Keeps the large blocks a job's tiles free for the next tiles' arrays.
//
// Every tile allocates and frees the same few large arrays (its point
// grids, the copy of its decoded surface), tens of megabytes each. Under
// glibc's default settings, blocks that large are mapped fresh for each
// tile and unmapped when freed, so every page of them faults and is zeroed
// again: a tenth of a compression's time when a program that did not tune
// its allocator (a Python script, a host application) runs the job.
// Handing those arrays a resource that keeps freed blocks and gives them
// back to the next request of a similar size costs one fault per page per
// job instead, whatever the host's allocator settings
// (sspc::tune_process_allocator, which the command line calls, makes glibc
// keep them itself).
//
// Blocks below kLargeBlock go straight to the upstream resource, as do
// blocks over-aligned beyond max_align_t. At most `capacity` bytes of
// freed blocks are kept; a block that would pass it is given back.
// Thread safe: tiles in flight allocate and free on any thread.
#include <cstddef>
#include <map>
#include <memory_resource>
#include <mutex>
#include <unordered_map>

namespace sspc::streaming {

class LargeBlockCache final : public std::pmr::memory_resource {
 public:
  static constexpr std::size_t kLargeBlock = std::size_t{1} << 20;

  explicit LargeBlockCache(std::size_t capacity,
                           std::pmr::memory_resource* upstream = std::pmr::new_delete_resource());
  ~LargeBlockCache() override;
  LargeBlockCache(const LargeBlockCache&) = delete;
  LargeBlockCache& operator=(const LargeBlockCache&) = delete;

  // Bytes of freed blocks held for reuse.
  std::size_t kept_bytes() const;
  // Blocks taken from the upstream resource so far, and requests served
  // from kept blocks: what a test or a measurement reads.
  std::size_t fresh_blocks() const;
  std::size_t reused_blocks() const;

  // The size a request of `bytes` (>= kLargeBlock) is given: rounded up to
  // an eighth of its power of two, so that requests a few per cent apart
  // share blocks.
  static std::size_t block_size(std::size_t bytes);

 private:
  void* do_allocate(std::size_t bytes, std::size_t alignment) override;
  void do_deallocate(void* p, std::size_t bytes, std::size_t alignment) override;
  bool do_is_equal(const std::pmr::memory_resource& other) const noexcept override { return this == &other; }

  bool cached(std::size_t bytes, std::size_t alignment) const {
    return bytes >= kLargeBlock && alignment <= alignof(std::max_align_t);
  }

  const std::size_t capacity_;
  std::pmr::memory_resource* const upstream_;
  mutable std::mutex mutex_;
  std::multimap<std::size_t, void*> kept_;           // freed blocks by size
  std::unordered_map<void*, std::size_t> in_use_;    // block sizes of live ones
  std::size_t kept_bytes_ = 0;
  std::size_t fresh_ = 0;
  std::size_t reused_ = 0;
};

}  // namespace sspc::streaming
