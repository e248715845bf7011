// Each rank's coding progress through the shared directory: what one rank
// posts, rank 0 reads and sums; a rank that has posted nothing, or whose
// file is cut short, counts as nothing done.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "streaming/rank_progress.hpp"
#include "tests/codec/codec_test_support.hpp"

using sspc::streaming::RankCoding;
using sspc::streaming::RankProgressBoard;

TEST_CASE("rank progress posted by one rank is read by another", "[streaming][mpi][progress]") {
  sspc::test::ScratchDir dir("rank-progress");
  RankProgressBoard rank1(dir.file(""), 1, 3);
  rank1.post({2, 5, 2'000'000, 4'000'000, 4.0});
  const RankProgressBoard rank0(dir.file(""), 0, 3);
  const std::vector<RankCoding> all = rank0.read();
  REQUIRE(all.size() == 3);
  CHECK(all[0].tiles_total == 0);  // rank 0 has not posted
  CHECK(all[1].tiles_done == 2);
  CHECK(all[1].tiles_total == 5);
  CHECK(all[1].points_done == 2'000'000);
  CHECK(all[1].points_total == 4'000'000);
  CHECK(all[1].seconds == 4.0);
  CHECK(all[1].points_per_second() == 500'000.0);
  CHECK(all[2].points_done == 0);  // rank 2 has not posted
  CHECK_FALSE(std::filesystem::exists(rank0.path_of(1) + ".part"));
}

TEST_CASE("rank 0's coding event sums every rank and gives each rank's rate", "[streaming][mpi][progress]") {
  sspc::test::ScratchDir dir("rank-progress-sum");
  RankProgressBoard(dir.file(""), 1, 2).post({3, 4, 300, 400, 2.0});
  RankProgressBoard rank0(dir.file(""), 0, 2);
  const sspc::streaming::ProgressEvent e = rank0.coding_event({1, 4, 100, 400, 1.0});
  CHECK(std::string(e.stage) == "coding");
  CHECK(e.tiles_done == 4);
  CHECK(e.tiles_total == 8);
  CHECK(e.points_done == 400);
  CHECK(e.points_total == 800);
  REQUIRE(e.rank_rates.size() == 2);
  CHECK(e.rank_rates[0] == 100.0);
  CHECK(e.rank_rates[1] == 150.0);
}

TEST_CASE("rank progress: a cut file reads as nothing done, and the last tile is always posted",
          "[streaming][mpi][progress]") {
  sspc::test::ScratchDir dir("rank-progress-cut");
  RankProgressBoard rank1(dir.file(""), 1, 2, std::chrono::hours(1));
  std::ofstream(rank1.path_of(1), std::ios::binary) << "short";
  CHECK(RankProgressBoard(dir.file(""), 0, 2).read()[1].tiles_total == 0);
  rank1.post({0, 3, 0, 30, 0.0});
  rank1.post({1, 3, 10, 30, 0.1});  // within the hour's gap of the first: not written
  CHECK(RankProgressBoard(dir.file(""), 0, 2).read()[1].tiles_done == 0);
  rank1.post({3, 3, 30, 30, 0.2});  // the last: written whatever the gap
  CHECK(RankProgressBoard(dir.file(""), 0, 2).read()[1].tiles_done == 3);
}
