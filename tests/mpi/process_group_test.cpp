// flemc::ProcessGroup: run alone and under `mpirun -n 2` and `-n 3` (CTest Mpi.*); every rank
// runs the same tests in the same order (the operations are collective) and must see the same
// vectors as a process alone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "flemc/tune/process_group.hpp"

namespace flemc {
namespace {

/// A result that depends on its index only (and is not trivially guessed from it).
struct Result {
  std::uint64_t index = 0;
  double value = 0.0;
  int computed_by = -1;
};

std::vector<Result> computeAll(ProcessGroup& group, std::size_t n) {
  return group.computeIndexed<Result>(n, [&](IndexRange mine, std::span<Result> out) {
    EXPECT_EQ(out.size(), mine.size());
    for (std::size_t k = 0; k < mine.size(); ++k) {
      const std::size_t i = mine.begin + k;
      out[k] = {i, std::sin(0.37 * static_cast<double>(i)) * 1e3, group.rank()};
    }
  });
}

TEST(ProcessGroup, SharesCoverEveryIndexOnceInOrder) {
  for (std::size_t n : {0u, 1u, 2u, 3u, 5u, 7u, 64u, 1000u}) {
    for (int size = 1; size <= 9; ++size) {
      std::size_t next = 0;
      for (int r = 0; r < size; ++r) {
        const IndexRange block = ProcessGroup::share(n, r, size);
        EXPECT_EQ(block.begin, next) << n << " " << size << " " << r;
        EXPECT_LE(block.size(), n / static_cast<std::size_t>(size) + 1);
        EXPECT_GE(block.size(), n / static_cast<std::size_t>(size));
        next = block.end;
      }
      EXPECT_EQ(next, n);
    }
  }
}

TEST(ProcessGroup, GathersEveryResultInIndexOrder) {
  ProcessGroup& group = ProcessGroup::world();
  // Fewer indices than ranks, none, uneven and even splits.
  for (std::size_t n : {0u, 1u, 2u, 5u, 6u, 1024u}) {
    SCOPED_TRACE("n = " + std::to_string(n) + ", rank " + std::to_string(group.rank()));
    const std::vector<Result> all = computeAll(group, n);
    ASSERT_EQ(all.size(), n);
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(all[i].index, i);
      EXPECT_EQ(all[i].value, std::sin(0.37 * static_cast<double>(i)) * 1e3);
      // The rank that owns i's block computed it (and nothing was left unset).
      int owner = -1;
      for (int r = 0; r < group.size(); ++r) {
        const IndexRange block = ProcessGroup::share(n, r, group.size());
        if (i >= block.begin && i < block.end) owner = r;
      }
      EXPECT_EQ(all[i].computed_by, owner);
    }
  }
}

TEST(ProcessGroup, ReductionOfTheGatheredVectorIsTheSameForAnyRankCount) {
  ProcessGroup& group = ProcessGroup::world();
  const std::vector<Result> all = computeAll(group, 777);
  double sum = 0.0;
  for (const Result& r : all) sum += r.value;
  std::vector<Result> alone = computeAll(ProcessGroup::serial(), 777);
  double alone_sum = 0.0;
  for (const Result& r : alone) alone_sum += r.value;
  EXPECT_EQ(sum, alone_sum);  // bit for bit
}

TEST(ProcessGroup, BroadcastsRankZerosValues) {
  ProcessGroup& group = ProcessGroup::world();
  EXPECT_EQ(group.broadcastCode(group.isRoot() ? 7 : group.rank() + 100), 7);
  std::vector<double> candidate;
  if (group.isRoot()) candidate = {1.5, -2.25, 1e-300};
  group.broadcast(candidate);
  EXPECT_EQ(candidate, (std::vector<double>{1.5, -2.25, 1e-300}));
  // Rank 0's empty vector empties the others'.
  std::vector<double> empty;
  if (!group.isRoot()) empty = {3.0, 4.0};
  group.broadcast(empty);
  EXPECT_TRUE(empty.empty());
  std::string text = group.isRoot() ? "evaluation,stage\n0,initial\n" : "stale";
  group.broadcast(text);
  EXPECT_EQ(text, "evaluation,stage\n0,initial\n");
}

TEST(ProcessGroup, SerialGroupIsOneProcess) {
  ProcessGroup& serial = ProcessGroup::serial();
  EXPECT_EQ(serial.size(), 1);
  EXPECT_TRUE(serial.isRoot());
  EXPECT_FALSE(serial.distributed());
  EXPECT_EQ(serial.broadcastCode(3), 3);
}

TEST(ProcessGroup, WorldMatchesTheLauncher) {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  const int expected = size != nullptr ? std::atoi(size) : 1;
  EXPECT_EQ(ProcessGroup::world().size(), expected);
}

}  // namespace
}  // namespace flemc

int main(int argc, char** argv) {
  flemc::ProcessGroupSession session(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  // Only rank 0 prints gtest's report; a failure on any rank still fails the job.
  if (!flemc::ProcessGroup::world().isRoot()) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int code = RUN_ALL_TESTS();
  return session.finish(code, code != 0 ? "process group tests failed" : "");
}
