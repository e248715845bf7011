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

// This member's share of `inputs` (one range per file, in the canonical
// order), once every member has found that it sees the input member 0
// sees: the same file names with the same sizes, times of change and point
// counts. Empty for a group of one: the whole input. Collective; throws
// InvalidArgument on every member when a member sees another input, and
// the readers' errors.
std::vector<io::RecordRange> agree_on_share(const BucketingGroup& group, const std::vector<std::string>& inputs,
                                            const io::PointReaderOptions& hint);

// The merge of every member's sample of its share, on member 0: the sample
// one process would take of the whole input (CoordinateSample). Elsewhere
// the member's own, raised to the common level. Collective.
CoordinateSample gather_sample(const BucketingGroup& group, const CoordinateSample& mine);

}  // namespace sspc::streaming
