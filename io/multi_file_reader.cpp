#include "io/multi_file_reader.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <tuple>

#include "error/error.hpp"
#include "io/point_format.hpp"

namespace sspc::io {
namespace {

namespace fs = std::filesystem;

bool is_point_file_name(const fs::path& p) {
  static const std::set<std::string> kExtensions{".ply", ".las", ".laz", ".pcd", ".xyz", ".txt", ".csv"};
  return kExtensions.count(file_extension(p.string())) > 0;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

void add_directory(const fs::path& dir, std::vector<std::string>& out) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && is_point_file_name(e.path())) found.push_back(e.path().string());
  }
  if (ec) throw Error(ErrorCode::Io, dir.string() + ": cannot list the directory: " + ec.message());
  if (found.empty())
    throw Error(ErrorCode::InvalidArgument,
                dir.string() + ": no point file in the directory (.ply, .las, .laz, .pcd, .xyz, .txt, .csv)");
  std::sort(found.begin(), found.end());
  out.insert(out.end(), found.begin(), found.end());
}

void add_list(const std::string& list, std::vector<std::string>& out) {
  std::ifstream in(list);
  if (!in) throw Error(ErrorCode::Io, list + ": cannot open the list of inputs");
  const fs::path base = fs::path(list).parent_path();
  std::string line;
  std::size_t added = 0;
  while (std::getline(in, line)) {
    const std::string name = trim(line);
    if (name.empty() || name[0] == '#') continue;
    const fs::path p(name);
    out.push_back(p.is_absolute() ? p.string() : (base / p).string());
    ++added;
  }
  if (in.bad()) throw Error(ErrorCode::Io, list + ": cannot read the list of inputs");
  if (added == 0) throw Error(ErrorCode::InvalidArgument, list + ": the list names no file");
}

std::string absolute_of(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  return ec ? fs::absolute(path).lexically_normal().string() : p.string();
}

std::string file_name_of(const std::string& path) { return fs::path(path).filename().string(); }

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::string triple(const std::array<double, 3>& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.9g, %.9g, %.9g)", v[0], v[1], v[2]);
  return buf;
}

// What `a` carries that `b` lacks, as the user should read it.
std::vector<std::string> missing_from(const std::vector<AttributeField>& a, const std::vector<AttributeField>& b) {
  std::vector<std::string> names;
  for (const AttributeField& f : a) {
    const bool named = std::any_of(b.begin(), b.end(), [&](const AttributeField& g) { return g.name == f.name; });
    if (!named) names.push_back(f.name);
  }
  return names;
}

[[noreturn]] void different_fields(const std::string& first, const std::vector<AttributeField>& a,
                                   const std::string& other, const std::vector<AttributeField>& b) {
  std::string what;
  if (const auto only = missing_from(a, b); !only.empty()) what += "; " + other + " lacks " + joined(only);
  if (const auto only = missing_from(b, a); !only.empty()) what += "; " + first + " lacks " + joined(only);
  std::vector<std::string> shared;
  for (const AttributeField& f : a) {
    const auto g = std::find_if(b.begin(), b.end(), [&](const AttributeField& x) { return x.name == f.name; });
    if (g == b.end()) continue;
    if (*g == f) shared.push_back(f.name);
    else
      what += "; " + f.name + " is " + scalar_type_name(f.type) + " in " + first + ", " + scalar_type_name(g->type) +
              " in " + other;
  }
  throw Error(ErrorCode::InvalidArgument,
              other + ": its points carry other attributes than those of " + first + what +
                  (shared.empty() ? std::string("; give --attributes none")
                                  : "; give --attributes " + joined(shared) + " to keep those both have"));
}

// The coordinate system records by what they say: id and bytes, in id
// order (descriptions are free text and the order of records is not
// meaningful).
std::vector<std::pair<std::uint16_t, std::vector<std::uint8_t>>> crs_of(const LasFrame& f) {
  std::vector<std::pair<std::uint16_t, std::vector<std::uint8_t>>> crs;
  for (const LasRecord& r : f.kept_records)
    if (is_crs_record(r.user_id, r.record_id)) crs.emplace_back(r.record_id, r.data);
  std::sort(crs.begin(), crs.end());
  return crs;
}

}  // namespace

