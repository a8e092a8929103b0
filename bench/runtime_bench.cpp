// runtime_bench: what the runtime costs, measured on three graphs, for each executor
// (sequential; tbb with 1 and 2 threads).
//
//   1. hand-off: producer -> consumer, N std::uint64_t tokens through one channel, the consumer
//      sums them (the sum is checked). ns per token at depth 64 (and at depths 2 and 1024).
//   2. chain of 8: source -> 8 stages -> sink, each stage does 1/8 of a calibrated busy kernel
//      (10 us per token in all), against a plain loop calling the same kernel 8 times per token.
//      The overhead is chain time / loop time - 1. Also the zero-work chain: ns per token per
//      stage of the bare runtime.
//   3. replication: source -> replicate<Stage>(k = 2) -> sink with a 50 us compute-bound stage,
//      on tbb with 1 and with 2 threads; speedup = time(1t) / time(2t).
//
// Every graph runs once, so each repetition builds a fresh one; only the run() call is timed
// (std::chrono::steady_clock). The reported value is the median over --repeat runs. Every
// measurement is checked (sums) and comes with the runtime's profile of its median run
// (slices, ready time, achieved parallelism).
//
// The machine may be shared, so the harness also says how disturbed a run was: the CPU time of
// the calling thread against the wall time of single-thread runs, the CPUs other programs kept
// busy during each section (/proc/stat minus this process), and the replicas' summed work time
// against the plain loop's. "noise.noisy" in the JSON (NOISY in the table) flags a run whose
// timings should not be trusted; the targets are still evaluated.
//
// Usage: runtime_bench [--json] [--quick] [--repeat N] [--profile]
//   --json     print exactly one JSON object on stdout (the table otherwise)
//   --quick    small sizes, for a smoke test (a few seconds)
//   --repeat N repetitions per measurement (default 5); the median is reported
//   --profile  with the table: also print the runtime's profile of each median run
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "mcpl/runtime.hpp"
#include "mcpl/runtime/clock.hpp"

namespace {

using u64 = std::uint64_t;
using Clock = std::chrono::steady_clock;
using json = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------------
// The busy kernel: a dependent chain of multiply, add, xor-shift (an LCG with an output
// mix). Not vectorisable, no closed form; the result is passed on and summed by the sink, so
// it cannot be optimised away. Out of line, so that a stage and the plain loop run the very
// same code.

[[gnu::noinline]] u64 busy_kernel(u64 x, u64 iters) noexcept {
  for (u64 i = 0; i < iters; ++i) {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    x ^= x >> 29;
  }
  return x;
}

template <class T>
inline void do_not_optimize(const T& v) {
  asm volatile("" : : "r,m"(v) : "memory");
}

double ns_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::nano>(b - a).count();
}

// CPU time of the calling thread: compared with the wall time of a run it tells whether the
// thread was descheduled (a shared machine), which the wall time alone cannot.
double thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
}

// CPU time used machine-wide (from /proc/stat) and by this process, to tell how much of the
// machine other programs took while a section ran.
struct CpuSnapshot {
  double machine_busy_s = -1;  // negative: /proc/stat unreadable
  double own_s = 0;
  Clock::time_point at;
};

CpuSnapshot cpu_snapshot() {
  CpuSnapshot c;
  c.at = Clock::now();
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  c.own_s = static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
  if (std::FILE* f = std::fopen("/proc/stat", "r")) {
    unsigned long long v[8] = {};
    if (std::fscanf(f, "cpu %llu %llu %llu %llu %llu %llu %llu %llu", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6],
                    &v[7]) == 8) {
      // user nice system idle iowait irq softirq steal: all but idle and iowait are busy
      // (steal too: the hypervisor gave the CPU to someone else).
      const unsigned long long busy = v[0] + v[1] + v[2] + v[5] + v[6] + v[7];
      const long hz = sysconf(_SC_CLK_TCK);
      c.machine_busy_s = static_cast<double>(busy) / static_cast<double>(hz > 0 ? hz : 100);
    }
    std::fclose(f);
  }
  return c;
}

// Average number of CPUs other programs kept busy between two snapshots (negative: unknown).
double external_cpus(const CpuSnapshot& a, const CpuSnapshot& b) {
  if (a.machine_busy_s < 0 || b.machine_busy_s < 0) return -1;
  const double wall = std::chrono::duration<double>(b.at - a.at).count();
  if (wall <= 0) return -1;
  const double other = (b.machine_busy_s - a.machine_busy_s) - (b.own_s - a.own_s);
  return std::max(0.0, other / wall);
}

double loadavg_1m() {
  double l = -1;
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = -1;
    std::fclose(f);
  }
  return l;
}

class BenchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void require(bool ok, const std::string& what) {
  if (!ok) throw BenchError(what);
}

