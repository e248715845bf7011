#include "streaming/tile_coding.hpp"

#include <tbb/parallel_pipeline.h>

#include "engine/codec/tile_decoder.hpp"
#include "error/error.hpp"
#include "io/byte_order.hpp"
#include "streaming/job_journal.hpp"
#include "streaming/kept_tiles.hpp"
#include "streaming/seed_chunks.hpp"
#include "streaming/tile_attributes.hpp"
#include "streaming/tile_reading.hpp"

namespace sspc::streaming {

namespace {

// serialize_finished_tile's layout: the region (6 f64), the counts (5 u64),
// the stream sizes (u64 each), then the payload and the attribute section,
// each as a u64 size and its bytes.
constexpr std::size_t kFixedBytes = 6 * 8 + 5 * 8 + engine::kTileStreamCount * 8 + 5 * 8;

class Packer {
 public:
  explicit Packer(std::vector<std::uint8_t>& out) : out_(out) {}
  template <class T>
  void put(T value) {
    std::uint8_t bytes[sizeof(T)];
    io::store_le<T>(bytes, value);
    out_.insert(out_.end(), bytes, bytes + sizeof(T));
  }
  void put_bytes(std::span<const std::uint8_t> bytes) {
    put<std::uint64_t>(bytes.size());
    out_.insert(out_.end(), bytes.begin(), bytes.end());
  }

 private:
  std::vector<std::uint8_t>& out_;
};

class Unpacker {
 public:
  Unpacker(std::span<const std::uint8_t> bytes, const std::string& where) : bytes_(bytes), where_(where) {}
  template <class T>
  T get() {
    need(sizeof(T));
    const T value = io::load_le<T>(bytes_.data() + at_);
    at_ += sizeof(T);
    return value;
  }
  std::vector<std::uint8_t> get_bytes() {
    const auto size = get<std::uint64_t>();
    need(size);
    std::vector<std::uint8_t> v(bytes_.begin() + static_cast<std::ptrdiff_t>(at_),
                                bytes_.begin() + static_cast<std::ptrdiff_t>(at_ + size));
    at_ += static_cast<std::size_t>(size);
    return v;
  }
  void finish() const {
    if (at_ != bytes_.size())
      throw Error(ErrorCode::Corrupted, where_ + ": " + std::to_string(bytes_.size() - at_) +
                                            " bytes after the end of the tile record");
  }

