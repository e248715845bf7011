#pragma once
// Decompresses one tile (paper §5), mirroring TileEncoder: parse the
// streams → rebuild patches as D·X (ranges, parallel-safe) → prepare the
// sampler → sample points per seed (ranges, parallel-safe), then the points
// coded directly. The engine itself starts no threads.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/codec/codec_parameters.hpp"
#include "engine/codec/patch_reconstruction.hpp"
#include "engine/codec/tile_header.hpp"
#include "engine/codec/tile_streams.hpp"
#include "engine/piece_runner.hpp"

namespace sspc::engine {

// The direct points a tile decodes to at its stored density, appended to
// xyz: each cell's position, then the points given themselves (swept),
// clamped into the region, then `filled` points beside them
// (direct_fill.hpp). What TileDecoder::direct_points makes, and what an
// encoder makes of the cells it coded without decoding them.
// run: how the filled points' neighbour visits run (the points are the same).
void stored_direct_points(const TileHeader& header, double direct_step, std::span<const DirectCell> cells,
                          std::span<const double> direct_xyz, std::size_t filled, std::vector<double>& xyz,
                          const PieceRunner& run = {});

class TileDecoder {
 public:
  // dictionary: k by d decoded atoms; payload: tile header and streams;
  // context names the tile in errors. sampling: the density asked for
  // (output_sampling.hpp): the seeds' lattices, and which direct points
  // are kept (lattice_thinning.hpp); by default the stored density.
  TileDecoder(const CodecParameters& params, const Eigen::MatrixXd& dictionary,
              std::span<const std::uint8_t> payload, std::string context,
              const OutputSampling& sampling = OutputSampling::stored());
  // Movable until prepare_sampling(): the reconstruction refers to the
  // records' buffer, which a move carries over.
  TileDecoder(TileDecoder&&) = default;

  std::size_t seed_count() const { return content_.records.size(); }
  void rebuild_patches(std::size_t begin, std::size_t end) { surface_.rebuild_patches(begin, end); }
  void prepare_sampling() { surface_.prepare_sampling(); }
  // Appends the points of seed i (interleaved xyz) that lie in the tile's
  // region.
  void sample(std::size_t i, std::vector<double>& xyz) const { surface_.sample(i, xyz); }
  // Appends the directly coded points, then the points the direct stream
  // stands for beyond them (direct_fill.hpp), all inside the region; at a
  // requested density, those of them the thinning keeps.
  void direct_points(std::vector<double>& xyz, const PieceRunner& run = {}) const;
  std::size_t direct_point_count() const { return content_.direct_count(); }
  std::size_t filled_point_count() const { return content_.direct_filled; }
  // Kept points in their input order (their attribute streams say their
  // coding order).
  bool in_input_order() const { return content_.in_input_order; }

  const TileHeader& header() const { return header_; }
  const std::vector<DecodedPatch>& patches() const { return surface_.patches(); }

 private:
  TileHeader header_;
  CodecParameters params_;  // the container's, with the tile's own radius
  OutputSampling sampling_;
  TileContent content_;
  PatchReconstruction surface_;
};

}  // namespace sspc::engine
