#include "streaming/coordinate_sample.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <numeric>

namespace sspc::streaming {

namespace {

// The finalizer of splitmix64: every input bit moves every output bit.
std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBull;
  x ^= x >> 31;
  return x;
}

// Past this level nothing but copies of one position is left to halve;
// they share one hash and stay together.
constexpr int kDeepestLevel = 63;

}  // namespace

std::uint64_t coordinate_hash(const double* xyz) {
  std::uint64_t h = 0x9E3779B97F4A7C15ull;
  for (int a = 0; a < 3; ++a) {
    const double v = xyz[a] == 0 ? 0.0 : xyz[a];  // -0 and +0 are one position
    h = mix(h ^ std::bit_cast<std::uint64_t>(v));
  }
  return h;
}

void CoordinateSample::offer(const double* xyz, std::uint64_t hash) {
  if (!keeps(hash)) return;
  hashes_.push_back(hash);
  xyz_.insert(xyz_.end(), xyz, xyz + 3);
  if (hashes_.size() > budget_) thin();
}

void CoordinateSample::offer_all(const io::PointBlock& block) {
  for (std::size_t i = 0; i < block.size(); ++i) offer(&block.xyz[3 * i], coordinate_hash(&block.xyz[3 * i]));
}

void CoordinateSample::raise_to(int level) {
  if (level <= level_) return;
  level_ = std::min(level, kDeepestLevel);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < hashes_.size(); ++i) {
    if (!keeps(hashes_[i])) continue;
    hashes_[kept] = hashes_[i];
    std::copy_n(&xyz_[3 * i], 3, &xyz_[3 * kept]);
    ++kept;
  }
  hashes_.resize(kept);
  xyz_.resize(3 * kept);
}

void CoordinateSample::thin() {
  while (hashes_.size() > budget_ && level_ < kDeepestLevel) raise_to(level_ + 1);
}

void CoordinateSample::merge(const CoordinateSample& other) {
  raise_to(other.level_);
  for (std::size_t i = 0; i < other.hashes_.size(); ++i) offer(&other.xyz_[3 * i], other.hashes_[i]);
}

double CoordinateSample::kept_fraction() const { return std::ldexp(1.0, -level_); }

io::PointBlock CoordinateSample::points() const {
  std::vector<std::uint32_t> order(hashes_.size());
  std::iota(order.begin(), order.end(), 0u);
  const auto before = [&](std::uint32_t a, std::uint32_t b) {
    if (hashes_[a] != hashes_[b]) return hashes_[a] < hashes_[b];
    return std::lexicographical_compare(&xyz_[3 * std::size_t{a}], &xyz_[3 * std::size_t{a}] + 3,
                                        &xyz_[3 * std::size_t{b}], &xyz_[3 * std::size_t{b}] + 3);
  };
  std::sort(order.begin(), order.end(), before);
  io::PointBlock out;
  out.xyz.reserve(xyz_.size());
  for (std::uint32_t i : order) out.xyz.insert(out.xyz.end(), &xyz_[3 * std::size_t{i}], &xyz_[3 * std::size_t{i}] + 3);
  return out;
}

}  // namespace sspc::streaming
