#include "streaming/tile_bucketer.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>

#include <tbb/task_arena.h>

#include "error/error.hpp"
#include "io/point_format.hpp"
#include "io/region_filter.hpp"
#include "io/scene_share.hpp"
#include "io/source_metadata.hpp"
#include "streaming/block_pipeline.hpp"
#include "streaming/bucket_file.hpp"
#include "streaming/bucketing_exchange.hpp"
#include "streaming/point_block_bytes.hpp"

namespace sspc::streaming {

namespace {

constexpr std::size_t kBlockPoints = 1 << 16;

// Blocks read ahead of the in-order stage: two per thread of the caller's
// arena keep every thread busy while one parses; at most 16 (about 40 MB).
std::size_t blocks_in_flight() {
  const int threads = tbb::this_task_arena::max_concurrency();
  return static_cast<std::size_t>(std::clamp(2 * threads, 2, 16));
}

bool is_finite_point(const double* p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

// This process's share of the input: one range per file in the canonical
// order; empty when it reads the whole input (alone).
using InputShare = std::vector<io::RecordRange>;

io::PointReaderOptions reader_hint(const BucketingOptions& options) {
  io::PointReaderOptions hint;
  if (options.crop) hint.region = *options.crop;
  hint.xyz_columns = options.xyz_columns;
  return hint;
}

// `records`, when given, counts the records read before the crop.
std::unique_ptr<io::PointReader> open_input(const BucketingOptions& options, int read, const InputShare& share,
                                            std::uint64_t* records = nullptr) {
  io::ReadProgressSink progress;
  if (options.progress) progress = [&options, read](const io::ReadProgress& p) { options.progress(read, p); };
  // The crop goes to every file as a region hint too: a COPC file then
  // reads only the octree nodes that meet it.
  const io::PointReaderOptions hint = reader_hint(options);
  auto reader = share.empty() ? io::open_scene_reader(options.inputs, options.attributes, std::move(progress), hint)
                              : io::open_scene_share(options.inputs, options.attributes, share, std::move(progress),
                                                     hint);
  if (records) reader = io::count_records(std::move(reader), *records);
  return options.crop ? io::keep_inside(std::move(reader), *options.crop) : std::move(reader);
}


struct Survey {
  std::uint64_t finite = 0;   // of the whole input, once combined
  std::uint64_t dropped = 0;
  std::uint64_t share_finite = 0;  // of this process's share
  std::uint64_t share_read = 0;    // points of the share, finite or not
  std::vector<std::uint64_t> file_records;  // of each file of the share, before the crop
  BucketLayout layout;
  std::vector<std::string> dropped_fields;  // what the reader leaves out
  std::vector<double> peaks;                 // of each attribute
  std::array<double, 3> lo{};
  std::array<double, 3> hi{};
  CoordinateSample probe{0};
  io::SourceMetadata metadata;
  std::vector<std::string> notes;
  // Every finite point, while they number at most one tile's worth: a cloud
  // that fits one tile is then coded from memory, with no more reads.
  io::PointBlock resident;
  bool resident_complete = true;
};

void validate(const BucketingOptions& options) {
  if (options.inputs.empty() ||
      std::any_of(options.inputs.begin(), options.inputs.end(), [](const std::string& i) { return i.empty(); }))
    throw Error(ErrorCode::InvalidArgument, "bucketing: no input file given");
  const std::string where = io::scene_label(options.inputs);
  if (options.target_points == 0)
    throw Error(ErrorCode::InvalidArgument, where + ": target points per tile must be at least 1");
  if (!options.halo_for)
    throw Error(ErrorCode::InvalidArgument, where + ": no function to choose the halo width");
}

// Appends the finite points of `block` to `out` until it holds `limit`; a
// block without non-finite points goes in whole.
void keep_prefix(const io::PointBlock& block, std::size_t finite, std::size_t limit, io::PointBlock& out) {
  if (out.size() >= limit) return;
  if (finite == block.size() && out.size() + finite <= limit) {
    out.append_all(block);
    return;
  }
  for (std::size_t i = 0; i < block.size() && out.size() < limit; ++i)
    if (is_finite_point(&block.xyz[3 * i])) out.append(block, i);
}

// What read 1 learns of one block, in parallel.
struct BlockBounds {
  std::size_t finite = 0;
  std::array<double, 3> lo{};
  std::array<double, 3> hi{};
  std::vector<double> peaks;  // largest magnitude of each attribute
  std::vector<std::uint64_t> hashes;  // coordinate_hash of each finite point, for the probe
};

void find_bounds(const io::PointBlock& block, BlockBounds& b) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  b.finite = 0;
  b.lo = {kInf, kInf, kInf};
  b.hi = {-kInf, -kInf, -kInf};
  b.hashes.assign(block.size(), 0);
  for (std::size_t i = 0; i < block.size(); ++i) {
    const double* p = &block.xyz[3 * i];
    if (!is_finite_point(p)) continue;
    ++b.finite;
    b.hashes[i] = coordinate_hash(p);
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = std::min(b.lo[a], p[a]);
      b.hi[a] = std::max(b.hi[a], p[a]);
    }
  }
  b.peaks.assign(block.attributes.field_count(), 0.0);
  for (std::size_t f = 0; f < b.peaks.size(); ++f) b.peaks[f] = block.attributes.largest_magnitude(f);
}

void offer_to_probe(const io::PointBlock& block, const BlockBounds& b, CoordinateSample& probe) {
  for (std::size_t i = 0; i < block.size(); ++i)
    if (is_finite_point(&block.xyz[3 * i])) probe.offer(&block.xyz[3 * i], b.hashes[i]);
}

// Read 1's serial part, in file order: the box (min and max do not depend
// on the order, nor does the probe), counts, and the resident block or
// the probe.
void take_bounds(const io::PointBlock& block, const BlockBounds& b, std::uint64_t resident_points, Survey& s) {
  for (int a = 0; a < 3; ++a) {
    s.lo[a] = std::min(s.lo[a], b.lo[a]);
    s.hi[a] = std::max(s.hi[a], b.hi[a]);
  }
  s.finite += b.finite;
  s.dropped += block.size() - b.finite;
  s.peaks.resize(b.peaks.size(), 0.0);
  for (std::size_t f = 0; f < b.peaks.size(); ++f) s.peaks[f] = std::max(s.peaks[f], b.peaks[f]);
  if (s.resident_complete && s.resident.size() + b.finite <= resident_points) {
    keep_prefix(block, b.finite, resident_points, s.resident);
    return;
  }
  if (s.resident_complete) {
    // Too many for one tile: the resident block goes to the probe.
    s.resident_complete = false;
    s.probe.offer_all(s.resident);
    s.resident = io::PointBlock();
  }
  offer_to_probe(block, b, s.probe);
}

// Read 1: bounding box, counts and the probe.
Survey survey(const BucketingOptions& options, const InputShare& share, std::size_t probe_points,
              std::uint64_t resident_points, std::size_t tokens) {
  std::uint64_t records = 0;
  auto reader = open_input(options, 1, share, &records);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Survey s;
  s.layout = BucketLayout{reader->has_normals(), reader->attribute_fields(), options.exact_coordinates};
  s.dropped_fields = reader->dropped_fields();
  s.notes = reader->notes();
  s.resident.set_attribute_fields(s.layout.attributes);
  s.probe = CoordinateSample(probe_points);
  // Readers check the declared count against the file size, so it is safe
  // to size from; the resident block is a prefix of the input.
  const auto expected = [&](std::uint64_t limit) { return static_cast<std::size_t>(std::min(reader->point_count(), limit)); };
  s.resident.xyz.reserve(3 * expected(resident_points));
  if (s.layout.normals) s.resident.normals.reserve(3 * expected(resident_points));
  s.lo = {kInf, kInf, kInf};
  s.hi = {-kInf, -kInf, -kInf};
  stream_point_blocks<BlockBounds>(
      *reader, kBlockPoints, tokens, [](PointBlockJob<BlockBounds>& job) { find_bounds(job.points, job.result); },
      [&](const PointBlockJob<BlockBounds>& job) {
        take_bounds(job.points, job.result, resident_points, s);
      });
  // After the read: the sources' counts are then those read.
  s.metadata = reader->metadata();
  // Of several files, the sources' counts as read (a file outside the
  // share still has its declared count there).
  if (share.size() == 1) s.file_records = {records};
  for (std::size_t i = 0; share.size() > 1 && i < share.size(); ++i)
    s.file_records.push_back(share[i].size() > 0 ? s.metadata.sources.at(i).points : 0);
  s.share_finite = s.finite;
  s.share_read = s.finite + s.dropped;
  return s;
}

double choose_halo(const BucketingOptions& options, const CoordinateSample& sample) {
  const double halo = options.halo_for(PointProbe{sample.points(), sample.kept_fraction()});
  if (!std::isfinite(halo) || halo < 0)
    throw Error(ErrorCode::InvalidArgument, io::scene_label(options.inputs) + ": halo width " + std::to_string(halo) +
                                                " chosen from the probe is not finite and non-negative");
  return halo;
}

[[noreturn]] void changed(const std::string& input, const std::string& what) {
  throw Error(ErrorCode::Corrupted, input + ": input changed between reads: " + what);
}

bool inside(const Survey& s, const double* p) {
  for (int a = 0; a < 3; ++a)
    if (p[a] < s.lo[a] || p[a] > s.hi[a]) return false;
  return true;
}

// Marks a point that is not finite in a read's per-point results.
constexpr std::uint32_t kSkipped = std::numeric_limits<std::uint32_t>::max();

// A block of reads 2 and 3: per point a cell or tile (kSkipped where the
// point is not finite), and whether every finite point lay in read 1's box.
struct BlockPlaces {
  std::size_t finite = 0;
  bool all_inside = true;
  std::vector<std::uint32_t> place;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> halo;  // (point in block, tile), read 3
};

// The parallel part of reads 2 and 3: place(p) of every finite point, then
// halo(p, i, places) for read 3's halo tiles.
template <class Place, class Halo>
void find_places(const io::PointBlock& block, const Survey& s, BlockPlaces& b, Place&& place, Halo&& halo) {
  b.finite = 0;
  b.all_inside = true;
  b.place.assign(block.size(), kSkipped);
  b.halo.clear();
  for (std::size_t i = 0; i < block.size(); ++i) {
    const double* p = &block.xyz[3 * i];
    if (!is_finite_point(p)) continue;
    ++b.finite;
    b.all_inside = b.all_inside && inside(s, p);
    b.place[i] = static_cast<std::uint32_t>(place(p));
    halo(p, i, b);
  }
}

// Reads 2 and 3 check, block by block in file order, that they see the
// points the survey saw; `seen` counts finite points so far. The message
// names the first point that differs, as a serial read would.
void check_unchanged(const std::string& input, const Survey& s, const PointBlockJob<BlockPlaces>& job,
                     std::uint64_t& seen) {
  const BlockPlaces& b = job.result;
  if (b.all_inside && seen + b.finite <= s.share_finite) {
    seen += b.finite;
    return;
  }
  for (std::size_t i = 0; i < job.points.size(); ++i) {
    const double* p = &job.points.xyz[3 * i];
    if (!is_finite_point(p)) continue;
    if (++seen > s.share_finite || !inside(s, p))
      changed(input, "point " + std::to_string(job.first_index + i) + " is new or outside the first read's box");
  }
}

// Reads 2 and 3: find(job) in parallel, then, in file order, the check and
// take(job).
template <class Find, class Take>
void reread(const BucketingOptions& options, const InputShare& share, int read, const Survey& s, std::size_t tokens,
            Find&& find, Take&& take) {
  const std::string input = io::scene_label(options.inputs);
  auto reader = open_input(options, read, share);
  if (reader->has_normals() != s.layout.normals) changed(input, "normals appeared or vanished");
  if (reader->attribute_fields() != s.layout.attributes) changed(input, "its attributes changed");
  std::uint64_t seen = 0;
  stream_point_blocks<BlockPlaces>(*reader, kBlockPoints, tokens, find, [&](const PointBlockJob<BlockPlaces>& job) {
    check_unchanged(input, s, job, seen);
    take(job);
  });
  if (seen != s.share_finite)
    changed(input, std::to_string(seen) + " finite points, first read had " + std::to_string(s.share_finite));
}

// Read 2: the population of every fine cell.
std::vector<std::uint64_t> count_cells(const BucketingOptions& options, const InputShare& share, const Survey& s,
                                       const CellGrid& cells, std::size_t tokens) {
  std::vector<std::uint64_t> counts(cells.cell_count(), 0);
  reread(
      options, share, 2, s, tokens,
      [&](PointBlockJob<BlockPlaces>& job) {
        find_places(job.points, s, job.result, [&](const double* p) { return cells.cell_of(p[0], p[1]); },
                    [](const double*, std::size_t, BlockPlaces&) {});
      },
      [&](const PointBlockJob<BlockPlaces>& job) {
        for (std::uint32_t c : job.result.place)
          if (c != kSkipped) ++counts[c];
      });
  return counts;
}

// Read 3: every finite point to its own bucket and to its halo buckets.
std::vector<TileCounts> distribute(const BucketingOptions& options, const InputShare& share, const Survey& s,
                                   const TileLayout& layout, double halo, const std::string& directory, int part,
                                   std::size_t tokens) {
  std::vector<std::array<double, 3>> bases(layout.tile_count());
  for (std::size_t t = 0; t < bases.size(); ++t) bases[t] = layout.box(t).min;
  BucketWriterSet writers(directory, std::move(bases), s.layout, options.buffer_budget, part);
  std::vector<TileCounts> counts(layout.tile_count());
  const auto find = [&](PointBlockJob<BlockPlaces>& job) {
    std::vector<std::size_t> halo_tiles;
    find_places(
        job.points, s, job.result, [&](const double* p) { return layout.tile_of(p[0], p[1]); },
        [&](const double* p, std::size_t i, BlockPlaces& b) {
          if (!options.halo_points) return;
          layout.halo_tiles(b.place[i], p[0], p[1], halo, halo_tiles);
          for (std::size_t t : halo_tiles)
            b.halo.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(t));
        });
  };
  // Own and halo buckets each get their points in file order.
  const auto take = [&](const PointBlockJob<BlockPlaces>& job) {
    const io::PointBlock& block = job.points;
    auto next_halo = job.result.halo.begin();
    for (std::size_t i = 0; i < block.size(); ++i) {
      const std::uint32_t own = job.result.place[i];
      if (own == kSkipped) continue;
      writers.append(own, BucketKind::Own, block, i);
      ++counts[own].own;
      for (; next_halo != job.result.halo.end() && next_halo->first == i; ++next_halo) {
        writers.append(next_halo->second, BucketKind::Halo, block, i);
        ++counts[next_halo->second].halo;
      }
    }
  };
  reread(options, share, 3, s, tokens, find, take);
  writers.finish();
  return counts;
}


