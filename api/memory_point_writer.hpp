#pragma once
// A point writer that keeps what it is given in a PointCloud, for a
// decompression to memory: the blocks the decompressor would write to a
// file, appended as they come.
#include <string>
#include <vector>

#include "io/point_writer.hpp"
#include "sspc/points.hpp"

namespace sspc::api {

class MemoryPointWriter final : public io::PointWriter {
 public:
  // `target` is emptied and given one column per field; it must outlive
  // the writer.
  MemoryPointWriter(PointCloud& target, const std::vector<io::AttributeField>& fields, std::string name);

  void write(const io::PointBlock& block) override;
  void commit() override {}
  std::uint64_t points_written() const override { return target_.size(); }
  const std::string& path() const override { return name_; }

 private:
  PointCloud& target_;
  std::vector<io::AttributeField> fields_;
  std::string name_;
};

}  // namespace sspc::api
