// The dynamic work queue (studies/distributed/work_queue.h). Run as a plain
// test (one process) and under mpirun with 2 and 3 ranks (tests/CMakeLists.txt):
// every item's values reach rank 0 exactly once and equal a serial evaluation,
// and a failing item stops the run with that item named on every rank.

#include "studies/distributed/work_queue.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "base/input_error.h"
#include "studies/distributed/mpi_session.h"

namespace famvr {
namespace {

/// A deterministic per-item computation with uneven cost.
void Model(size_t item, double* values) {
  double x = 0.1 + 1e-3 * static_cast<double>(item);
  const int iterations = 200 + static_cast<int>((item * 7919) % 5000);
  for (int i = 0; i < iterations; ++i) x = 3.7 * x * (1.0 - x);
  values[0] = x;
  values[1] = static_cast<double>(item) * 0.5;
}

void CheckEveryItemArrivesOnce(bool root_evaluates) {
  WorkQueueOptions options;
  options.root_evaluates = root_evaluates;
  options.items = 257;
  options.values_per_item = 2;
  options.chunk = 5;
  options.threads = 2;
  std::vector<int> seen(options.items, 0);
  std::vector<double> got(options.items * 2, 0.0);
  std::atomic<int> computed_here{0};
  const auto evaluate = [&](size_t item, double* values) {
    ++computed_here;
    Model(item, values);
  };
  const WorkQueueOutcome outcome = RunWorkQueue(options, evaluate, [&](size_t item, const double* values) {
    ++seen[item];
    got[item * 2] = values[0];
    got[item * 2 + 1] = values[1];
  });
  EXPECT_FALSE(outcome.failed);
  // Together the ranks computed each item once; a serving-only rank 0 computed none.
  const std::vector<double> per_rank = MpiSession::AllGather({static_cast<double>(computed_here.load())});
  double total = 0.0;
  for (double count : per_rank) total += count;
  EXPECT_EQ(total, static_cast<double>(options.items));
  if (!root_evaluates && MpiSession::distributed()) {
    EXPECT_EQ(per_rank[0], 0.0);
  }
  if (!MpiSession::is_root()) return;  // only rank 0 receives values
  for (size_t item = 0; item < options.items; ++item) {
    ASSERT_EQ(seen[item], 1) << item;
    double expected[2];
    Model(item, expected);
    EXPECT_EQ(got[item * 2], expected[0]) << item;
    EXPECT_EQ(got[item * 2 + 1], expected[1]) << item;
  }
}

TEST(WorkQueue, EveryItemArrivesOnceWithTheSerialValues) { CheckEveryItemArrivesOnce(true); }
TEST(WorkQueue, WorkersDoAllTheWorkWhenRankZeroOnlyServes) { CheckEveryItemArrivesOnce(false); }

TEST(WorkQueue, AFailingItemIsNamedOnEveryRank) {
  WorkQueueOptions options;
  options.items = 120;
  options.values_per_item = 2;
  options.chunk = 3;
  options.threads = 1;
  const auto evaluate = [](size_t item, double* values) {
    if (item == 77) throw InputError("item 77 is invalid");
    Model(item, values);
  };
  const WorkQueueOutcome outcome = RunWorkQueue(options, evaluate, [](size_t, const double*) {});
  EXPECT_TRUE(outcome.failed);
  EXPECT_EQ(outcome.failed_item, 77u);
  EXPECT_TRUE(outcome.input_error);
  EXPECT_NE(outcome.message.find("item 77 is invalid"), std::string::npos) << outcome.message;
}

TEST(WorkQueue, EmptyQueue) {
  WorkQueueOptions options;
  options.values_per_item = 1;
  int calls = 0;
  const WorkQueueOutcome outcome = RunWorkQueue(
      options, [](size_t, double*) {}, [&](size_t, const double*) { ++calls; });
  EXPECT_FALSE(outcome.failed);
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace famvr

int main(int argc, char** argv) {
  famvr::MpiSessionGuard mpi(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (!famvr::MpiSession::is_root()) {
    // One report, from rank 0; the other ranks still fail the job through their exit code.
    delete ::testing::UnitTest::GetInstance()->listeners().Release(
        ::testing::UnitTest::GetInstance()->listeners().default_result_printer());
  }
  return RUN_ALL_TESTS();
}
