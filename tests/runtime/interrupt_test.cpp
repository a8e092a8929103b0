// A stop requested while a graph runs (Ctrl-C: runtime/interrupt.hpp): on every executor the run
// ends with Interrupted, not as a failure of the process that saw it, every body is unwound, and
// the same graph runs to completion again once the request is cleared.
#include <gtest/gtest.h>

#include <atomic>

#include "test_processes.hpp"

namespace mcpl::test {
namespace {

struct Alive {  // counts the bodies not yet unwound (bodies run on several threads)
  std::atomic<int>* n;
  explicit Alive(std::atomic<int>* c) : n(c) { ++*n; }
  ~Alive() { --*n; }
  Alive(const Alive&) = delete;
  Alive& operator=(const Alive&) = delete;
};

class Interrupt : public ::testing::TestWithParam<ExecCase> {};

TEST_P(Interrupt, EndsTheRunUnwindsEveryBodyAndTheGraphRunsAgain) {
  std::atomic<int> alive{0};
  bool stop_at_50 = true;
  std::vector<std::int64_t> got;
  GraphBuilder b("interrupted");
  auto& src = b.add<FnProcess>("source");
  auto& out = src.output<std::int64_t>("out");
  src.body([&]() -> Task {
    Alive a(&alive);
    for (std::int64_t i = 0; i < 1000; ++i) {
      if (i == 50 && stop_at_50) request_stop();  // as the signal handler does, from anywhere
      co_await out.write(i);
    }
  });
  auto& mid = b.add<FnProcess>("middle");
  auto& in = mid.input<std::int64_t>("in");
  auto& fwd = mid.output<std::int64_t>("out");
  mid.body([&]() -> Task {
    Alive a(&alive);
    while (auto v = co_await in.read()) co_await fwd.write(*v);
  });
  auto& sink = b.add<Collector<>>("sink", &got);
  b.connect(out, in, 4);
  b.connect(fwd, sink.in, 4);
  Graph g = std::move(b).build();
  clear_stop();
  EXPECT_THROW((void)run(g, GetParam().options()), Interrupted);
  clear_stop();
  EXPECT_EQ(alive, 0);
  EXPECT_LT(got.size(), 1000u);
  got.clear();
  stop_at_50 = false;
  const RunResult r = run(g, GetParam().options());
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(got.size(), 1000u);
  EXPECT_EQ(alive, 0);
}

INSTANTIATE_TEST_SUITE_P(Executors, Interrupt, ::testing::ValuesIn(all_executors_and_virtual()), exec_name);

TEST(Interrupt, ALongLoopStopsBetweenItsSteps) {
  clear_stop();
  EXPECT_NO_THROW(throw_if_stopped());
  request_stop();
  EXPECT_TRUE(stop_requested());
  EXPECT_THROW(throw_if_stopped(), Interrupted);
  clear_stop();
  EXPECT_FALSE(stop_requested());
}

}  // namespace
}  // namespace mcpl::test
