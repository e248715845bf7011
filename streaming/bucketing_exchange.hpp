#pragma once
// What the members of a BucketingGroup agree on and pass to each other
// around pass 1's reads (streaming/tile_bucketer.cpp): the bucket
// directory, each member's share of the input once all have found they see
// the same input, the halo width, the probe.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/point_block.hpp"
#include "io/point_format.hpp"
#include "io/scene_share.hpp"
#include "streaming/bucketing_group.hpp"
#include "streaming/coordinate_sample.hpp"
#include "streaming/scratch_dir.hpp"

namespace sspc::streaming {

// Member 0's value, on every member.
double broadcast_value(const BucketingGroup& group, double value);

// The bucket directory member 0 made (`made` there, null elsewhere), on
// every member. Collective; throws Io on every member when one cannot see it.
std::string share_directory(const BucketingGroup& group, const ScratchDir* made);

// The input as the members agreed on it, and this member's share of it.
struct SharedInput {
  std::vector<std::string> paths;        // the canonical order
  std::vector<io::FileExtent> extents;   // of each file
  std::vector<io::RecordRange> share;    // one range per file; empty: the whole input
};

// This member's share of `inputs`, once every member has found that it sees
// the input member 0 sees: the same file names with the same sizes, times
// of change and point counts. Its share is empty for a group of one: the
// whole input. Collective; throws InvalidArgument on every member when a
// member sees another input, and the readers' errors.
SharedInput agree_on_share(const BucketingGroup& group, const std::vector<std::string>& inputs,
                           const io::PointReaderOptions& hint);

// After read 1 in a group of several, with `found` the records this member
// read of each file of its share (before any crop), holds the files that
// declare their lines (io::FileExtent::declared) to that count, as a read
// of the whole file does: sums the members' counts of those files (one
// reduction), then
//   - when the members together found fewer, throws on every member the
//     reader's own error (io::lines_end_early: the file, the line its end
//     is at, the records found and declared), for the first such file;
//   - when they found more, ends this member's range of the file
//     (io::RecordRange::most) where the declared records end, since a read
//     of the whole file stops there.
// Returns whether this member's share changed (its read 1 is to be
// redone). Nothing to do, and no reduction, when no file declares its
// lines. Collective.
bool hold_to_declared(const BucketingGroup& group, SharedInput& input, const std::vector<std::uint64_t>& found);

// The merge of every member's sample of its share, on member 0: the sample
// one process would take of the whole input (CoordinateSample). Elsewhere
// the member's own, raised to the common level. Collective.
CoordinateSample gather_sample(const BucketingGroup& group, const CoordinateSample& mine);

}  // namespace sspc::streaming
