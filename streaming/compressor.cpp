#include "streaming/compressor.hpp"

#include <chrono>
#include <optional>

#include "io/container_writer.hpp"
#include "streaming/compression_job.hpp"
#include "streaming/free_memory.hpp"
#include "streaming/job_journal.hpp"
#include "streaming/seed_chunks.hpp"
#include "streaming/tile_coding.hpp"

namespace sspc::streaming {

CompressionReport compress_file(const CompressOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const ResourcePlan plan = plan_resources(options.memory_budget, options.threads, options.keep_freed_blocks);
  tbb::task_arena arena = worker_arena(plan.threads);
  const std::unique_ptr<PreparedCompression> job = prepare_compression(options, plan, arena);
  CompressionReport report = job->report;
  // The head goes first in the file; for one tile it waits for that tile,
  // which decides whether the file needs its dictionary. The file is open
  // from the start, so an output that cannot be written stops the job here.
  io::ContainerWriter writer(options.output);
  const auto write_head = [&] {
    writer.write_head(job->header, job->parameters, job->dictionary, job->metadata, job->attribute_blob);
  };
  if (!dictionary_waits_for_tiles(job->tiles.size(), job->context.params)) write_head();
  std::optional<JobJournal> journal;
  if (options.resume) {
    journal.emplace(options.output, job->journal_key, 0);
    report.notes.insert(report.notes.end(), journal->notes().begin(), journal->notes().end());
  }
  TileCoder coder(job->context, bucket_loader(*job), job->sample ? &*job->sample : nullptr, job->buckets.directory(),
                  plan.kept_block_bytes);
  const std::size_t total = job->tiles.size();
  if (options.progress) options.progress(progress_of("coding", 0, total, 0, report.points_in));
  std::uint64_t points_done = 0;
  arena.execute([&] {
    report.resumed_tiles = code_tiles(coder, job->tiles, plan.tokens, journal ? &*journal : nullptr,
               [&](std::size_t, const FinishedTile& f) {
                 if (!writer.has_head()) {
                   if (f.seeds == 0) leave_out_dictionary(*job, report);
                   write_head();
                 }
                 writer.append_tile(f.payload, f.region_min, f.region_max, f.own_points,
                                    static_cast<std::uint32_t>(f.seeds), static_cast<std::uint32_t>(f.direct_points),
                                    f.attribute_section);
                 count_tile(report, f);
                 points_done += f.own_points;
                 return_free_memory(writer.tile_count());
                 if (options.progress)
                   options.progress(progress_of("coding", writer.tile_count(), total, points_done, report.points_in));
               });
  });
  if (!writer.has_head()) write_head();
  writer.commit();
  // The output is complete: what the journal held is in it.
  if (journal) {
    journal.reset();
    JobJournal::remove_all(options.output);
  }
  report.tiles = writer.tile_count();
  report.bytes = writer.bytes_written();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace sspc::streaming
