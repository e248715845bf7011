#include "io/counted_point_reader.hpp"

#include <algorithm>
#include <limits>

namespace sspc::io {

std::size_t CountedPointReader::read(PointBlock& block, std::size_t max_points) {
  if (failure_) throw *failure_;
  if (max_points == 0) {
    throw Error(ErrorCode::InvalidArgument, path() + ": read of a block of 0 points");
  }
  // At the end of the lines a share of a file that declares its count
  // holds no more than that count.
  const std::uint64_t limit = count_known_ ? count_ : std::numeric_limits<std::uint64_t>::max();
  const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(max_points, limit - done_));
  block.xyz.resize(3 * n);
  block.normals.resize(normals_ ? 3 * n : 0);
  block.set_attribute_fields(attributes_);
  block.attributes.resize(n);
  if (n == 0) return 0;
  std::size_t got = 0;
  try {
    got = decode(done_, n, block.xyz.data(), normals_ ? block.normals.data() : nullptr, block.attributes);
    if (got > n || (got < n && !to_end_of_lines_))
      throw Error(ErrorCode::Internal, path() + ": " + std::to_string(got) + " of " + std::to_string(n) +
                                           " points decoded before the end of the file");
  } catch (const Error& e) {
    failure_ = e;
    block.clear();
    throw;
  }
  if (got < n) {
    block.xyz.resize(3 * got);
    block.normals.resize(normals_ ? 3 * got : 0);
    block.attributes.resize(got);
  }
  done_ += got;
  return got;
}

void CountedPointReader::start_at(std::uint64_t record) {
  const std::uint64_t step = start_step();
  const std::vector<std::uint64_t> chunks = record == 0 || step > 0 ? std::vector<std::uint64_t>{} : chunk_starts();
  const bool startable = record == 0 || (step > 0 ? record % step == 0
                                                  : std::binary_search(chunks.begin(), chunks.end(), record));
  if (done_ != 0 || record > count_ || !startable)
    throw Error(ErrorCode::InvalidArgument, path() + ": a read cannot start at point " + std::to_string(record) +
                                                " of " + std::to_string(count_) + " here");
  if (record == 0) return;
  move_to(record);
  done_ = record;
}

void CountedPointReader::read_text_bytes(std::uint64_t first, std::uint64_t last) {
  if (done_ != 0 || first > last || last > text_bytes())
    throw Error(ErrorCode::InvalidArgument, path() + ": a read cannot take the lines of bytes " +
                                                std::to_string(first) + ".." + std::to_string(last) + " of " +
                                                std::to_string(text_bytes()) + " here");
  keep_lines(first, last);
  to_end_of_lines_ = true;
}

void CountedPointReader::move_to(std::uint64_t record) { PointReader::start_at(record); }

void CountedPointReader::keep_lines(std::uint64_t first, std::uint64_t last) {
  PointReader::read_text_bytes(first, last);
}

void CountedPointReader::set_attributes(std::vector<AttributeField> fields) {
  check_unique_names(fields, path());
  attributes_ = std::move(fields);
}

}  // namespace sspc::io
