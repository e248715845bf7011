#include "streaming/mpi_compression.hpp"

#include <unistd.h>

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "error/error.hpp"
#include "io/attribute_blob.hpp"
#include "io/container_writer.hpp"
#include "streaming/bucket_file.hpp"
#include "streaming/compression_job.hpp"
#include "streaming/job_journal.hpp"
#include "streaming/mpi_bucketing_group.hpp"
#include "streaming/mpi_container_file.hpp"
#include "streaming/rank_progress.hpp"
#include "streaming/seed_chunks.hpp"
#include "streaming/tile_coding.hpp"

namespace sspc::streaming {

namespace {

// MPI counts are ints: larger buffers go in pieces of this many bytes.
constexpr std::uint64_t kMaxPiece = std::uint64_t{1} << 30;
// How often a waiting rank looks whether the others are done.
constexpr std::chrono::milliseconds kIdlePoll{2};

// A message between ranks of one sspc binary: values in its own layout.
class Message {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const std::uint8_t*>(&value);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  void put_bytes(std::span<const std::uint8_t> b) {
    put<std::uint64_t>(b.size());
    bytes.insert(bytes.end(), b.begin(), b.end());
  }
  void put_string(const std::string& s) {
    put_bytes(std::span(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
  }
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    std::memcpy(&value, take(sizeof(T)), sizeof(T));
    return value;
  }
  std::vector<std::uint8_t> get_bytes() {
    const auto n = get<std::uint64_t>();
    const std::uint8_t* p = take(n);
    return {p, p + n};
  }
  std::string get_string() {
    const std::vector<std::uint8_t> b = get_bytes();
    return {b.begin(), b.end()};
  }

  std::vector<std::uint8_t> bytes;

 private:
  const std::uint8_t* take(std::uint64_t n) {
    if (n > bytes.size() - at_) throw Error(ErrorCode::Internal, "a message between ranks ended early");
    const std::uint8_t* p = bytes.data() + at_;
    at_ += static_cast<std::size_t>(n);
    return p;
  }
  std::size_t at_ = 0;
};

void broadcast(std::vector<std::uint8_t>& bytes, int root) {
  std::uint64_t size = bytes.size();
  MPI_Bcast(&size, 1, MPI_UINT64_T, root, MPI_COMM_WORLD);
  bytes.resize(static_cast<std::size_t>(size));
  for (std::uint64_t at = 0; at < size; at += kMaxPiece)
    MPI_Bcast(bytes.data() + at, static_cast<int>(std::min(kMaxPiece, size - at)), MPI_BYTE, root, MPI_COMM_WORLD);
}

// Waits for `request` asleep between tests: a blocking MPI wait spins on
// its core, which a rank waiting for rank 0's pass 1 (or for a slower
// rank) would take from the ranks that share the node with it.
void wait_idle(MPI_Request& request) {
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(kIdlePoll);
  }
}

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "?";
  return name;
}

// A tile of the job as every rank knows it.
struct JobTile {
  std::size_t tile = 0;  // in the layout
  TileBox box;
  TileCounts counts;
};

// What rank 0 tells every rank once the job is prepared.
struct SharedJob {
  std::uint64_t journal_key = 0;
  TileCodingContext context;
  std::string bucket_directory;
  std::string bucket_host;
  BucketLayout layout;
  int parts = 0;  // TileBuckets::parts
  bool in_memory = false;  // one tile, held by rank 0
  std::vector<JobTile> tiles;  // container order
  std::uint64_t head_size = 0;
  bool with_attributes = false;
};

Message describe(const PreparedCompression& job, std::uint64_t head_size) {
  static_assert(std::is_trivially_copyable_v<engine::CodecParameters>);
  static_assert(std::is_trivially_copyable_v<CloudFrame>);
  Message m;
  m.put(job.journal_key);
  m.put(job.context.frame);
  m.put(job.context.params);
  const Eigen::MatrixXd& atoms = job.context.atoms;
  m.put<std::int64_t>(atoms.rows());
  m.put<std::int64_t>(atoms.cols());
  m.put_bytes(std::span(reinterpret_cast<const std::uint8_t*>(atoms.data()),
                        static_cast<std::size_t>(atoms.size()) * sizeof(double)));
  m.put(job.context.rule.per_tile);
  m.put(job.context.rule.grow_where_flat);
  m.put_bytes(job.attribute_blob);
  m.put_string(job.buckets.directory());
  m.put_string(host_name());
  m.put(job.buckets.has_normals());
  m.put(job.context.params.kept_points);  // bucket files of kept points hold exact coordinates
  m.put<std::uint64_t>(job.buckets.attribute_fields().size());
  for (const io::AttributeField& f : job.buckets.attribute_fields()) {
    m.put_string(f.name);
    m.put(f.type);
    m.put(f.kind);
  }
  m.put<int>(job.buckets.parts());
  m.put<bool>(job.buckets.tile_count() == 1);
  m.put<std::uint64_t>(job.tiles.size());
  for (std::size_t t : job.tiles) m.put(JobTile{t, job.buckets.tile_box(t), job.buckets.counts(t)});
  m.put(head_size);
  return m;
}

SharedJob understand(Message& m) {
  SharedJob s;
  s.journal_key = m.get<std::uint64_t>();
  s.context.frame = m.get<CloudFrame>();
  s.context.params = m.get<engine::CodecParameters>();
  const auto rows = m.get<std::int64_t>();
  const auto cols = m.get<std::int64_t>();
  const std::vector<std::uint8_t> atoms = m.get_bytes();
  s.context.atoms.resize(rows, cols);
  std::memcpy(s.context.atoms.data(), atoms.data(), atoms.size());
  s.context.rule.per_tile = m.get<bool>();
  s.context.rule.grow_where_flat = m.get<bool>();
  const std::vector<std::uint8_t> blob = m.get_bytes();
  s.with_attributes = !blob.empty();
  if (s.with_attributes) s.context.attributes = io::parse_attribute_blob(blob, "the attributes from rank 0");
  s.bucket_directory = m.get_string();
  s.bucket_host = m.get_string();
  s.layout.normals = m.get<bool>();
  s.layout.exact_coordinates = m.get<bool>();
  const auto fields = m.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < fields; ++i) {
    io::AttributeField f;
    f.name = m.get_string();
    f.type = m.get<io::ScalarType>();
    f.kind = m.get<io::AttributeKind>();
    s.layout.attributes.push_back(f);
  }
  s.parts = m.get<int>();
  s.in_memory = m.get<bool>();
  s.tiles.resize(static_cast<std::size_t>(m.get<std::uint64_t>()));
  for (JobTile& t : s.tiles) t = m.get<JobTile>();
  s.head_size = m.get<std::uint64_t>();
  return s;
}

