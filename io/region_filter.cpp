#include "io/region_filter.hpp"

#include <cmath>

#include "error/error.hpp"

namespace sspc::io {
namespace {

class CroppedReader final : public FilteringReader {
 public:
  CroppedReader(std::unique_ptr<PointReader> inner, const RegionBox& box)
      : FilteringReader(std::move(inner)), box_(box) {}

  // Reads on until a block keeps at least one point: a 0 must mean the end.
  std::size_t read(PointBlock& block, std::size_t max_points) override {
    block.clear();
    block.set_attribute_fields(inner_->attribute_fields());
    while (block.size() == 0) {
      if (inner_->read(scratch_, max_points) == 0) break;
      for (std::size_t i = 0; i < scratch_.size(); ++i)
        if (region_contains(box_, &scratch_.xyz[3 * i])) block.append(scratch_, i);
    }
    return block.size();
  }

 private:
  RegionBox box_;
  PointBlock scratch_;
};

}  // namespace

bool region_contains(const RegionBox& box, const double* p) {
  for (int a = 0; a < 3; ++a)
    if (!(p[a] >= box[a] && p[a] <= box[3 + a])) return false;
  return true;
}

std::unique_ptr<PointReader> keep_inside(std::unique_ptr<PointReader> inner, const RegionBox& box) {
  for (int a = 0; a < 3; ++a) {
    if (!(box[a] <= box[3 + a])) {
      throw Error(ErrorCode::InvalidArgument, inner->path() + ": crop box " + "xyz"[a] +
                                                  " range is empty or not a number");
    }
  }
  return std::make_unique<CroppedReader>(std::move(inner), box);
}

std::unique_ptr<PointReader> open_cropped_reader(const std::string& path, const RegionBox& box,
                                                 PointReaderOptions options) {
  options.region = box;
  return keep_inside(open_point_reader(path, options), box);
}

}  // namespace sspc::io
