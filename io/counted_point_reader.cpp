#include "io/counted_point_reader.hpp"

#include <algorithm>

namespace sspc::io {

std::size_t CountedPointReader::read(PointBlock& block, std::size_t max_points) {
  if (failure_) throw *failure_;
  if (max_points == 0) {
    throw Error(ErrorCode::InvalidArgument, path() + ": read of a block of 0 points");
  }
  const auto n = static_cast<std::size_t>(
      std::min<std::uint64_t>(max_points, count_ - done_));
  block.xyz.resize(3 * n);
  block.normals.resize(normals_ ? 3 * n : 0);
  block.set_attribute_fields(attributes_);
  block.attributes.resize(n);
  if (n == 0) return 0;
  try {
    decode(done_, n, block.xyz.data(), normals_ ? block.normals.data() : nullptr, block.attributes);
  } catch (const Error& e) {
    failure_ = e;
    block.clear();
    throw;
  }
  done_ += n;
  return n;
}

void CountedPointReader::start_at(std::uint64_t record) {
  const std::uint64_t step = start_step();
  if (done_ != 0 || record > count_ || (record != 0 && (step == 0 || record % step != 0)))
    throw Error(ErrorCode::InvalidArgument, path() + ": a read cannot start at point " + std::to_string(record) +
                                                " of " + std::to_string(count_) + " here");
  if (record == 0) return;
  move_to(record);
  done_ = record;
}

void CountedPointReader::move_to(std::uint64_t record) { PointReader::start_at(record); }

void CountedPointReader::set_attributes(std::vector<AttributeField> fields) {
  check_unique_names(fields, path());
  attributes_ = std::move(fields);
}

}  // namespace sspc::io
