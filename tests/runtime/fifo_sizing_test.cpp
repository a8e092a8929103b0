// FIFO sizing: recording per-operation service times, the trace-driven replay, and the sizing,
// against answers worked out by hand. The replay and sizing tests use records built by hand
// (synthetic nanoseconds), so they are exact; the end-to-end tests record real runs.
#include <gtest/gtest.h>

#include <stdexcept>

#include "reconvergent.hpp"
#include "test_processes.hpp"

namespace mcpl::test {
namespace {

using Kind = ServiceRecord::OpKind;

// Builds a ServiceRecord by hand.
struct RecordBuilder {
  ServiceRecord r;
  int process(const std::string& name) {
    r.processes.push_back(name);
    r.ops.emplace_back();
    r.tail_ns.push_back(0);
    return static_cast<int>(r.processes.size()) - 1;
  }
  int channel(const std::string& name, int producer, int consumer, std::size_t depth) {
    ServiceRecord::ChannelInfo c;
    c.name = name;
    c.out_port = name.substr(0, name.find(' '));
    c.producer = producer;
    c.consumer = consumer;
    c.depth = depth;
    r.channels.push_back(c);
    return static_cast<int>(r.channels.size()) - 1;
  }
  void op(int p, std::uint64_t work, int c, Kind k) { r.ops[static_cast<std::size_t>(p)].push_back({work, c, k}); }
  void write(int p, std::uint64_t work, int c) { op(p, work, c, Kind::write); }
  void read(int p, std::uint64_t work, int c) { op(p, work, c, Kind::read); }
  void read_end(int p, std::uint64_t work, int c) { op(p, work, c, Kind::read_end); }
  void tail(int p, std::uint64_t work) { r.tail_ns[static_cast<std::size_t>(p)] = work; }
};

std::vector<std::size_t> all(std::size_t n, std::size_t d) { return std::vector<std::size_t>(n, d); }

// --- (d) the replay's makespan of a pipeline, by hand --------------------------------------
// source -> stage -> sink, N tokens. source works a, then writes; stage reads, works b, writes;
// sink reads, works c. With a <= b and c <= b the stage is the bottleneck and never waits
// after its first token: it reads token 0 at a, writes token k at a + (k+1) b; the sink reads
// token k then and finishes the last at a + N b + c. Depth 1 changes nothing (the source is
// ahead, the sink keeps up): 10 + 100 * 30 + 20 = 3030 ns either way.
ServiceRecord pipeline(int n, std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  RecordBuilder rb;
  const int src = rb.process("source"), stage = rb.process("stage"), snk = rb.process("sink");
  const int c0 = rb.channel("source.out -> stage.in", src, stage, 2);
  const int c1 = rb.channel("stage.out -> sink.in", stage, snk, 2);
  for (int i = 0; i < n; ++i) {
    rb.write(src, a, c0);
    rb.read(stage, 0, c0);
    rb.write(stage, b, c1);
    rb.read(snk, i == 0 ? 0 : c, c1);
  }
  rb.read_end(stage, 0, c0);
  rb.read_end(snk, c, c1);
  return rb.r;
}

TEST(Replay, PipelineMakespanMatchesTheArithmetic) {
  const ServiceRecord r = pipeline(100, 10, 30, 20);
  for (std::size_t d : {kUnboundedDepth, std::size_t{1}, std::size_t{2}, std::size_t{64}}) {
    const ReplayResult x = replay(r, all(2, d));
    ASSERT_FALSE(x.deadlocked) << x.message;
    EXPECT_EQ(x.makespan_ns, 3030u) << "depth " << d;
  }
  // Unbounded, the source (10 ns a token) runs ahead of the stage (30 ns): token k is written
  // at 10 (k+1) and read at 10 + 30 k. Just after the last write (token 99, at 1000 ns) 100
  // are written and 33 read (tokens 0..32; token 33's read falls at 1000 too, after the
  // write): the queue peaks at 67.
  const ReplayResult u = replay(r, all(2, kUnboundedDepth));
  EXPECT_EQ(u.high_water[0], 67u);
  EXPECT_EQ(u.high_water[1], 1u);  // the sink keeps up
  // The source the bottleneck (a = 30, b = 10, c = 20): the stage writes token k at
  // 30 (k+1) + 10, the sink finishes the last at 30 * 100 + 10 + 20 = 3030 too.
  EXPECT_EQ(replay(pipeline(100, 30, 10, 20), all(2, 1)).makespan_ns, 3030u);
}

TEST(Replay, RejectsATruncatedRecordAndWrongDepths) {
  ServiceRecord r = pipeline(3, 1, 1, 1);
  EXPECT_THROW((void)replay(r, all(3, 1)), std::invalid_argument);
  r.truncated = true;
  EXPECT_THROW((void)replay(r, all(2, 1)), std::invalid_argument);
}

// --- the reconvergent fork-join of deadlock_test.cpp, as a record ---------------------------
// fork writes token i to `short` (straight to join), then to `long` (through batch, which
// reads K tokens before it writes any); join reads the long branch first. While batch gathers
// K tokens join waits on `long`, so `short` must hold K tokens; with K - 1 the fork blocks on
// a FULL short branch while batch and join wait on EMPTY ones.
// (K and N: reconvergent.hpp, the graph the recording tests below run.)

// fork: 1 ns before each write to short; batch: 1 ns per read; join: 1000 ns per token (the
// slow end, so that buffering beyond K cannot buy anything: the fork and batch are idle most
// of the time and a token on the long branch is always there before join wants it).
ServiceRecord reconvergent_record() {
  RecordBuilder rb;
  const int fork = rb.process("fork"), batch = rb.process("batch"), join = rb.process("join");
  const int s = rb.channel("fork.short -> join.short", fork, join, 2);
  const int l = rb.channel("fork.long -> batch.in", fork, batch, 1);
  const int o = rb.channel("batch.out -> join.long", batch, join, 1);
  for (int i = 0; i < N; ++i) {
    rb.write(fork, 1, s);
    rb.write(fork, 0, l);
  }
  for (int g = 0; g < N / K; ++g) {
    for (int i = 0; i < K; ++i) rb.read(batch, 1, l);
    for (int i = 0; i < K; ++i) rb.write(batch, 0, o);
  }
  rb.read_end(batch, 1, l);
  for (int i = 0; i < N; ++i) {
    rb.read(join, i == 0 ? 0 : 1000, o);
    rb.read(join, 0, s);
  }
  rb.read_end(join, 1000, o);
  return rb.r;
}

// The critical path of the pipeline above, by hand: the source's first token (10 ns), then the
// stage's 100 tokens back to back (100 x 30), then the sink's last 20 ns: 10 + 3000 + 20 =
// 3030, the makespan. A slower sink (50 ns a token) takes the path over after its first token:
// source 10, stage 30 (its first token), sink 100 x 50 = 5000 (its first read waits, the rest
// are its own work).
TEST(Replay, CriticalPathMatchesTheArithmetic) {
  const ReplayResult x = replay(pipeline(100, 10, 30, 20), all(2, kUnboundedDepth), true);
  ASSERT_FALSE(x.deadlocked) << x.message;
  ASSERT_EQ(x.critical_ns.size(), 3u);
  EXPECT_EQ(x.critical_ns[0], 10u);
  EXPECT_EQ(x.critical_ns[1], 3000u);
  EXPECT_EQ(x.critical_ns[2], 20u);
  const ReplayResult y = replay(pipeline(100, 10, 30, 50), all(2, kUnboundedDepth), true);
  EXPECT_EQ(y.makespan_ns, 5040u);
  EXPECT_EQ(y.critical_ns[0], 10u);
  EXPECT_EQ(y.critical_ns[1], 30u);
  EXPECT_EQ(y.critical_ns[2], 5000u);
  // Without the flag there is none; with it the path adds up to the makespan on any depths.
  EXPECT_TRUE(replay(pipeline(10, 1, 3, 2), all(2, 1)).critical_ns.empty());
  for (std::size_t d : {std::size_t{1}, std::size_t{4}}) {
    const ReplayResult z = replay(reconvergent_record(), {d + 5, 1, 1}, true);
    ASSERT_FALSE(z.deadlocked) << z.message;
    std::uint64_t sum = 0;
    for (auto c : z.critical_ns) sum += c;
    EXPECT_EQ(sum, z.makespan_ns) << "depth " << d;
    EXPECT_GT(z.critical_ns[2], z.critical_ns[0]);  // the slow join bounds the run
  }
}

TEST(Replay, AShallowShortBranchDeadlocksNamingTheChannels) {
  const ServiceRecord r = reconvergent_record();
  const ReplayResult x = replay(r, {K - 1, 1, 1});
  ASSERT_TRUE(x.deadlocked);
  EXPECT_NE(x.message.find("'fork' waits to write 'fork.short -> join.short' (FULL, depth 5)"), std::string::npos) << x.message;
  EXPECT_NE(x.message.find("'join' waits to read 'batch.out -> join.long' (EMPTY"), std::string::npos) << x.message;
  EXPECT_NE(x.message.find("'batch' waits to read 'fork.long -> batch.in' (EMPTY"), std::string::npos) << x.message;
  EXPECT_EQ(x.deadlock_channels.size(), 3u);
  const ReplayResult y = replay(r, {K, 1, 1});
  EXPECT_FALSE(y.deadlocked) << y.message;
}

// (a) The sizer finds exactly K on the short branch: K - 1 deadlocks (above), and at K the run
// is as fast as unbounded within 1 %: join, 1000 ns a token, needs long token j at about
// 1000 j; the fork, one short slot freed per join token, has the next batch gathered K tokens
// (a few ns of fork and batch work) before join has finished the current one.
TEST(FifoSizing, FindsExactlyKOnTheShortBranch) {
  const FifoSizing s = size_fifos(reconvergent_record());
  ASSERT_TRUE(s.sized) << s.message;
  EXPECT_EQ(s.channel("fork.short -> join.short").depth_needed, static_cast<std::size_t>(K)) << s.to_text();
  EXPECT_EQ(s.channel("fork.long -> batch.in").depth_needed, 1u) << s.to_text();
  EXPECT_EQ(s.channel("batch.out -> join.long").depth_needed, 1u) << s.to_text();
  EXPECT_LE(static_cast<double>(s.sized_makespan_ns), 1.01 * static_cast<double>(s.unbounded_makespan_ns));
  EXPECT_TRUE(s.given_deadlocks);  // as built, short had depth 2
  EXPECT_EQ(s.channel("fork.short -> join.short").depth_given, 2u);
  EXPECT_NE(s.to_text().find("fork.short -> join.short"), std::string::npos);
}

// (b) Rate mismatch: buffering does not help throughput. Producer 100 ns a token, consumer
// 300 ns (and mirrored). Consumer slower: with depth 1 the producer writes token k+1 the moment
// the consumer takes token k, so the consumer never waits: makespan 100 + 200 * 300 either way,
// while unbounded the queue grows to about 2/3 of the tokens. Producer slower: the consumer
// takes every token the moment it is written; the queue never holds more than one.
ServiceRecord pair(int n, std::uint64_t p, std::uint64_t c) {
  RecordBuilder rb;
  const int src = rb.process("producer"), snk = rb.process("consumer");
  const int ch = rb.channel("producer.out -> consumer.in", src, snk, 4);
  for (int i = 0; i < n; ++i) {
    rb.write(src, p, ch);
    rb.read(snk, i == 0 ? 0 : c, ch);
  }
  rb.read_end(snk, c, ch);
  return rb.r;
}

TEST(FifoSizing, ARateMismatchNeedsDepthOne) {
  const FifoSizing slow_consumer = size_fifos(pair(200, 100, 300));
  ASSERT_TRUE(slow_consumer.sized);
  EXPECT_EQ(slow_consumer.unbounded_makespan_ns, 100u + 200u * 300u);
  EXPECT_EQ(slow_consumer.sized_makespan_ns, 100u + 200u * 300u);
  EXPECT_EQ(slow_consumer.channels[0].depth_needed, 1u) << slow_consumer.to_text();
  EXPECT_GT(slow_consumer.channels[0].high_water_unbounded, 100u);
  const FifoSizing slow_producer = size_fifos(pair(200, 300, 100));
  EXPECT_EQ(slow_producer.channels[0].depth_needed, 1u) << slow_producer.to_text();
  EXPECT_EQ(slow_producer.channels[0].high_water_unbounded, 1u);
  EXPECT_EQ(slow_producer.unbounded_makespan_ns, 200u * 300u + 100u);
}

// (c) A bursty producer: sleeps S = 1000 ns, then writes 8 tokens at once, 10 times; a steady
// consumer works C = 100 ns a token. The consumer drains a burst in 800 ns and then waits
// (starved) for the next, so at each burst it is parked on the empty channel and takes the
// first token the instant it is written (operations take no time in the model). The other 7
// must wait in the channel: depth 7 lets the producer write its burst without stopping and the
// run ends with the last burst at 10 S = 10000 plus 8 C: 10800 ns, as unbounded. Depth 6:
// the 8th write waits for the consumer's second read, C later, so every burst starts C later
// than the one before: burst k (1..10) at k S + (k-1) C, the last at 10 S + 9 C = 10900, and
// the makespan 10900 + 8 C = 11700 ns, 8.3 % slower. So the answer is 7, not 8: one of the
// burst's tokens is always in the consumer's hands. (With 8 C > S the consumer would never
// catch up and depth would not matter; with 8 C = S exactly, ties.)
ServiceRecord bursty(int bursts, std::uint64_t sleep, std::uint64_t work) {
  RecordBuilder rb;
  const int src = rb.process("burst"), snk = rb.process("steady");
  const int ch = rb.channel("burst.out -> steady.in", src, snk, 2);
  for (int b = 0; b < bursts; ++b)
    for (int i = 0; i < 8; ++i) {
      rb.write(src, i == 0 ? sleep : 0, ch);
      rb.read(snk, b == 0 && i == 0 ? 0 : work, ch);
    }
  rb.read_end(snk, work, ch);
  return rb.r;
}

TEST(FifoSizing, ABurstOfEightNeedsSevenSlotsWhenTheConsumerWaitsForIt) {
  const ServiceRecord r = bursty(10, 1000, 100);
  EXPECT_EQ(replay(r, {kUnboundedDepth}).makespan_ns, 10800u);
  EXPECT_EQ(replay(r, {7}).makespan_ns, 10800u);
  EXPECT_EQ(replay(r, {6}).makespan_ns, 11700u);
  const FifoSizing s = size_fifos(r);
  EXPECT_EQ(s.channels[0].depth_needed, 7u) << s.to_text();
  EXPECT_EQ(s.channels[0].high_water_unbounded, 7u);
  // A looser criterion (10 %) lets depth 6 do: 11700 / 10800 = 1.083.
  FifoSizingOptions loose;
  loose.max_slowdown = 0.10;
  EXPECT_EQ(size_fifos(r, loose).channels[0].depth_needed, 6u);
}

// --- recording ------------------------------------------------------------------------------

// The graph is reconvergent.hpp's, with busy work in the join (so that it is the slow end).
constexpr auto kJoinWork = std::chrono::microseconds(20);

class Recording : public testing::TestWithParam<ExecCase> {};

TEST_P(Recording, IsOffByDefault) {
  std::vector<int> got;
  Graph g = reconvergent({64, 64, 64}, &got, kJoinWork);
  auto r = run(g, GetParam().options());
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.service);
}

// The order of a process's operations, blocking and not, and end-of-stream reads.
TEST_P(Recording, RecordsEveryOperationInOrder) {
  std::vector<int> got;
  Graph g = reconvergent({64, 64, 64}, &got, kJoinWork);
  RunOptions o = GetParam().options();
  o.record_service = true;
  auto r = run(g, o);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r.service);
  const ServiceRecord& s = *r.service;
  EXPECT_FALSE(s.truncated);
  EXPECT_TRUE(s.completed);
  ASSERT_EQ(s.processes, (std::vector<std::string>{"fork", "batch", "join"}));
  ASSERT_EQ(s.channels.size(), 3u);
  EXPECT_EQ(s.channels[0].name, "fork.short -> join.short");
  EXPECT_EQ(s.channels[0].out_port, "fork.short");
  EXPECT_EQ(s.channels[0].depth, 64u);
  const auto& fork = s.ops[0];
  ASSERT_EQ(fork.size(), static_cast<std::size_t>(2 * N));
  for (std::size_t i = 0; i < fork.size(); ++i) {
    EXPECT_EQ(fork[i].kind, Kind::write);
    EXPECT_EQ(fork[i].channel, i % 2 == 0 ? 0 : 1);
  }
  const auto& batch = s.ops[1];
  ASSERT_EQ(batch.size(), static_cast<std::size_t>(2 * N + 1));
  EXPECT_EQ(batch.back().kind, Kind::read_end);
  const auto& join = s.ops[2];
  ASSERT_EQ(join.size(), static_cast<std::size_t>(2 * N + 1));
  EXPECT_EQ(join.back().kind, Kind::read_end);
  EXPECT_EQ(join.back().channel, 2);
  // The join's busy work (20 us a token) sits before its next read of the long branch.
  for (std::size_t i = 2; i < join.size(); i += 2) EXPECT_GE(join[i].work_ns, 19'000u) << i;
  std::uint64_t work = s.tail_ns[2];
  for (const auto& x : join) work += x.work_ns;
  EXPECT_LE(static_cast<double>(work), r.profile.process("join").work_ns * 1.0001 + 1000);
}

// The recording rides on the wake flags of the channels: on depth-1 channels, where every
// process parks over and over, each process's operations are still all there, in the order its
// program does them (the same as on deep channels, whatever the executor); a deadlocked run's
// record says so.
class RecordingWhileParking : public testing::TestWithParam<ExecCase> {};

std::vector<std::vector<std::pair<int, Kind>>> op_sequences(const ServiceRecord& s) {
  std::vector<std::vector<std::pair<int, Kind>>> v;
  for (const auto& ops : s.ops) {
    v.emplace_back();
    for (const auto& o : ops) v.back().emplace_back(o.channel, o.kind);
  }
  return v;
}

TEST_P(RecordingWhileParking, KeepsEveryOperationInProgramOrder) {
  RunOptions o = GetParam().options();
  o.record_service = true;
  std::vector<int> got;
  Graph g = reconvergent({K, 1, 1}, &got);
  auto r = run(g, o);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(got.size(), static_cast<std::size_t>(N));
  const ServiceRecord& s = *r.service;
  EXPECT_FALSE(s.truncated);
  EXPECT_TRUE(s.completed);
  // On one thread the fork must find fork.long full and park. On two or more, the batch may
  // pop the token before the fork's re-check every time, so a park cannot be required there.
  if (GetParam().threads == 1 || GetParam().kind == ExecutorKind::sequential) {
    EXPECT_GT(r.profile.channel("fork.long -> batch.in").full_waits, 0u);
  }
  const auto seq = op_sequences(s);
  // fork: short, long, short, long, ...
  ASSERT_EQ(seq[0].size(), static_cast<std::size_t>(2 * N));
  for (std::size_t i = 0; i < seq[0].size(); ++i) EXPECT_EQ(seq[0][i], std::make_pair(i % 2 == 0 ? 0 : 1, Kind::write)) << i;
  // batch: K reads of fork.long, K writes to join.long, ..., end of stream.
  ASSERT_EQ(seq[1].size(), static_cast<std::size_t>(2 * N + 1));
  for (std::size_t i = 0; i + 1 < seq[1].size(); ++i)
    EXPECT_EQ(seq[1][i], (i / K) % 2 == 0 ? std::make_pair(1, Kind::read) : std::make_pair(2, Kind::write)) << i;
  EXPECT_EQ(seq[1].back(), std::make_pair(1, Kind::read_end));
  // join: long, short, long, short, ..., end of stream on long.
  ASSERT_EQ(seq[2].size(), static_cast<std::size_t>(2 * N + 1));
  for (std::size_t i = 0; i + 1 < seq[2].size(); ++i) EXPECT_EQ(seq[2][i], std::make_pair(i % 2 == 0 ? 2 : 0, Kind::read)) << i;
  EXPECT_EQ(seq[2].back(), std::make_pair(2, Kind::read_end));

  std::vector<int> got_deep;
  Graph deep = reconvergent({64, 64, 64}, &got_deep);
  auto rd = run(deep, o);
  ASSERT_TRUE(rd.ok());
  EXPECT_EQ(op_sequences(*rd.service), seq);
}

TEST_P(RecordingWhileParking, ADeadlockedRunsRecordIsMarkedIncomplete) {
  RunOptions o = GetParam().options();
  o.record_service = true;
  std::vector<int> got;
  Graph g = reconvergent({K - 1, 1, 1}, &got);
  auto r = run(g, o);
  ASSERT_EQ(r.status, RunStatus::deadlocked);
  ASSERT_TRUE(r.service);
  EXPECT_FALSE(r.service->completed);
  EXPECT_FALSE(r.service->truncated);
  // The fork filled the short branch (K - 1 writes) and got one token into the long one.
  const auto seq = op_sequences(*r.service);
  std::size_t short_writes = 0;
  for (const auto& x : seq[0]) short_writes += x == std::make_pair(0, Kind::write) ? 1 : 0;
  EXPECT_EQ(short_writes, static_cast<std::size_t>(K - 1));
}

INSTANTIATE_TEST_SUITE_P(Executors, RecordingWhileParking, testing::ValuesIn(all_executors()), exec_name);

TEST(Recording, NonBlockingOperationsAreRecordedAndTheCapTruncates) {
  for (std::size_t cap : {std::size_t{1000}, std::size_t{3}}) {
    GraphBuilder b("nb");
    auto& p = b.add<FnProcess>("p");
    auto& out = p.output<int>("out");
    auto& c = b.add<FnProcess>("c");
    auto& in = c.input<int>("in");
    p.body([&]() -> Task {
      for (int i = 0; i < 4; ++i)
        if (!out.write_nb(i)) throw std::runtime_error("full");
      co_return;
    });
    c.body([&]() -> Task {
      int n = 0;
      while (n < 4) {
        if (in.read_nb()) ++n;
        else co_await c.yield();
      }
      while (co_await in.read()) {
      }
    });
    b.connect(out, in, 8);
    Graph g = std::move(b).build();
    RunOptions o;
    o.record_service = true;
    o.service_op_cap = cap;
    auto r = run(g, o);
    ASSERT_TRUE(r.ok());
    const ServiceRecord& s = *r.service;
    if (cap == 3) {
      EXPECT_TRUE(s.truncated);
      EXPECT_THROW((void)size_fifos(s), std::invalid_argument);
      continue;
    }
    EXPECT_FALSE(s.truncated);
    ASSERT_EQ(s.ops[0].size(), 4u);
    ASSERT_EQ(s.ops[1].size(), 5u);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(s.ops[1][static_cast<std::size_t>(i)].kind, Kind::read);
    EXPECT_EQ(s.ops[1][4].kind, Kind::read_end);
  }
}

// (a), end to end: record a real run with deep channels, size, and check with real runs: the
// sized depths complete, the short branch one shallower deadlocks.
TEST_P(Recording, SizingARealRunFindsAtLeastKAndKMinusOneDeadlocks) {
  std::vector<int> got;
  Graph g = reconvergent({64, 64, 64}, &got, kJoinWork);
  RunOptions o = GetParam().options();
  o.record_service = true;
  auto r = run(g, o);
  ASSERT_TRUE(r.ok());
  const FifoSizing s = size_fifos(*r.service);
  ASSERT_TRUE(s.sized) << s.message;
  const std::vector<std::size_t> d = s.depths();
  EXPECT_GE(d[0], static_cast<std::size_t>(K)) << s.to_text();
  EXPECT_EQ(s.channels[0].high_water_seen, r.profile.channel("fork.short -> join.short").high_water);
  {
    std::vector<int> got2;
    Graph g2 = reconvergent(d, &got2, kJoinWork);
    auto r2 = run(g2, GetParam().options());
    EXPECT_TRUE(r2.ok()) << s.to_text();
    EXPECT_EQ(got2.size(), static_cast<std::size_t>(N));
  }
  {
    std::vector<int> got3;
    std::vector<std::size_t> shallow = d;
    shallow[0] = K - 1;
    Graph g3 = reconvergent(shallow, &got3, kJoinWork);
    auto r3 = run(g3, GetParam().options());
    EXPECT_EQ(r3.status, RunStatus::deadlocked);
  }
}

INSTANTIATE_TEST_SUITE_P(Executors, Recording,
                         testing::Values(ExecCase{ExecutorKind::sequential, 1}, ExecCase{ExecutorKind::tbb, 2}),
                         exec_name);

}  // namespace
}  // namespace mcpl::test