std::vector<std::string> expand_point_inputs(const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const std::string& name : names) {
    if (name.size() > 1 && name[0] == '@') {
      add_list(name.substr(1), out);
      continue;
    }
    std::error_code ec;
    if (fs::is_directory(name, ec)) add_directory(name, out);
    else out.push_back(name);
  }
  std::set<std::string> seen;
  for (const std::string& p : out) {
    if (!seen.insert(absolute_of(p)).second)
      throw Error(ErrorCode::InvalidArgument, p + ": given twice (its points would count twice)");
  }
  return out;
}

std::string scene_label(const std::vector<std::string>& paths) {
  if (paths.empty()) return "no input";
  if (paths.size() == 1) return paths[0];
  return paths[0] + " (and " + std::to_string(paths.size() - 1) + " more files)";
}

void sort_scene_inputs(std::vector<std::string>& paths) {
  std::vector<std::tuple<std::string, std::string, std::string>> keyed;
  for (std::string& p : paths) keyed.emplace_back(file_name_of(p), absolute_of(p), std::move(p));
  std::sort(keyed.begin(), keyed.end());
  for (std::size_t i = 0; i < paths.size(); ++i) paths[i] = std::move(std::get<2>(keyed[i]));
}

MultiFileReader::MultiFileReader(std::vector<std::string> paths, AttributeSelection selection,
                                 ReadProgressSink progress, PointReaderOptions options,
                                 std::vector<RecordRange> share)
    : paths_(std::move(paths)),
      selection_(std::move(selection)),
      progress_(std::move(progress)),
      options_(std::move(options)),
      share_(std::move(share)) {
  if (paths_.empty()) throw Error(ErrorCode::InvalidArgument, "no input file given");
  if (!share_.empty() && share_.size() != paths_.size())
    throw Error(ErrorCode::InvalidArgument, scene_label(paths_) + ": a share of " + std::to_string(share_.size()) +
                                                " files for " + std::to_string(paths_.size()));
  label_ = scene_label(paths_);
  // A share reads its part of a text file, not the whole of it to count
  // its points.
  if (!share_.empty()) options_.count_text_points = false;
  std::vector<SourceMetadata> frames;
  std::set<std::string> dropped;
  for (std::size_t i = 0; i < paths_.size(); ++i) {
    const std::unique_ptr<PointReader> r = open(i, false);
    if (i == 0) {
      normals_ = r->has_normals();
      fields_ = r->attribute_fields();
    } else if (r->has_normals() != normals_) {
      const std::string& with = normals_ ? paths_[0] : paths_[i];
      const std::string& without = normals_ ? paths_[i] : paths_[0];
      throw Error(ErrorCode::InvalidArgument, paths_[i] + ": " + with + " has normals and " + without +
                                                  " has none; give files that all have normals, or none that has");
    } else if (r->attribute_fields() != fields_) {
      different_fields(paths_[0], fields_, paths_[i], r->attribute_fields());
    }
    point_count_ += r->point_count();
    for (const std::string& d : r->dropped_fields()) dropped.insert(d);
    frames.push_back(r->metadata());
    metadata_.sources.push_back({file_name_of(paths_[i]), r->point_count()});
  }
  dropped_.assign(dropped.begin(), dropped.end());
  merge_frames(frames);
}

std::unique_ptr<PointReader> MultiFileReader::open(std::size_t file, bool in_share) const {
  std::unique_ptr<PointReader> whole = open_point_reader(paths_[file], options_);
  if (in_share && !share_.empty()) whole = read_range(std::move(whole), share_[file]);
  return select_attributes(std::move(whole), selection_);
}