// Sum of 0 .. n-1, modulo 2^64 like the consumer's sum.
u64 triangular(u64 n) { return n % 2 == 0 ? (n / 2) * (n - 1) : n * ((n - 1) / 2); }

// ---------------------------------------------------------------------------------------------
// Processes

struct Source : mcpl::Process {
  mcpl::Out<u64> out{this, "out"};
  u64 n;
  explicit Source(u64 count) : n(count) {}
  std::string kind() const override { return "source"; }
  mcpl::Task run() override {
    for (u64 i = 0; i < n; ++i) co_await out.write(i);
  }
};

struct SumSink : mcpl::Process {
  mcpl::In<u64> in{this, "in"};
  u64 sum = 0;
  u64 count = 0;
  std::string kind() const override { return "sum_sink"; }
  mcpl::Task run() override {
    while (auto v = co_await in.read()) {
      sum += *v;
      ++count;
    }
  }
};

// A pass-through stage doing `iters` iterations of the kernel per token (none: a bare copy).
struct WorkStage : mcpl::Process {
  mcpl::In<u64> in{this, "in"};
  mcpl::Out<u64> out{this, "out"};
  u64 iters;
  explicit WorkStage(u64 iterations) : iters(iterations) {}
  std::string kind() const override { return "work_stage"; }
  mcpl::Task run() override {
    while (auto v = co_await in.read()) {
      const u64 r = iters != 0 ? busy_kernel(*v, iters) : *v;
      co_await out.write(r);
    }
  }
};

// ---------------------------------------------------------------------------------------------
// Executors and samples

struct Exec {
  std::string key;  // used in the JSON keys: sequential, tbb_1t, tbb_2t
  mcpl::ExecutorKind kind;
  int threads;
  mcpl::RunOptions options() const {
    mcpl::RunOptions o;
    o.executor = kind;
    o.threads = threads;
    return o;
  }
};

const Exec kSequential{"sequential", mcpl::ExecutorKind::sequential, 1};
const Exec kTbb1{"tbb_1t", mcpl::ExecutorKind::tbb, 1};
const Exec kTbb2{"tbb_2t", mcpl::ExecutorKind::tbb, 2};

struct Sample {
  double ns = 0;      // wall time of the run
  double cpu_ns = 0;  // CPU time of the calling thread meanwhile
  mcpl::Profile profile;
};

// The repetitions of one measurement.
struct Series {
  std::vector<double> ns;
  std::vector<double> cpu_ns;
  std::vector<mcpl::Profile> profiles;  // one per run; empty for the plain loops

  void add(Sample s, bool with_profile = true) {
    ns.push_back(s.ns);
    cpu_ns.push_back(s.cpu_ns);
    if (with_profile) profiles.push_back(std::move(s.profile));
  }
  // Median share of the wall time the calling thread was on a CPU (about 1 when undisturbed,
  // for runs the calling thread does alone: the plain loops, sequential, tbb with 1 thread).
  double cpu_share() const {
    std::vector<double> v;
    for (std::size_t i = 0; i < ns.size(); ++i) v.push_back(ns[i] > 0 ? cpu_ns[i] / ns[i] : 0.0);
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[(v.size() - 1) / 2];
  }
  // Index of the median run (the lower middle one for an even count).
  std::size_t median_index() const {
    std::vector<std::size_t> idx(ns.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return ns[a] < ns[b]; });
    return idx[(idx.size() - 1) / 2];
  }
  double median() const {
    std::vector<double> v = ns;
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  }
  double min() const { return *std::min_element(ns.begin(), ns.end()); }
  double max() const { return *std::max_element(ns.begin(), ns.end()); }
  const mcpl::Profile& median_profile() const { return profiles.at(median_index()); }
};

// Runs a built graph; only the run() call is timed.
Sample timed_run(mcpl::Graph& g, const Exec& e, const std::string& what) {
  const mcpl::RunOptions o = e.options();
  const double c0 = thread_cpu_ns();
  const auto t0 = Clock::now();
  mcpl::RunResult r = mcpl::run(g, o);
  const auto t1 = Clock::now();
  const double c1 = thread_cpu_ns();
  require(r.ok(), what + " on " + e.key + " deadlocked: " + (r.deadlock ? r.deadlock->message : std::string()));
  return {ns_between(t0, t1), c1 - c0, std::move(r.profile)};
}

// ---------------------------------------------------------------------------------------------
// The graphs

Sample handoff_once(const Exec& e, u64 n, std::size_t depth) {
  mcpl::GraphBuilder b("handoff");
  auto& src = b.add<Source>("producer", n);
  auto& dst = b.add<SumSink>("consumer");
  b.connect(src.out, dst.in, depth);
  mcpl::Graph g = std::move(b).build();
  Sample s = timed_run(g, e, "hand-off");
  require(dst.count == n && dst.sum == triangular(n),
          "hand-off on " + e.key + ": consumer got " + std::to_string(dst.count) + " tokens summing to " +
              std::to_string(dst.sum) + ", expected " + std::to_string(n) + " summing to " + std::to_string(triangular(n)));
  return s;
}

