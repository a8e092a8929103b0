// An exception in one body stops the whole graph: every other body is unwound, nothing keeps
// running, and run() rethrows naming the process.
#include <gtest/gtest.h>

#include <atomic>

#include "test_processes.hpp"

namespace mcpl::test {
namespace {

std::atomic<int> alive{0};     // bodies whose frame is still alive
std::atomic<int> running{0};   // bodies inside a slice right now
struct Guard {
  Guard() { ++alive; }
  ~Guard() { --alive; }
};

struct Stage : Process {
  In<int> in{this, "in"};
  Out<int> out{this, "out"};
  int fail_at;
  explicit Stage(int f) : fail_at(f) {}
  Task run() override {
    Guard g;
    int seen = 0;
    while (auto v = co_await in.read()) {
      ++running;
      spin_for(std::chrono::microseconds(5));
      --running;
      if (++seen == fail_at) throw std::runtime_error("boom at token " + std::to_string(seen));
      co_await out.write(*v);
    }
  }
};
struct Source : Process {
  Out<int> out{this, "out"};
  Task run() override {
    Guard g;
    for (int i = 0;; ++i) co_await out.write(i);  // endless: only cancellation stops it
  }
};
struct Sink : Process {
  In<int> in{this, "in"};
  Task run() override {
    Guard g;
    while (co_await in.read()) {
    }
  }
};

class Failure : public testing::TestWithParam<ExecCase> {};

TEST_P(Failure, StopsTheGraphUnwindsEveryBodyAndNamesTheProcess) {
  for (int fail_at : {1, 50}) {
    {
      GraphBuilder b("failing");
      auto& src = b.add<Source>("src");
      auto& s1 = b.add<Stage>("s1", -1);
      auto& s2 = b.add<Stage>("bad", fail_at);
      auto& s3 = b.add<Stage>("s3", -1);
      auto& snk = b.add<Sink>("sink");
      b.connect(src.out, s1.in, 4);
      b.connect(s1.out, s2.in, 4);
      b.connect(s2.out, s3.in, 4);
      b.connect(s3.out, snk.in, 4);
      Graph g = std::move(b).build();
      try {
        (void)run(g, GetParam().options());
        FAIL() << "expected ProcessFailure";
      } catch (const ProcessFailure& f) {
        EXPECT_EQ(f.process(), "bad");
        EXPECT_EQ(std::string(f.what()), "process 'bad' failed: boom at token " + std::to_string(fail_at));
        EXPECT_THROW(f.rethrow_cause(), std::runtime_error);
      }
      EXPECT_EQ(running.load(), 0);
      EXPECT_EQ(alive.load(), 0) << "a body was left suspended";
    }
  }
}

TEST_P(Failure, AFailureInTheFirstProcessIsReported) {
  GraphBuilder b("first");
  auto& p = b.add<FnProcess>("thrower");
  auto& out = p.output<int>("out");
  p.body([&]() -> Task {
    throw std::invalid_argument("bad configuration");
    co_await out.write(0);
  });
  auto& s = b.add<Sink>("sink");
  b.connect(out, s.in);
  Graph g = std::move(b).build();
  try {
    (void)run(g, GetParam().options());
    FAIL();
  } catch (const ProcessFailure& f) {
    EXPECT_EQ(f.process(), "thrower");
    EXPECT_NE(std::string(f.what()).find("bad configuration"), std::string::npos);
  }
  EXPECT_EQ(alive.load(), 0);
}

INSTANTIATE_TEST_SUITE_P(Executors, Failure, testing::ValuesIn(all_executors()), exec_name);

}  // namespace
}  // namespace mcpl::test
