#pragma once
// Points as bytes between processes of one sspc binary (the probe and a
// one-tile cloud gathered from the ranks that read them): in the machine's
// own layout, exactly as held, so the receiver holds the same values.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "io/point_block.hpp"

namespace sspc::streaming {

// Appends points [0, count) of `block` to `out`.
void append_point_bytes(const io::PointBlock& block, std::size_t count, std::vector<std::uint8_t>& out);

// Appends to `block` every run of points append_point_bytes wrote into
// `bytes` (one after the other), from blocks with normals or not as
// `normals` says and with `block`'s attribute fields. Throws Internal when
// the bytes end inside a run.
void read_point_bytes(std::span<const std::uint8_t> bytes, bool normals, io::PointBlock& block);

}  // namespace sspc::streaming
