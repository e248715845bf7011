#pragma once
// The order of a TileEncoder's stages after the dictionary is known, in one
// place for every caller. The engine starts no threads: `ranges` decides how
// the per-seed and per-point stages run. It provides
//   std::size_t chunks(std::size_t n) const;        // how many pieces [0, n) is cut into
//   void operator()(std::size_t n, Body body) const; // body(chunk, begin, end) for each piece
//   PieceRunner pieces() const;                       // for pieces the engine cuts itself
// and its pieces must not depend on the thread count, so the points gathered
// per piece come out in the same order on every run.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "engine/codec/tile_encoder.hpp"
#include "engine/dictionary/batch_omp.hpp"
#include "engine/piece_runner.hpp"

namespace sspc::engine {

// The whole of [0, n) at once, on the calling thread.
struct SerialRanges {
  std::size_t chunks(std::size_t n) const { return n > 0 ? 1 : 0; }
  template <class Body>
  void operator()(std::size_t n, Body&& body) const {
    if (n > 0) body(std::size_t{0}, std::size_t{0}, n);
  }
  PieceRunner pieces() const { return {}; }
};

// The dictionary's training signals of up to max_count patches (see
// TileEncoder::training_patches), their columns filled over `ranges`.
template <class Ranges>
Eigen::MatrixXd training_signals(const TileEncoder& enc, std::size_t max_count, const Ranges& ranges) {
  const std::vector<std::size_t> chosen = enc.training_patches(max_count);
  Eigen::MatrixXd y(enc.signal_length(), static_cast<Eigen::Index>(chosen.size()));
  ranges(chosen.size(), [&](std::size_t, std::size_t b, std::size_t e) { enc.fill_training_signals(chosen, b, e, y); });
  return y;
}

namespace stages {

// One piece's sampled points and where each of its seeds' points end (in
// doubles, within the piece); until the refusals are settled, the lattice
// point of each point too.
struct SurfacePart {
  std::vector<double> xyz;
  std::vector<std::size_t> ends;
  std::vector<std::uint32_t> lattice;
};

// Samples again, after prepare_sampling(), the seeds marked in `again`, by
// sample_seed(i, earlier points of i, xyz); the rest keep their points.
// The earlier points carry their lattice indices while the part has them;
// the part has none after.
template <class Ranges, class SampleSeed>
void sample_again(TileEncoder& enc, const Ranges& ranges, std::span<const std::uint8_t> again,
                  std::vector<SurfacePart>& parts, SampleSeed&& sample_seed) {
  ranges(enc.seed_count(), [&](std::size_t c, std::size_t b, std::size_t e) {
    SurfacePart& part = parts[c];
    const bool indexed = 3 * part.lattice.size() == part.xyz.size();
    std::vector<double> fresh;
    fresh.reserve(part.xyz.size());
    std::size_t from = 0;
    for (std::size_t i = b; i < e; ++i) {
      std::size_t& to = part.ends[i - b];
      const std::span<const double> earlier = std::span<const double>(part.xyz).subspan(from, to - from);
      if (again[i]) {
        const std::span<const std::uint32_t> lattice =
            indexed ? std::span<const std::uint32_t>(part.lattice).subspan(from / 3, (to - from) / 3)
                    : std::span<const std::uint32_t>();
        sample_seed(i, SurfaceSampler::EarlierPoints{earlier, lattice}, fresh);
      } else {
        fresh.insert(fresh.end(), earlier.begin(), earlier.end());
      }
      from = to;
      to = fresh.size();
    }
    part.xyz.swap(fresh);
    part.lattice = {};
  });
}

// The decoder's points, one part per piece, refusing misfit patches on the
// way. When any was refused, the patches it competed with are sampled again
// where it competed (their neighbours then own what it covered).
template <class Ranges>
std::vector<SurfacePart> surface(TileEncoder& enc, const Ranges& ranges) {
  const std::size_t seeds = enc.seed_count();
  std::vector<SurfacePart> parts(ranges.chunks(seeds));
  ranges(seeds, [&](std::size_t c, std::size_t b, std::size_t e) {
    SurfacePart& part = parts[c];
    for (std::size_t i = b; i < e; ++i) {
      const std::size_t first = part.xyz.size();
      enc.sample_surface(i, part.xyz, &part.lattice);
      enc.judge_patch(i, std::span<const double>(part.xyz).subspan(first));
      part.ends.push_back(part.xyz.size());
    }
  });
  if (enc.any_refused()) {
    const SilencedCompetitors refused = enc.refused_competitors();
    enc.prepare_sampling();
    sample_again(enc, ranges, refused.changed, parts,
                 [&](std::size_t i, const SurfaceSampler::EarlierPoints& earlier, std::vector<double>& xyz) {
                   enc.resample_surface(i, refused, earlier, xyz);
                 });
  }
  // Settled: what follows samples whole seeds again.
  for (SurfacePart& part : parts) part.lattice = {};
  return parts;
}

inline std::vector<std::span<const double>> views(const std::vector<SurfacePart>& parts) {
  std::vector<std::span<const double>> points;
  for (const SurfacePart& part : parts) points.emplace_back(part.xyz);
  return points;
}

// Per seed, one past its last point in the surface numbered part after part.
inline std::vector<std::size_t> seed_ends(const std::vector<SurfacePart>& parts) {
  std::vector<std::size_t> ends;
  std::size_t before = 0;
  for (const SurfacePart& part : parts) {
    for (const std::size_t e : part.ends) ends.push_back(before + e / 3);
    before += part.xyz.size() / 3;
  }
  return ends;
}

// The surface with each patch's density level balanced against the input
// points it stands for (TileEncoder::balance_density), set on the encoder.
template <class Ranges>
void balanced_surface(TileEncoder& enc, const Ranges& ranges, std::vector<SurfacePart>& parts) {
  enc.set_surface(views(parts), ranges.pieces());
  ranges(enc.own_point_count(), [&](std::size_t, std::size_t b, std::size_t e) { enc.find_nearest_surface(b, e); });
  const std::vector<std::uint8_t> changed = enc.balance_density(seed_ends(parts));
  if (std::find(changed.begin(), changed.end(), 1) == changed.end()) return;
  enc.prepare_sampling();
  sample_again(enc, ranges, changed, parts,
               [&](std::size_t i, const SurfaceSampler::EarlierPoints&, std::vector<double>& xyz) {
                 enc.sample_surface(i, xyz);
               });
  enc.set_surface(views(parts), ranges.pieces());
}

}  // namespace stages

// Sparse codes, the surface the decoder will rebuild, the input points it
// misses, then the payload; with keep_surface, the surface too, and the
// direct points where they need no decode.
template <class Ranges>
EncodedTile code_tile(TileEncoder& enc, const BatchOmp& omp, const Ranges& ranges, bool keep_surface = false) {
  const std::size_t seeds = enc.seed_count();
  ranges(seeds, [&](std::size_t, std::size_t b, std::size_t e) { enc.code_patches(omp, b, e); });
  enc.start_reconstruction(omp.dictionary(), ranges.pieces());
  ranges(seeds, [&](std::size_t, std::size_t b, std::size_t e) { enc.rebuild_patches(b, e); });
  enc.prepare_sampling();
  std::size_t surface_points = 0;
  std::vector<double> surface;
  {
    std::vector<stages::SurfacePart> parts = stages::surface(enc, ranges);
    stages::balanced_surface(enc, ranges, parts);
    for (const stages::SurfacePart& part : parts) surface_points += part.xyz.size() / 3;
    if (keep_surface) {
      surface.reserve(3 * surface_points);
      for (const stages::SurfacePart& part : parts) surface.insert(surface.end(), part.xyz.begin(), part.xyz.end());
    }
  }
  ranges(enc.own_point_count(), [&](std::size_t, std::size_t b, std::size_t e) { enc.find_direct_points(b, e); });
  EncodedTile tile = enc.finish(ranges.pieces(), keep_surface);
  tile.surface_points = surface_points;
  tile.surface = std::move(surface);
  return tile;
}

}  // namespace sspc::engine