// The survey of the whole input from the members' surveys of their shares:
// counts summed, the box's bounds and the attribute peaks reduced, the
// sources' counts as read summed; a one-tile cloud gathered on member 0.
void combine_surveys(const BucketingGroup& group, const BucketingOptions& options, const InputShare& share,
                     Survey& s) {
  std::vector<std::uint64_t> counts{s.finite, s.dropped};
  const bool per_file = !share.empty() && s.metadata.sources.size() == share.size();
  for (std::size_t i = 0; per_file && i < share.size(); ++i)
    counts.push_back(share[i].size() > 0 ? s.metadata.sources[i].points : 0);
  group.sum(counts);
  s.finite = counts[0];
  s.dropped = counts[1];
  for (std::size_t i = 0; per_file && i < share.size(); ++i) s.metadata.sources[i].points = counts[2 + i];
  if (s.metadata.sources.empty())
    s.metadata.sources.push_back({std::filesystem::path(options.inputs[0]).filename().string(), s.finite + s.dropped});
  std::vector<double> lo(s.lo.begin(), s.lo.end()), hi(s.hi.begin(), s.hi.end());
  s.peaks.resize(s.layout.attributes.size(), 0.0);
  group.least(lo);
  group.largest(hi);
  group.largest(s.peaks);
  std::copy(lo.begin(), lo.end(), s.lo.begin());
  std::copy(hi.begin(), hi.end(), s.hi.begin());
  if (s.finite + s.dropped == 0) s.peaks.clear();  // no block read: as one process has them
  if (s.finite == 0) s.lo = s.hi = {0, 0, 0};
  if (group.members() == 1) return;
  if (s.finite <= options.target_points) {
    std::vector<std::uint8_t> mine;
    append_point_bytes(s.resident, s.resident.size(), mine);
    const std::vector<std::uint8_t> all = group.gather(mine);
    s.resident = io::PointBlock();
    s.resident.set_attribute_fields(s.layout.attributes);
    read_point_bytes(all, s.layout.normals, s.resident);
    return;
  }
  // A share that fits one tile held its points: they go to the probe.
  if (s.resident_complete) s.probe.offer_all(s.resident);
  s.resident = io::PointBlock();
}

