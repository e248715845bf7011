#pragma once
// Block writer interface: every point format is written through it. Each
// writer writes under a temporary name beside the target (AtomicFile) and
// renames onto it only in commit(), so a failure leaves nothing under the
// target name and an existing file there untouched; to a stream (stdout, a
// pipe, a device) the bytes go through in order, or, for a writer that
// fills in its header at the end, at commit().
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/point_block.hpp"
#include "io/point_format.hpp"

namespace sspc::io {

struct SourceMetadata;  // io/source_metadata.hpp

class PointWriter {
 public:
  virtual ~PointWriter() = default;
  // Throws InvalidArgument for a block without the normals asked for, or
  // past a declared count; Io when the bytes cannot be written.
  virtual void write(const PointBlock& block) = 0;
  // Completes the header, flushes and renames. Throws InvalidArgument when
  // fewer points than declared were written, Io on a failed rename.
  virtual void commit() = 0;
  virtual std::uint64_t points_written() const = 0;
  virtual const std::string& path() const = 0;
  // What the format cannot hold as given (a float attribute rounded into
  // an integer LAS field), for the user to be told; empty when nothing.
  virtual std::vector<std::string> notes() const { return {}; }
};

struct PointWriterOptions {
  // Empty: from the extension (.ply .las .pcd .xyz .txt .csv).
  std::optional<PointFormat> format;
  bool write_normals = false;     // blocks must then carry normals (not LAS)
  bool double_precision = false;  // PLY, PCD and XYZ: doubles, not floats
  bool ascii = false;             // PLY and PCD: text instead of binary
  // Empty: unknown, the count is filled in at commit.
  std::optional<std::uint64_t> point_count;
  // Not owned; may be null. The LAS writer gives back a LAS input's frame.
  const SourceMetadata* metadata = nullptr;
  // The attributes every block carries, written after the coordinates
  // (and normals) under their names; LAS puts those it knows in their
  // record fields and its extra bytes.
  std::vector<AttributeField> attributes;
};

// The format a writer would use for `path`: its extension's (.laz is LAS,
// compressed), PLY for a stream without one (stdout "-", a pipe, a device;
// "-.las" is stdout in LAS: io/output_target.hpp). Throws InvalidArgument
// naming a file's extension that says no format.
PointFormat point_format_for_path(const std::string& path);

// Throws InvalidArgument for a bad combination of options (normals in
// LAS), Io when the temporary file cannot be created.
std::unique_ptr<PointWriter> open_point_writer(const std::string& path,
                                               const PointWriterOptions& options);

// Digits of a count field written before the count is known and
// overwritten at commit: enough for any 64-bit count, then spaces to the
// field's width. Readers split header lines at white space, so trailing
// spaces read as the plain count (leading zeros did too, but looked like a
// defect and read as octal to some).
inline constexpr std::size_t kCountFieldDigits = 20;
std::string padded_count(std::uint64_t count);

// A point count given up front, or not: the checks writers make against it.
class DeclaredCount {
 public:
  explicit DeclaredCount(std::optional<std::uint64_t> count) : count_(count) {}
  bool known() const { return count_.has_value(); }
  std::uint64_t value() const { return count_.value_or(0); }
  // Throws InvalidArgument when n more points after `written` exceed it.
  void check_room(std::uint64_t written, std::size_t n, const std::string& path) const;
  // Throws InvalidArgument when a known count was not reached.
  void check_complete(std::uint64_t written, const std::string& path) const;

 private:
  std::optional<std::uint64_t> count_;
};

// The checks every writer makes on a block: whole points, and normals when
// `normals`, and the attribute fields `attributes` with a row per point
// (when not null). Throws InvalidArgument naming `path`.
void check_block(const PointBlock& block, bool normals, const std::string& path,
                 const std::vector<AttributeField>* attributes = nullptr);

}  // namespace sspc::io
