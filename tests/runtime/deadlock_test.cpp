// Deadlock: diagnosis of artificial and true deadlocks, and Parks' bounded scheduling growing
// exactly the channel that needs it to exactly the depth worked out by hand.
#include <gtest/gtest.h>

#include <chrono>

#include "reconvergent.hpp"
#include "test_processes.hpp"

namespace mcpl::test {
namespace {

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "message:\n" << (text)

class Deadlock : public testing::TestWithParam<ExecCase> {};

// Diagnosed at quiescence, not by a timeout: the run returns as soon as no process can run
// (ctest's timeout would catch a hang). In virtual time that is exactly the instant the last
// process parked: here, with no work, time 0.
TEST_P(Deadlock, AShallowBranchIsDiagnosedWithTheCycleAtQuiescence) {
  std::vector<int> got;
  Graph g = reconvergent({K - 1, 1, 1}, &got);
  auto r = run(g, GetParam().options());
  if (GetParam().clock == ClockKind::virtual_time) {
    EXPECT_EQ(r.profile.wall_ns, 0.0);
  }
  ASSERT_EQ(r.status, RunStatus::deadlocked);
  ASSERT_TRUE(r.deadlock);
  const DeadlockReport& d = *r.deadlock;
  EXPECT_TRUE(d.artificial);
  ASSERT_EQ(d.waiting.size(), 3u);
  ASSERT_EQ(d.cycles.size(), 1u);
  ASSERT_EQ(d.cycles[0].size(), 3u);
  const std::string& m = d.message;
  EXPECT_HAS(m, "'fork' waits to write channel 'fork.short -> join.short' (FULL, depth 5)");
  EXPECT_HAS(m, "'join' waits to read channel 'batch.out -> join.long' (EMPTY, depth 1)");
  EXPECT_HAS(m, "'batch' waits to read channel 'fork.long -> batch.in' (EMPTY, depth 1)");
  EXPECT_HAS(m, "cycle:");
  EXPECT_HAS(m, "artificial deadlock");
  // The profile of a deadlocked run is still there.
  EXPECT_EQ(r.profile.channel("fork.short -> join.short").high_water, static_cast<std::size_t>(K - 1));
  EXPECT_TRUE(got.empty());
}

TEST_P(Deadlock, GrowingFullChannelsFindsTheDepthWorkedOutByHand) {
  for (std::size_t start : {std::size_t{1}, std::size_t{3}, static_cast<std::size_t>(K - 1)}) {
    std::vector<int> got;
    Graph g = reconvergent({start, 1, 1}, &got);
    RunOptions o = GetParam().options();
    o.grow_full_channels = true;
    auto r = run(g, o);
    ASSERT_TRUE(r.ok()) << r.deadlock->message;
    ASSERT_EQ(r.grown.size(), 1u);
    EXPECT_EQ(r.grown[0].channel, "fork.short -> join.short");
    EXPECT_EQ(r.grown[0].initial_depth, start);
    EXPECT_EQ(r.grown[0].needed_depth, static_cast<std::size_t>(K));
    EXPECT_EQ(r.profile.channel("fork.short -> join.short").depth, static_cast<std::size_t>(K));
    EXPECT_EQ(r.profile.channel("fork.short -> join.short").initial_depth, start);
    ASSERT_EQ(got.size(), static_cast<std::size_t>(N));
    for (int i = 0; i < N; ++i) EXPECT_EQ(got[static_cast<std::size_t>(i)], i);
  }
}

TEST_P(Deadlock, EnoughDepthRunsWithoutGrowth) {
  std::vector<int> got;
  Graph g = reconvergent({K, 1, 1}, &got);
  RunOptions o = GetParam().options();
  o.grow_full_channels = true;
  auto r = run(g, o);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.grown.empty());
  EXPECT_EQ(got.size(), static_cast<std::size_t>(N));
}

// Two processes that each read the other's output before writing: a true deadlock.
TEST_P(Deadlock, AReadCycleIsATrueDeadlockThatGrowthCannotFix) {
  GraphBuilder b("ring");
  auto& a = b.add<FnProcess>("a");
  auto& a_in = a.input<int>("in");
  auto& a_out = a.output<int>("out");
  auto& c = b.add<FnProcess>("b");
  auto& c_in = c.input<int>("in");
  auto& c_out = c.output<int>("out");
  a.body([&]() -> Task {
    while (auto v = co_await a_in.read()) co_await a_out.write(*v);
  });
  c.body([&]() -> Task {
    while (auto v = co_await c_in.read()) co_await c_out.write(*v);
  });
  b.connect(a_out, c_in, 4);
  b.connect(c_out, a_in, 4);
  Graph g = std::move(b).build();
  RunOptions o = GetParam().options();
  o.grow_full_channels = true;
  auto r = run(g, o);
  ASSERT_EQ(r.status, RunStatus::deadlocked);
  EXPECT_FALSE(r.deadlock->artificial);
  ASSERT_EQ(r.deadlock->cycles.size(), 1u);
  EXPECT_EQ(r.deadlock->cycles[0].size(), 2u);
  EXPECT_HAS(r.deadlock->message, "true deadlock");
  EXPECT_TRUE(r.grown.empty());
}

TEST_P(Deadlock, AWriterBlockedOnAFinishedConsumerIsNamed) {
  GraphBuilder b("early-exit");
  auto& src = b.add<Counter<>>("src", 100);
  auto& quitter = b.add<FnProcess>("quitter");
  auto& in = quitter.input<std::int64_t>("in");
  quitter.body([&]() -> Task {
    co_await in.read();  // reads one, then leaves
  });
  b.connect(src.out, in, 2);
  Graph g = std::move(b).build();
  RunOptions o = GetParam().options();
  o.grow_full_channels = true;  // growing would never end: it must not try
  auto r = run(g, o);
  ASSERT_EQ(r.status, RunStatus::deadlocked);
  EXPECT_FALSE(r.deadlock->artificial);
  EXPECT_HAS(r.deadlock->message, "'src' waits to write channel 'src.out -> quitter.in' (FULL, depth 2), but 'quitter' has finished");
}

INSTANTIATE_TEST_SUITE_P(Executors, Deadlock, testing::ValuesIn(all_executors_and_virtual()), exec_name);

}  // namespace
}  // namespace mcpl::test
