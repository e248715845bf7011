#include "streaming/large_block_cache.hpp"

#include <bit>
#include <cstdint>

namespace sspc::streaming {

namespace {

// A kept block serves requests down to four fifths of its size: tiles of
// one job differ by some per cent, and the pages of a block that a larger
// user touched stay resident under a smaller one (the command line's peak
// rose by an eighth when blocks served requests down to half their size).
constexpr std::size_t kServedFifths = 5;

}  // namespace

LargeBlockCache::LargeBlockCache(std::size_t capacity, std::pmr::memory_resource* upstream)
    : capacity_(capacity), upstream_(upstream) {}

LargeBlockCache::~LargeBlockCache() {
  for (const auto& [size, p] : kept_) upstream_->deallocate(p, size, alignof(std::max_align_t));
}

std::size_t LargeBlockCache::block_size(std::size_t bytes) {
  const std::size_t eighth = std::bit_floor(bytes) / 8;
  return (bytes + eighth - 1) / eighth * eighth;
}

void* LargeBlockCache::do_allocate(std::size_t bytes, std::size_t alignment) {
  if (!cached(bytes, alignment)) return upstream_->allocate(bytes, alignment);
  const std::size_t size = block_size(bytes);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = kept_.lower_bound(size);
    if (it != kept_.end() && 4 * it->first <= kServedFifths * size) {
      void* p = it->second;
      in_use_.emplace(p, it->first);
      kept_bytes_ -= it->first;
      kept_.erase(it);
      ++reused_;
      return p;
    }
  }
  void* p = upstream_->allocate(size, alignof(std::max_align_t));
  const std::lock_guard<std::mutex> lock(mutex_);
  in_use_.emplace(p, size);
  ++fresh_;
  return p;
}

void LargeBlockCache::do_deallocate(void* p, std::size_t bytes, std::size_t alignment) {
  if (!cached(bytes, alignment)) return upstream_->deallocate(p, bytes, alignment);
  std::size_t size = 0;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = in_use_.find(p);
    size = it->second;
    in_use_.erase(it);
    if (kept_bytes_ + size <= capacity_) {
      kept_.emplace(size, p);
      kept_bytes_ += size;
      return;
    }
  }
  upstream_->deallocate(p, size, alignof(std::max_align_t));
}

std::size_t LargeBlockCache::kept_bytes() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return kept_bytes_;
}

std::size_t LargeBlockCache::fresh_blocks() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return fresh_;
}

std::size_t LargeBlockCache::reused_blocks() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return reused_;
}

}  // namespace sspc::streaming