void MultiFileReader::merge_frames(const std::vector<SourceMetadata>& frames) {
  const bool one_format = std::all_of(frames.begin(), frames.end(),
                                      [&](const SourceMetadata& m) { return m.format == frames[0].format; });
  // Mixed formats: PLY, the format that carries no frame.
  metadata_.format = one_format ? frames[0].format : PointFormat::Ply;
  const auto framed = std::count_if(frames.begin(), frames.end(), [](const SourceMetadata& m) { return m.las.has_value(); });
  if (framed == 0) return;
  if (framed != static_cast<std::ptrdiff_t>(frames.size())) {
    notes_.push_back("some inputs are LAS and others are not: the scene keeps no LAS frame");
    return;
  }
  LasFrame merged = *frames[0].las;
  const auto crs = crs_of(merged);
  bool scales_differ = false, offsets_differ = false;
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const LasFrame& f = *frames[i].las;
    if (crs_of(f) != crs)
      throw Error(ErrorCode::InvalidArgument,
                  paths_[i] + ": its coordinate system records differ from those of " + paths_[0] +
                      "; a scene has one coordinate system: reproject the files to one first");
    for (int a = 0; a < 3; ++a) {
      scales_differ = scales_differ || f.scale[a] != merged.scale[a];
      offsets_differ = offsets_differ || f.offset[a] != frames[0].las->offset[a];
      merged.scale[a] = std::min(merged.scale[a], f.scale[a]);
    }
  }
  if (offsets_differ) {
    for (int a = 0; a < 3; ++a) {
      double least = merged.offset[a];
      for (const SourceMetadata& m : frames) least = std::min(least, m.las->offset[a]);
      // As the LAS writer rounds its own offsets: a multiple of a million
      // steps, so every file's grid point stays near one of the scene's.
      const double step = merged.scale[a] * 1e6;
      merged.offset[a] = std::floor(least / step) * step;
    }
    notes_.push_back("the inputs' LAS offsets differ: the scene's is " + triple(merged.offset));
  }
  if (scales_differ)
    notes_.push_back("the inputs' LAS scales differ: the scene keeps the finest, " + triple(merged.scale));
  metadata_.las = std::move(merged);
}

std::size_t MultiFileReader::read(PointBlock& block, std::size_t max_points) {
  while (true) {
    if (!current_) {
      if (next_ == paths_.size()) {
        block.clear();
        return 0;
      }
      if (!share_.empty() && share_[next_].size() == 0) {
        ++next_;  // outside the share: not opened
        continue;
      }
      current_ = open(next_, true);
      if (current_->has_normals() != normals_ || current_->attribute_fields() != fields_)
        throw Error(ErrorCode::Corrupted,
                    paths_[next_] + ": input changed since it was opened: its normals or attributes differ");
      current_points_ = 0;
    }
    const std::size_t n = current_->read(block, max_points);
    if (n > 0) {
      current_points_ += n;
      points_done_ += n;
      if (progress_) progress_({next_, paths_.size(), points_done_, point_count_});
      return n;
    }
    metadata_.sources[next_].points = current_points_;
    current_.reset();
    ++next_;
    if (progress_) progress_({next_, paths_.size(), points_done_, point_count_});
  }
}

std::unique_ptr<PointReader> open_scene_reader(std::vector<std::string> paths, const AttributeSelection& selection,
                                               ReadProgressSink progress, PointReaderOptions options) {
  if (paths.empty()) throw Error(ErrorCode::InvalidArgument, "no input file given");
  if (paths.size() == 1) return select_attributes(open_point_reader(paths[0], options), selection);
  sort_scene_inputs(paths);
  return std::make_unique<MultiFileReader>(std::move(paths), selection, std::move(progress), std::move(options));
}

std::unique_ptr<PointReader> open_scene_share(std::vector<std::string> paths, const AttributeSelection& selection,
                                              std::vector<RecordRange> share, ReadProgressSink progress,
                                              PointReaderOptions options) {
  if (paths.empty()) throw Error(ErrorCode::InvalidArgument, "no input file given");
  if (share.size() != paths.size())
    throw Error(ErrorCode::InvalidArgument, scene_label(paths) + ": a share of " + std::to_string(share.size()) +
                                                " files for " + std::to_string(paths.size()));
  if (paths.size() == 1) {
    options.count_text_points = false;
    return select_attributes(read_range(open_point_reader(paths[0], options), share[0]), selection);
  }
  sort_scene_inputs(paths);
  return std::make_unique<MultiFileReader>(std::move(paths), selection, std::move(progress), std::move(options),
                                           std::move(share));
}

}  // namespace sspc::io