 private:
  void need(std::uint64_t n) const {
    if (n > bytes_.size() - at_)
      throw Error(ErrorCode::Truncated, where_ + ": tile record ends at byte " + std::to_string(bytes_.size()) +
                                            ", needs " + std::to_string(n) + " more from byte " + std::to_string(at_));
  }
  std::span<const std::uint8_t> bytes_;
  const std::string& where_;
  std::size_t at_ = 0;
};

FinishedTile finished(KeptTile kept) {
  FinishedTile f;
  f.payload = std::move(kept.payload);
  f.attribute_section = std::move(kept.attribute_section);
  f.region_min = kept.header.region_min;
  f.region_max = kept.header.region_max;
  f.own_points = kept.points;
  f.direct_points = kept.points;
  return f;
}

}  // namespace

std::vector<std::uint8_t> serialize_finished_tile(const FinishedTile& t) {
  std::vector<std::uint8_t> out;
  out.reserve(kFixedBytes + 16 + t.payload.size() + t.attribute_section.size());
  Packer p(out);
  for (double v : t.region_min) p.put(v);
  for (double v : t.region_max) p.put(v);
  for (std::uint64_t v : {t.own_points, t.seeds, t.direct_points, t.swept_points, t.uncovered}) p.put(v);
  for (std::uint64_t v : t.stream_bytes) p.put(v);
  p.put(std::uint64_t{t.achieved.samples});
  p.put(std::uint64_t{t.achieved.far});
  for (double v : {t.achieved.squared_sum, t.achieved.max, t.achieved.far_distance}) p.put(v);
  p.put_bytes(t.payload);
  p.put_bytes(t.attribute_section);
  return out;
}

FinishedTile parse_finished_tile(std::span<const std::uint8_t> bytes, const std::string& where) {
  Unpacker u(bytes, where);
  FinishedTile t;
  for (double& v : t.region_min) v = u.get<double>();
  for (double& v : t.region_max) v = u.get<double>();
  for (std::uint64_t* v : {&t.own_points, &t.seeds, &t.direct_points, &t.swept_points, &t.uncovered})
    *v = u.get<std::uint64_t>();
  for (std::uint64_t& v : t.stream_bytes) v = u.get<std::uint64_t>();
  t.achieved.samples = u.get<std::uint64_t>();
  t.achieved.far = u.get<std::uint64_t>();
  for (double* v : {&t.achieved.squared_sum, &t.achieved.max, &t.achieved.far_distance}) *v = u.get<double>();
  t.payload = u.get_bytes();
  t.attribute_section = u.get_bytes();
  u.finish();
  return t;
}

TileCoder::TileCoder(const TileCodingContext& context, TileLoader load, DictionaryPass* sample, std::string label,
                     std::size_t kept_block_bytes)
    : memory_(kept_block_bytes),
      context_(context), omp_(context.atoms), load_(std::move(load)), sample_(sample), label_(std::move(label)) {}

std::shared_ptr<TileWork> TileCoder::open(std::size_t tile) {
  auto work = std::make_shared<TileWork>();
  work->tile = tile;
  if (sample_) work->ready = sample_->take(tile);
  if (!work->ready) work->points = load_(tile);
  return work;
}

FinishedTile TileCoder::code(TileWork& work) const {
  const engine::CodecParameters& params = context_.params;
  if (params.kept_points) return finished(code_kept_tile(work.points, context_.frame, params, context_.attributes));
  std::unique_ptr<TileEncoding> t = std::move(work.ready);
  if (!t) t = std::make_unique<TileEncoding>(std::move(work.points), context_.frame, &memory_);
  const RadiusRule& rule = context_.rule;
  if (!t->prepared())
    t->prepare(params, rule.per_tile ? t->radius_scale(params, params.radius_growth.factor, rule.grow_where_flat) : 0);
  engine::EncodedTile encoded = t->code(omp_, params, !context_.attributes.empty());
  FinishedTile f;
  f.region_min = t->header().region_min;
  f.region_max = t->header().region_max;
  f.own_points = t->points().own;
  f.seeds = encoded.seeds;
  f.direct_points = encoded.direct_points;
  f.swept_points = encoded.swept_points;
  f.uncovered = t->uncovered();
  for (int s = 0; s < engine::kTileStreamCount; ++s) f.stream_bytes[s] = encoded.stream_bytes[s];
  f.achieved = encoded.achieved;
  if (!context_.attributes.empty())
    f.attribute_section = code_attributes(encoded, t->points().points, t->points().own);
  f.payload = std::move(encoded.payload);
  return f;
}

// The attributes on the points the decoder will make of the payload: the
// encoder's surface (the decoder's own), then the direct points as the
// payload decodes them (made from the coded cells where no sweep needs a
// decode). A tile whose every attribute holds one value needs
// only to know it makes some (LAS formats bring fields a scan leaves
// constant).
std::vector<std::uint8_t> TileCoder::code_attributes(engine::EncodedTile& encoded, const io::PointBlock& input,
                                                     std::size_t own) const {
  if (encoded.surface_points > 0)
    if (std::optional<std::vector<std::uint8_t>> uniform = encode_uniform_tile_attributes(context_.attributes, input, own))
      return std::move(*uniform);
  std::vector<double> decoded = std::move(encoded.surface);
  if (encoded.direct) {
    decoded.insert(decoded.end(), encoded.direct->begin(), encoded.direct->end());
  } else {
    // Sweeps: their points as the decoder makes them.
    const engine::TileDecoder decoder(context_.params, omp_.dictionary(), encoded.payload, label_ + ": own tile");
    if (decoder.direct_point_count() > 0) decoder.direct_points(decoded, parallel_pieces());
  }
  return encode_tile_attributes(context_.attributes, decoded, input, own);
}

namespace {

// The journal's record of `tile`; null when it no longer checks or parses,
// and the tile is then coded again.
std::shared_ptr<FinishedTile> journaled(const JobJournal& journal, std::size_t tile) {
  const std::optional<std::vector<std::uint8_t>> bytes = journal.read(tile);
  if (!bytes) return nullptr;
  try {
    return std::make_shared<FinishedTile>(parse_finished_tile(*bytes, journal.path() + ": tile " + std::to_string(tile)));
  } catch (const Error&) {
    return nullptr;
  }
}

}  // namespace

std::size_t code_tiles(TileCoder& coder, const std::vector<std::size_t>& tiles, std::size_t tokens, JobJournal* journal,
                const std::function<void(std::size_t position, const FinishedTile& tile)>& take) {
  std::size_t next = 0;
  std::size_t taken = 0;
  std::size_t read_back = 0;
  tbb::parallel_pipeline(
      tokens,
      tbb::make_filter<void, std::shared_ptr<TileWork>>(
          tbb::filter_mode::serial_in_order,
          [&](tbb::flow_control& fc) -> std::shared_ptr<TileWork> {
            if (next == tiles.size()) {
              fc.stop();
              return nullptr;
            }
            const std::size_t tile = tiles[next++];
            if (journal && journal->holds(tile))
              if (std::shared_ptr<FinishedTile> f = journaled(*journal, tile)) {
                auto work = std::make_shared<TileWork>();
                work->tile = tile;
                work->finished = std::move(f);
                ++read_back;
                return work;
              }
            return coder.open(tile);
          }) &
          tbb::make_filter<std::shared_ptr<TileWork>, std::shared_ptr<FinishedTile>>(
              tbb::filter_mode::parallel,
              [&](std::shared_ptr<TileWork> work) {
                if (work->finished) return work->finished;
                // The tile's points and patches are gone before the writer waits.
                auto f = std::make_shared<FinishedTile>(coder.code(*work));
                if (journal) journal->record(work->tile, serialize_finished_tile(*f));
                return f;
              }) &
          tbb::make_filter<std::shared_ptr<FinishedTile>, void>(
              tbb::filter_mode::serial_in_order,
              [&](const std::shared_ptr<FinishedTile>& f) { take(taken++, *f); }));
  return read_back;
}

}  // namespace sspc::streaming
