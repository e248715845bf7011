#include "engine/codec/tile_streams.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>

#include "engine/codec/kept_points.hpp"
#include "engine/codec/normal_predictor.hpp"
#include "engine/codec/seed_separation.hpp"
#include "engine/codec/tile_header.hpp"
#include "engine/coding/byte_stream.hpp"
#include "engine/coding/gap_model.hpp"
#include "engine/coding/integer_models.hpp"
#include "engine/coding/lattice_point_coder.hpp"
#include "engine/coding/range_coder.hpp"
#include "engine/geometry/morton.hpp"
#include "error/error.hpp"

namespace sspc::engine {

namespace {

constexpr std::int64_t kMaxLevelMagnitude = std::int64_t{1} << 24;

SeedCell cell_of(std::uint64_t morton) {
  return {static_cast<std::int32_t>(morton_compact(morton)),
          static_cast<std::int32_t>(morton_compact(morton >> 1)),
          static_cast<std::int32_t>(morton_compact(morton >> 2))};
}

// Each stream's models live in one struct; code() runs for both directions,
// so encoder and decoder cannot drift apart.
struct Coder {
  RangeEncoder* enc = nullptr;
  RangeDecoder* dec = nullptr;
  bool bit(bool b, BitModel& m) { return enc ? (enc->encode(b, m), b) : dec->decode(m); }
  std::int64_t sint(std::int64_t v, SignedIntModel& m) {
    return enc ? (m.encode(*enc, v), v) : m.decode(*dec);
  }
  std::uint32_t symbol(std::uint32_t v, SymbolModel& m) {
    return enc ? (m.encode(*enc, v), v) : m.decode(*dec);
  }
  // On the encoding side a value out of range is a bug of the caller, not
  // corrupt input.
  [[noreturn]] void fail(const std::string& what) {
    if (dec) dec->fail(what);
    throw Error(ErrorCode::Internal, "tile encoder: " + what);
  }
};

struct FrameModels {
  SignedIntModel du, dv;
  SymbolModel angle;
  int cells;
  explicit FrameModels(const CodecParameters& p)
      : angle(1u << p.angle_bits), cells(1 << p.normal_bits) {}
  FrameCode prev;
  // predicted: the normal cell the neighbouring seeds suggest, if any;
  // otherwise the previous seed's normal is the reference.
  void code(Coder& c, FrameCode& f, const std::optional<NormalCell>& predicted) {
    const std::int64_t ru = predicted ? (*predicted)[0] : prev.normal_u;
    const std::int64_t rv = predicted ? (*predicted)[1] : prev.normal_v;
    const std::int64_t u = ru + c.sint(std::int64_t{f.normal_u} - ru, du);
    const std::int64_t v = rv + c.sint(std::int64_t{f.normal_v} - rv, dv);
    if (u < 0 || u >= cells || v < 0 || v >= cells) c.fail("normal code out of range");
    f.normal_u = static_cast<std::uint16_t>(u);
    f.normal_v = static_cast<std::uint16_t>(v);
    f.angle = static_cast<std::uint16_t>(c.symbol(f.angle, angle));
    prev = f;
  }
};

struct SupportModels {
  std::array<BitModel, 2> full;
  std::vector<SymbolModel> extent;
  bool prev_full = true;
  SupportModels() : extent(PatchSupport::kLevels + 1, SymbolModel(PatchSupport::kLevels + 1)) {}
  void code(Coder& c, PatchSupport& s) {
    const bool is_full = c.bit(s.full(), full[prev_full]);
    prev_full = is_full;
    if (is_full) {
      s.extent.fill(PatchSupport::kLevels);
      return;
    }
    int prev = PatchSupport::kLevels;
    for (auto& e : s.extent) {
      e = static_cast<std::uint8_t>(c.symbol(e, extent[prev]));
      prev = e;
    }
  }
};

struct CoefficientModels {
  std::vector<std::array<BitModel, 2>> used;
  std::vector<SignedIntModel> level;
  std::vector<std::uint8_t> prev_used;
  explicit CoefficientModels(int atoms) : used(atoms), level(atoms), prev_used(atoms, 0) {}
  void code(Coder& c, QuantizedCode& q) {
    const int atoms = static_cast<int>(used.size());
    std::size_t next = 0;
    QuantizedCode out;
    for (int a = 0; a < atoms; ++a) {
      const bool is_used = next < q.atoms.size() && q.atoms[next] == a;
      if (!c.bit(is_used, used[a][prev_used[a]])) {
        prev_used[a] = 0;
        continue;
      }
      prev_used[a] = 1;
      const std::int64_t v = c.sint(is_used ? q.levels[next] : 0, level[a]);
      if (v == 0 || v > kMaxLevelMagnitude || v < -kMaxLevelMagnitude)
        c.fail("coefficient level out of range");
      out.atoms.push_back(static_cast<std::uint16_t>(a));
      out.levels.push_back(static_cast<std::int32_t>(v));
      if (is_used) ++next;
    }
    q = std::move(out);
  }
};

struct DensityModels {
  std::array<BitModel, 2> empty;
  SignedIntModel delta;
  std::int32_t prev = -3 * kDensitySteps;
  bool prev_empty = false;
  void code(Coder& c, SeedRecord& r) {
    r.empty = c.bit(r.empty, empty[prev_empty]);
    prev_empty = r.empty;
    if (r.empty) return;
    const std::int64_t level = prev + c.sint(std::int64_t{r.density_level} - prev, delta);
    if (level < kMinDensityLevel || level > kMaxDensityLevel) c.fail("density level out of range");
    r.density_level = static_cast<std::int32_t>(level);
    prev = r.density_level;
  }
};

// Runs one stream over all records in either direction.
template <class Step>
void run_stream(Coder& c, std::span<SeedRecord> records, Step&& step) {
  for (std::size_t i = 0; i < records.size(); ++i) {
    step(c, records[i]);
    if (c.dec && (i & 1023) == 0 && c.dec->overrun()) c.fail("stream ends early");
  }
  if (c.dec && c.dec->overrun()) c.fail("stream ends early");
}

template <class Step>
void code_stream(std::span<SeedRecord> records, Step&& step, RangeEncoder* enc,
                 RangeDecoder* dec) {
  Coder c{enc, dec};
  run_stream(c, records, step);
}

// The seed cells as Morton gaps, each from the one before (parameters
// before "SPP7").
void code_seed_gaps(std::span<SeedRecord> records, RangeEncoder* enc, RangeDecoder* dec) {
  GapModel gaps;
  std::uint64_t prev = 0;
  bool first = true;
  code_stream(records, [&](Coder& c, SeedRecord& r) {
    if (c.enc) {
      const std::uint64_t m = morton_code(r.cell);
      gaps.encode(*c.enc, first ? m : m - prev - 1);
      prev = m;
    } else {
      const std::uint64_t gap = gaps.decode(*c.dec, "seed");
      const std::uint64_t m = first ? gap : prev + 1 + gap;
      if ((!first && m <= prev) || (m >> 63) != 0) c.fail("seed order overflows");
      r.cell = cell_of(m);
      prev = m;
    }
    first = false;
  }, enc, dec);
}

// The seed cells as one set of the 2^21 cube ("SPP7"): the lattice point
// coder's mode bit, then its occupancy tree or Morton gaps. It gives the
// cells in ascending Morton order, which is the records' order, so the
// other streams keep theirs.
void code_seed_lattice(std::span<SeedRecord> records, RangeEncoder* enc, RangeDecoder* dec) {
  if (records.empty()) return;
  if (enc) {
    // A negative axis wraps past 2^21, which the coder refuses as outside its cube.
    std::vector<LatticeCell> cells(records.size());
    for (std::size_t i = 0; i < records.size(); ++i)
      for (int a = 0; a < 3; ++a) cells[i][a] = static_cast<std::uint32_t>(records[i].cell[a]);
    encode_lattice_points(*enc, cells, kMaxLatticeDepth);
    return;
  }
  const std::vector<LatticeCell> cells = decode_lattice_points(*dec, records.size(), kMaxLatticeDepth);
  if (dec->overrun()) dec->fail("stream ends early");
  for (std::size_t i = 0; i < records.size(); ++i)
    for (int a = 0; a < 3; ++a) records[i].cell[a] = static_cast<std::int32_t>(cells[i][a]);
}

// Decoding runs the streams in order: frames are predicted from the decoded
// seeds. Encoding only reads the records, so `run` may run its streams at
// once, each on its own coder.
void code_all(std::span<SeedRecord> records, const CodecParameters& params,
              std::array<RangeEncoder*, kTileStreamCount> enc,
              std::array<RangeDecoder*, kTileStreamCount> dec, const PieceRunner& run = {}) {
  auto e = [&](TileStream s) { return enc[static_cast<int>(s)]; };
  auto d = [&](TileStream s) { return dec[static_cast<int>(s)]; };
  const std::array<std::function<void()>, 5> streams = {
      [&] {
        if (params.seed_cells_by_lattice)
          code_seed_lattice(records, e(TileStream::Seeds), d(TileStream::Seeds));
        else
          code_seed_gaps(records, e(TileStream::Seeds), d(TileStream::Seeds));
        // Checked on both sides: an encoder must never write a tile its decoder refuses.
        if (find_crowded_seed(records, min_seed_separation_cells(params.radius, params.seed_step)))
          Coder{e(TileStream::Seeds), d(TileStream::Seeds)}.fail("two seeds are closer than the radius allows");
      },
      [&] {
        FrameModels frames(params);
        const int reach = static_cast<int>(std::lround(2 * params.radius / params.seed_step));
        const auto predicted = predict_normal_cells(records, reach, params.normal_bits);
        code_stream(records,
                    [&](Coder& c, SeedRecord& r) { frames.code(c, r.frame, predicted[&r - records.data()]); },
                    e(TileStream::Frames), d(TileStream::Frames));
      },
      [&] {
        SupportModels supports;
        code_stream(records, [&](Coder& c, SeedRecord& r) { supports.code(c, r.support); },
                    e(TileStream::Supports), d(TileStream::Supports));
      },
      [&] {
        CoefficientModels coefficients(params.atoms);
        code_stream(records, [&](Coder& c, SeedRecord& r) { coefficients.code(c, r.code); },
                    e(TileStream::Coefficients), d(TileStream::Coefficients));
      },
      [&] {
        DensityModels densities;
        code_stream(records, [&](Coder& c, SeedRecord& r) { densities.code(c, r); },
                    e(TileStream::Densities), d(TileStream::Densities));
      },
  };
  run_pieces(run, streams.size(), [&](std::size_t p) { streams[p](); });
}

}  // namespace

std::size_t coefficient_stream_bytes(std::span<const QuantizedCode> codes, int atoms) {
  RangeEncoder encoder;
  Coder c{&encoder, nullptr};
  CoefficientModels models(atoms);
  for (const QuantizedCode& code : codes) {
    QuantizedCode q = code;
    models.code(c, q);
  }
  return encoder.finish().size();
}

int tile_stream_count(const CodecParameters& params) {
  return params.direct_step > 0 ? kTileStreamCount : kTileStreamCount - 1;
}

const char* tile_stream_name(TileStream s) {
  switch (s) {
    case TileStream::Seeds: return "seeds";
    case TileStream::Frames: return "frames";
    case TileStream::Supports: return "supports";
    case TileStream::Coefficients: return "coefficients";
    case TileStream::Densities: return "densities";
    case TileStream::Direct: return "direct";
  }
  return "unknown";
}

EncodedTile encode_tile_streams(const TileContent& content, const CodecParameters& params,
                                const PieceRunner& run) {
  const int streams = tile_stream_count(params);
  if (!content.direct.empty() && streams < kTileStreamCount)
    throw Error(ErrorCode::Internal, "tile encoder: direct points without a direct layer");
  std::array<RangeEncoder, kTileStreamCount> encoders;
  std::array<RangeEncoder*, kTileStreamCount> enc{};
  for (int s = 0; s < kTileStreamCount; ++s) enc[s] = &encoders[s];
  // The record coders take mutable records (decoding fills them); encoding
  // only reads, so a private copy keeps the caller's content const.
  std::vector<SeedRecord> records = content.records;
  DirectHead direct;
  run_pieces(run, 2, [&](std::size_t p) {
    if (p == 0) code_all(records, params, enc, {}, run);
    else
      direct = encode_direct_stream(
          encoders[static_cast<int>(TileStream::Direct)],
          {content.direct, content.direct_in_input_order, content.direct_xyz, content.direct_point_cells,
           content.direct_input_points, content.sensors},
          params, run);
  });
  ByteWriter w;
  w.write_varint(content.records.size());
  if (streams == kTileStreamCount) write_direct_head(w, direct, params);
  EncodedTile tile;
  tile.seeds = content.records.size();
  tile.direct_points = direct.count;
  tile.swept_points = direct.swept();
  tile.direct_cells_only = direct.swept() == 0 && direct.cells == content.direct.size();
  tile.direct_in_input_order = direct.form == DirectForm::Sequence;
  tile.direct_filled = direct.filled;
  std::array<std::vector<std::uint8_t>, kTileStreamCount> bytes;
  for (int s = 0; s < streams; ++s) {
    bytes[s] = encoders[s].finish();
    w.write_varint(bytes[s].size());
    tile.stream_bytes[s] = bytes[s].size();
  }
  for (const auto& b : bytes) w.write_bytes(b);
  tile.payload = w.take();
  return tile;
}

namespace {

struct PayloadLayout {
  TileStreamHead head;
  std::array<std::span<const std::uint8_t>, kTileStreamCount> streams;
};

TileStreamHead read_head(ByteReader& r, const CodecParameters& params, std::uint64_t max_stream) {
  TileStreamHead head;
  const int streams = tile_stream_count(params);
  head.seeds = r.read_count(kMaxSeedsPerTile, "seed count");
  if (streams == kTileStreamCount) head.direct = read_direct_head(r, params);
  for (int s = 0; s < streams; ++s) head.sizes[s] = r.read_count(max_stream, "stream size");
  return head;
}

PayloadLayout parse_layout(std::span<const std::uint8_t> payload, const CodecParameters& params,
                           const std::string& context) {
  ByteReader r(payload, context);
  PayloadLayout layout;
  layout.head = read_head(r, params, payload.size());
  for (int s = 0; s < kTileStreamCount; ++s) layout.streams[s] = r.read_bytes(layout.head.sizes[s]);
  r.expect_end();
  return layout;
}

}  // namespace

TileStreamHead tile_stream_head(std::span<const std::uint8_t> payload, const CodecParameters& params,
                                const std::string& context) {
  if (params.kept_points) {
    // Kept points: the cells and their repeats count as the direct stream.
    const KeptHead kept = kept_points_head(payload, context);
    TileStreamHead head;
    head.direct.count = head.direct.cells = kept.points;
    head.in_input_order = kept.order == KeptOrder::Sequence;
    head.sizes[static_cast<int>(TileStream::Direct)] = kept.cell_bytes + kept.repeat_bytes;
    return head;
  }
  ByteReader r(payload, context);
  return read_head(r, params, std::uint64_t{1} << 40);
}

std::uint64_t tile_payload_size(std::span<const std::uint8_t> head, const CodecParameters& params,
                                const std::string& context) {
  const TileHeaderLayout layout = tile_header_layout(params);
  const std::span<const std::uint8_t> streams = tile_streams_part(head, layout, context);
  const std::uint64_t header = tile_header_size(layout);
  if (params.kept_points) {
    const KeptHead kept = kept_points_head(streams, context);
    return header + kept.head_bytes + kept.cell_bytes + kept.repeat_bytes;
  }
  ByteReader r(streams, context);
  const TileStreamHead declared = read_head(r, params, std::uint64_t{1} << 40);
  std::uint64_t size = header + r.offset();
  for (std::size_t s : declared.sizes) size += s;
  return size;
}

TileContent decode_tile_streams(std::span<const std::uint8_t> payload, const CodecParameters& params,
                                const std::string& context) {
  if (params.kept_points) {
    DecodedKeptPoints decoded = decode_kept_points(payload, context);
    TileContent kept;
    kept.direct = std::move(decoded.cells);
    kept.in_input_order = decoded.order == KeptOrder::Sequence;
    return kept;
  }
  const PayloadLayout layout = parse_layout(payload, params, context);
  std::vector<RangeDecoder> decoders;
  decoders.reserve(kTileStreamCount);
  for (int s = 0; s < kTileStreamCount; ++s)
    decoders.emplace_back(layout.streams[s],
                          context + ": " + tile_stream_name(static_cast<TileStream>(s)) + " stream");
  std::array<RangeDecoder*, kTileStreamCount> dec{};
  for (int s = 0; s < kTileStreamCount; ++s) dec[s] = &decoders[s];
  TileContent content;
  content.records.resize(layout.head.seeds);
  code_all(content.records, params, {}, dec);
  DecodedDirect direct = decode_direct_stream(decoders[static_cast<int>(TileStream::Direct)], layout.head.direct, params);
  content.direct = std::move(direct.cells);
  content.direct_xyz = std::move(direct.swept);
  content.direct_filled = layout.head.direct.filled;
  // A cut stream can still decode to plausible symbols from the zeros fed
  // past its end; consuming it exactly is what proves it whole.
  for (const RangeDecoder& d : decoders)
    if (!d.at_exact_end()) d.fail("stream length does not match its content");
  return content;
}

}  // namespace sspc::engine
