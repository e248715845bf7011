#pragma once
// XXH64 with seed 0, the checksum of every checked byte range of a .sspc
// file: one-shot over a span, or incremental for data that arrives in parts.
#include <cstdint>
#include <memory>
#include <span>

struct XXH64_state_s;

namespace sspc::io {

std::uint64_t xxh64(std::span<const std::uint8_t> bytes);

class Xxh64 {
 public:
  Xxh64();
  ~Xxh64();
  Xxh64(Xxh64&&) noexcept;
  Xxh64& operator=(Xxh64&&) noexcept;

  void update(std::span<const std::uint8_t> bytes);
  // The checksum of everything given so far; more updates may follow.
  std::uint64_t digest() const;

 private:
  struct Free {
    void operator()(XXH64_state_s* state) const;
  };
  std::unique_ptr<XXH64_state_s, Free> state_;
};

}  // namespace sspc::io
