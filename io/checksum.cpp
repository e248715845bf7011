#include "io/checksum.hpp"

#include <xxhash.h>

#include <new>

namespace sspc::io {

namespace {
constexpr XXH64_hash_t kSeed = 0;
}

std::uint64_t xxh64(std::span<const std::uint8_t> bytes) {
  return XXH64(bytes.data(), bytes.size(), kSeed);
}

void Xxh64::Free::operator()(XXH64_state_s* state) const {
  XXH64_freeState(state);
}

Xxh64::Xxh64() : state_(XXH64_createState()) {
  if (!state_) throw std::bad_alloc();
  XXH64_reset(state_.get(), kSeed);
}

Xxh64::~Xxh64() = default;
Xxh64::Xxh64(Xxh64&&) noexcept = default;
Xxh64& Xxh64::operator=(Xxh64&&) noexcept = default;

void Xxh64::update(std::span<const std::uint8_t> bytes) {
  XXH64_update(state_.get(), bytes.data(), bytes.size());
}

std::uint64_t Xxh64::digest() const { return XXH64_digest(state_.get()); }

}  // namespace sspc::io
