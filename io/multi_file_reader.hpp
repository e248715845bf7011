#pragma once
// Several point files read as one scene (a city delivered as hundreds of
// LAS/LAZ tiles): one PointReader over the files in a canonical order, so
// the scene's points, and everything made from them, do not depend on the
// order the files were named in. The files must agree on what a point
// carries; their LAS frames are merged (docs/formats-io.md, "Several
// files as one scene").
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "io/attribute_selection.hpp"
#include "io/point_reader.hpp"
#include "io/scene_share.hpp"
#include "io/source_metadata.hpp"

namespace sspc::io {

// The file names as a command line gives them, expanded: a directory
// stands for the point files in it (by extension: .ply .las .laz .pcd .xyz
// .txt .csv; not recursive), "@list.txt" for the paths in that file, one a
// line (blank lines and lines starting with '#' skipped; relative paths are
// relative to the list's directory). Other names are kept as given. Throws
// Io when a list cannot be read, InvalidArgument when a name does not
// exist, a directory or list yields no file, or one file comes twice.
std::vector<std::string> expand_point_inputs(const std::vector<std::string>& names);

// Sorts `paths` into the canonical order of a scene: by file name, then by
// absolute path. The order a scene is given in, and the directory it sits
// in, then change nothing in its points' order.
void sort_scene_inputs(std::vector<std::string>& paths);

// The inputs as messages name them: the file, or "first (and N more
// files)"; "no input" for none.
std::string scene_label(const std::vector<std::string>& paths);

// How far a read of several files has gone; points as each file declares.
struct ReadProgress {
  std::size_t files_done = 0;
  std::size_t files_total = 0;
  std::uint64_t points_done = 0;
  std::uint64_t points_total = 0;
};
using ReadProgressSink = std::function<void(const ReadProgress&)>;

// The files in the order given (sort them with sort_scene_inputs first),
// each through select_attributes(selection). Every file is opened once
// here to check that they agree, then closed; read() opens one at a time.
//   - Attributes (after the selection): the same fields in every file, or
//     InvalidArgument naming two files and what one has that the other
//     lacks, with the shared fields to give to --attributes.
//   - Normals: in all files or in none (InvalidArgument).
//   - LAS frames: the coordinate system records (is_crs_record), compared
//     by record id and content, must be the same (InvalidArgument naming the
//     two files). The merged frame is the first file's with, per axis, the
//     finest scale, and the offset of the files when they share one, else
//     their least rounded down as the LAS writer rounds (a multiple of a
//     million steps); notes() says so. Some files LAS and others not: no
//     frame, and a note.
// metadata().sources lists every file (name without directory) with its
// point count: as declared until the file has been read, then as read.
// read() throws Corrupted when a file no longer agrees with what it was
// when opened.
class MultiFileReader final : public PointReader {
 public:
  // options: how each file is opened (a region hint goes to every file, so
  // each COPC file reads only the octree nodes that meet it).
  // share: one range per file (io/scene_share.hpp), the records read() reads
  // of it, a file with none left unread; empty: every file whole. The
  // files' checks and metadata are those of every file whole all the same,
  // but a text file's points are not counted (its declared count is 0).
  MultiFileReader(std::vector<std::string> paths, AttributeSelection selection, ReadProgressSink progress = {},
                  PointReaderOptions options = {}, std::vector<RecordRange> share = {});

  const std::string& path() const override { return label_; }
  std::uint64_t point_count() const override { return point_count_; }
  bool has_normals() const override { return normals_; }
  const std::vector<AttributeField>& attribute_fields() const override { return fields_; }
  std::vector<std::string> dropped_fields() const override { return dropped_; }
  std::vector<std::string> notes() const override { return notes_; }
  const SourceMetadata& metadata() const override { return metadata_; }
  std::size_t read(PointBlock& block, std::size_t max_points) override;

 private:
  // The file whole, or (in_share) its range of the share.
  std::unique_ptr<PointReader> open(std::size_t file, bool in_share) const;
  void merge_frames(const std::vector<SourceMetadata>& frames);

  std::vector<std::string> paths_;
  AttributeSelection selection_;
  ReadProgressSink progress_;
  PointReaderOptions options_;
  std::vector<RecordRange> share_;
  std::string label_;  // "first (and N more files)", for messages
  std::uint64_t point_count_ = 0;
  bool normals_ = false;
  std::vector<AttributeField> fields_;
  std::vector<std::string> dropped_;
  std::vector<std::string> notes_;
  SourceMetadata metadata_;
  std::size_t next_ = 0;  // the file read() opens when current_ ends
  std::unique_ptr<PointReader> current_;
  std::uint64_t current_points_ = 0;
  std::uint64_t points_done_ = 0;
};

// One file as itself, several as a MultiFileReader in the canonical order
// (sort_scene_inputs). Throws InvalidArgument for no file.
std::unique_ptr<PointReader> open_scene_reader(std::vector<std::string> paths, const AttributeSelection& selection,
                                               ReadProgressSink progress = {}, PointReaderOptions options = {});

// The same reading only `share` of the scene: one range per file, the files
// in the canonical order (scene_share over file_extents of the sorted
// paths). Throws InvalidArgument when the share has another file count.
std::unique_ptr<PointReader> open_scene_share(std::vector<std::string> paths, const AttributeSelection& selection,
                                              std::vector<RecordRange> share, ReadProgressSink progress = {},
                                              PointReaderOptions options = {});

}  // namespace sspc::io