// The container positions [first, last) rank `rank` codes. One tile held
// in memory by rank 0 stays there.
std::pair<std::size_t, std::size_t> share_of(const SharedJob& job, int rank, int ranks) {
  if (job.in_memory) return rank == 0 ? std::pair<std::size_t, std::size_t>{0, job.tiles.size()}
                                      : std::pair<std::size_t, std::size_t>{job.tiles.size(), job.tiles.size()};
  std::vector<std::uint64_t> points;
  for (const JobTile& t : job.tiles) points.push_back(t.counts.own + t.counts.halo);
  return contiguous_share(points, rank, ranks);
}

// Every rank's value, on rank 0 (empty elsewhere).
template <class T>
std::vector<T> gather_on_rank_0(T mine, MPI_Datatype type, int rank, int ranks) {
  std::vector<T> all(rank == 0 ? static_cast<std::size_t>(ranks) : 0);
  MPI_Gather(&mine, 1, type, all.data(), 1, type, 0, MPI_COMM_WORLD);
  return all;
}

// CPU seconds of this process so far, all its threads.
double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// Reads a tile from the shared bucket directory, as TileBuckets::load does.
TilePoints read_tile(const SharedJob& job, const JobTile& t) {
  TilePoints p;
  p.tile = t.tile;
  p.box = t.box;
  p.own = static_cast<std::size_t>(t.counts.own);
  p.points = read_tile_buckets(job.bucket_directory, t.tile, job.parts, t.box.min, job.layout, t.counts.own,
                               t.counts.halo);
  return p;
}