void sum_counts(const BucketingGroup& group, std::vector<TileCounts>& counts) {
  std::vector<std::uint64_t> flat;
  for (const TileCounts& c : counts) {
    flat.push_back(c.own);
    flat.push_back(c.halo);
  }
  group.sum(flat);
  for (std::size_t t = 0; t < counts.size(); ++t) counts[t] = {flat[2 * t], flat[2 * t + 1]};
}

}  // namespace

void TileBuckets::check_loadable(std::size_t tile) const {
  if (tile >= tile_count())
    throw Error(ErrorCode::InvalidArgument, directory_ + ": tile " + std::to_string(tile) +
                                                " out of range (" + std::to_string(tile_count()) + " tiles)");
  if (handed_over_) throw Error(ErrorCode::Internal, "the in-memory tile was already handed over");
}

void TileBuckets::hand_over(std::size_t tile, io::PointBlock& out) {
  check_loadable(tile);
  if (!in_memory_) return load(tile, out);
  out = std::move(resident_);
  handed_over_ = true;
}

void TileBuckets::load(std::size_t tile, io::PointBlock& out) const {
  check_loadable(tile);
  if (in_memory_) {
    out = resident_;
    return;
  }
  const TileCounts c = counts_[tile];
  const std::array<double, 3> base = layout_.box(tile).min;
  out = read_tile_buckets(directory_, tile, parts_, base, layout_of_points_, c.own, c.halo);
}

