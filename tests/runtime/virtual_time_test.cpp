// The virtual-time executor: waits, work and occupancy equal to the arithmetic of the graph,
// the same on every run and every machine; processors shared as a desktop's cores; polling and
// deadlock in virtual time; and its service record replaying to its own makespan.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "reconvergent.hpp"
#include "test_processes.hpp"

namespace mcpl::test {
namespace {

using std::chrono::microseconds;
constexpr std::uint64_t us = 1000;  // ns

RunOptions virtual_clock(int cores = 0) {
  RunOptions o;
  o.clock = ClockKind::virtual_time;
  o.virtual_cores = cores;
  return o;
}

RunResult pair(microseconds produce, microseconds consume, int n, std::size_t depth, const RunOptions& o) {
  return pair_run(produce, consume, n, depth, o);
}

// The pair's timeline by hand. The consumer reads token i at read[i] (when it is written, or when
// it is done with the one before), the producer writes token k at write[k] (when it is made, or
// when token k - depth has been read and the slot is free).
struct PairArithmetic {
  std::vector<std::uint64_t> write, read;
  std::uint64_t makespan = 0;
  PairArithmetic(std::uint64_t produce, std::uint64_t consume, int n, std::size_t depth) : write(n), read(n) {
    const auto d = static_cast<int>(depth);
    for (int k = 0; k < n; ++k) {
      const std::uint64_t made = (k == 0 ? 0 : write[k - 1]) + produce;
      write[k] = k >= d ? std::max(made, read[k - d]) : made;
      read[k] = k == 0 ? write[0] : std::max(write[k], read[k - 1] + consume);
    }
    makespan = read[n - 1] + consume;
  }
  double occupancy_area() const {  // token-nanoseconds in the channel
    double a = 0;
    for (std::size_t k = 0; k < write.size(); ++k) a += static_cast<double>(read[k] - write[k]);
    return a;
  }
};

// A slow consumer (3:1): the producer waits on FULL exactly as long as the arithmetic says, the
// consumer only for the first token, and the channel's shares are those waits over the run.
TEST(VirtualTime, SlowConsumerGivesTheArithmeticsWaitsExactly) {
  const int n = 400;
  const RunResult r = pair(microseconds(20), microseconds(60), n, 4, virtual_clock());
  ASSERT_TRUE(r.ok());
  const PairArithmetic a(20 * us, 60 * us, n, 4);
  EXPECT_EQ(a.makespan, 24'020 * us);  // 20 us for the first token, then 400 x 60 us
  EXPECT_EQ(a.write.back(), 23'720 * us);
  const auto& p = r.profile.process("producer");
  const auto& c = r.profile.process("consumer");
  const auto& ch = r.profile.channels.at(0);
  EXPECT_EQ(r.profile.executor, "virtual");
  EXPECT_DOUBLE_EQ(r.profile.wall_ns, static_cast<double>(a.makespan));
  EXPECT_DOUBLE_EQ(p.work_ns, n * 20.0 * us);
  EXPECT_DOUBLE_EQ(p.wait_out_ns, static_cast<double>(a.write.back()) - n * 20.0 * us);  // 15.72 ms
  EXPECT_DOUBLE_EQ(p.wait_in_ns, 0);
  EXPECT_DOUBLE_EQ(c.work_ns, n * 60.0 * us);
  EXPECT_DOUBLE_EQ(c.wait_in_ns, 20.0 * us);  // the first token only
  EXPECT_DOUBLE_EQ(c.wait_out_ns, 0);
  EXPECT_DOUBLE_EQ(p.ready_ns + c.ready_ns, 0);  // a processor each
  EXPECT_DOUBLE_EQ(ch.full_wait_ns, p.wait_out_ns);
  EXPECT_DOUBLE_EQ(ch.empty_wait_ns, c.wait_in_ns);
  EXPECT_DOUBLE_EQ(ch.full_share, p.wait_out_ns / static_cast<double>(a.makespan));
  EXPECT_EQ(ch.high_water, 4u);
  EXPECT_NEAR(ch.mean_occupancy, a.occupancy_area() / static_cast<double>(a.makespan), 1e-9);
}

// A slow producer (3:1): the consumer starves on EMPTY 40 us of every 60, the producer never waits.
TEST(VirtualTime, SlowProducerStarvesTheConsumerExactly) {
  const int n = 400;
  const RunResult r = pair(microseconds(60), microseconds(20), n, 4, virtual_clock());
  ASSERT_TRUE(r.ok());
  const PairArithmetic a(60 * us, 20 * us, n, 4);
  EXPECT_EQ(a.makespan, 24'020 * us);
  const auto& p = r.profile.process("producer");
  const auto& c = r.profile.process("consumer");
  EXPECT_DOUBLE_EQ(p.wait_out_ns, 0);
  EXPECT_DOUBLE_EQ(p.work_ns, n * 60.0 * us);
  EXPECT_DOUBLE_EQ(c.wait_in_ns, (60 + (n - 1) * 40.0) * us);
  EXPECT_DOUBLE_EQ(r.profile.wall_ns, static_cast<double>(a.makespan));
  EXPECT_NEAR(r.profile.channels.at(0).mean_occupancy, a.occupancy_area() / static_cast<double>(a.makespan), 1e-9);
  EXPECT_EQ(r.profile.channels.at(0).high_water, 1u);
}

// The same graph twice: the same profile, to the nanosecond.
TEST(VirtualTime, TwoRunsGiveTheSameProfile) {
  const RunResult a = pair(microseconds(7), microseconds(11), 300, 3, virtual_clock());
  const RunResult b = pair(microseconds(7), microseconds(11), 300, 3, virtual_clock());
  EXPECT_EQ(a.profile.to_json(), b.profile.to_json());
}

// One core: the run is the sum of both sides' work, and whoever is woken while the other works
// waits for the core (ready time), never on its channel longer than the arithmetic allows.
TEST(VirtualTime, OneCoreRunsTheWorkOneAfterTheOther) {
  const int n = 200;
  const RunResult r = pair(microseconds(20), microseconds(40), n, 4, virtual_clock(1));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.profile.threads, 1);
  double work = 0;
  for (const auto& p : r.profile.processes) work += p.work_ns;
  EXPECT_DOUBLE_EQ(work, n * 60.0 * us);
  EXPECT_DOUBLE_EQ(r.profile.wall_ns, work);  // never idle, never both at once
  // Every instant of a process's life is work, a wait on a channel, or a wait for the core; the
  // consumer lives to the end, the producer finishes when it has written its last token.
  const auto life = [](const ProcessProfile& p) { return p.work_ns + p.wait_in_ns + p.wait_out_ns + p.ready_ns; };
  EXPECT_DOUBLE_EQ(life(r.profile.process("consumer")), r.profile.wall_ns);
  EXPECT_LT(life(r.profile.process("producer")), r.profile.wall_ns);
  EXPECT_GT(r.profile.process("producer").ready_ns, 0);  // woken while the consumer had the core
}

// Two cores for three equal independent chains: two run, the third waits for a core.
TEST(VirtualTime, CoresAreSharedInWakeOrder) {
  GraphBuilder b("three");
  std::vector<std::int64_t> got[3];
  for (int i = 0; i < 3; ++i) {
    auto& s = b.add<Counter<>>("src" + std::to_string(i), 10, microseconds(10));
    auto& d = b.add<Collector<>>("dst" + std::to_string(i), &got[i]);
    b.connect(s.out, d.in, 16);  // deep enough that no source waits on its sink
  }
  Graph g = std::move(b).build();
  const RunResult r = run(g, virtual_clock(2));
  ASSERT_TRUE(r.ok());
  // 300 us of source work on 2 cores; the sinks' work is nothing, so 150 us at best, and a
  // source that holds a core keeps it until it parks (when it has written all 10): 200 us.
  EXPECT_DOUBLE_EQ(r.profile.wall_ns, 200.0 * us);
  EXPECT_DOUBLE_EQ(r.profile.process("src0").ready_ns, 0);
  EXPECT_DOUBLE_EQ(r.profile.process("src1").ready_ns, 0);
  EXPECT_DOUBLE_EQ(r.profile.process("src2").ready_ns, 100.0 * us);
}

// A process that polls with read_nb and yields sees a token at the virtual time it is written,
// and does not stop time while it polls.
struct Poller : Process {
  In<std::int64_t> in{this, "in"};
  std::vector<std::uint64_t>* polls;
  explicit Poller(std::vector<std::uint64_t>* p) : polls(p) {}
  Task run() override {
    std::uint64_t n = 0;
    while (!in.eos()) {
      if (auto v = in.read_nb()) {
        polls->push_back(n);
        n = 0;
      } else {
        ++n;
        co_await yield();
      }
    }
  }
};
TEST(VirtualTime, PollingSeesTokensAtTheirTime) {
  GraphBuilder b("poll");
  std::vector<std::uint64_t> polls;
  auto& s = b.add<Counter<>>("src", 5, microseconds(30));
  auto& p = b.add<Poller>("poller", &polls);
  b.connect(s.out, p.in, 2);
  Graph g = std::move(b).build();
  const RunResult r = run(g, virtual_clock());
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(polls.size(), 5u);
  EXPECT_DOUBLE_EQ(r.profile.wall_ns, 150.0 * us);
  // The poller's yields wait for the next event (the source's next write): one failed poll per
  // token, not a spin of virtual nothing.
  for (auto n : polls) EXPECT_LE(n, 2u);
}

// The reconvergent fork-join: a shallow short branch deadlocks in virtual time too, named as
// on the other executors; deep enough, the record of the run replays to its own makespan.
TEST(VirtualTime, DeadlockIsDiagnosedAsOnTheOtherExecutors) {
  std::vector<int> got;
  Graph g = reconvergent({static_cast<std::size_t>(K - 1), 64, 64}, &got, microseconds(5));
  const RunResult r = run(g, virtual_clock());
  ASSERT_FALSE(r.ok());
  ASSERT_TRUE(r.deadlock);
  EXPECT_TRUE(r.deadlock->artificial);
  EXPECT_NE(r.deadlock->message.find("'fork' waits to write channel 'fork.short -> join.short' (FULL"), std::string::npos)
      << r.deadlock->message;
}

TEST(VirtualTime, ItsRecordReplaysToItsOwnMakespan) {
  for (const std::size_t depth : {std::size_t{6}, std::size_t{8}, std::size_t{64}}) {
    std::vector<int> got;
    Graph g = reconvergent({depth, 3, 2}, &got, microseconds(20));
    RunOptions o = virtual_clock();
    o.record_service = true;
    const RunResult r = run(g, o);
    ASSERT_TRUE(r.ok());
    ASSERT_TRUE(r.service);
    std::vector<std::size_t> depths;
    for (const auto& c : r.service->channels) depths.push_back(c.depth);
    const ReplayResult rr = replay(*r.service, depths);
    ASSERT_FALSE(rr.deadlocked) << rr.message;
    EXPECT_DOUBLE_EQ(static_cast<double>(rr.makespan_ns), r.profile.wall_ns) << "depth " << depth;
    EXPECT_EQ(got.size(), static_cast<std::size_t>(N));
  }
}

TEST(VirtualTime, IsAModeOfTheSequentialExecutorOnly) {
  std::vector<int> got;
  Graph g = reconvergent({64, 64, 64}, &got);
  RunOptions o = virtual_clock();
  o.executor = ExecutorKind::tbb;
  try {
    (void)run(g, o);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sequential"), std::string::npos) << e.what();
  }
  EXPECT_EQ(parse_clock("virtual"), ClockKind::virtual_time);
  EXPECT_EQ(parse_clock("wall"), ClockKind::wall);
  EXPECT_THROW((void)parse_clock("sundial"), std::invalid_argument);
}

// Growing full channels (Parks) works in virtual time: the short branch grows to exactly K.
TEST(VirtualTime, GrowsAFullChannelToExactlyK) {
  std::vector<int> got;
  Graph g = reconvergent({1, 64, 64}, &got, microseconds(3));
  RunOptions o = virtual_clock();
  o.grow_full_channels = true;
  const RunResult r = run(g, o);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.grown.size(), 1u);
  EXPECT_EQ(r.grown[0].needed_depth, static_cast<std::size_t>(K));
}

}  // namespace
}  // namespace mcpl::test
