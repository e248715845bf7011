#include "io/scene_share.hpp"

#include <algorithm>

#include "error/error.hpp"
#include "io/byte_source.hpp"
#include "io/text_lines.hpp"

namespace sspc::io {

namespace {

// Where a read of `f` can start nearest before `into` (< f.length).
std::uint64_t start_before(const FileExtent& f, std::uint64_t into) {
  if (f.by_bytes) return into;
  if (f.start_step > 0) return into / f.start_step * f.start_step;
  if (!f.chunk_starts.empty()) {
    const auto after = std::upper_bound(f.chunk_starts.begin(), f.chunk_starts.end(), into);
    return after == f.chunk_starts.begin() ? 0 : *(after - 1);
  }
  return 2 * into < f.length ? 0 : f.length;
}

// a x b / c, exactly (a product of a file's bytes and records may pass
// 2^64).
std::uint64_t scaled(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  __extension__ using Wide = unsigned __int128;
  return static_cast<std::uint64_t>(static_cast<Wide>(a) * b / c);
}

// The records a file weighs in the cut.
std::uint64_t records_of(const FileExtent& f) {
  return f.by_bytes && f.estimated_records > 0 ? f.estimated_records : f.length;
}

// A place in the scene: a file and a place in it (of its length), or past
// the last file.
struct Place {
  std::size_t file = 0;
  std::uint64_t at = 0;
};

// Where cut number k of `parts` falls.
Place cut(const std::vector<FileExtent>& files, std::uint64_t total, int k, int parts) {
  // k x total / parts without overflow: parts and k are small.
  const auto n = static_cast<std::uint64_t>(parts), i = static_cast<std::uint64_t>(k);
  const std::uint64_t wanted = total / n * i + total % n * i / n;
  std::uint64_t start = 0;
  for (std::size_t file = 0; file < files.size(); ++file) {
    const FileExtent& f = files[file];
    const std::uint64_t records = records_of(f);
    if (wanted < start + records) {
      const std::uint64_t into = wanted - start;
      // As far into the bytes as into the records.
      const std::uint64_t place = records == f.length ? into : scaled(into, f.length, records);
      return {file, start_before(f, place)};
    }
    start += records;
  }
  return {files.size(), 0};
}

// Where `place` lies in file `file`, of `length`: its start, its end, or
// inside.
std::uint64_t within(const Place& place, std::size_t file, std::uint64_t length) {
  if (place.file < file) return 0;
  if (place.file > file) return length;
  return place.at;
}

class RangeReader final : public FilteringReader {
 public:
  RangeReader(std::unique_ptr<PointReader> inner, RecordRange range)
      : FilteringReader(std::move(inner)), range_(range), by_bytes_(inner_->text_bytes() > 0) {
    const std::uint64_t length = by_bytes_ ? inner_->text_bytes() : inner_->point_count();
    if (range.last < range.first || range.last > length)
      throw Error(ErrorCode::InvalidArgument, inner_->path() + ": " + (by_bytes_ ? "bytes " : "points ") +
                                                  std::to_string(range.first) + ".." + std::to_string(range.last) +
                                                  " are not in the file's " + std::to_string(length));
    // An empty range reads nothing, wherever it lies (at the end of a file
    // read only whole).
    if (range.size() == 0) return;
    if (by_bytes_) inner_->read_text_bytes(range.first, range.last);
    else inner_->start_at(range.first);
  }

  std::uint64_t point_count() const override { return by_bytes_ ? 0 : range_.size(); }

  std::size_t read(PointBlock& block, std::size_t max_points) override {
    // Lines go on to the end of those of the range, however many they are.
    const std::uint64_t left = range_.size() == 0 ? 0
                               : by_bytes_        ? std::min<std::uint64_t>(max_points, range_.most - done_)
                                                  : range_.size() - done_;
    if (left == 0) {
      block.clear();
      return 0;
    }
    const std::size_t n = inner_->read(block, static_cast<std::size_t>(std::min<std::uint64_t>(max_points, left)));
    done_ += n;
    return n;
  }

 private:
  RecordRange range_;
  bool by_bytes_ = false;
  std::uint64_t done_ = 0;
};

class CountingReader final : public FilteringReader {
 public:
  CountingReader(std::unique_ptr<PointReader> inner, std::uint64_t& records)
      : FilteringReader(std::move(inner)), records_(records) {}

  std::size_t read(PointBlock& block, std::size_t max_points) override {
    const std::size_t n = inner_->read(block, max_points);
    records_ += n;
    return n;
  }

 private:
  std::uint64_t& records_;
};

// The lines of the last `data` bytes of file `path` (its data), estimated
// from the newlines in four 16 KiB windows spread over them (lines may be
// longer in one part of a file than in another): the same on every process
// that sees the same file.
std::uint64_t estimated_lines(const std::string& path, std::uint64_t data) {
  constexpr std::uint64_t kWindow = 1 << 14;
  constexpr std::uint64_t kWindows = 4;
  const std::shared_ptr<const ByteSource> source = open_file_source(path);
  const std::uint64_t begin = source->size() - data;
  const std::uint64_t window = std::min(data, kWindow);
  std::uint64_t newlines = 0, sampled = 0;
  for (std::uint64_t k = 0; k < kWindows; ++k) {
    const std::uint64_t at = begin + (data - window) * k / (kWindows - 1);
    newlines += newlines_in(*source, at, at + window);
    sampled += window;
  }
  if (sampled == 0) return 1;
  return std::max<std::uint64_t>(1, scaled(newlines, data, sampled));
}

}  // namespace

std::vector<FileExtent> file_extents(const std::vector<std::string>& paths, const PointReaderOptions& options) {
  PointReaderOptions uncounted = options;
  uncounted.count_text_points = false;
  std::vector<FileExtent> extents;
  for (const std::string& p : paths) {
    const std::unique_ptr<PointReader> r = open_point_reader(p, uncounted);
    if (r->text_bytes() > 0)
      extents.push_back({r->text_bytes(), 0, {}, true, estimated_lines(p, r->text_bytes()), r->declared_lines()});
    else if (r->start_step() > 0) extents.push_back({r->point_count(), r->start_step(), {}, false, 0});
    else extents.push_back({r->point_count(), 0, r->chunk_starts(), false, 0});
  }
  return extents;
}

std::vector<RecordRange> scene_share(const std::vector<FileExtent>& files, int part, int parts) {
  if (parts < 1 || part < 0 || part >= parts)
    throw Error(ErrorCode::InvalidArgument, "share " + std::to_string(part) + " of " + std::to_string(parts));
  std::uint64_t total = 0;
  for (const FileExtent& f : files) total += records_of(f);
  const Place begin = cut(files, total, part, parts);
  const Place end = cut(files, total, part + 1, parts);
  std::vector<RecordRange> share;
  for (std::size_t file = 0; file < files.size(); ++file)
    share.push_back({within(begin, file, files[file].length), within(end, file, files[file].length)});
  return share;
}

std::unique_ptr<PointReader> read_range(std::unique_ptr<PointReader> reader, RecordRange range) {
  return std::make_unique<RangeReader>(std::move(reader), range);
}

std::unique_ptr<PointReader> count_records(std::unique_ptr<PointReader> inner, std::uint64_t& records) {
  return std::make_unique<CountingReader>(std::move(inner), records);
}

}  // namespace sspc::io
