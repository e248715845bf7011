#include "streaming/bucketing_exchange.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <memory>
#include <span>

#include "error/error.hpp"
#include "io/byte_source.hpp"
#include "io/checksum.hpp"
#include "io/multi_file_reader.hpp"
#include "io/text_lines.hpp"

namespace sspc::streaming {

namespace {

template <class T>
void put_value(const T& value, std::vector<std::uint8_t>& out) {
  const std::size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &value, sizeof(T));
}

template <class T>
T value_at(const std::vector<std::uint8_t>& bytes, std::size_t at) {
  T value{};
  if (at + sizeof(T) <= bytes.size()) std::memcpy(&value, bytes.data() + at, sizeof(T));
  return value;
}

}  // namespace

double broadcast_value(const BucketingGroup& group, double value) {
  std::vector<std::uint8_t> bytes;
  put_value(value, bytes);
  group.broadcast(bytes);
  return value_at<double>(bytes, 0);
}

std::string share_directory(const BucketingGroup& group, const ScratchDir* made) {
  std::vector<std::uint8_t> bytes;
  if (made) bytes.assign(made->path().begin(), made->path().end());
  group.broadcast(bytes);
  const std::string directory(bytes.begin(), bytes.end());
  group.agree([&] {
    if (!made && !std::filesystem::is_directory(directory))
      throw Error(ErrorCode::Io, directory + ": the bucket directory made by the first process of the job is not "
                                             "visible here: --tmp must be a directory they all share");
  });
  return directory;
}

namespace {

// The input as one member sees it: the files in the canonical order, what
// the cut needs of each, and a digest of those with each file's name, size
// and time of change. A text file's points are not known before it is read:
// its extent is its bytes, which with its size and time of change stand
// for its contents.
struct InputView {
  std::vector<std::string> paths;
  std::vector<io::FileExtent> extents;
  std::uint64_t length = 0;  // records, and bytes of the files cut by bytes
  std::uint64_t digest = 0;
};

InputView input_view(const std::vector<std::string>& inputs, const io::PointReaderOptions& hint) {
  std::vector<std::string> paths = inputs;
  io::sort_scene_inputs(paths);
  InputView view;
  view.extents = io::file_extents(paths, hint);
  view.paths = paths;
  io::Xxh64 hash;
  const auto add = [&](const auto& value) {
    hash.update(std::span(reinterpret_cast<const std::uint8_t*>(&value), sizeof value));
  };
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const std::string name = std::filesystem::path(paths[i]).filename().string();
    hash.update(std::span(reinterpret_cast<const std::uint8_t*>(name.data()), name.size()));
    std::error_code ec;
    add(static_cast<std::uint64_t>(std::filesystem::file_size(paths[i], ec)));
    add(static_cast<std::int64_t>(std::filesystem::last_write_time(paths[i], ec).time_since_epoch().count()));
    const io::FileExtent& e = view.extents[i];
    add(e.length);
    add(e.start_step);
    add(static_cast<std::uint8_t>(e.by_bytes));
    add(e.estimated_records);
    add(static_cast<std::uint64_t>(e.chunk_starts.size()));
    hash.update(std::span(reinterpret_cast<const std::uint8_t*>(e.chunk_starts.data()),
                          e.chunk_starts.size() * sizeof(std::uint64_t)));
    add(static_cast<std::uint8_t>(e.declared.has_value()));
    add(e.declared ? e.declared->records : 0);
    view.length += e.length;
  }
  view.digest = hash.digest();
  return view;
}

}  // namespace

