// A record rewritten for another replica count predicts the run at that count exactly: in
// virtual time the rewritten record of a run at k replicas replays to the makespan of a real run
// at k' replicas, with the processes and channels that run has, for both shapes of stage.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "test_processes.hpp"

namespace mcpl::test {
namespace {

using std::chrono::microseconds;

RunOptions recorded_virtual() {
  RunOptions o;
  o.clock = ClockKind::virtual_time;
  o.record_service = true;
  return o;
}

std::uint64_t unbounded_makespan(const ServiceRecord& r) {
  const ReplayResult rr = replay(r, std::vector<std::size_t>(r.channels.size(), kUnboundedDepth));
  EXPECT_FALSE(rr.deadlocked) << rr.message;
  return rr.makespan_ns;
}

std::set<std::string> names(const std::vector<std::string>& v) { return {v.begin(), v.end()}; }
std::set<std::string> channel_names(const ServiceRecord& r) {
  std::set<std::string> s;
  for (const auto& c : r.channels) s.insert(c.name);
  return s;
}

// source (3 us a token) -> s (k replicas of 30 us a token) -> sink (2 us a token).
ServiceRecord pipeline_record(std::size_t k, std::size_t depth = 1024) {
  GraphBuilder b("pipe");
  std::vector<std::int64_t> got;
  auto& src = b.add<Counter<>>("source", 40, microseconds(3));
  auto s = replicate<Work>(b, "s", k, depth, std::chrono::nanoseconds(microseconds(30)));
  auto& dst = b.add<Collector<>>("sink", &got, microseconds(2));
  b.connect(src.out, s.in, depth);
  b.connect(s.out, dst.in, depth);
  Graph g = std::move(b).build();
  RunResult r = run(g, recorded_virtual());
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(got.size(), 40u);
  return std::move(*r.service);
}

TEST(RecordReplicas, ARoundRobinStagesRecordPredictsEveryCount) {
  for (std::size_t from : {1u, 3u, 5u}) {
    const ServiceRecord rec = pipeline_record(from);
    EXPECT_EQ(replicas_in_record(rec, "s", StageShape::round_robin), from);
    for (std::size_t to : {1u, 2u, 3u, 5u, 7u}) {
      SCOPED_TRACE("from " + std::to_string(from) + " to " + std::to_string(to));
      const ServiceRecord real = pipeline_record(to);
      const ServiceRecord predicted = with_replicas(rec, "s", StageShape::round_robin, to);
      EXPECT_EQ(unbounded_makespan(predicted), unbounded_makespan(real));
      EXPECT_EQ(names(predicted.processes), names(real.processes));
      EXPECT_EQ(channel_names(predicted), channel_names(real));
      EXPECT_EQ(replicas_in_record(predicted, "s", StageShape::round_robin), to);
    }
  }
}

// The rewritten record also replays at finite depths as the real run at that count does.
TEST(RecordReplicas, FiniteDepthsToo) {
  const ServiceRecord rec = pipeline_record(1, 2);
  const ServiceRecord real = pipeline_record(4, 2);
  const ServiceRecord predicted = with_replicas(rec, "s", StageShape::round_robin, 4);
  const auto at_depths = [](const ServiceRecord& r) {
    std::vector<std::size_t> d;
    for (const auto& c : r.channels) d.push_back(c.depth);
    return replay(r, d).makespan_ns;
  };
  EXPECT_EQ(at_depths(predicted), at_depths(real));
}

// A split stage: a feeder writes each job to every core, each core does 1/P of the job's work,
// a drain reads each core's share in turn.
struct Feeder : Process {
  std::vector<std::unique_ptr<Out<int>>> cores;
  explicit Feeder(int p) {
    for (int c = 0; c < p; ++c) cores.push_back(std::make_unique<Out<int>>(this, "core" + std::to_string(c)));
  }
  Task run() override {
    for (int j = 0; j < 30; ++j) {
      co_await work_for(microseconds(5));
      for (auto& c : cores) co_await c->write(j);
    }
  }
};
struct Core : Process {
  In<int> in{this, "in"};
  Out<int> out{this, "out"};
  std::chrono::nanoseconds share;
  explicit Core(std::chrono::nanoseconds s) : share(s) {}
  Task run() override {
    while (auto j = co_await in.read()) {
      co_await work_for(share);
      co_await out.write(*j);
    }
  }
};
struct Drain : Process {
  std::vector<std::unique_ptr<In<int>>> cores;
  explicit Drain(int p) {
    for (int c = 0; c < p; ++c) cores.push_back(std::make_unique<In<int>>(this, "core" + std::to_string(c)));
  }
  Task run() override {
    for (;;) {
      for (auto& c : cores)
        if (!co_await c->read()) co_return;
      co_await work_for(microseconds(4));
    }
  }
};

ServiceRecord split_record(int p) {
  GraphBuilder b("split");
  auto& f = b.add<Feeder>("feeder", p);
  auto& d = b.add<Drain>("drain", p);
  for (int c = 0; c < p; ++c) {
    auto& core = b.add<Core>("cores/" + std::to_string(c), std::chrono::nanoseconds(microseconds(120 / p)));
    b.connect(*f.cores[static_cast<std::size_t>(c)], core.in, 8);
    b.connect(core.out, *d.cores[static_cast<std::size_t>(c)], 8);
  }
  Graph g = std::move(b).build();
  RunResult r = run(g, recorded_virtual());
  EXPECT_TRUE(r.ok());
  return std::move(*r.service);
}

TEST(RecordReplicas, ASplitStagesRecordPredictsEveryCount) {
  for (int from : {1, 3}) {
    const ServiceRecord rec = split_record(from);
    for (int to : {1, 2, 3, 4, 6}) {
      SCOPED_TRACE("from " + std::to_string(from) + " to " + std::to_string(to));
      const ServiceRecord real = split_record(to);
      const ServiceRecord predicted = with_replicas(rec, "cores", StageShape::split, static_cast<std::size_t>(to));
      EXPECT_EQ(unbounded_makespan(predicted), unbounded_makespan(real));
      EXPECT_EQ(names(predicted.processes), names(real.processes));
      EXPECT_EQ(channel_names(predicted), channel_names(real));
    }
  }
}

// A stage that is not in the record, or whose operations are not of its shape, is refused,
// naming the stage and the process.
struct TwoPerToken : Process {
  In<std::int64_t> in{this, "in"};
  Out<std::int64_t> out{this, "out"};
  Task run() override {
    while (auto v = co_await in.read()) {
      co_await out.write(*v);
      co_await out.write(*v);
    }
  }
};
TEST(RecordReplicas, RefusesWhatItCannotRewrite) {
  const ServiceRecord rec = pipeline_record(2);
  try {
    (void)with_replicas(rec, "nowhere", StageShape::round_robin, 2);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no stage 'nowhere'"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)with_replicas(rec, "s", StageShape::round_robin, 0), std::invalid_argument);

  GraphBuilder b("doubler");
  std::vector<std::int64_t> got;
  auto& src = b.add<Counter<>>("source", 5);
  auto& d = b.add<TwoPerToken>("d");
  auto& dst = b.add<Collector<>>("sink", &got);
  b.connect(src.out, d.in, 16);
  b.connect(d.out, dst.in, 16);
  Graph g = std::move(b).build();
  RunResult r = run(g, recorded_virtual());
  try {
    (void)with_replicas(*r.service, "d", StageShape::round_robin, 2);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stage 'd': 'd' is not a per-token map"), std::string::npos) << e.what();
  }
  ServiceRecord cut = rec;
  cut.truncated = true;
  EXPECT_THROW((void)with_replicas(cut, "s", StageShape::round_robin, 3), std::invalid_argument);
}

}  // namespace
}  // namespace mcpl::test