// The report's counts, summed over ranks.
std::vector<std::uint64_t> counts_of(const CompressionReport& r) {
  std::vector<std::uint64_t> c{r.seeds, r.direct_points, r.swept_points, r.uncovered, r.attribute_bytes,
                               r.resumed_tiles, r.achieved.samples, r.achieved.far};
  c.insert(c.end(), r.stream_bytes.begin(), r.stream_bytes.end());
  return c;
}

void set_counts(CompressionReport& r, const std::vector<std::uint64_t>& c) {
  r.seeds = c[0];
  r.direct_points = c[1];
  r.swept_points = c[2];
  r.uncovered = c[3];
  r.attribute_bytes = c[4];
  r.resumed_tiles = c[5];
  r.achieved.samples = c[6];
  r.achieved.far = c[7];
  for (int s = 0; s < engine::kTileStreamCount; ++s) r.stream_bytes[s] = c[8 + static_cast<std::size_t>(s)];
}

}  // namespace

std::pair<std::size_t, std::size_t> contiguous_share(const std::vector<std::uint64_t>& weights, int rank, int ranks) {
  // One more per tile, so that empty tiles are spread too.
  std::uint64_t total = 0;
  for (std::uint64_t w : weights) total += w + 1;
  const std::size_t n = weights.size();
  std::size_t first = n, last = n;
  std::uint64_t before = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t w = weights[i] + 1;
    const auto owner = static_cast<int>((2 * before + w) * static_cast<std::uint64_t>(ranks) / (2 * total));
    if (owner == rank && first == n) first = i;
    if (owner > rank) {
      last = i;
      break;
    }
    before += w;
  }
  return first == n ? std::pair<std::size_t, std::size_t>{n, n} : std::pair<std::size_t, std::size_t>{first, last};
}

std::uint64_t sum_over_ranks(std::uint64_t value) {
  std::uint64_t sum = 0;
  MPI_Allreduce(&value, &sum, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  return sum;
}

std::string text_from_rank(const std::string& text, int root) {
  std::vector<std::uint8_t> bytes(text.begin(), text.end());
  broadcast(bytes, root);
  return std::string(bytes.begin(), bytes.end());
}

bool started_by_mpi_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(name)) return true;
  return false;
}