void TileBuckets::hand_back(io::PointBlock points) {
  if (!in_memory_ || !handed_over_) throw Error(ErrorCode::Internal, "no in-memory tile was handed over");
  resident_ = std::move(points);
  handed_over_ = false;
}

TileBuckets bucket_points(const BucketingOptions& options) {
  validate(options);
  const SoloGroup alone;
  const BucketingGroup& group = options.group ? *options.group : alone;
  const bool lead = group.member() == 0;
  const int part = group.members() > 1 ? group.member() : -1;
  // Made first so an unusable temporary directory fails before the long
  // reads; removed by its destructor whatever throws below.
  std::optional<ScratchDir> dir;
  group.agree([&] {
    if (lead) dir.emplace(options.temp_dir, "sspc-buckets-");
  });
  std::string directory = share_directory(group, dir ? &*dir : nullptr);
  SharedInput input = agree_on_share(group, options.inputs, reader_hint(options));
  const InputShare& share = input.share;
  const std::size_t tokens = blocks_in_flight();
  Survey s;
  group.agree([&] { s = survey(options, share, options.probe_points, options.target_points, tokens); });
  // A file whose lines hold other than the count it declares fails here, or
  // its shares end at that count and are surveyed again.
  const bool resurvey = hold_to_declared(group, input, s.file_records);
  group.agree([&] {
    if (resurvey) s = survey(options, share, options.probe_points, options.target_points, tokens);
  });
  combine_surveys(group, options, share, s);
  const bool one_tile = s.finite <= options.target_points;
  // One tile has no neighbours to take a halo from.
  double halo = 0;
  // The members' probes together are the probe of the whole input.
  if (!one_tile && group.members() > 1) s.probe = gather_sample(group, s.probe);
  group.agree([&] {
    if (lead && !one_tile) halo = choose_halo(options, s.probe);
  });
  halo = broadcast_value(group, halo);
  // One tile needs one cell: cells as wide as the whole extent.
  const double cell_width = one_tile ? std::max(s.hi[0] - s.lo[0], s.hi[1] - s.lo[1]) : halo;
  const CellGrid cells(s.lo, s.hi, cell_width);
  std::vector<std::uint64_t> cell_counts(cells.cell_count(), 0);
  if (!one_tile) {
    group.agree([&] { cell_counts = count_cells(options, share, s, cells, tokens); });
    group.sum(cell_counts);
  }
  TileLayout layout = TileLayout::balanced(cells, cell_counts, options.target_points);
  std::vector<TileCounts> counts{TileCounts{s.finite, 0}};
  if (!one_tile) {
    group.agree([&] { counts = distribute(options, share, s, layout, halo, directory, part, tokens); });
    sum_counts(group, counts);
  }
  TileBuckets buckets(std::move(dir), std::move(directory), std::move(layout));
  buckets.parts_ = part < 0 ? 0 : group.members();
  buckets.points_read_ = s.share_read;
  buckets.resident_ = std::move(s.resident);
  buckets.in_memory_ = one_tile;
  buckets.counts_ = std::move(counts);
  buckets.finite_points_ = s.finite;
  buckets.dropped_ = s.dropped;
  buckets.bbox_min_ = s.lo;
  buckets.bbox_max_ = s.hi;
  buckets.layout_of_points_ = s.layout;
  buckets.dropped_fields_ = s.dropped_fields;
  buckets.notes_ = s.notes;
  buckets.attribute_peaks_ = s.peaks;
  buckets.halo_ = options.halo_points ? halo : 0.0;
  buckets.metadata_ = std::move(s.metadata);
  return buckets;
}

}  // namespace sspc::streaming
