// Two graphs running at once in one program, each on its own thread, on both executors: each
// gets exactly its own tokens, also when their processes poll and yield (the TBB executor's yield
// queue is one per engine, not one for the program). Run under ThreadSanitizer in its tree.
#include <gtest/gtest.h>

#include <numeric>
#include <thread>

#include "test_processes.hpp"

namespace mcpl::test {
namespace {

// source -> poller (read_nb, yielding when empty) -> sink; the source counts from `base`.
struct PollingPipeline {
  std::vector<std::int64_t> got;
  Graph graph;
  PollingPipeline(std::int64_t base, int n) : graph(build(base, n)) {}
  Graph build(std::int64_t base, int n) {
    GraphBuilder b("polling" + std::to_string(base));
    auto& src = b.add<FnProcess>("source");
    auto& out = src.output<std::int64_t>("out");
    src.body([&out, base, n]() -> Task {
      for (std::int64_t i = 0; i < n; ++i) co_await out.write(base + i);
    });
    auto& poll = b.add<FnProcess>("poller");
    auto& in = poll.input<std::int64_t>("in");
    auto& fwd = poll.output<std::int64_t>("out");
    poll.body([&poll, &in, &fwd]() -> Task {
      for (;;) {
        if (auto v = in.read_nb()) {
          co_await fwd.write(*v * 2);
        } else if (in.eos()) {
          co_return;
        } else {
          co_await poll.yield();
        }
      }
    });
    auto& sink = b.add<Collector<>>("sink", &got);
    b.connect(out, in, 3);
    b.connect(fwd, sink.in, 3);
    return std::move(b).build();
  }
};

void check(const PollingPipeline& p, std::int64_t base, int n, const std::string& what) {
  ASSERT_EQ(p.got.size(), static_cast<std::size_t>(n)) << what;
  for (int i = 0; i < n; ++i) ASSERT_EQ(p.got[static_cast<std::size_t>(i)], 2 * (base + i)) << what << " token " << i;
}

struct Pair {
  ExecutorKind a, b;
  int threads;
};

class TwoGraphs : public ::testing::TestWithParam<Pair> {};

TEST_P(TwoGraphs, RunAtOnceEachWithItsOwnTokens) {
  const Pair c = GetParam();
  for (int round = 0; round < 10; ++round) {
    PollingPipeline one(1000, 300), two(5000, 200);
    RunResult r1, r2;
    const auto options = [&c](ExecutorKind k) {
      RunOptions o;
      o.executor = k;
      o.threads = c.threads;
      return o;
    };
    std::thread t1([&] { r1 = run(one.graph, options(c.a)); });
    std::thread t2([&] { r2 = run(two.graph, options(c.b)); });
    t1.join();
    t2.join();
    ASSERT_TRUE(r1.ok());
    ASSERT_TRUE(r2.ok());
    check(one, 1000, 300, "the first graph, round " + std::to_string(round));
    check(two, 5000, 200, "the second graph, round " + std::to_string(round));
    // Their profiles count their own tokens only.
    std::uint64_t tokens = 0;
    for (const auto& ch : r1.profile.channels) tokens += ch.tokens;
    EXPECT_EQ(tokens, 600u);
  }
}

// A long graph that yields all the time beside short ones that start, yield and end: a short
// graph must not end while the long one's yielded process waits on a task only the short one's
// arena would run.
TEST(TwoGraphs, ShortGraphsEndingBesideALongOneLeaveItsYieldsServed) {
  PollingPipeline long_one(0, 20000);
  RunResult r1;
  std::thread t1([&] {
    RunOptions o;
    o.executor = ExecutorKind::tbb;
    o.threads = 1;
    r1 = run(long_one.graph, o);
  });
  for (int round = 0; round < 200; ++round) {
    PollingPipeline short_one(100, 3);
    RunOptions o;
    o.executor = ExecutorKind::tbb;
    o.threads = 1;
    ASSERT_TRUE(run(short_one.graph, o).ok());
    check(short_one, 100, 3, "short graph " + std::to_string(round));
  }
  t1.join();
  ASSERT_TRUE(r1.ok());
  check(long_one, 0, 20000, "the long graph");
}

INSTANTIATE_TEST_SUITE_P(Executors, TwoGraphs,
                         ::testing::Values(Pair{ExecutorKind::tbb, ExecutorKind::tbb, 1}, Pair{ExecutorKind::tbb, ExecutorKind::tbb, 2},
                                           Pair{ExecutorKind::tbb, ExecutorKind::sequential, 2},
                                           Pair{ExecutorKind::sequential, ExecutorKind::sequential, 1}),
                         [](const ::testing::TestParamInfo<Pair>& i) {
                           const auto n = [](ExecutorKind k) { return std::string(k == ExecutorKind::tbb ? "tbb" : "seq"); };
                           return n(i.param.a) + "_" + n(i.param.b) + "_x" + std::to_string(i.param.threads);
                         });

}  // namespace
}  // namespace mcpl::test