SharedInput agree_on_share(const BucketingGroup& group, const std::vector<std::string>& inputs,
                           const io::PointReaderOptions& hint) {
  if (group.members() == 1) return {};
  InputView view;
  group.agree([&] { view = input_view(inputs, hint); });
  std::vector<std::uint8_t> lead;
  put_value(view.digest, lead);
  put_value(static_cast<std::uint64_t>(view.extents.size()), lead);
  put_value(view.length, lead);
  group.broadcast(lead);
  SharedInput shared;
  group.agree([&] {
    if (value_at<std::uint64_t>(lead, 0) != view.digest)
      throw Error(ErrorCode::InvalidArgument,
                  io::scene_label(inputs) + ": the input differs between the processes of the job: here " +
                      std::to_string(view.extents.size()) + " files (" + std::to_string(view.length) +
                      " points and bytes of text), for the first process " +
                      std::to_string(value_at<std::uint64_t>(lead, 8)) + " files (" +
                      std::to_string(value_at<std::uint64_t>(lead, 16)) +
                      ") (names, sizes, times of change and point counts compared): every process must see the same "
                      "files");
    shared.share = io::scene_share(view.extents, group.member(), group.members());
  });
  shared.paths = std::move(view.paths);
  shared.extents = std::move(view.extents);
  return shared;
}

namespace {

// The line a read of the whole of file `file` ends at: its data's newlines
// counted by each member in its share, summed.
std::uint64_t line_at_end(const BucketingGroup& group, const SharedInput& input, std::size_t file) {
  std::shared_ptr<const io::ByteSource> source;
  std::vector<std::uint64_t> newlines{0};
  std::uint64_t data_begin = 0;
  group.agree([&] {
    source = io::open_file_source(input.paths[file]);
    data_begin = source->size() - input.extents[file].length;
    const io::RecordRange& range = input.share[file];
    newlines[0] = io::newlines_in(*source, data_begin + range.first, data_begin + range.last);
  });
  group.sum(newlines);
  std::uint64_t line = 0;
  group.agree([&] { line = io::end_line(*source, data_begin, newlines[0]); });
  return line;
}

}  // namespace

bool hold_to_declared(const BucketingGroup& group, SharedInput& input, const std::vector<std::uint64_t>& found) {
  std::vector<std::size_t> declaring;
  for (std::size_t i = 0; i < input.extents.size(); ++i)
    if (input.extents[i].declared) declaring.push_back(i);
  if (declaring.empty() || input.share.empty()) return false;
  std::vector<std::uint64_t> sums;
  for (std::size_t i : declaring) sums.push_back(found.at(i));
  group.sum(sums);
  for (std::size_t k = 0; k < declaring.size(); ++k) {
    const io::DeclaredLines& declared = *input.extents[declaring[k]].declared;
    if (sums[k] >= declared.records) continue;
    // Every member has the same sums, so every member is here.
    const std::uint64_t line = line_at_end(group, input, declaring[k]);
    group.agree([&] { throw io::lines_end_early(input.paths[declaring[k]], line, sums[k], declared); });
  }
  bool changed = false;
  for (std::size_t k = 0; k < declaring.size(); ++k) {
    const std::size_t file = declaring[k];
    const std::uint64_t records = input.extents[file].declared->records;
    if (sums[k] == records) continue;
    const std::uint64_t before = group.sum_before(found[file]);
    const std::uint64_t most = records > before ? records - before : 0;
    if (most >= found[file]) continue;
    input.share[file].most = most;
    changed = true;
  }
  return changed;
}

CoordinateSample gather_sample(const BucketingGroup& group, const CoordinateSample& mine) {
  std::vector<double> level{static_cast<double>(mine.level())};
  group.largest(level);
  CoordinateSample raised = mine;
  raised.raise_to(static_cast<int>(level[0]));
  std::vector<std::uint8_t> bytes;
  const io::PointBlock points = raised.points();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double* p = &points.xyz[3 * i];
    put_value(coordinate_hash(p), bytes);
    for (int a = 0; a < 3; ++a) put_value(p[a], bytes);
  }
  const std::vector<std::uint8_t> all = group.gather(bytes);
  if (group.member() != 0) return raised;
  CoordinateSample merged(raised.budget());
  merged.raise_to(raised.level());
  constexpr std::size_t kRecord = sizeof(std::uint64_t) + 3 * sizeof(double);
  for (std::size_t at = 0; at + kRecord <= all.size(); at += kRecord) {
    const double p[3] = {value_at<double>(all, at + 8), value_at<double>(all, at + 16), value_at<double>(all, at + 24)};
    merged.offer(p, value_at<std::uint64_t>(all, at));
  }
  return merged;
}

}  // namespace sspc::streaming
