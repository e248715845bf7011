#pragma once
// Predicts each seed's quantized normal from the positions of the seeds
// around it, which the decoder holds before it reads any frame: the frames
// stream then codes only the (mostly zero) correction. Exact integer
// arithmetic on the seed cells, so encoder and decoder agree bit for bit on
// any machine.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "engine/codec/seed_record.hpp"

namespace sspc::engine {

using NormalCell = std::array<std::uint16_t, 2>;  // hemi-octahedral (u, v)

// For each record, the normal cell of the least-squares plane through the
// seeds within `reach` cells (squared distance <= reach^2), or nothing when
// fewer than 3 neighbours span a plane. normal_bits as in FrameQuantizer.
std::vector<std::optional<NormalCell>> predict_normal_cells(std::span<const SeedRecord> records,
                                                            int reach, int normal_bits);

}  // namespace sspc::engine
