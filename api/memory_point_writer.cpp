#include "api/memory_point_writer.hpp"

#include "api/conversions.hpp"

namespace sspc::api {

MemoryPointWriter::MemoryPointWriter(PointCloud& target, const std::vector<io::AttributeField>& fields,
                                     std::string name)
    : target_(target), fields_(fields), name_(std::move(name)) {
  target_ = {};
  for (const io::AttributeField& f : fields_) target_.attributes.push_back({f.name, value_type(f.type), {}});
}

void MemoryPointWriter::write(const io::PointBlock& block) {
  io::check_block(block, false, name_, &fields_);
  target_.xyz.insert(target_.xyz.end(), block.xyz.begin(), block.xyz.end());
  for (std::size_t f = 0; f < fields_.size(); ++f) {
    const auto column = block.attributes.column(f);
    std::vector<std::uint8_t>& values = target_.attributes[f].values;
    values.insert(values.end(), column.begin(), column.end());
  }
}

}  // namespace sspc::api
