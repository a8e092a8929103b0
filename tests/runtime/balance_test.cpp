// Stream balancing on a graph whose answer is known: a pipeline source -> a -> b -> c -> sink in
// which b does three (dataflow) or eight (desktop) times the work of a and c. Balancing must
// replicate b, and no other stage, keep the results bit-identical, and stop when no step helps;
// a balanced pipeline must be left alone; the budget and the target must stop it too. The
// pipelines run in virtual time, so every figure is the arithmetic's and the answers are exact
// on any machine; one run on the wall clock checks only what load cannot change. The search
// rules are also checked on a timing-free measure (a model of the pipeline's time).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <time.h>

#include <cmath>
#include <thread>

#include "test_processes.hpp"

namespace mcpl::test {
namespace {

using std::chrono::microseconds;

// Spins until this thread has had `d` of CPU time, in a stretch that must not suspend.
void spin_cpu_for(std::chrono::nanoseconds d) {
  auto cpu_ns = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
  };
  const std::int64_t until = cpu_ns() + d.count();
  while (cpu_ns() < until) {
  }
}

struct Pipeline {
  microseconds a, b, c;
  std::int64_t tokens = 300;
  ExecutorKind executor = ExecutorKind::sequential;
  int threads = 1;
  ClockKind clock = ClockKind::virtual_time;
  int virtual_cores = 0;  // 0: every process its own processor
  RunOptions::ServiceClock service_clock = RunOptions::ServiceClock::thread_cpu;

  BalanceRun operator()(const Replicas& reps, bool record) const {
    GraphBuilder g("pipeline");
    std::vector<std::int64_t> got;
    auto& src = g.add<Counter<>>("source", tokens);
    auto ra = replicate<Work>(g, "a", reps.at("a"), 4, std::chrono::nanoseconds(a));
    auto rb = replicate<Work>(g, "b", reps.at("b"), 4, std::chrono::nanoseconds(b));
    auto rc = replicate<Work>(g, "c", reps.at("c"), 4, std::chrono::nanoseconds(c));
    auto& dst = g.add<Collector<>>("sink", &got);
    g.connect(src.out, ra.in, 4);
    g.connect(ra.out, rb.in, 4);
    g.connect(rb.out, rc.in, 4);
    g.connect(rc.out, dst.in, 4);
    Graph graph = std::move(g).build();
    RunOptions o;
    o.executor = executor;
    o.threads = threads;
    o.clock = clock;
    o.virtual_cores = virtual_cores;
    o.record_service = record;
    o.service_clock = service_clock;
    BalanceRun br;
    br.run = run(graph, o);
    br.iterations = 1;
    br.wall_ms_per_iteration = br.run.profile.wall_ns / 1e6;
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the outputs in order
    for (std::int64_t v : got) h = (h ^ static_cast<std::uint64_t>(v)) * 1099511628211ull;
    br.output_hash = h;
    return br;
  }
};

std::vector<BalanceStage> abc() { return {{"a", "work", 1}, {"b", "work", 1}, {"c", "work", 1}}; }

// The dataflow model with 8 replicas a stage at most.
BalanceOptions dataflow(double min_gain = 0.03) {
  BalanceOptions o;
  o.model = BalanceModel::dataflow;
  o.budget.per_stage["work"] = 8;
  o.min_gain = min_gain;
  return o;
}

// The dataflow model replays recorded work; the recording measures it as the thread's CPU time,
// so time the thread does not run (here a sleep, on a busy machine a preemption) is not work.
struct Sleeper : Process {
  Out<std::int64_t> out{this, "out"};
  Task run() override {
    for (std::int64_t i = 0; i < 3; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(3));
      spin_cpu_for(microseconds(200));
      co_await out.write(std::move(i));
    }
  }
};

