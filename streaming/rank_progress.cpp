#include "streaming/rank_progress.hpp"

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <utility>

namespace sspc::streaming {

namespace {

// Five 8-byte fields in the host's order: every rank of one job runs the
// same binary, and the file lives only as long as the job.
constexpr std::size_t kRecordBytes = 5 * 8;

std::array<char, kRecordBytes> record_of(const RankCoding& s) {
  std::array<char, kRecordBytes> out{};
  const std::uint64_t fields[4] = {s.tiles_done, s.tiles_total, s.points_done, s.points_total};
  std::memcpy(out.data(), fields, sizeof fields);
  std::memcpy(out.data() + sizeof fields, &s.seconds, sizeof s.seconds);
  return out;
}

}  // namespace

RankProgressBoard::RankProgressBoard(std::string directory, int rank, int ranks,
                                     std::chrono::steady_clock::duration gap)
    : directory_(std::move(directory)), rank_(rank), ranks_(ranks), gap_(gap) {}

std::string RankProgressBoard::path_of(int rank) const {
  return (std::filesystem::path(directory_) / ("coding-progress." + std::to_string(rank))).string();
}

void RankProgressBoard::post(const RankCoding& state) {
  const auto now = std::chrono::steady_clock::now();
  const bool edge = state.tiles_done == 0 || state.tiles_done == state.tiles_total;
  if (!edge && now - last_ < gap_) return;
  last_ = now;
  // Written beside, then renamed over: a reader sees the old record or the
  // new one, never half of each. Progress is advisory, so a failed write
  // loses a report and nothing else.
  const std::string path = path_of(rank_), part = path + ".part";
  {
    std::ofstream out(part, std::ios::binary | std::ios::trunc);
    const auto record = record_of(state);
    out.write(record.data(), static_cast<std::streamsize>(record.size()));
    if (!out) return;
  }
  std::error_code ignored;
  std::filesystem::rename(part, path, ignored);
}

std::vector<RankCoding> RankProgressBoard::read() const {
  std::vector<RankCoding> all(static_cast<std::size_t>(ranks_));
  for (int r = 0; r < ranks_; ++r) {
    std::ifstream in(path_of(r), std::ios::binary);
    std::array<char, kRecordBytes> record{};
    if (!in.read(record.data(), static_cast<std::streamsize>(record.size()))) continue;
    std::uint64_t fields[4];
    std::memcpy(fields, record.data(), sizeof fields);
    RankCoding& s = all[static_cast<std::size_t>(r)];
    s.tiles_done = fields[0];
    s.tiles_total = fields[1];
    s.points_done = fields[2];
    s.points_total = fields[3];
    std::memcpy(&s.seconds, record.data() + sizeof fields, sizeof s.seconds);
  }
  return all;
}

ProgressEvent RankProgressBoard::coding_event(const RankCoding& own) {
  const auto now = std::chrono::steady_clock::now();
  if (others_.empty() || now - last_read_ >= gap_) {
    others_ = read();
    last_read_ = now;
  }
  ProgressEvent e;
  e.stage = "coding";
  for (int r = 0; r < ranks_; ++r) {
    const RankCoding& s = r == rank_ ? own : others_[static_cast<std::size_t>(r)];
    e.tiles_done += s.tiles_done;
    e.tiles_total += s.tiles_total;
    e.points_done += s.points_done;
    e.points_total += s.points_total;
    e.rank_rates.push_back(s.points_per_second());
  }
  return e;
}

}  // namespace sspc::streaming
