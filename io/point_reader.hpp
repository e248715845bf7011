#pragma once
// Block reader interface: every point format is read through it, a block at
// a time, so callers never need the whole file in memory.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/point_block.hpp"
#include "io/text_lines.hpp"

namespace sspc::io {

struct SourceMetadata;  // io/source_metadata.hpp

class PointReader {
 public:
  virtual ~PointReader() = default;
  virtual const std::string& path() const = 0;
  // Number of points the file declares (all of them, before any filtering).
  // Readers check it against the file size when opening, so it is safe to
  // size buffers from it. 0 when not known before the read: a text file
  // opened without its count (PointReaderOptions::count_text_points), a
  // share of a text file (read_text_bytes).
  virtual std::uint64_t point_count() const = 0;
  virtual bool has_normals() const = 0;
  // Whether the file stores x, y and z as 32-bit floats (PLY, PCD): a
  // writer keeps every value when it writes floats, and text then needs no
  // more digits than a float's. False by default (doubles, or integers on a
  // scale as LAS).
  virtual bool float_coordinates() const { return false; }
  // The attributes every block carries, in this order; none by default.
  virtual const std::vector<AttributeField>& attribute_fields() const;
  // What the reader leaves out of the blocks that the file has (LAS wave
  // packets, PLY list properties), for the user to be told; empty when
  // nothing is dropped.
  virtual std::vector<std::string> dropped_fields() const { return {}; }
  // What the user should be told about how the input was read (several
  // files' frames merged); empty by default.
  virtual std::vector<std::string> notes() const { return {}; }
  // Replaces the contents of `block` with up to `max_points` next points;
  // returns how many were read, 0 at the end of the file. Throws sspc::Error
  // naming the file and the position on malformed or truncated input.
  virtual std::size_t read(PointBlock& block, std::size_t max_points) = 0;
  // What the file says about its frame, for a writer to give back. The
  // default holds the format PLY and nothing else.
  virtual const SourceMetadata& metadata() const;
  // Where a read can start inside the file, so that several processes can
  // each read a part of it (io/scene_share.hpp): at any multiple of this
  // many records; 0 when only at the first (lists, chunks of several
  // sizes), the default.
  virtual std::uint64_t start_step() const { return 0; }
  // The records a read can start at when they are not the multiples of a
  // step: the first of each chunk, increasing (LAZ with chunks of several
  // sizes, COPC's octree nodes); empty by default.
  virtual std::vector<std::uint64_t> chunk_starts() const { return {}; }
  // Before the first read: reads begin at record `record`, a multiple of
  // start_step() or one of chunk_starts(), at most point_count(). Throws
  // InvalidArgument otherwise.
  virtual void start_at(std::uint64_t record);
  // Text whose records are its lines (io/text_lines.hpp) is cut by bytes
  // instead: the bytes of its data, from the first record line on, where a
  // read can start at any byte; 0 for a file cut by records (the default)
  // or with no record line.
  virtual std::uint64_t text_bytes() const { return 0; }
  // Before the first read: reads only the records whose lines start in
  // bytes [first, last) of the data (first <= last <= text_bytes()), to the
  // end of the last one. Throws InvalidArgument otherwise.
  virtual void read_text_bytes(std::uint64_t first, std::uint64_t last);
  // Of a file cut by bytes whose header declares its records (ascii PLY,
  // ascii PCD; not XYZ or CSV): that count, which its lines together must
  // hold, as a read of the whole file checks; none by default. A job that
  // reads the file in shares checks their records summed against it
  // (streaming/bucketing_exchange.hpp).
  virtual std::optional<DeclaredLines> declared_lines() const { return std::nullopt; }
};

// A reader that changes what another gives (a crop, a range, a choice of
// attributes, a count) and otherwise describes the file as that one does:
// path, counts, normals, fields, notes and metadata are its inner reader's
// unless a derived class says otherwise. Positioning (start_at, text bytes,
// chunks) is not passed on: a filter reads from where its inner reader is.
class FilteringReader : public PointReader {
 public:
  explicit FilteringReader(std::unique_ptr<PointReader> inner) : inner_(std::move(inner)) {}

  const std::string& path() const override { return inner_->path(); }
  std::uint64_t point_count() const override { return inner_->point_count(); }
  bool has_normals() const override { return inner_->has_normals(); }
  bool float_coordinates() const override { return inner_->float_coordinates(); }
  const std::vector<AttributeField>& attribute_fields() const override { return inner_->attribute_fields(); }
  std::vector<std::string> dropped_fields() const override { return inner_->dropped_fields(); }
  std::vector<std::string> notes() const override { return inner_->notes(); }
  const SourceMetadata& metadata() const override { return inner_->metadata(); }

 protected:
  std::unique_ptr<PointReader> inner_;
};

// Reads every remaining point of `reader` into one block.
PointBlock read_all(PointReader& reader);

}  // namespace sspc::io