MpiSession::MpiSession() {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

void MpiSession::wait_for_all() const {
  MPI_Request request;
  MPI_Ibarrier(MPI_COMM_WORLD, &request);
  wait_idle(request);
}

void MpiSession::agree(const std::function<void()>& step) const {
  ErrorCode code = ErrorCode::Internal;
  std::string message;
  bool failed = true;
  try {
    step();
    failed = false;
  } catch (const Error& e) {
    code = e.code();
    message = e.what();
  } catch (const std::exception& e) {
    message = e.what();
  }
  int first = failed ? rank_ : size_;
  int lowest = size_;
  MPI_Request request;
  MPI_Iallreduce(&first, &lowest, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD, &request);
  wait_idle(request);
  first = lowest;
  if (first == size_) return;
  Message m;
  if (rank_ == first) {
    m.put(code);
    m.put_string(message);
  }
  broadcast(m.bytes, first);
  code = m.get<ErrorCode>();
  message = m.get_string();
  throw Error(code, size_ > 1 ? "rank " + std::to_string(first) + " of " + std::to_string(size_) + ": " + message
                              : message);
}

CompressionReport compress_file_mpi(const CompressOptions& options, const MpiSession& session) {
  const auto start = std::chrono::steady_clock::now();
  const int rank = session.rank();
  const ResourcePlan plan = plan_resources(options.memory_budget, options.threads, options.keep_freed_blocks);
  tbb::task_arena arena = worker_arena(plan.threads);
  std::unique_ptr<PreparedCompression> job;
  std::vector<std::uint8_t> head;
  Message description;
  // Pass 1 over all ranks, each its share of the input; then the sample on
  // rank 0 from the buckets.
  const MpiBucketingGroup group(session);
  std::optional<TileBuckets> buckets;
  const double cpu_before = cpu_seconds();
  buckets.emplace(bucket_input(options, plan, arena, &group));
  const double pass1_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto points_read = gather_on_rank_0<std::uint64_t>(buckets->points_read(), MPI_UINT64_T, rank, session.size());
  const auto pass1_cpu = gather_on_rank_0<double>(cpu_seconds() - cpu_before, MPI_DOUBLE, rank, session.size());
  session.agree([&] {
    if (rank != 0) return;
    job = prepare_compression(options, arena, std::move(*buckets));
    head = io::encode_container_head(options.output, job->header, job->parameters, job->dictionary, job->metadata,
                                     job->attribute_blob);
    description = describe(*job, head.size());
  });
  broadcast(description.bytes, 0);
  SharedJob shared = understand(description);
  // Rank 0 codes from its own context, which the others' copies equal.
  const TileCodingContext& context = rank == 0 ? job->context : shared.context;
  const auto [first, last] = share_of(shared, rank, session.size());
  std::vector<std::size_t> mine;
  std::uint64_t share_points = 0, all_points = 0;  // own points, for the progress
  for (std::size_t i = 0; i < shared.tiles.size(); ++i) {
    all_points += shared.tiles[i].counts.own;
    if (i < first || i >= last) continue;
    mine.push_back(shared.tiles[i].tile);
    share_points += shared.tiles[i].counts.own;
  }

  buckets.reset();  // rank 0's are the job's now; the others' own nothing
  CompressionReport report = rank == 0 ? job->report : CompressionReport{};
  report.pass1.points_read = points_read;
  report.pass1.cpu_seconds = pass1_cpu;
  report.pass1.wall_seconds = pass1_wall;
  RankFrames frames;
  std::optional<JobJournal> journal;
  std::optional<RankProgressBoard> board;
  RankCoding coded;
  session.agree([&] {
    if (options.resume) {
      journal.emplace(options.output, shared.journal_key, rank);
      if (rank == 0) report.notes.insert(report.notes.end(), journal->notes().begin(), journal->notes().end());
    }
    if (mine.empty()) return;
    if (rank != 0 && !std::filesystem::is_directory(shared.bucket_directory))
      throw Error(ErrorCode::Io, shared.bucket_directory + ": the bucket directory rank 0 made on " +
                                     shared.bucket_host + " is not visible on " + host_name() +
                                     ": --tmp must be a directory every rank shares");
    TileLoader load = rank == 0 ? bucket_loader(*job) : TileLoader([&](std::size_t tile) {
      const auto it = std::find_if(shared.tiles.begin() + static_cast<std::ptrdiff_t>(first),
                                   shared.tiles.begin() + static_cast<std::ptrdiff_t>(last),
                                   [&](const JobTile& t) { return t.tile == tile; });
      return read_tile(shared, *it);
    });
    DictionaryPass* sample = rank == 0 && job->sample ? &*job->sample : nullptr;
    TileCoder coder(context, std::move(load), sample, shared.bucket_directory, plan.kept_block_bytes);
    board.emplace(shared.bucket_directory, rank, session.size());
    coded = {0, mine.size(), 0, share_points, 0};
    const auto coding_start = std::chrono::steady_clock::now();
    const auto tell = [&] {
      coded.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - coding_start).count();
      // Rank 0 reports from its own state: only the others' need a file.
      if (rank != 0) board->post(coded);
      if (!options.progress) return;
      ProgressEvent e = board->coding_event(coded);
      e.tiles_total = shared.tiles.size();  // ranks yet to post count too
      e.points_total = all_points;
      options.progress(e);
    };
    tell();
    arena.execute([&] {
      report.resumed_tiles = code_tiles(coder, mine, plan.tokens, journal ? &*journal : nullptr,
                                        [&](std::size_t position, const FinishedTile& f) {
        const io::TileFrameInput input{static_cast<std::uint32_t>(first + position),
                                       f.payload, f.region_min, f.region_max, f.own_points,
                                       static_cast<std::uint32_t>(f.seeds),
                                       static_cast<std::uint32_t>(f.direct_points), f.attribute_section};
        frames.entries.push_back(io::encode_tile_frame(options.output, input, shared.with_attributes,
                                                       frames.bytes.size(), frames.bytes));
        count_tile(report, f);
        coded.tiles_done = position + 1;
        coded.points_done += f.own_points;
        tell();
      });
    });
  });

  report.coding.tiles = gather_on_rank_0<std::uint64_t>(coded.tiles_done, MPI_UINT64_T, rank, session.size());
  report.coding.points = gather_on_rank_0<std::uint64_t>(coded.points_done, MPI_UINT64_T, rank, session.size());
  report.coding.seconds = gather_on_rank_0<double>(coded.seconds, MPI_DOUBLE, rank, session.size());

  // A job of one tile leaves out the dictionary when that tile codes no
  // patch, as in one process (streaming/compressor.cpp): the same bytes.
  if (dictionary_waits_for_tiles(shared.tiles.size(), shared.context.params)) {
    std::uint64_t seeds = report.seeds, all_seeds = 0;
    MPI_Allreduce(&seeds, &all_seeds, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    if (all_seeds == 0) {
      std::uint64_t head_size = 0;
      session.agree([&] {
        if (rank != 0) return;
        leave_out_dictionary(*job, report);
        head = io::encode_container_head(options.output, job->header, job->parameters, job->dictionary,
                                         job->metadata, job->attribute_blob);
        head_size = head.size();
      });
      MPI_Bcast(&head_size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
      shared.head_size = head_size;
    }
  }

  // Offsets: the ranks' frames follow each other in rank order.
  std::uint64_t my_bytes = frames.bytes.size(), before = 0, total = 0;
  MPI_Exscan(&my_bytes, &before, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  if (rank == 0) before = 0;  // MPI_Exscan leaves rank 0's undefined
  MPI_Allreduce(&my_bytes, &total, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  const std::uint64_t offset = shared.head_size + before;
  for (io::TileIndexEntry& e : frames.entries) e.offset += offset;
  const std::uint64_t index_offset = shared.head_size + total;

  // The index, gathered on rank 0 in rank order: container order.
  static_assert(std::is_trivially_copyable_v<io::TileIndexEntry>);
  const int entry_bytes = static_cast<int>(frames.entries.size() * sizeof(io::TileIndexEntry));
  std::vector<int> sizes(static_cast<std::size_t>(session.size())), starts(sizes.size());
  MPI_Gather(&entry_bytes, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<io::TileIndexEntry> index(rank == 0 ? shared.tiles.size() : 0);
  for (std::size_t r = 1; r < sizes.size(); ++r) starts[r] = starts[r - 1] + sizes[r - 1];
  MPI_Gatherv(frames.entries.data(), entry_bytes, MPI_BYTE, index.data(), sizes.data(), starts.data(), MPI_BYTE, 0,
              MPI_COMM_WORLD);
  std::vector<std::uint64_t> counts = counts_of(report);
  MPI_Reduce(rank == 0 ? MPI_IN_PLACE : counts.data(), counts.data(), static_cast<int>(counts.size()), MPI_UINT64_T,
             MPI_SUM, 0, MPI_COMM_WORLD);
  if (rank == 0) set_counts(report, counts);
  // The sample's sums and largest values, gathered as the counts are.
  double squares = report.achieved.squared_sum;
  double largest[2] = {report.achieved.max, report.achieved.far_distance};
  MPI_Reduce(rank == 0 ? MPI_IN_PLACE : &squares, &squares, 1, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
  MPI_Reduce(rank == 0 ? MPI_IN_PLACE : largest, largest, 2, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
  if (rank == 0) {
    report.achieved.squared_sum = squares;
    report.achieved.max = largest[0];
    report.achieved.far_distance = largest[1];
  }

  std::optional<PartialOutput> partial;
  Message name;
  session.agree([&] {
    if (rank != 0) return;
    partial.emplace(options.output);
    name.put_string(partial->path());
  });
  broadcast(name.bytes, 0);
  const std::string path = name.get_string();
  if (options.progress) options.progress(progress_of("writing", 0, 0, 0, 0));
  const std::vector<std::uint8_t> tail = rank == 0 ? io::encode_container_tail(index, index_offset)
                                                   : std::vector<std::uint8_t>{};
  const std::optional<std::string> failure =
      write_collectively(path, frames, offset, rank == 0 ? head : std::vector<std::uint8_t>{}, tail, index_offset);
  session.agree([&] {
    if (failure) throw Error(ErrorCode::Io, *failure);
  });
  journal.reset();
  session.agree([&] {
    if (rank != 0) return;
    partial->publish();
    // The output is complete: what the journal held is in it.
    if (options.resume) JobJournal::remove_all(options.output);
  });
  report.tiles = shared.tiles.size();
  report.bytes = index_offset + (rank == 0 ? tail.size() : 0);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace sspc::streaming