TEST(Balance, RecordedWorkIsTheThreadsCpuTime) {
  for (const auto clock : {RunOptions::ServiceClock::thread_cpu, RunOptions::ServiceClock::wall}) {
    GraphBuilder g("sleeper");
    std::vector<std::int64_t> got;
    auto& s = g.add<Sleeper>("sleeper");
    auto& c = g.add<Collector<>>("sink", &got);
    g.connect(s.out, c.in, 4);
    Graph graph = std::move(g).build();
    RunOptions o;
    o.record_service = true;
    o.service_clock = clock;
    const RunResult r = run(graph, o);
    ASSERT_TRUE(r.service.has_value());
    const auto& ops = r.service->ops[0];
    ASSERT_EQ(ops.size(), 3u);
    for (const auto& op : ops) {
      if (clock == RunOptions::ServiceClock::thread_cpu) {
        EXPECT_GE(op.work_ns, 150'000u);  // the 200 us spin
        EXPECT_LT(op.work_ns, 2'000'000u);  // not the 3 ms sleep
      } else {
        EXPECT_GE(op.work_ns, 3'000'000u);  // the sleep counts
      }
    }
  }
}

// The declared clock records exactly what a process declares, whatever the thread did meanwhile,
// and nothing for a process that declares nothing.
struct Declaring : Process {
  Out<std::int64_t> out{this, "out"};
  Task run() override {
    for (std::int64_t i = 0; i < 4; ++i) {
      spin_cpu_for(microseconds(50));  // real work the model prices otherwise
      declare_work(microseconds(7 + i));
      declare_work(microseconds(1));
      co_await out.write(std::move(i));
    }
    declare_work(microseconds(3));  // after the last operation: the tail
  }
};
TEST(Balance, DeclaredWorkIsRecordedExactly) {
  for (const auto exec : {ExecutorKind::sequential, ExecutorKind::tbb}) {
    GraphBuilder g("declaring");
    std::vector<std::int64_t> got;
    auto& d = g.add<Declaring>("declaring");
    auto& c = g.add<Collector<>>("sink", &got, microseconds(20));
    g.connect(d.out, c.in, 2);
    Graph graph = std::move(g).build();
    RunOptions o;
    o.executor = exec;
    o.threads = 2;
    o.record_service = true;
    o.service_clock = RunOptions::ServiceClock::declared;
    const RunResult r = run(graph, o);
    ASSERT_TRUE(r.service.has_value());
    const auto& ops = r.service->ops[0];
    ASSERT_EQ(ops.size(), 4u);
    for (std::size_t i = 0; i < ops.size(); ++i) EXPECT_EQ(ops[i].work_ns, (8 + i) * 1000) << i;
    EXPECT_EQ(r.service->tail_ns[0], 3000u);
    // The sink's work_for(20 us) after each token counts as declared: before each read but the first.
    const auto& sink = r.service->ops[1];
    for (std::size_t i = 0; i < sink.size(); ++i) EXPECT_EQ(sink[i].work_ns, i == 0 ? 0u : 20000u) << i;
    EXPECT_EQ(r.service->tail_ns[1], 0u);
  }
}

TEST(Balance, StageOfNamesReplicasAndGlue) {
  const std::vector<BalanceStage> s = {{"x->y/belief_unary", "raster_core", 2}, {"x->y/pairwise_core", "pairwise_core", 1}};
  EXPECT_EQ(stage_of("x->y/belief_unary", s), "x->y/belief_unary");
  EXPECT_EQ(stage_of("x->y/belief_unary/3", s), "x->y/belief_unary");
  EXPECT_EQ(stage_of("x->y/belief_unary/distribute", s), "x->y/belief_unary");
  EXPECT_EQ(stage_of("x->y/pairwise_core/0", s), "x->y/pairwise_core");
  EXPECT_EQ(stage_of("x->y/belief_unary_extra", s), "");
  EXPECT_EQ(stage_of("x->y/belief_unary/a1", s), "");
  EXPECT_EQ(stage_of("x->y/belief_sampler", s), "");
}

// The dataflow model (every process its own processor, the run's record replayed): b's load is
// three times the others', so one step takes it to exactly 3 replicas; then a, b and c are
// level, a balanced group, and nothing else is replicated. Every trial is predicted from the
// first run's record; the balanced design's one real run gives the predicted time exactly.
TEST(Balance, DataflowReplicatesTheSlowStageAndNoOther) {
  const Pipeline pipe{microseconds(20), microseconds(60), microseconds(20)};
  BalanceOptions o = dataflow(0.1);
  const BalanceResult r = balance(abc(), pipe, o);
  SCOPED_TRACE(r.to_text());
  EXPECT_EQ(r.initial.bottleneck, "b");
  EXPECT_FALSE(r.initial.predicted);
  EXPECT_EQ(r.final.replicas.at("a"), 1u);
  EXPECT_EQ(r.final.replicas.at("b"), 3u);
  EXPECT_EQ(r.final.replicas.at("c"), 1u);
  ASSERT_EQ(r.steps.size(), 1u);
  EXPECT_EQ(r.steps[0].label(), "b 1->3");
  EXPECT_TRUE(r.steps[0].accepted);
  EXPECT_TRUE(r.steps[0].point.predicted);
  // 300 tokens: 60 us each at the bottleneck, then 20 us (plus the pipeline's fill).
  EXPECT_DOUBLE_EQ(r.initial.ms_per_iteration, (20 + 300 * 60 + 20) / 1e3);
  EXPECT_DOUBLE_EQ(r.final.ms_per_iteration, (20 + 300 * 20 + 40 + 20) / 1e3);
  EXPECT_EQ(r.stop_reason.find("balanced"), 0u) << r.stop_reason;
  ASSERT_TRUE(r.confirmed);
  EXPECT_FALSE(r.confirmed->predicted);
  EXPECT_DOUBLE_EQ(r.confirmed->ms_per_iteration, r.final.ms_per_iteration);
  EXPECT_EQ(r.runs, 2);  // the start and the confirmation: no trial ran the graph
  const auto ch = r.changes();
  ASSERT_EQ(ch.size(), 1u);
  EXPECT_EQ(ch.begin()->first, "b");
  const auto j = nlohmann::json::parse(r.to_json());
  EXPECT_EQ(j["schema"], "mcpl.balance/1");
  EXPECT_EQ(j["changes"].size(), 1u);
  EXPECT_EQ(j["final"]["replicas"]["b"], 3u);
  EXPECT_TRUE(j["final"]["predicted"].get<bool>());
  EXPECT_TRUE(j["final"]["wall_ms_per_iteration"].is_null());
  EXPECT_DOUBLE_EQ(j["confirmed"]["ms_per_iteration"].get<double>(), r.final.ms_per_iteration);
  EXPECT_EQ(j["runs"], 2);
}

// A balanced pipeline is never replicated further: no trial, no change, one run.
TEST(Balance, ABalancedPipelineIsLeftAlone) {
  const Pipeline pipe{microseconds(20), microseconds(20), microseconds(20)};
  BalanceOptions o = dataflow();
  const BalanceResult r = balance(abc(), pipe, o);
  SCOPED_TRACE(r.to_text());
  EXPECT_TRUE(r.changes().empty());
  EXPECT_TRUE(r.steps.empty());
  EXPECT_EQ(r.stop_reason.find("balanced"), 0u) << r.stop_reason;
  EXPECT_FALSE(r.confirmed);
  EXPECT_EQ(r.runs, 1);
}

// Two slow stages of different loads and a target: b (60 us) first, to 2 replicas (30 us, the
// next load within the tie), then c to 2 (20 us), b to 3 (20 us); then b and c together, to 6
// and 4, where every stage takes 10 us a token; a never moves.
TEST(Balance, DataflowTakesEachStageToItsOwnCount) {
  const Pipeline pipe{microseconds(10), microseconds(60), microseconds(40)};
  BalanceOptions o = dataflow();
  // Every stage at 10 us a token: the last token leaves a at 3 ms, b and c take 100 us more.
  o.target_ms = 3.2;
  const BalanceResult r = balance(abc(), pipe, o);
  SCOPED_TRACE(r.to_text());
  EXPECT_EQ(r.final.replicas.at("a"), 1u);
  EXPECT_EQ(r.final.replicas.at("b"), 6u);
  EXPECT_EQ(r.final.replicas.at("c"), 4u);
  EXPECT_NE(r.stop_reason.find("target met"), std::string::npos) << r.stop_reason;
  ASSERT_TRUE(r.confirmed);
  EXPECT_DOUBLE_EQ(r.confirmed->ms_per_iteration, r.final.ms_per_iteration);
}

// The same pipeline on the wall clock and oneTBB's threads, the stages busy-working their 20,
// 60 and 20 us, recorded by the work they declare (mcpl balance's default, --work declared):
// b is the bottleneck and the first stage replicated, the balanced design gives the same
// results, and a run of it confirms the prediction (its time is printed, not judged). With the
// thread's CPU time as the record instead, a TSan build on a busy machine once measured c above
// b (docs/testing.md): that record is a measurement, not a fact a test can rely on.
TEST(Balance, OnTheWallClockTheSlowStageIsReplicatedFirst) {
  Pipeline pipe{microseconds(20), microseconds(60), microseconds(20)};
  pipe.executor = ExecutorKind::tbb;
  pipe.threads = 2;
  pipe.clock = ClockKind::wall;
  pipe.service_clock = RunOptions::ServiceClock::declared;
  pipe.tokens = 200;
  BalanceOptions o = dataflow(0.1);
  const BalanceResult r = balance(abc(), pipe, o);
  SCOPED_TRACE(r.to_text());
  EXPECT_EQ(r.initial.bottleneck, "b");
  ASSERT_FALSE(r.steps.empty());
  EXPECT_EQ(r.steps.front().changes.front().stage, "b");
  EXPECT_GE(r.final.replicas.at("b"), 2u);
  ASSERT_TRUE(r.confirmed);
}

// The desktop model on 2 cores (simulated: virtual time, two virtual cores): b alone bounds the
// run (80 us per token against 50 us of work per core); with 2 replicas the cores bound it; a
// third replica, or a or c, cannot help on 2 cores. Exact: the same answer on any machine.
TEST(Balance, DesktopReplicatesTheSlowStageUpToTheCores) {
  Pipeline pipe{microseconds(10), microseconds(80), microseconds(10)};
  pipe.virtual_cores = 2;
  BalanceOptions o;
  o.model = BalanceModel::desktop;
  o.budget.per_stage["work"] = 6;
  o.min_gain = 0.15;
  const BalanceResult r = balance(abc(), pipe, o);
  SCOPED_TRACE(r.to_text());
  EXPECT_EQ(r.initial.bottleneck, "b");
  EXPECT_EQ(r.final.replicas.at("b"), 2u);
  EXPECT_EQ(r.final.replicas.at("a"), 1u);
  EXPECT_EQ(r.final.replicas.at("c"), 1u);
  EXPECT_LT(r.final.ms_per_iteration, 0.7 * r.initial.ms_per_iteration);
  EXPECT_GE(r.final.ms_per_iteration, 300 * 100e-3 / 2);  // the cores' bound: 100 us of work a token on 2
  EXPECT_NE(r.stop_reason.find("no step helps"), std::string::npos) << r.stop_reason;
  EXPECT_FALSE(r.confirmed);  // the desktop model runs every trial
}

// The search rules on a timing-free measure: a model of the pipeline's time (the slowest
// stage's per-token time over its replicas, or the total work over the threads), with a hand-
// made profile whose work shares say the same.
struct ModelMeasure {
  double a = 1, b = 4, c = 1;  // per token
  double threads = 1e9;        // cores
  int* runs = nullptr;
  BalanceRun operator()(const Replicas& reps, bool) const {
    if (runs) ++*runs;
    const double ta = a / reps.at("a"), tb = b / reps.at("b"), tc = c / reps.at("c");
    const double t = std::max({ta, tb, tc, (a + b + c) / threads});
    BalanceRun br;
    br.wall_ms_per_iteration = t;
    br.output_hash = 42;
    Profile& p = br.run.profile;
    p.threads = 2;
    p.wall_ns = t * 1e6;
    auto add = [&](const std::string& stage, double per, std::size_t k) {
      for (std::size_t i = 0; i < k; ++i) {
        ProcessProfile pp;
        pp.name = k == 1 ? stage : stage + "/" + std::to_string(i);
        pp.kind = "work";
        pp.work_ns = per / static_cast<double>(k) * 1e6;
        pp.work_share = pp.work_ns / p.wall_ns;
        pp.wait_in_share = 1 - pp.work_share;
        p.processes.push_back(pp);
      }
    };
    add("a", a, reps.at("a"));
    add("b", b, reps.at("b"));
    add("c", c, reps.at("c"));
    return br;
  }
};

TEST(Balance, StopsAtTheBudget) {
  BalanceOptions o;
  o.budget.per_stage["work"] = 3;
  const BalanceResult r = balance(abc(), ModelMeasure{}, o);
  SCOPED_TRACE(r.to_text());
  EXPECT_EQ(r.final.replicas.at("b"), 3u);
  EXPECT_EQ(r.final.replicas.at("a"), 1u);
  EXPECT_NE(r.stop_reason.find("budget"), std::string::npos) << r.stop_reason;
}

TEST(Balance, TotalBudgetCountsEveryStageOfTheKind) {
  BalanceOptions o;
  o.budget.total["work"] = 5;  // a + b + c: b may grow to 3
  const BalanceResult r = balance(abc(), ModelMeasure{}, o);
  SCOPED_TRACE(r.to_text());
  EXPECT_EQ(r.final.replicas.at("b"), 3u);
  std::size_t total = 0;
  for (const auto& [n, k] : r.final.replicas) total += k;
  EXPECT_LE(total, 5u);
}

TEST(Balance, StopsAtTheTarget) {
  BalanceOptions o;
  o.target_ms = 2.5;
  const BalanceResult r = balance(abc(), ModelMeasure{}, o);
  SCOPED_TRACE(r.to_text());
  EXPECT_EQ(r.final.replicas.at("b"), 2u);  // 4 -> 2: met, no further step
  EXPECT_NE(r.stop_reason.find("target met"), std::string::npos) << r.stop_reason;
}

TEST(Balance, StopsWhenNoStepHelps) {
  BalanceOptions o;
  int runs = 0;
  ModelMeasure m;
  m.threads = 2;  // (1 + 4 + 1) / 2 = 3: b beyond 2 replicas gains nothing
  m.runs = &runs;
  const BalanceResult r = balance(abc(), m, o);
  SCOPED_TRACE(r.to_text());
  EXPECT_EQ(r.final.replicas.at("b"), 2u);
  EXPECT_EQ(r.final.replicas.at("a"), 1u);
  EXPECT_EQ(r.final.replicas.at("c"), 1u);
  EXPECT_NE(r.stop_reason.find("no step helps"), std::string::npos);
  EXPECT_EQ(runs, 1 + 1 + 3);  // the start, b -> 2 kept, then three candidates dropped
  EXPECT_DOUBLE_EQ(r.final.ms_per_iteration, 3.0);
}

TEST(Balance, RepeatKeepsTheFastestRun) {
  // Every other run is twice as slow (a busy machine): with two runs per design the fast one
  // counts, and the slow one never decides a step.
  struct Noisy : ModelMeasure {
    int* calls;
    explicit Noisy(int* counter) : calls(counter) {}
    BalanceRun operator()(const Replicas& reps, bool rec) const {
      BalanceRun br = ModelMeasure::operator()(reps, rec);
      if ((*calls)++ % 2 == 0) br.wall_ms_per_iteration *= 2;
      return br;
    }
  };
  int calls = 0;
  BalanceOptions o;
  o.repeat = 2;
  o.budget.per_stage["work"] = 2;
  const BalanceResult r = balance(abc(), Noisy(&calls), o);
  SCOPED_TRACE(r.to_text());
  EXPECT_DOUBLE_EQ(r.initial.ms_per_iteration, 4.0);
  EXPECT_DOUBLE_EQ(r.final.ms_per_iteration, 2.0);
  EXPECT_EQ(calls % 2, 0);
  EXPECT_NE(r.to_text().find("each run is made 2 times"), std::string::npos);
}

TEST(Balance, ChangedResultsAreAnError) {
  struct Flaky : ModelMeasure {
    BalanceRun operator()(const Replicas& reps, bool rec) const {
      BalanceRun br = ModelMeasure::operator()(reps, rec);
      br.output_hash = reps.at("b") == 1 ? 1 : 2;
      return br;
    }
  };
  try {
    (void)balance(abc(), Flaky{}, {});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("changed the results"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("b 1->2"), std::string::npos) << e.what();
  }
}

TEST(Balance, BadOptionsAreRefused) {
  EXPECT_THROW((void)balance({}, ModelMeasure{}, {}), std::invalid_argument);
  BalanceOptions o;
  o.min_gain = std::nan("");
  EXPECT_THROW((void)balance(abc(), ModelMeasure{}, o), std::invalid_argument);
  o = {};
  o.target_ms = -1;
  EXPECT_THROW((void)balance(abc(), ModelMeasure{}, o), std::invalid_argument);
  o = {};
  o.model = BalanceModel::dataflow;  // the measure records nothing
  EXPECT_THROW((void)balance(abc(), ModelMeasure{}, o), std::runtime_error);
  EXPECT_THROW((void)parse_balance_model("fpga"), std::invalid_argument);
}

}  // namespace
}  // namespace mcpl::test