constexpr int kChainStages = 8;

Sample chain_once(const Exec& e, u64 n, u64 stage_iters, std::size_t depth, u64 expected_sum) {
  mcpl::GraphBuilder b("chain8");
  auto& src = b.add<Source>("source", n);
  mcpl::Out<u64>* prev = &src.out;
  for (int s = 0; s < kChainStages; ++s) {
    auto& st = b.add<WorkStage>("stage" + std::to_string(s), stage_iters);
    b.connect(*prev, st.in, depth);
    prev = &st.out;
  }
  auto& sink = b.add<SumSink>("sink");
  b.connect(*prev, sink.in, depth);
  mcpl::Graph g = std::move(b).build();
  Sample s = timed_run(g, e, "chain8");
  require(sink.count == n && sink.sum == expected_sum,
          "chain8 on " + e.key + ": sink got " + std::to_string(sink.count) + " tokens summing to " +
              std::to_string(sink.sum) + ", expected " + std::to_string(n) + " summing to " + std::to_string(expected_sum));
  return s;
}

// The plain loop: the same per-token work as a chain of `stages` stages, without the runtime.
Sample loop_once(u64 n, u64 stage_iters, int stages, u64& sum_out) {
  const double c0 = thread_cpu_ns();
  const auto t0 = Clock::now();
  u64 sum = 0;
  for (u64 i = 0; i < n; ++i) {
    u64 v = i;
    for (int s = 0; s < stages; ++s) v = stage_iters != 0 ? busy_kernel(v, stage_iters) : v;
    sum += v;
  }
  do_not_optimize(sum);
  const auto t1 = Clock::now();
  const double c1 = thread_cpu_ns();
  sum_out = sum;
  return {ns_between(t0, t1), c1 - c0, {}};
}

Sample replicated_once(const Exec& e, u64 n, std::size_t k, u64 iters, std::size_t depth, u64 expected_sum) {
  mcpl::GraphBuilder b("replicated");
  auto& src = b.add<Source>("source", n);
  auto rep = mcpl::replicate<WorkStage>(b, "work", k, depth, iters);
  auto& sink = b.add<SumSink>("sink");
  b.connect(src.out, rep.in, depth);
  b.connect(rep.out, sink.in, depth);
  mcpl::Graph g = std::move(b).build();
  Sample s = timed_run(g, e, "replicated k=" + std::to_string(k));
  require(sink.count == n && sink.sum == expected_sum,
          "replicated k=" + std::to_string(k) + " on " + e.key + ": sink got " + std::to_string(sink.count) +
              " tokens summing to " + std::to_string(sink.sum) + ", expected " + std::to_string(n) + " summing to " +
              std::to_string(expected_sum));
  return s;
}

// ---------------------------------------------------------------------------------------------
// Calibration

// ns per kernel iteration: the fastest of several short runs (the least disturbed one).
double calibrate_ns_per_iter() {
  constexpr u64 kIters = 200'000;
  double best = std::numeric_limits<double>::infinity();
  u64 acc = 0;
  for (int r = 0; r < 25; ++r) {
    const auto t0 = Clock::now();
    acc += busy_kernel(static_cast<u64>(r) + 1, kIters);
    const auto t1 = Clock::now();
    best = std::min(best, ns_between(t0, t1) / static_cast<double>(kIters));
  }
  do_not_optimize(acc);
  return best;
}

