#include "io/scene_share.hpp"

#include <algorithm>

#include "error/error.hpp"

namespace sspc::io {

namespace {

// Where cut number k of `parts` falls: a record index of the scene.
std::uint64_t cut(const std::vector<FileExtent>& files, std::uint64_t total, int k, int parts) {
  // k x total / parts without overflow: parts and k are small.
  const auto n = static_cast<std::uint64_t>(parts), i = static_cast<std::uint64_t>(k);
  const std::uint64_t wanted = total / n * i + total % n * i / n;
  std::uint64_t start = 0;
  for (const FileExtent& f : files) {
    if (wanted < start + f.points) {
      const std::uint64_t into = wanted - start;
      if (f.start_step > 0) return start + into / f.start_step * f.start_step;
      return 2 * into < f.points ? start : start + f.points;
    }
    start += f.points;
  }
  return total;
}

class RangeReader final : public PointReader {
 public:
  RangeReader(std::unique_ptr<PointReader> inner, RecordRange range) : inner_(std::move(inner)), range_(range) {
    if (range.last < range.first || range.last > inner_->point_count())
      throw Error(ErrorCode::InvalidArgument, inner_->path() + ": points " + std::to_string(range.first) + ".." +
                                                  std::to_string(range.last) + " are not in the file's " +
                                                  std::to_string(inner_->point_count()));
    // An empty range reads nothing, wherever it lies (at the end of a file
    // read only whole).
    if (range.size() > 0) inner_->start_at(range.first);
  }

  const std::string& path() const override { return inner_->path(); }
  std::uint64_t point_count() const override { return range_.size(); }
  bool has_normals() const override { return inner_->has_normals(); }
  bool float_coordinates() const override { return inner_->float_coordinates(); }
  const std::vector<AttributeField>& attribute_fields() const override { return inner_->attribute_fields(); }
  std::vector<std::string> dropped_fields() const override { return inner_->dropped_fields(); }
  std::vector<std::string> notes() const override { return inner_->notes(); }
  const SourceMetadata& metadata() const override { return inner_->metadata(); }

  std::size_t read(PointBlock& block, std::size_t max_points) override {
    const std::uint64_t left = range_.size() - done_;
    if (left == 0) {
      block.clear();
      return 0;
    }
    const std::size_t n = inner_->read(block, static_cast<std::size_t>(std::min<std::uint64_t>(max_points, left)));
    done_ += n;
    return n;
  }

 private:
  std::unique_ptr<PointReader> inner_;
  RecordRange range_;
  std::uint64_t done_ = 0;
};

}  // namespace

std::vector<FileExtent> file_extents(const std::vector<std::string>& paths, const PointReaderOptions& options) {
  std::vector<FileExtent> extents;
  for (const std::string& p : paths) {
    const std::unique_ptr<PointReader> r = open_point_reader(p, options);
    extents.push_back({r->point_count(), r->start_step()});
  }
  return extents;
}

std::vector<RecordRange> scene_share(const std::vector<FileExtent>& files, int part, int parts) {
  if (parts < 1 || part < 0 || part >= parts)
    throw Error(ErrorCode::InvalidArgument, "share " + std::to_string(part) + " of " + std::to_string(parts));
  std::uint64_t total = 0;
  for (const FileExtent& f : files) total += f.points;
  const std::uint64_t begin = cut(files, total, part, parts);
  const std::uint64_t end = cut(files, total, part + 1, parts);
  std::vector<RecordRange> share;
  std::uint64_t start = 0;
  for (const FileExtent& f : files) {
    const std::uint64_t first = std::clamp(begin, start, start + f.points) - start;
    const std::uint64_t last = std::clamp(end, start, start + f.points) - start;
    share.push_back({first, last});
    start += f.points;
  }
  return share;
}

std::unique_ptr<PointReader> read_range(std::unique_ptr<PointReader> reader, RecordRange range) {
  return std::make_unique<RangeReader>(std::move(reader), range);
}

}  // namespace sspc::io
