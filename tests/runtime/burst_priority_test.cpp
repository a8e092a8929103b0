// Bursts (runtime/burst.hpp): a copy moves only the burst's tokens, a map over bursts gives the
// kernel every token's own index and adds up what the tokens declare, and a pipeline in bursts
// gives what the same pipeline a token at a time gives. Priorities (GraphBuilder::set_priority):
// of two processes runnable at once, the TBB executor starts the one of higher priority first,
// whichever was woken first, and the order changes no result.
#include <gtest/gtest.h>

#include <mutex>

#include "mcpl/runtime/burst.hpp"
#include "test_processes.hpp"

namespace mcpl::test {
namespace {

// Counts the copies and moves of its value, to see what a burst's copy touches.
struct Tracked {
  static inline int copies = 0;
  int v = -1;
  Tracked() = default;
  explicit Tracked(int x) : v(x) {}
  Tracked(const Tracked& o) : v(o.v) { ++copies; }
  Tracked& operator=(const Tracked& o) {
    v = o.v;
    ++copies;
    return *this;
  }
  Tracked(Tracked&&) = default;
  Tracked& operator=(Tracked&& o) {
    v = o.v;
    ++copies;
    return *this;
  }
};

TEST(Burst, ACopyOrAMoveTakesOnlyTheBurstsTokens) {
  Burst<Tracked> b;
  b.push_back(Tracked(4));
  b.push_back(Tracked(5));
  Tracked::copies = 0;
  const Burst<Tracked> c = b;
  EXPECT_EQ(Tracked::copies, 2);
  Burst<Tracked> d;
  d = std::move(b);
  EXPECT_EQ(Tracked::copies, 4);
  ASSERT_EQ(c.size, 2u);
  ASSERT_EQ(d.size, 2u);
  EXPECT_EQ(c[1].v, 5);
  EXPECT_EQ(d[0].v, 4);
  int sum = 0;
  for (const Tracked& t : d) sum += t.v;
  EXPECT_EQ(sum, 9);
}

TEST(Burst, TheBurstDividesTheTokensPerFiring) {
  EXPECT_EQ(burst_dividing(256), 8u);
  EXPECT_EQ(burst_dividing(96), 8u);
  EXPECT_EQ(burst_dividing(12), 6u);
  EXPECT_EQ(burst_dividing(7), 7u);
  EXPECT_EQ(burst_dividing(11), 1u);  // a prime above the largest burst: a token at a time
  EXPECT_EQ(burst_dividing(256, 3), 2u);
  EXPECT_EQ(burst_dividing(256, 100), kBurstMax);
}

// A per-token kernel that checks its firing index and declares work and counts.
struct Square {
  std::int64_t operator()(std::int64_t v, Firing& at) const {
    EXPECT_EQ(static_cast<std::int64_t>(at.index), v);  // the token's own place in the stream
    at.declare(std::chrono::nanoseconds(v));
    at.count(1, static_cast<std::uint32_t>(v));
    return v * v;
  }
};

TEST(Burst, EachGivesTheKernelEveryTokensIndexAndAddsUpItsWork) {
  Each<Square> each{Square{}};
  Burst<std::int64_t> in;
  for (std::int64_t v = 12; v < 16; ++v) in.push_back(v);
  Firing at{3};  // the fourth burst of four: tokens 12 .. 15
  const Burst<std::int64_t> out = each(std::move(in), at);
  ASSERT_EQ(out.size, 4u);
  EXPECT_EQ(out[0], 144);
  EXPECT_EQ(out[3], 225);
  EXPECT_EQ(at.work.count(), 12 + 13 + 14 + 15);
  EXPECT_TRUE(at.counted);
  EXPECT_EQ(at.counts[0], 4u);
  EXPECT_EQ(at.counts[1], 54u);
}

// source -> (bursts of b) -> squares, replicated -> sink: the same squares in the same order
// for every burst and executor.
std::vector<std::int64_t> squares(std::size_t b, ExecutorKind exec, int threads, bool prioritise = false) {
  constexpr std::int64_t kTokens = 48;
  std::vector<std::int64_t> got;
  GraphBuilder g("bursts");
  auto& src = g.add<FnProcess>("source");
  auto& out = src.output<Burst<std::int64_t>>("out");
  src.body([&out, b]() -> Task {
    for (std::int64_t first = 0; first < kTokens; first += static_cast<std::int64_t>(b)) {
      Burst<std::int64_t> t;
      for (std::int64_t v = first; v < first + static_cast<std::int64_t>(b); ++v) t.push_back(v);
      co_await out.write(std::move(t));
    }
  });
  using Stage = Map<Burst<std::int64_t>, Burst<std::int64_t>, Each<Square>>;
  auto stage = replicate<Stage>(g, "square", 3, 2, "square", Each<Square>{Square{}});
  g.connect(out, stage.in, 2);
  auto& sink = g.add<FnProcess>("sink");
  auto& in = sink.input<Burst<std::int64_t>>("in");
  sink.body([&in, &got]() -> Task {
    while (auto t = co_await in.read())
      for (std::int64_t v : *t) got.push_back(v);
  });
  g.connect(stage.out, in, 2);
  if (prioritise) {
    g.set_priority(*stage.replicas[1], 9);
    g.set_priority(sink, 4);
  }
  Graph graph = std::move(g).build();
  RunOptions o;
  o.executor = exec;
  o.threads = threads;
  EXPECT_TRUE(run(graph, o).ok());
  return got;
}

TEST(Burst, APipelineInBurstsGivesWhatItGivesATokenAtATime) {
  const std::vector<std::int64_t> one = squares(1, ExecutorKind::sequential, 1);
  ASSERT_EQ(one.size(), 48u);
  for (std::size_t i = 0; i < one.size(); ++i) ASSERT_EQ(one[i], static_cast<std::int64_t>(i * i));
  for (std::size_t b : {2u, 4u, 6u, 8u}) {
    EXPECT_EQ(squares(b, ExecutorKind::sequential, 1), one) << "burst " << b;
    EXPECT_EQ(squares(b, ExecutorKind::tbb, 2), one) << "burst " << b;
  }
}

// A starter wakes `a` and then `b`, one token each, on one TBB thread: which runs first?
std::vector<std::string> first_served(unsigned priority_a, unsigned priority_b, bool priorities = true) {
  std::vector<std::string> order;
  std::mutex m;
  GraphBuilder g("priorities");
  auto& starter = g.add<FnProcess>("starter");
  auto& to_a = starter.output<int>("to_a");
  auto& to_b = starter.output<int>("to_b");
  starter.body([&to_a, &to_b]() -> Task {
    co_await to_a.write(1);
    co_await to_b.write(2);
  });
  auto& a = g.add<FnProcess>("a");
  auto& b = g.add<FnProcess>("b");
  In<int>& in_a = a.input<int>("in");
  In<int>& in_b = b.input<int>("in");
  const auto body = [&order, &m](In<int>& in, std::string name) {
    return [&in, &order, &m, name]() -> Task {
      while (auto v = co_await in.read()) {
        std::lock_guard lock(m);
        order.push_back(name);
      }
    };
  };
  a.body(body(in_a, "a"));
  b.body(body(in_b, "b"));
  g.set_priority(a, priority_a);
  g.set_priority(b, priority_b);
  g.connect(to_a, in_a, 1);
  g.connect(to_b, in_b, 1);
  Graph graph = std::move(g).build();
  RunOptions o;
  o.executor = ExecutorKind::tbb;
  o.threads = 1;
  o.priorities = priorities;
  EXPECT_TRUE(run(graph, o).ok());
  return order;
}

TEST(Priority, OfTwoRunnableProcessesTheHigherOneStartsFirst) {
  // `a` is woken first and `b` second: whichever TBB would take first on its own, the
  // priority decides.
  EXPECT_EQ(first_served(5, 0), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(first_served(0, 5), (std::vector<std::string>{"b", "a"}));
  EXPECT_EQ(first_served(3, 7), (std::vector<std::string>{"b", "a"}));
  EXPECT_EQ(first_served(7, 3), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(first_served(0, 0, true).size(), 2u);
  EXPECT_EQ(first_served(5, 0, false).size(), 2u);  // off: TBB's own order, both served
}

TEST(Priority, ChangesNoResult) {
  // The replicated squares with priorities on one replica and on the sink.
  const std::vector<std::int64_t> plain = squares(4, ExecutorKind::sequential, 1);
  for (int threads : {1, 2}) {
    EXPECT_EQ(squares(4, ExecutorKind::tbb, threads, true), plain);
    EXPECT_EQ(squares(1, ExecutorKind::tbb, threads, true), plain);
  }
}

}  // namespace
}  // namespace mcpl::test
