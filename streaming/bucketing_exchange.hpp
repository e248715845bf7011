#pragma once
// What the members of a BucketingGroup agree on and pass to each other
// around pass 1's reads (streaming/tile_bucketer.cpp): the bucket
// directory, each member's share of the input once all have found they see
// the same input, the halo width, the input's first points.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/point_block.hpp"
#include "io/point_format.hpp"
#include "io/scene_share.hpp"
#include "streaming/bucketing_group.hpp"
#include "streaming/scratch_dir.hpp"

namespace sspc::streaming {

// Member 0's value, on every member.
double broadcast_value(const BucketingGroup& group, double value);

// The bucket directory member 0 made (`made` there, null elsewhere), on
// every member. Collective; throws Io on every member when one cannot see it.
std::string share_directory(const BucketingGroup& group, const ScratchDir* made);

// This member's share of `inputs` (one range per file, in the canonical
// order), once every member has found that it sees the input member 0
// sees: the same file names with the same sizes, times of change and point
// counts. Empty for a group of one: the whole input. Collective; throws
// InvalidArgument on every member when a member sees another input, and
// the readers' errors.
std::vector<io::RecordRange> agree_on_share(const BucketingGroup& group, const std::vector<std::string>& inputs,
                                            const io::PointReaderOptions& hint);

// Points [0, n) of each member's `first`, n such that the members' runs in
// member order are the first `limit` points of their concatenation; the
// bytes (streaming/point_block_bytes.hpp) on member 0. `first` holds the
// first points of the member's share. Collective.
std::vector<std::uint8_t> gather_first_points(const BucketingGroup& group, std::size_t limit,
                                              const io::PointBlock& first);

}  // namespace sspc::streaming
