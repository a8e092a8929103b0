// Channel semantics: FIFO order, the depth bound, close and drain, end of stream,
// non-blocking calls, write after close, nested tasks.
#include <gtest/gtest.h>

#include "test_processes.hpp"

namespace mcpl::test {
namespace {

class ChannelTest : public testing::TestWithParam<ExecCase> {};

TEST_P(ChannelTest, DeliversEveryTokenInOrderAndNeverExceedsDepth) {
  for (std::size_t depth : {1u, 2u, 3u, 7u, 64u}) {
    GraphBuilder b("fifo");
    std::vector<std::int64_t> got;
    auto& src = b.add<Counter<>>("src", 10'000);
    auto& dst = b.add<Collector<>>("dst", &got);
    b.connect(src.out, dst.in, depth);
    Graph g = std::move(b).build();
    auto r = run(g, GetParam().options());
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(got.size(), 10'000u);
    for (std::int64_t i = 0; i < 10'000; ++i) ASSERT_EQ(got[static_cast<std::size_t>(i)], i);
    const auto& c = r.profile.channels.at(0);
    EXPECT_EQ(c.tokens, 10'000u);
    EXPECT_LE(c.high_water, depth) << "depth " << depth;
    EXPECT_GE(c.high_water, 1u);
    EXPECT_LE(c.mean_occupancy, static_cast<double>(depth));
  }
}

TEST_P(ChannelTest, ReaderDrainsWhatIsLeftAfterCloseThenSeesEndOfStream) {
  GraphBuilder b("drain");
  std::vector<int> got;
  int reads_after_eos = 0;
  auto& w = b.add<FnProcess>("w");
  auto& out = w.output<int>("out");
  w.body([&]() -> Task {
    for (int i = 0; i < 5; ++i) co_await out.write(i);
    out.close();
    co_return;
  });
  auto& r = b.add<FnProcess>("r");
  auto& in = r.input<int>("in");
  r.body([&]() -> Task {
    while (auto v = co_await in.read()) got.push_back(*v);
    // End of stream is sticky.
    for (int i = 0; i < 3; ++i)
      if (!(co_await in.read())) ++reads_after_eos;
    EXPECT_TRUE(in.eos());
  });
  b.connect(out, in, 8);
  Graph g = std::move(b).build();
  ASSERT_TRUE(run(g, GetParam().options()).ok());
  EXPECT_EQ(got, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(reads_after_eos, 3);
}

TEST_P(ChannelTest, OutputsAreClosedWhenTheBodyReturns) {
  GraphBuilder b("autoclose");
  std::vector<std::int64_t> got;
  auto& src = b.add<Counter<>>("src", 3);
  auto& mid = b.add<PassThrough<>>("mid");
  auto& dst = b.add<Collector<>>("dst", &got);
  b.connect(src.out, mid.in);
  b.connect(mid.out, dst.in);
  Graph g = std::move(b).build();
  ASSERT_TRUE(run(g, GetParam().options()).ok());
  EXPECT_EQ(got.size(), 3u);
}

TEST_P(ChannelTest, WriteAfterCloseFailsTheRunNamingThePort) {
  GraphBuilder b("late");
  auto& w = b.add<FnProcess>("writer");
  auto& out = w.output<int>("out");
  w.body([&]() -> Task {
    co_await out.write(1);
    out.close();
    co_await out.write(2);
  });
  std::vector<int> got;
  auto& r = b.add<FnProcess>("reader");
  auto& in = r.input<int>("in");
  r.body([&]() -> Task {
    while (auto v = co_await in.read()) got.push_back(*v);
  });
  b.connect(out, in, 4);
  Graph g = std::move(b).build();
  try {
    (void)run(g, GetParam().options());
    FAIL() << "expected ProcessFailure";
  } catch (const ProcessFailure& f) {
    EXPECT_EQ(f.process(), "writer");
    EXPECT_NE(std::string(f.what()).find("writer.out"), std::string::npos) << f.what();
    EXPECT_NE(std::string(f.what()).find("after it was closed"), std::string::npos) << f.what();
  }
}

TEST_P(ChannelTest, NonBlockingCallsReportFullAndEmpty) {
  GraphBuilder b("nb");
  int accepted = 0, rejected = 0;
  std::vector<int> got;
  auto& w = b.add<FnProcess>("w");
  auto& out = w.output<int>("out");
  auto& go = w.output<int>("go");
  auto& r = b.add<FnProcess>("r");
  auto& in = r.input<int>("in");
  auto& go_in = r.input<int>("go");
  auto& ack = r.output<int>("ack");
  auto& ack_in = w.input<int>("ack");
  w.body([&]() -> Task {
    // Depth 2: the third non-blocking write must be refused. The reader starts only on "go", so
    // on a parallel executor it cannot drain a slot between the writes.
    for (int i = 0; i < 3; ++i) (out.write_nb(i) ? accepted : rejected)++;
    EXPECT_TRUE(out.full());
    co_await go.write(1);
    co_await ack_in.read();  // the reader has drained
    EXPECT_FALSE(out.full());
  });
  r.body([&]() -> Task {
    co_await go_in.read();
    while (got.size() < 2) {
      if (auto v = in.read_nb()) got.push_back(*v);
      else co_await r.yield();
    }
    EXPECT_FALSE(in.read_nb().has_value());
    co_await ack.write(1);
    EXPECT_FALSE(co_await in.read());  // closed when w returns
  });
  b.connect(out, in, 2);
  b.connect(go, go_in, 1);
  b.connect(ack, ack_in, 1);
  Graph g = std::move(b).build();
  ASSERT_TRUE(run(g, GetParam().options()).ok());
  EXPECT_EQ(accepted, 2);
  EXPECT_EQ(rejected, 1);
  EXPECT_EQ(got, (std::vector<int>{0, 1}));
}

// A helper coroutine that reads two tokens: its waits suspend the whole process.
Task read_pair(In<int>& in, std::vector<int>& into) {
  for (int k = 0; k < 2; ++k)
    if (auto v = co_await in.read()) into.push_back(*v);
}

TEST_P(ChannelTest, NestedTasksSuspendTheProcess) {
  GraphBuilder b("nested");
  std::vector<int> got;
  auto& w = b.add<FnProcess>("w");
  auto& out = w.output<int>("out");
  w.body([&]() -> Task {
    for (int i = 0; i < 10; ++i) co_await out.write(i);
  });
  auto& r = b.add<FnProcess>("r");
  auto& in = r.input<int>("in");
  r.body([&]() -> Task {
    for (int k = 0; k < 5; ++k) co_await read_pair(in, got);
  });
  b.connect(out, in, 1);
  Graph g = std::move(b).build();
  ASSERT_TRUE(run(g, GetParam().options()).ok());
  ASSERT_EQ(got.size(), 10u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(got[static_cast<std::size_t>(i)], i);
}

TEST_P(ChannelTest, MoveOnlyTokensTravel) {
  GraphBuilder b("moveonly");
  int sum = 0;
  auto& w = b.add<FnProcess>("w");
  auto& out = w.output<std::unique_ptr<int>>("out");
  w.body([&]() -> Task {
    for (int i = 1; i <= 4; ++i) co_await out.write(std::make_unique<int>(i));
  });
  auto& r = b.add<FnProcess>("r");
  auto& in = r.input<std::unique_ptr<int>>("in");
  r.body([&]() -> Task {
    while (auto v = co_await in.read()) sum += **v;
  });
  b.connect(out, in, 2);
  Graph g = std::move(b).build();
  ASSERT_TRUE(run(g, GetParam().options()).ok());
  EXPECT_EQ(sum, 10);
}

TEST(Graph, RunsAgainWithTheSameTokens) {
  GraphBuilder b("again");
  std::vector<std::int64_t> got;
  auto& src = b.add<Counter<>>("src", 2);
  auto& dst = b.add<Collector<>>("dst", &got);
  b.connect(src.out, dst.in);
  Graph g = std::move(b).build();
  ASSERT_TRUE(run(g).ok());
  EXPECT_TRUE(g.has_run());
  const RunResult again = run(g);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(got, (std::vector<std::int64_t>{0, 1, 0, 1}));
  EXPECT_EQ(again.profile.channel("src.out -> dst.in").tokens, 2u);  // this run's, not both
}

INSTANTIATE_TEST_SUITE_P(Executors, ChannelTest, testing::ValuesIn(all_executors()), exec_name);

}  // namespace
}  // namespace mcpl::test
