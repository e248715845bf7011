#pragma once
// The ranks of an MPI job as a BucketingGroup: pass 1 split over them
// (streaming/mpi_compression.hpp). Only in builds with SSPC_MPI.
#include "streaming/bucketing_group.hpp"
#include "streaming/mpi_compression.hpp"

namespace sspc::streaming {

class MpiBucketingGroup final : public BucketingGroup {
 public:
  explicit MpiBucketingGroup(const MpiSession& session) : session_(session) {}

  int member() const override { return session_.rank(); }
  int members() const override { return session_.size(); }
  void agree(const std::function<void()>& step) const override { session_.agree(step); }
  void sum(std::vector<std::uint64_t>& values) const override;
  void least(std::vector<double>& values) const override;
  void largest(std::vector<double>& values) const override;
  std::uint64_t sum_before(std::uint64_t value) const override;
  void broadcast(std::vector<std::uint8_t>& bytes) const override;
  std::vector<std::uint8_t> gather(const std::vector<std::uint8_t>& mine) const override;

 private:
  const MpiSession& session_;
};

}  // namespace sspc::streaming
