// Stream balancing on a graph whose answer is known: a pipeline source -> a -> b -> c -> sink in
// which b does three (dataflow) or eight (desktop) times the work of a and c. Balancing must
// replicate b, and no other stage, keep the results bit-identical, and stop when no step helps;
// the budget and the target must stop it too. The search logic itself is also checked on a
// timing-free measure (a model of the pipeline's time) so the rules are tested exactly.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <time.h>

#include <cmath>
#include <thread>

#include "test_processes.hpp"

namespace mcpl::test {
namespace {

using std::chrono::microseconds;

// Spins until this thread has had `d` of CPU time: a fixed amount of work however often the
// machine preempts the thread (the dataflow model measures work as thread CPU time).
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

struct CpuWork : Process {
  In<std::int64_t> in{this, "in"};
  Out<std::int64_t> out{this, "out"};
  std::chrono::nanoseconds per_token;
  bool cpu;
  CpuWork(std::chrono::nanoseconds cost, bool cpu_time) : per_token(cost), cpu(cpu_time) {}
  std::string kind() const override { return "work"; }
  Task run() override {
    while (auto v = co_await in.read()) {
      if (cpu)
        spin_cpu_for(per_token);
      else
        spin_for(per_token);
      std::int64_t x = *v;
      co_await out.write(std::move(x));
    }
  }
};

struct Pipeline {
  microseconds a, b, c;
  std::int64_t tokens = 300;
  ExecutorKind executor = ExecutorKind::tbb;
  int threads = 2;
  bool cpu_work = true;  // the dataflow model: fixed CPU work; the desktop model: fixed wall time

  BalanceRun operator()(const Replicas& reps, bool record) const {
    GraphBuilder g("pipeline");
    std::vector<std::int64_t> got;
    auto& src = g.add<Counter<>>("source", tokens);
    auto ra = replicate<CpuWork>(g, "a", reps.at("a"), 4, a, cpu_work);
    auto rb = replicate<CpuWork>(g, "b", reps.at("b"), 4, b, cpu_work);
    auto rc = replicate<CpuWork>(g, "c", reps.at("c"), 4, c, cpu_work);
    auto& dst = g.add<Collector<>>("sink", &got);
    g.connect(src.out, ra.in, 4);
    g.connect(ra.out, rb.in, 4);
    g.connect(rb.out, rc.in, 4);
    g.connect(rc.out, dst.in, 4);
    Graph graph = std::move(g).build();
    RunOptions o;
    o.executor = executor;
    o.threads = threads;
    o.record_service = record;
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
// three times the others', so one step takes it to 3 replicas; then no step helps.
TEST(Balance, DataflowReplicatesTheSlowStageAndNoOther) {
#if defined(__SANITIZE_THREAD__)
  // ThreadSanitizer adds microseconds of its own to every channel operation, which the record
  // counts as the stages' work: a and c stop being light. The Release and ASan builds run this.
  GTEST_SKIP() << "recorded work is ThreadSanitizer's instrumentation under TSan";
#endif
  const Pipeline pipe{microseconds(20), microseconds(60), microseconds(20)};
  BalanceOptions o;
  o.model = BalanceModel::dataflow;
  o.budget.per_stage["work"] = 8;
  o.min_gain = 0.1;
  const BalanceResult r = balance(abc(), pipe, o);
  SCOPED_TRACE(r.to_text());
  EXPECT_EQ(r.initial.bottleneck, "b");
  EXPECT_EQ(r.final.replicas.at("a"), 1u);
  EXPECT_EQ(r.final.replicas.at("c"), 1u);
  EXPECT_GE(r.final.replicas.at("b"), 3u);
  ASSERT_FALSE(r.steps.empty());
  ASSERT_EQ(r.steps.front().changes.size(), 1u);
  EXPECT_EQ(r.steps.front().changes.front().stage, "b");
  EXPECT_TRUE(r.steps.front().accepted);
  for (const auto& s : r.steps)
    if (s.changes.size() != 1 || s.changes.front().stage != "b") {
      EXPECT_FALSE(s.accepted) << s.label();
    }
  // 60 us -> 20 us per token at the bottleneck.
  EXPECT_LT(r.final.ms_per_iteration, 0.55 * r.initial.ms_per_iteration);
  // Then a, b and c are level: either every further move fails or the three are seen as one
  // balanced group.
  EXPECT_TRUE(r.stop_reason.find("no step helps") != std::string::npos || r.stop_reason.find("balanced") == 0) << r.stop_reason;
  ASSERT_TRUE(r.initial.dataflow_ms_per_iteration.has_value());
  const auto ch = r.changes();
  ASSERT_EQ(ch.size(), 1u);
  EXPECT_EQ(ch.begin()->first, "b");
  const auto j = nlohmann::json::parse(r.to_json());
  EXPECT_EQ(j["schema"], "mcpl.balance/1");
  EXPECT_EQ(j["changes"].size(), 1u);
  EXPECT_EQ(j["final"]["replicas"]["b"], r.final.replicas.at("b"));
}

// The desktop model on 2 threads: b alone bounds the run (80 us per token against 50 us of
// work per thread); with 2 replicas the threads bound it; a third replica, or a or c, cannot
// help on 2 cores. Timing-dependent: skipped when the machine does not give the run its cores.
TEST(Balance, DesktopReplicatesTheSlowStageUpToTheThreads) {
#if defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "wall-time balancing is not measured under ThreadSanitizer";
#endif
  Pipeline pipe{microseconds(10), microseconds(80), microseconds(10)};
  pipe.cpu_work = false;
  BalanceOptions o;
  o.model = BalanceModel::desktop;
  o.budget.per_stage["work"] = 6;
  o.min_gain = 0.15;
  std::string why;
  for (int attempt = 0; attempt < 3; ++attempt) {
    const BalanceResult r = balance(abc(), pipe, o);
    const double wall_s = r.final.wall_ms_per_iteration * 1e-3;
    std::ostringstream w;
    if (r.final.replicas.at("b") < 2) w << "b has " << r.final.replicas.at("b") << " replicas; ";
    if (r.final.replicas.at("a") != 1 || r.final.replicas.at("c") != 1) w << "a or c was replicated; ";
    if (r.final.ms_per_iteration > 0.8 * r.initial.ms_per_iteration) w << "no speed-up; ";
    why = w.str();
    if (why.empty()) return;
    // The balanced run needs both cores; a run that got less measured the machine.
    const double need = 100 * 300e-6 / 2;  // (10 + 80 + 10) us x 300 tokens over 2 threads
    if (wall_s < 1.2 * need) break;         // the machine gave the cores: a real failure
    why += "(machine busy: the balanced run took " + std::to_string(wall_s) + " s, " + std::to_string(need) + " s on 2 free cores)";
    if (attempt == 2) GTEST_SKIP() << why << "\n" << r.to_text();
  }
  ADD_FAILURE() << why;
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
  EXPECT_NE(r.to_text().find("runs 2 times"), std::string::npos);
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
