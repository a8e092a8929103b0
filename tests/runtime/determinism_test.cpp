// Kahn determinism, bit for bit: a graph with randomness, fan-out, fan-in and replication gives
// the same output on both executors, at every thread count, at every replication factor and
// every channel depth, and a different output for a different seed.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>

#include "test_processes.hpp"

namespace mcpl::test {
namespace {

struct Sample {
  double x = 0;
  std::uint64_t id = 0;
};

struct Generator : Process {
  Out<Sample> out{this, "out"};
  int n;
  explicit Generator(int count) : n(count) {}
  Task run() override {
    for (int i = 0; i < n; ++i) co_await out.write(Sample{rng().normal(), static_cast<std::uint64_t>(i)});
  }
};

struct Fork : Process {
  In<Sample> in{this, "in"};
  Out<Sample> a{this, "a"};
  Out<Sample> b{this, "b"};
  Task run() override {
    while (auto s = co_await in.read()) {
      co_await a.write(*s);
      co_await b.write(*s);
    }
  }
};

// A replicable per-token stage: draws from the token's own stream, and does an uneven amount
// of work so that replicas finish out of order under TBB.
struct Noise : Process {
  In<Sample> in{this, "in"};
  Out<Sample> out{this, "out"};
  Task run() override {
    while (auto s = co_await in.read()) {
      Rng r = rng_at(in.index());
      double acc = s->x;
      const int work = static_cast<int>(r.below(2000));
      for (int k = 0; k < work; ++k) acc = acc * 0.999999 + 1e-9 * k;
      co_await out.write(Sample{acc + 0.1 * r.normal(), s->id});
    }
  }
};

// A stateful stage on the process's own stream.
struct Walk : Process {
  In<Sample> in{this, "in"};
  Out<Sample> out{this, "out"};
  Task run() override {
    double state = 0;
    while (auto s = co_await in.read()) {
      state = 0.9 * state + s->x * rng().uniform(-1, 1);
      co_await out.write(Sample{state, s->id});
    }
  }
};

struct Join : Process {
  In<Sample> a{this, "a"};
  In<Sample> b{this, "b"};
  Out<Sample> out{this, "out"};
  Task run() override {
    for (;;) {
      auto x = co_await a.read();
      auto y = co_await b.read();
      if (!x || !y) break;
      if (x->id != y->id) throw std::runtime_error("join: streams out of step");
      co_await out.write(Sample{x->x * 0.5 + y->x, x->id});
    }
  }
};

struct Hasher : Process {
  In<Sample> in{this, "in"};
  std::uint64_t* result;
  std::uint64_t* count;
  Hasher(std::uint64_t* r, std::uint64_t* c) : result(r), count(c) {}
  Task run() override {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    while (auto s = co_await in.read()) {
      const std::uint64_t bits = std::bit_cast<std::uint64_t>(s->x);
      h = mix_keys(h, bits ^ (s->id << 1));
      ++*count;
    }
    *result = h;
  }
};

struct Outcome {
  std::uint64_t hash = 0, count = 0;
};

Outcome run_case(const ExecCase& e, std::size_t replicas, std::size_t depth, std::uint64_t seed) {
  GraphBuilder b("determinism");
  Outcome o;
  auto& gen = b.add<Generator>("gen", 600);
  auto& fork = b.add<Fork>("fork");
  auto noise = replicate<Noise>(b, "noise", replicas, depth);
  auto& walk = b.add<Walk>("walk");
  auto& join = b.add<Join>("join");
  auto& hash = b.add<Hasher>("hash", &o.hash, &o.count);
  b.connect(gen.out, fork.in, depth);
  b.connect(fork.a, noise.in, depth);
  b.connect(fork.b, walk.in, depth + 3);
  b.connect(noise.out, join.a, depth);
  b.connect(walk.out, join.b, depth);
  b.connect(join.out, hash.in, depth);
  Graph g = std::move(b).build();
  RunOptions opt = e.options();
  opt.seed = seed;
  auto r = run(g, opt);
  EXPECT_TRUE(r.ok()) << (r.deadlock ? r.deadlock->message : "");
  return o;
}

TEST(Determinism, EveryExecutorThreadCountReplicationAndDepthGivesTheSameBits) {
  const Outcome ref = run_case({ExecutorKind::sequential, 1}, 1, 2, 42);
  ASSERT_EQ(ref.count, 600u);
  for (const ExecCase& e : all_executors())
    for (std::size_t k : {1u, 2u, 3u, 5u})
      for (std::size_t depth : {1u, 2u, 16u}) {
        const Outcome o = run_case(e, k, depth, 42);
        EXPECT_EQ(o.count, ref.count) << e.label() << " k=" << k << " depth=" << depth;
        EXPECT_EQ(o.hash, ref.hash) << e.label() << " k=" << k << " depth=" << depth;
      }
}

TEST(Determinism, RepeatedTbbRunsAgree) {
  const Outcome ref = run_case({ExecutorKind::sequential, 1}, 1, 2, 7);
  for (int rep = 0; rep < 10; ++rep) EXPECT_EQ(run_case({ExecutorKind::tbb, 2}, 4, 1, 7).hash, ref.hash) << "repetition " << rep;
}

TEST(Determinism, TheSeedChangesTheOutput) {
  EXPECT_NE(run_case({ExecutorKind::sequential, 1}, 1, 2, 1).hash, run_case({ExecutorKind::sequential, 1}, 1, 2, 2).hash);
}

TEST(Replicate, NamesItsProcessesAndPreservesOrder) {
  GraphBuilder b("rep");
  std::vector<std::int64_t> got;
  auto& src = b.add<Counter<>>("src", 100);
  auto stage = replicate<PassThrough<>>(b, "stage", 3, 2);
  auto& dst = b.add<Collector<>>("dst", &got);
  b.connect(src.out, stage.in);
  b.connect(stage.out, dst.in);
  ASSERT_EQ(stage.replicas.size(), 3u);
  Graph g = std::move(b).build();
  for (const char* name : {"stage/distribute", "stage/0", "stage/1", "stage/2", "stage/collect"}) EXPECT_NO_THROW(g.process(name));
  RunOptions o;
  o.executor = ExecutorKind::tbb;
  o.threads = 2;
  ASSERT_TRUE(run(g, o).ok());
  ASSERT_EQ(got.size(), 100u);
  for (std::int64_t i = 0; i < 100; ++i) EXPECT_EQ(got[static_cast<std::size_t>(i)], i);
}

TEST(Replicate, RejectsZeroReplicas) {
  GraphBuilder b("rep0");
  EXPECT_THROW(replicate<PassThrough<>>(b, "stage", 0, 2), GraphError);
}

}  // namespace
}  // namespace mcpl::test
