// The job's cache of large blocks: a freed block serves the next request of
// a similar size, small and over-aligned requests pass through, and what it
// keeps stays within its capacity.
#include <catch2/catch.hpp>

#include <cstddef>
#include <memory_resource>
#include <vector>

#include "engine/geometry/untouched_allocator.hpp"
#include "streaming/large_block_cache.hpp"

namespace {

using sspc::streaming::LargeBlockCache;
constexpr std::size_t kMiB = std::size_t{1} << 20;

// Counts what reaches the upstream resource.
class CountingResource final : public std::pmr::memory_resource {
 public:
  std::size_t allocations = 0;
  std::size_t live = 0;

 private:
  void* do_allocate(std::size_t bytes, std::size_t alignment) override {
    ++allocations;
    ++live;
    return std::pmr::new_delete_resource()->allocate(bytes, alignment);
  }
  void do_deallocate(void* p, std::size_t bytes, std::size_t alignment) override {
    --live;
    std::pmr::new_delete_resource()->deallocate(p, bytes, alignment);
  }
  bool do_is_equal(const std::pmr::memory_resource& other) const noexcept override { return this == &other; }
};

}  // namespace

TEST_CASE("LargeBlockCache gives a freed block to the next request of a similar size", "[block_cache]") {
  CountingResource upstream;
  {
    LargeBlockCache cache(64 * kMiB, &upstream);
    void* a = cache.allocate(10 * kMiB);
    cache.deallocate(a, 10 * kMiB);
    CHECK(cache.kept_bytes() >= 10 * kMiB);
    // 9.5 MiB rounds into the same or a smaller class: served by the kept block.
    void* b = cache.allocate(9 * kMiB + kMiB / 2);
    CHECK(b == a);
    CHECK(cache.reused_blocks() == 1);
    CHECK(cache.kept_bytes() == 0);
    // Less than half of the kept block's size: a fresh block instead.
    cache.deallocate(b, 9 * kMiB + kMiB / 2);
    void* c = cache.allocate(3 * kMiB);
    CHECK(c != a);
    CHECK(cache.fresh_blocks() == 2);
    cache.deallocate(c, 3 * kMiB);
    CHECK(upstream.live == 2);
  }
  // The cache gives back everything it kept when it goes.
  CHECK(upstream.live == 0);
}

TEST_CASE("LargeBlockCache passes small and over-aligned requests through", "[block_cache]") {
  CountingResource upstream;
  LargeBlockCache cache(64 * kMiB, &upstream);
  void* small = cache.allocate(4096);
  cache.deallocate(small, 4096);
  CHECK(upstream.live == 0);
  void* aligned = cache.allocate(2 * kMiB, 4096);
  cache.deallocate(aligned, 2 * kMiB, 4096);
  CHECK(upstream.live == 0);
  CHECK(cache.kept_bytes() == 0);
  CHECK(upstream.allocations == 2);
}

TEST_CASE("LargeBlockCache keeps no more than its capacity", "[block_cache]") {
  CountingResource upstream;
  LargeBlockCache cache(5 * kMiB, &upstream);
  void* a = cache.allocate(4 * kMiB);
  void* b = cache.allocate(4 * kMiB);
  cache.deallocate(a, 4 * kMiB);
  cache.deallocate(b, 4 * kMiB);  // would pass 5 MiB: given back
  CHECK(cache.kept_bytes() == LargeBlockCache::block_size(4 * kMiB));
  CHECK(upstream.live == 1);
}

TEST_CASE("LargeBlockCache rounds sizes up by at most an eighth", "[block_cache]") {
  for (std::size_t bytes : {kMiB, kMiB + 1, 3 * kMiB + 12345, 100 * kMiB - 1}) {
    const std::size_t size = LargeBlockCache::block_size(bytes);
    CHECK(size >= bytes);
    CHECK(size <= bytes + bytes / 8);
  }
}

TEST_CASE("Untouched vectors draw their memory from the resource given", "[block_cache]") {
  CountingResource upstream;
  LargeBlockCache cache(64 * kMiB, &upstream);
  {
    sspc::engine::UntouchedVector<double> v(kMiB, &cache);  // 8 MiB
    CHECK(upstream.allocations == 1);
  }
  sspc::engine::UntouchedVector<double> w(kMiB, &cache);
  CHECK(upstream.allocations == 1);
  CHECK(cache.reused_blocks() == 1);
}
