#pragma once
// Small processes the runtime tests build graphs from.
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "mcpl/runtime.hpp"

namespace mcpl::test {

// Busy-waits on the wall clock, inside a stretch that must not suspend.
inline void spin_for(std::chrono::nanoseconds d) {
  const auto until = std::chrono::steady_clock::now() + d;
  while (std::chrono::steady_clock::now() < until) {
  }
}

// The processes declare their cost with `co_await work_for(d)`: d of virtual time under the
// virtual clock (exact), d of busy CPU time on the wall clock.

template <class T = std::int64_t>
struct Counter : Process {
  Out<T> out{this, "out"};
  std::int64_t n;
  std::chrono::nanoseconds per_token{0};
  explicit Counter(std::int64_t count, std::chrono::nanoseconds cost = {}) : n(count), per_token(cost) {}
  Task run() override {
    for (std::int64_t i = 0; i < n; ++i) {
      co_await work_for(per_token);
      co_await out.write(static_cast<T>(i));
    }
  }
};

template <class T = std::int64_t>
struct Collector : Process {
  In<T> in{this, "in"};
  std::vector<T>* sink;
  std::chrono::nanoseconds per_token{0};
  explicit Collector(std::vector<T>* s, std::chrono::nanoseconds cost = {}) : sink(s), per_token(cost) {}
  Task run() override {
    while (auto v = co_await in.read()) {
      co_await work_for(per_token);
      sink->push_back(*v);
    }
  }
};

template <class T = std::int64_t>
struct PassThrough : Process {
  In<T> in{this, "in"};
  Out<T> out{this, "out"};
  Task run() override {
    while (auto v = co_await in.read()) co_await out.write(std::move(*v));
  }
};

// A pass-through stage that busy-works for a fixed time per token (a per-token map, so it can be
// replicated).
struct Work : Process {
  In<std::int64_t> in{this, "in"};
  Out<std::int64_t> out{this, "out"};
  std::chrono::nanoseconds per_token;
  explicit Work(std::chrono::nanoseconds cost) : per_token(cost) {}
  std::string kind() const override { return "work"; }
  Task run() override {
    while (auto v = co_await in.read()) {
      co_await work_for(per_token);
      std::int64_t x = *v;
      co_await out.write(std::move(x));
    }
  }
};

// producer -> consumer, each busy `produce` / `consume` per token, n tokens through a channel of
// `depth`; checks every token arrived.
inline RunResult pair_run(std::chrono::nanoseconds produce, std::chrono::nanoseconds consume, int n, std::size_t depth,
                          const RunOptions& o) {
  GraphBuilder b("pair");
  std::vector<std::int64_t> got;
  auto& src = b.add<Counter<>>("producer", n, produce);
  auto& dst = b.add<Collector<>>("consumer", &got, consume);
  b.connect(src.out, dst.in, depth);
  Graph g = std::move(b).build();
  RunResult r = run(g, o);
  EXPECT_EQ(got.size(), static_cast<std::size_t>(n));
  return r;
}

// The executors every behaviour is checked on.
struct ExecCase {
  ExecutorKind kind;
  int threads;
  std::string label() const {
    if (clock == ClockKind::virtual_time) return "virtual";
    return kind == ExecutorKind::sequential ? "sequential" : "tbb" + std::to_string(threads);
  }
  RunOptions options() const {
    RunOptions o;
    o.executor = kind;
    o.threads = threads;
    o.clock = clock;
    return o;
  }
  ClockKind clock = ClockKind::wall;
};
inline std::vector<ExecCase> all_executors() {
  return {{ExecutorKind::sequential, 1}, {ExecutorKind::tbb, 1}, {ExecutorKind::tbb, 2}, {ExecutorKind::tbb, 4}};
}
// The same, and the sequential executor in virtual time.
inline std::vector<ExecCase> all_executors_and_virtual() {
  auto v = all_executors();
  v.push_back({ExecutorKind::sequential, 1, ClockKind::virtual_time});
  return v;
}
inline std::string exec_name(const testing::TestParamInfo<ExecCase>& i) { return i.param.label(); }

}  // namespace mcpl::test
