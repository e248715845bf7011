#pragma once
// The processes that run pass 1 together (streaming/tile_bucketer.hpp),
// each reading its own share of the input (io/scene_share.hpp), and how
// they combine what each learned: sums of counts, the box's least and
// largest values, bytes gathered in member order. One process is a group
// of one (SoloGroup), where each combination is its own argument;
// streaming/mpi_bucketing_group.hpp is a group of MPI ranks.
#include <cstdint>
#include <functional>
#include <vector>

namespace sspc::streaming {

class BucketingGroup {
 public:
  virtual ~BucketingGroup() = default;
  // 0 to members() - 1; member 0 makes the bucket directory and decides
  // what is decided once (the halo width).
  virtual int member() const = 0;
  virtual int members() const = 0;
  // Runs `step`, then agrees on its outcome: when it threw on any member,
  // every member throws (the error of the lowest member that failed), so
  // that no member waits in a combination the others never reach.
  virtual void agree(const std::function<void()>& step) const = 0;
  // Element by element over the members, the result on every member.
  virtual void sum(std::vector<std::uint64_t>& values) const = 0;
  virtual void least(std::vector<double>& values) const = 0;
  virtual void largest(std::vector<double>& values) const = 0;
  // The sum of `value` over the members before this one (0 on member 0).
  virtual std::uint64_t sum_before(std::uint64_t value) const = 0;
  // Member 0's bytes, on every member.
  virtual void broadcast(std::vector<std::uint8_t>& bytes) const = 0;
  // Every member's bytes one after the other in member order, on member 0;
  // empty on the others.
  virtual std::vector<std::uint8_t> gather(const std::vector<std::uint8_t>& mine) const = 0;
};

class SoloGroup final : public BucketingGroup {
 public:
  int member() const override { return 0; }
  int members() const override { return 1; }
  void agree(const std::function<void()>& step) const override { step(); }
  void sum(std::vector<std::uint64_t>&) const override {}
  void least(std::vector<double>&) const override {}
  void largest(std::vector<double>&) const override {}
  std::uint64_t sum_before(std::uint64_t) const override { return 0; }
  void broadcast(std::vector<std::uint8_t>&) const override {}
  std::vector<std::uint8_t> gather(const std::vector<std::uint8_t>& mine) const override { return mine; }
};

}  // namespace sspc::streaming
