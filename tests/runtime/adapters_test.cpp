// The adapters (map, zip, gather, broadcast), the rates they declare and the graph's balance
// equations solved from them, checked against the tokens a run moves; and a graph run again.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "reconvergent.hpp"
#include "test_processes.hpp"

namespace mcpl::test {
namespace {

constexpr int kTokens = 30;

struct Doubler {
  std::int64_t operator()(std::int64_t v, Firing& at) const {
    EXPECT_EQ(static_cast<std::int64_t>(at.index), v);  // the token's place in the stage's stream
    return 2 * v;
  }
};
struct Sum {
  std::int64_t operator()(const std::vector<std::int64_t>& v, Firing&) const {
    std::int64_t s = 0;
    for (auto x : v) s += x;
    return s;
  }
};
struct Combine {  // a + 10 b + 100 c, an absent input counting as 7
  std::int64_t operator()(std::optional<std::int64_t>&& a, std::optional<std::int64_t>&& b, std::optional<std::int64_t>&& c, Firing&) const {
    return *a + 10 * b.value_or(7) + 100 * c.value_or(7);
  }
};

// source -> doubled (x3 replicas) -> fan (broadcast x2) -> sum (gather) -> zip(sum, -, source copy) -> sink
struct Pipeline {
  std::vector<std::int64_t> got;
  Graph graph;
  explicit Pipeline(std::size_t replicas) : graph(build(replicas)) {}
  Graph build(std::size_t replicas) {
    GraphBuilder b("adapters");
    auto& src = b.add<Counter<>>("source", kTokens);
    src.out.set_rate(Rate(1));
    auto& copy = b.add<Broadcast<std::int64_t>>("copy", "broadcast", std::vector<std::string>{"to_map", "to_zip"});
    b.connect(src.out, copy.in, 4);
    auto stage = replicate<Map<std::int64_t, std::int64_t, Doubler>>(b, "doubled", replicas, 2, "doubler", Doubler{});
    b.connect(*copy.outs[0], stage.in, 2);
    auto& fan = b.add<Broadcast<std::int64_t>>("fan", "broadcast", std::vector<std::string>{"a", "b"});
    b.connect(stage.out, fan.in, 2);
    auto& sum = b.add<Gather<std::int64_t, std::int64_t, Sum>>("sum", "gather", 2, "in", Sum{});
    b.connect(*fan.outs[0], *sum.ins[0], 2);
    b.connect(*fan.outs[1], *sum.ins[1], 2);
    using Z = Zip<std::int64_t, Combine, std::int64_t, std::int64_t, std::int64_t>;
    auto& zip = b.add<Z>("zip", "zip", std::array<std::string, 3>{"sum", "", "source"}, Combine{});
    b.connect(sum.out, zip.input<0>(), 2);
    b.connect(*copy.outs[1], zip.input<2>(), 8);
    auto& sink = b.add<Collector<>>("sink", &got);
    sink.in.set_rate(Rate(1));
    b.connect(zip.out, sink.in, 2);
    return std::move(b).build();
  }
};

class Adapters : public testing::TestWithParam<ExecCase> {};

TEST_P(Adapters, ComputeInOrderWithReplicasAndAnAbsentZipInput) {
  Pipeline p(3);
  ASSERT_TRUE(run(p.graph, GetParam().options()).ok());
  ASSERT_EQ(p.got.size(), static_cast<std::size_t>(kTokens));
  for (std::int64_t i = 0; i < kTokens; ++i) EXPECT_EQ(p.got[static_cast<std::size_t>(i)], 4 * i + 70 + 100 * i) << "token " << i;
}

// The balance equations from the declared rates, against the tokens the run moved: every channel
// carries tokens_per_iteration x iterations, one iteration being one source token here.
TEST_P(Adapters, DeclaredRatesPredictEveryChannelsTokens) {
  Pipeline p(3);
  const GraphRates rates = rates_of(p.graph);
  ASSERT_TRUE(rates.consistent) << rates.problem;
  const RunResult r = run(p.graph, GetParam().options());
  ASSERT_TRUE(r.ok());
  for (std::size_t c = 0; c < p.graph.channels().size(); ++c) {
    const ChannelBase& ch = *p.graph.channels()[c];
    ASSERT_TRUE(rates.tokens[c].declared()) << ch.name();
    EXPECT_DOUBLE_EQ(static_cast<double>(r.profile.channel(ch.name()).tokens), rates.tokens[c].value() * kTokens) << ch.name();
  }
  // A replica of three sees a third of the stream; distribute fires once per token.
  EXPECT_EQ(rates.tokens[static_cast<std::size_t>(p.graph.channel_at("doubled/distribute.out1").index())].str(), "1/3");
  EXPECT_EQ(rates.firings[static_cast<std::size_t>(p.graph.process("doubled/2").index())].str(), "1/3");
  // The description carries them.
  const auto j = nlohmann::json::parse(describe_json(p.graph));
  EXPECT_TRUE(j["rates"]["consistent"].get<bool>());
  bool seen = false;
  for (const auto& c : j["channels"])
    if (c["from"] == "doubled/collect.out") {
      EXPECT_EQ(c["tokens_per_iteration"], "1");
      seen = true;
    }
  EXPECT_TRUE(seen);
}

// A graph runs again as it ran the first time: same outputs, same token counts, on any
// executor after any other.
TEST_P(Adapters, AGraphRunsAgainFromItsBuiltState) {
  Pipeline p(2);
  for (int k = 0; k < 3; ++k) {
    p.got.clear();
    RunOptions o = GetParam().options();
    if (k == 1) {  // the second run on the other executor (on the wall clock, which tbb needs)
      o.executor = o.executor == ExecutorKind::tbb ? ExecutorKind::sequential : ExecutorKind::tbb;
      o.clock = ClockKind::wall;
    }
    const RunResult r = run(p.graph, o);
    ASSERT_TRUE(r.ok()) << "run " << k;
    ASSERT_EQ(p.got.size(), static_cast<std::size_t>(kTokens)) << "run " << k;
    EXPECT_EQ(p.got.back(), 4 * (kTokens - 1) + 70 + 100 * (kTokens - 1));
    EXPECT_EQ(r.profile.channel("source.out -> copy.in").tokens, static_cast<std::uint64_t>(kTokens)) << "run " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Executors, Adapters, testing::ValuesIn(all_executors_and_virtual()), exec_name);

// A deadlocked run leaves tokens behind and a grown run a deeper channel: the next run starts
// from the built depths with empty channels, and deadlocks the same way again.
TEST(Rerun, AfterADeadlockAndAfterGrowingAChannel) {
  std::vector<int> got;
  Graph g = reconvergent({K - 1, 1, 1}, &got);
  for (int k = 0; k < 2; ++k) {
    const RunResult r = run(g, {});
    ASSERT_EQ(r.status, RunStatus::deadlocked) << "run " << k;
    EXPECT_EQ(r.profile.channel("fork.short -> join.short").high_water, static_cast<std::size_t>(K - 1)) << "run " << k;
  }
  RunOptions grow;
  grow.grow_full_channels = true;
  ASSERT_TRUE(run(g, grow).ok());
  EXPECT_EQ(g.channel("fork.short -> join.short").depth(), static_cast<std::size_t>(K));
  got.clear();
  const RunResult again = run(g, {});
  EXPECT_EQ(again.status, RunStatus::deadlocked) << "the grown depth must not carry over";
  EXPECT_EQ(g.channel("fork.short -> join.short").depth(), static_cast<std::size_t>(K - 1));
}

// Rates that contradict each other: a process that writes two tokens per firing joined with the
// one-per-firing path it forked from.
struct TwoPerToken : Process {
  In<std::int64_t> in{this, "in"};
  Out<std::int64_t> out{this, "out"};
  TwoPerToken() {
    in.set_rate(Rate(1));
    out.set_rate(Rate(2));
  }
  Task run() override {
    while (auto v = co_await in.read()) {
      co_await out.write(*v);
      co_await out.write(*v);
    }
  }
};

TEST(Rates, ContradictionsNameTheChannel) {
  GraphBuilder b("contradiction");
  auto& src = b.add<Counter<>>("source", 4);
  src.out.set_rate(Rate(1));
  auto& copy = b.add<Broadcast<std::int64_t>>("copy", "broadcast", std::vector<std::string>{"a", "b"});
  b.connect(src.out, copy.in);
  auto& twice = b.add<TwoPerToken>("twice");
  b.connect(*copy.outs[0], twice.in);
  auto& sum = b.add<Gather<std::int64_t, std::int64_t, Sum>>("sum", "gather", 2, "in", Sum{});
  b.connect(twice.out, *sum.ins[0]);
  b.connect(*copy.outs[1], *sum.ins[1]);
  std::vector<std::int64_t> got;
  auto& sink = b.add<Collector<>>("sink", &got);
  b.connect(sum.out, sink.in);
  Graph g = std::move(b).build();
  const GraphRates r = rates_of(g);
  EXPECT_FALSE(r.consistent);
  EXPECT_NE(r.problem.find("'sum'"), std::string::npos) << r.problem;
  EXPECT_NE(r.problem.find("channel '"), std::string::npos) << r.problem;
  // The sink declares nothing: its channel's rate is unknown, not guessed.
  EXPECT_FALSE(r.tokens[static_cast<std::size_t>(g.channel_at("sink.in").index())].declared());
  const auto j = nlohmann::json::parse(describe_json(g));
  EXPECT_FALSE(j["rates"]["consistent"].get<bool>());
  EXPECT_TRUE(j["rates"].contains("problem"));
}

}  // namespace
}  // namespace mcpl::test