// Token count for a run of about budget_ns, given a pilot's ns per token.
u64 tokens_for(double ns_per_token, double budget_ns, u64 lo, u64 hi) {
  const double want = budget_ns / std::max(ns_per_token, 0.1);
  u64 n = static_cast<u64>(std::clamp(want, static_cast<double>(lo), static_cast<double>(hi)));
  if (n >= 10'000) n -= n % 1000;
  return n;
}

// ---------------------------------------------------------------------------------------------
// Reporting

struct Options {
  bool json_out = false;
  bool quick = false;
  bool profile = false;
  int repeat = 5;
};

struct Sizes {
  double handoff_budget_ns;  // per run
  u64 handoff_pilot;
  u64 handoff_max;
  u64 chain_tokens;  // at 10 us per token
  double chain_zero_budget_ns;
  u64 replicated_tokens;  // at 50 us per token
};

Sizes sizes_for(bool quick) {
  if (quick) return {15e6, 5'000, 2'000'000, 1'000, 15e6, 400};
  return {120e6, 50'000, 20'000'000, 4'000, 120e6, 2'000};
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

double spread_pct(const Series& s) { return s.min() > 0 ? (s.max() / s.min() - 1.0) * 100.0 : 0.0; }

// Compact profile of one run, for the JSON diagnostics.
json summarize(const mcpl::Profile& p) {
  json j;
  j["wall_ns"] = std::llround(p.wall_ns);
  j["processes"] = json::array();
  for (const auto& q : p.processes) {
    j["processes"].push_back({{"name", q.name},
                              {"slices", q.slices},
                              {"work_ns", std::llround(q.work_ns)},
                              {"ready_ns", std::llround(q.ready_ns)},
                              {"wait_in_ns", std::llround(q.wait_in_ns)},
                              {"wait_out_ns", std::llround(q.wait_out_ns)}});
  }
  j["channels"] = json::array();
  for (const auto& c : p.channels) {
    j["channels"].push_back({{"name", c.name},
                             {"depth", c.depth},
                             {"tokens", c.tokens},
                             {"high_water", c.high_water},
                             {"mean_occupancy", std::round(c.mean_occupancy * 100) / 100},
                             {"full_waits", c.full_waits},
                             {"empty_waits", c.empty_waits},
                             {"full_wait_ns", std::llround(c.full_wait_ns)},
                             {"empty_wait_ns", std::llround(c.empty_wait_ns)}});
  }
  return j;
}

u64 total_slices(const mcpl::Profile& p) {
  u64 s = 0;
  for (const auto& q : p.processes) s += q.slices;
  return s;
}
// Achieved parallelism: the processes' summed working time over the wall time (at most the
// thread count; about 1 when a second thread never joined).
double parallelism(const mcpl::Profile& p) {
  double w = 0;
  for (const auto& q : p.processes) w += q.work_ns;
  return p.wall_ns > 0 ? w / p.wall_ns : 0.0;
}
double total_ready_ns(const mcpl::Profile& p) {
  double r = 0;
  for (const auto& q : p.processes) r += q.ready_ns;
  return r;
}

json series_json(const Series& s, u64 tokens) {
  json j;
  j["tokens"] = tokens;
  j["median_ns"] = std::llround(s.median());
  j["min_ns"] = std::llround(s.min());
  j["max_ns"] = std::llround(s.max());
  j["runs_ns"] = json::array();
  for (double t : s.ns) j["runs_ns"].push_back(std::llround(t));
  j["caller_cpu_share"] = std::round(s.cpu_share() * 1000) / 1000;
  if (!s.profiles.empty()) {
    j["parallelism_of_median_run"] = std::round(parallelism(s.median_profile()) * 1000) / 1000;
    j["profile_of_median_run"] = summarize(s.median_profile());
  }
  return j;
}

struct Target {
  std::string key;
  bool at_most;
  double threshold;
};

// ---------------------------------------------------------------------------------------------

int bench(const Options& opt) {
  const Sizes sz = sizes_for(opt.quick);
  const int R = opt.repeat;
  json out;
  json details;
  std::vector<std::string> table;  // lines, printed at the end
  std::vector<std::pair<std::string, const mcpl::Profile*>> profiles_to_print;
  std::vector<Series> keep;  // owns the series whose profiles are printed
  keep.reserve(64);
  // Single-thread measurements (the calling thread does all the work) and the share of their
  // wall time that thread was on a CPU: well below 1 means the machine was busy elsewhere.
  std::vector<std::pair<std::string, double>> solo_cpu;
  const double load_start = loadavg_1m();
  double work_inflation_2t = 1.0;

  // One-time costs out of the way: the TSC calibration (20 ms) and the TBB worker threads.
  (void)mcpl::ns_per_tick();
  (void)handoff_once(kTbb2, 10'000, 64);

  const double ns_per_iter = calibrate_ns_per_iter();
  const u64 iters_10us = std::max<u64>(kChainStages, static_cast<u64>(std::llround(10'000.0 / ns_per_iter)));
  const u64 stage_iters = std::max<u64>(1, iters_10us / kChainStages);
  const u64 iters_50us = std::max<u64>(1, static_cast<u64>(std::llround(50'000.0 / ns_per_iter)));

  out["benchmark"] = "mcpl runtime_bench";
  out["mode"] = opt.quick ? "quick" : "full";
  out["repeat"] = R;
  out["statistic"] = "median over repeats";
  out["hardware_concurrency"] = std::thread::hardware_concurrency();
  out["kernel"] = {{"ns_per_iter", ns_per_iter},
                   {"chain_iters_per_stage", stage_iters},
                   {"chain_iters_per_token", stage_iters * kChainStages},
                   {"replicated_iters_per_token", iters_50us}};

  char line[256];
  std::snprintf(line, sizeof line, "mcpl runtime_bench  (%s sizes, median of %d runs, %u hardware threads)",
                opt.quick ? "quick" : "full", R, std::thread::hardware_concurrency());
  table.push_back(line);
  std::snprintf(line, sizeof line, "busy kernel: %.3f ns/iter; chain: %llu iters/stage x 8; replicated stage: %llu iters",
                ns_per_iter, static_cast<unsigned long long>(stage_iters), static_cast<unsigned long long>(iters_50us));
  table.push_back(line);

  // ---- 1. hand-off ------------------------------------------------------------------------
  std::vector<std::pair<std::string, double>> external;  // per section: other programs' CPUs
  CpuSnapshot section_start = cpu_snapshot();
  auto end_section = [&](const std::string& name) {
    const CpuSnapshot now = cpu_snapshot();
    external.emplace_back(name, external_cpus(section_start, now));
    section_start = now;
  };
  table.push_back("");
  table.push_back("1. hand-off: producer -> consumer, std::uint64_t tokens, consumer sums (checked)");
  table.push_back("  executor     depth      tokens   ns/token    min..max ns   tokens/s   slices  tok/slice  ready ns/slice  cpu%   par");
  const std::size_t depths[] = {64, 2, 1024};
  for (const Exec& e : {kSequential, kTbb1, kTbb2}) {
    for (std::size_t depth : depths) {
      const Sample pilot = handoff_once(e, sz.handoff_pilot, depth);  // also the warm-up
      const u64 n = tokens_for(pilot.ns / static_cast<double>(sz.handoff_pilot), sz.handoff_budget_ns,
                               sz.handoff_pilot, sz.handoff_max);
      Series s;
      for (int r = 0; r < R; ++r) s.add(handoff_once(e, n, depth));
      const double per = s.median() / static_cast<double>(n);
      const std::string suffix = depth == 64 ? "" : "_depth" + std::to_string(depth);
      out["handoff_ns_" + e.key + suffix] = per;
      out["tokens_per_s_" + e.key + suffix] = 1e9 / per;
      details["handoff_" + e.key + "_depth" + std::to_string(depth)] = series_json(s, n);
      const mcpl::Profile& p = s.median_profile();
      const u64 consumer_slices = p.process("consumer").slices;
      const u64 slices = total_slices(p);
      std::snprintf(line, sizeof line, "  %-11s %6zu %11llu %10.1f %7.1f..%-7.1f %9.2fM %8llu %10.1f %15.0f %5.0f %5.2f", e.key.c_str(),
                    depth, static_cast<unsigned long long>(n), per, s.min() / static_cast<double>(n),
                    s.max() / static_cast<double>(n), 1e3 / per, static_cast<unsigned long long>(slices),
                    consumer_slices ? static_cast<double>(n) / static_cast<double>(consumer_slices) : 0.0,
                    slices ? total_ready_ns(p) / static_cast<double>(slices) : 0.0, s.cpu_share() * 100, parallelism(p));
      table.push_back(line);
      if (e.threads == 1) solo_cpu.emplace_back("hand-off " + e.key + " depth " + std::to_string(depth), s.cpu_share());
      keep.push_back(std::move(s));
      profiles_to_print.emplace_back("hand-off " + e.key + " depth " + std::to_string(depth), &keep.back().median_profile());
    }
  }

  end_section("handoff");

  // ---- 2. chain of 8 ----------------------------------------------------------------------
  table.push_back("");
  table.push_back("2. chain: source -> 8 stages -> sink, depth 64; stage = 1/8 of a ~10 us kernel vs a plain loop");
  {
    const u64 n = sz.chain_tokens;
    u64 expected = 0;
    (void)loop_once(n / 4 + 1, stage_iters, kChainStages, expected);  // warm-up
    (void)loop_once(n, stage_iters, kChainStages, expected);
    (void)chain_once(kSequential, n / 4 + 1, stage_iters, 64, [&] {
      u64 e = 0;
      (void)loop_once(n / 4 + 1, stage_iters, kChainStages, e);
      return e;
    }());
    Series loop, seq, tbb1;
    for (int r = 0; r < R; ++r) {  // interleaved, so that drift on a shared machine hits all three
      u64 sum = 0;
      loop.add(loop_once(n, stage_iters, kChainStages, sum), false);
      require(sum == expected, "plain loop: non-deterministic sum");
      seq.add(chain_once(kSequential, n, stage_iters, 64, expected));
      tbb1.add(chain_once(kTbb1, n, stage_iters, 64, expected));
    }
    const double loop_tok = loop.median() / static_cast<double>(n);
    const double ovh_seq = (seq.median() / loop.median() - 1.0) * 100.0;
    const double ovh_tbb1 = (tbb1.median() / loop.median() - 1.0) * 100.0;
    out["chain8_loop_ns_per_token"] = loop_tok;
    out["chain8_overhead_pct"] = ovh_seq;
    out["chain8_overhead_pct_tbb_1t"] = ovh_tbb1;
    details["chain8_loop"] = series_json(loop, n);
    details["chain8_sequential"] = series_json(seq, n);
    details["chain8_tbb_1t"] = series_json(tbb1, n);
    table.push_back("  run                tokens   us/token   spread  overhead vs loop   slices  ready ns/slice  cpu%");
    auto row = [&](const char* name, const Series& s, bool has_profile) {
      const double tok = s.median() / static_cast<double>(n);
      const u64 slices = has_profile ? total_slices(s.median_profile()) : 0;
      const double ready = has_profile && slices ? total_ready_ns(s.median_profile()) / static_cast<double>(slices) : 0.0;
      std::snprintf(line, sizeof line, "  %-15s %9llu %10.3f %7.1f%% %16s %8s %15s %5.0f", name, static_cast<unsigned long long>(n),
                    tok / 1e3, spread_pct(s), has_profile ? fmt("%+.2f %%", (s.median() / loop.median() - 1.0) * 100.0).c_str() : "-",
                    has_profile ? std::to_string(slices).c_str() : "-", has_profile ? fmt("%.0f", ready).c_str() : "-",
                    s.cpu_share() * 100);
      table.push_back(line);
      solo_cpu.emplace_back(std::string("chain8 10us ") + name, s.cpu_share());
    };
    row("plain loop", loop, false);
    row("sequential", seq, true);
    row("tbb_1t", tbb1, true);
    keep.push_back(std::move(seq));
    profiles_to_print.emplace_back("chain8 10us sequential", &keep.back().median_profile());
    keep.push_back(std::move(tbb1));
    profiles_to_print.emplace_back("chain8 10us tbb_1t", &keep.back().median_profile());
  }
  {
    table.push_back("  zero-work chain     tokens   ns/token/stage   min..max     slices  tok/slice(sink)  cpu%   par");
    for (const Exec& e : {kSequential, kTbb1, kTbb2}) {
      const u64 pilot_n = sz.handoff_pilot / 5;
      const Sample pilot = chain_once(e, pilot_n, 0, 64, triangular(pilot_n));
      const u64 n = tokens_for(pilot.ns / static_cast<double>(pilot_n), sz.chain_zero_budget_ns, pilot_n, sz.handoff_max);
      Series s;
      for (int r = 0; r < R; ++r) s.add(chain_once(e, n, 0, 64, triangular(n)));
      const double div = static_cast<double>(n) * kChainStages;
      const double per = s.median() / div;
      out["chain8_ns_per_token_per_stage_" + e.key] = per;
      details["chain8_zero_work_" + e.key] = series_json(s, n);
      const mcpl::Profile& p = s.median_profile();
      const u64 sink_slices = p.process("sink").slices;
      std::snprintf(line, sizeof line, "  %-15s %11llu %16.1f %6.1f..%-7.1f %8llu %16.1f %5.0f %5.2f", e.key.c_str(),
                    static_cast<unsigned long long>(n), per, s.min() / div, s.max() / div,
                    static_cast<unsigned long long>(total_slices(p)),
                    sink_slices ? static_cast<double>(n) / static_cast<double>(sink_slices) : 0.0, s.cpu_share() * 100,
                    parallelism(p));
      table.push_back(line);
      if (e.threads == 1) solo_cpu.emplace_back("chain8 zero-work " + e.key, s.cpu_share());
      keep.push_back(std::move(s));
      profiles_to_print.emplace_back("chain8 zero-work " + e.key, &keep.back().median_profile());
    }
  }

  end_section("chain8");

  // ---- 3. replication ---------------------------------------------------------------------
  table.push_back("");
  table.push_back("3. replication: source -> replicate<Stage>(\"work\", k, depth 64) -> sink, ~50 us per token");
  {
    const u64 n = sz.replicated_tokens;
    u64 expected = 0;
    (void)loop_once(n, iters_50us, 1, expected);
    (void)replicated_once(kTbb2, n / 10 + 1, 2, iters_50us, 64, [&] {
      u64 e = 0;
      (void)loop_once(n / 10 + 1, iters_50us, 1, e);
      return e;
    }());
    Series loop, k2_1t, k2_2t, k1_2t, k1_1t;
    for (int r = 0; r < R; ++r) {
      u64 sum = 0;
      loop.add(loop_once(n, iters_50us, 1, sum), false);
      require(sum == expected, "plain loop: non-deterministic sum");
      k2_1t.add(replicated_once(kTbb1, n, 2, iters_50us, 64, expected));
      k2_2t.add(replicated_once(kTbb2, n, 2, iters_50us, 64, expected));
      k1_2t.add(replicated_once(kTbb2, n, 1, iters_50us, 64, expected));
      k1_1t.add(replicated_once(kTbb1, n, 1, iters_50us, 64, expected));
    }
    const double speedup = k2_1t.median() / k2_2t.median();
    out["replicated_ms_tbb_1t"] = k2_1t.median() / 1e6;
    out["replicated_ms_tbb_2t"] = k2_2t.median() / 1e6;
    out["replicated_speedup_2t"] = speedup;
    out["replicated_speedup_vs_loop_2t"] = loop.median() / k2_2t.median();
    out["single_stage_ms_tbb_2t"] = k1_2t.median() / 1e6;
    out["single_stage_ms_tbb_1t"] = k1_1t.median() / 1e6;
    out["replicated_loop_ms"] = loop.median() / 1e6;
    details["replicated_loop"] = series_json(loop, n);
    details["replicated_k2_tbb_1t"] = series_json(k2_1t, n);
    details["replicated_k2_tbb_2t"] = series_json(k2_2t, n);
    details["single_stage_k1_tbb_2t"] = series_json(k1_2t, n);
    details["single_stage_k1_tbb_1t"] = series_json(k1_1t, n);
    table.push_back("  run                    tokens    time ms   spread   speedup vs k=2 1t   vs loop  cpu%   par");
    auto row = [&](const char* name, const Series& s, bool solo) {
      std::snprintf(line, sizeof line, "  %-20s %8llu %10.2f %7.1f%% %19.3f %9.3f %5.0f %5s", name, static_cast<unsigned long long>(n),
                    s.median() / 1e6, spread_pct(s), k2_1t.median() / s.median(), loop.median() / s.median(),
                    s.cpu_share() * 100, s.profiles.empty() ? "-" : fmt("%.2f", parallelism(s.median_profile())).c_str());
      table.push_back(line);
      if (solo) solo_cpu.emplace_back(std::string("replicated ") + name, s.cpu_share());
    };
    row("plain loop", loop, true);
    row("k=1 tbb_1t", k1_1t, true);
    row("k=1 tbb_2t", k1_2t, false);
    row("k=2 tbb_1t", k2_1t, true);
    row("k=2 tbb_2t", k2_2t, false);
    // The replicas' summed working time over the plain loop's time: about 1 when the replicas
    // had their cores to themselves; well above 1 when another program took a share of them
    // (a slice's time is wall time, so a preempted replica looks like a slow one).
    auto inflation = [&](const Series& s) {
      double w = 0;
      for (const auto& q : s.median_profile().processes)
        if (q.name == "work" || (q.name.rfind("work/", 0) == 0 && q.name != "work/distribute" && q.name != "work/collect"))
          w += q.work_ns;
      return w / loop.median();
    };
    work_inflation_2t = inflation(k2_2t);
    out["replicated_work_inflation_tbb_1t"] = inflation(k2_1t);
    out["replicated_work_inflation_tbb_2t"] = work_inflation_2t;
    std::snprintf(line, sizeof line, "  replicas' work / loop time: %.3f on tbb_1t, %.3f on tbb_2t (1.0 = undisturbed)", inflation(k2_1t),
                  work_inflation_2t);
    table.push_back(line);
    {
      const mcpl::Profile& p = k2_2t.median_profile();
      table.push_back("  k=2 tbb_2t median run, per process: work ms / ready ms / wait-in ms / wait-out ms / slices");
      for (const auto& q : p.processes) {
        std::snprintf(line, sizeof line, "    %-16s %8.2f %8.2f %8.2f %8.2f %8llu", q.name.c_str(), q.work_ns / 1e6, q.ready_ns / 1e6,
                      q.wait_in_ns / 1e6, q.wait_out_ns / 1e6, static_cast<unsigned long long>(q.slices));
        table.push_back(line);
      }
    }
    keep.push_back(std::move(k2_1t));
    profiles_to_print.emplace_back("replicated k=2 tbb_1t", &keep.back().median_profile());
    keep.push_back(std::move(k2_2t));
    profiles_to_print.emplace_back("replicated k=2 tbb_2t", &keep.back().median_profile());
    keep.push_back(std::move(k1_2t));
    profiles_to_print.emplace_back("single stage k=1 tbb_2t", &keep.back().median_profile());
  }

  end_section("replicated");

  // ---- noise ------------------------------------------------------------------------------
  {
    const double load_end = loadavg_1m();
    auto worst = std::min_element(solo_cpu.begin(), solo_cpu.end(),
                                  [](const auto& a, const auto& b) { return a.second < b.second; });
    json nj;
    nj["loadavg_1m_start"] = load_start;
    nj["loadavg_1m_end"] = load_end;
    nj["min_solo_cpu_share"] = worst != solo_cpu.end() ? worst->second : 1.0;
    nj["min_solo_cpu_share_at"] = worst != solo_cpu.end() ? worst->first : std::string();
    nj["replicated_work_inflation_tbb_2t"] = work_inflation_2t;
    double max_external = 0;
    std::string ext_text;
    for (const auto& [name, cpus] : external) {
      nj["external_cpus_" + name] = cpus;
      max_external = std::max(max_external, cpus);
      ext_text += (ext_text.empty() ? "" : ", ") + name + " " + (cpus < 0 ? std::string("?") : fmt("%.2f", cpus));
    }
    const bool noisy = (worst != solo_cpu.end() && worst->second < 0.9) || work_inflation_2t > 1.15 || max_external > 0.25;
    nj["noisy"] = noisy;
    out["noise"] = nj;
    table.push_back("");
    std::snprintf(line, sizeof line, "noise: load average %.2f at start, %.2f at end; lowest cpu%% of a single-thread run %.0f%% (%s)",
                  load_start, load_end, worst != solo_cpu.end() ? worst->second * 100 : 100.0,
                  worst != solo_cpu.end() ? worst->first.c_str() : "-");
    table.push_back(line);
    table.push_back("  CPUs kept busy by other programs, per section: " + ext_text);
    if (noisy)
      table.push_back("  NOISY: other programs took CPU time during the run (more than 0.25 CPU, a single-thread run under 90% cpu, "
                      "or the replicas' work over 1.15 x the loop): timings are inflated and 2-thread runs may have had one thread");
    table.push_back("  (cpu% = CPU time of the calling thread / wall time of the run, median over repeats;");
    table.push_back("   par = summed process working time / wall time of the median run, from RunResult::profile)");
  }

  // ---- targets ------------------------------------------------------------------------------
  const std::vector<Target> targets = {{"handoff_ns_sequential", true, 50},
                                       {"handoff_ns_tbb_2t", true, 200},
                                       {"chain8_overhead_pct", true, 5},
                                       {"replicated_speedup_2t", false, 1.8}};
  json tj;
  bool all_met = true;
  table.push_back("");
  table.push_back("targets");
  for (const Target& t : targets) {
    const double v = out.at(t.key).get<double>();
    const bool met = t.at_most ? v <= t.threshold : v >= t.threshold;
    all_met = all_met && met;
    tj[t.key] = {{"value", v}, {"op", t.at_most ? "<=" : ">="}, {"threshold", t.threshold}, {"met", met}};
    std::snprintf(line, sizeof line, "  %-24s %s %-6g %10.2f   %s", t.key.c_str(), t.at_most ? "<=" : ">=", t.threshold, v,
                  met ? "PASS" : "MISS");
    table.push_back(line);
  }
  out["targets"] = tj;
  out["all_targets_met"] = all_met;
  out["details"] = details;

  if (opt.json_out) {
    std::cout << out.dump(2) << std::endl;
  } else {
    for (const auto& l : table) std::cout << l << '\n';
    if (opt.profile) {
      for (const auto& [name, p] : profiles_to_print) {
        std::cout << "\n=== profile of the median run: " << name << " ===\n" << p->to_text();
      }
    }
    std::cout.flush();
  }
  return 0;
}

void usage(std::ostream& os) {
  os << "usage: runtime_bench [--json] [--quick] [--repeat N] [--profile]\n"
        "  --json      print exactly one JSON object on stdout (a table otherwise)\n"
        "  --quick     small sizes, for a smoke test (a few seconds)\n"
        "  --repeat N  repetitions of every measurement, median reported (default 5)\n"
        "  --profile   with the table, also print the runtime profile of each median run\n";
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  const std::vector<std::string> args(argv + 1, argv + argc);
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--json") {
      opt.json_out = true;
    } else if (a == "--quick") {
      opt.quick = true;
    } else if (a == "--profile") {
      opt.profile = true;
    } else if (a == "--repeat" || a.rfind("--repeat=", 0) == 0) {
      std::string v;
      if (a == "--repeat") {
        if (i + 1 >= args.size()) {
          std::cerr << "runtime_bench: --repeat needs a number\n";
          return 2;
        }
        v = args[++i];
      } else {
        v = a.substr(9);
      }
      char* end = nullptr;
      const long r = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || r < 1 || r > 1000) {
        std::cerr << "runtime_bench: --repeat wants a whole number from 1 to 1000, not '" << v << "'\n";
        return 2;
      }
      opt.repeat = static_cast<int>(r);
    } else if (a == "-h" || a == "--help") {
      usage(std::cout);
      return 0;
    } else {
      std::cerr << "runtime_bench: unknown option '" << a << "'\n";
      usage(std::cerr);
      return 2;
    }
  }
  try {
    return bench(opt);
  } catch (const BenchError& e) {
    std::cerr << "runtime_bench: verification failed: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "runtime_bench: " << e.what() << '\n';
    return 1;
  }
}
