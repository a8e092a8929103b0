// mcpl gaze profile / mcpl gaze balance: the profile and the stream balancing of the pose
// graphs (mcpl profile, mcpl balance) on the gaze pipeline's graph. The same runtime analysis
// names the bottleneck; the same balance() replicates it, here over the stages that map each
// frame on its own (gaze::replicable_stages()), and checks that every trial gives the same
// results (a hash of every frame's estimate, class and probabilities).
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "mcpl/commands.hpp"
#include "mcpl/gaze/pipeline.hpp"
#include "mcpl/gaze_args.hpp"
#include "mcpl/output.hpp"

namespace mcpl::cli {

namespace {

namespace fs = std::filesystem;

// FNV-1a over what the pipeline says of each frame: replication must not change a bit of it.
std::uint64_t results_hash(const gaze::PipelineResult& r) {
  std::uint64_t h = 1469598103934665603ULL;
  const auto mix = [&h](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
  };
  for (const gaze::FrameResult& f : r.frames) {
    mix(&f.frame, sizeof f.frame);
    const int g[2] = {f.gaze ? f.gaze->first : -1, f.gaze ? f.gaze->second : -1};
    mix(g, sizeof g);
    mix(&f.cls, sizeof f.cls);
    if (!f.probabilities.empty()) mix(f.probabilities.data(), f.probabilities.size() * sizeof(float));
  }
  return h;
}

struct ProfileGazeCli {
  GazeInputs in;
  std::string out;
  std::size_t trace_cap = RunOptions{}.trace_event_cap;
};

int run_profile_gaze(const ProfileGazeCli& c) {
  gaze::PipelineOptions o = c.in.options();
  gaze::PipelineResult res;
  Graph g = gaze::build_gaze_graph(o, res);
  make_out_dir(c.out);
  if (!c.in.quiet) std::cerr << "mcpl: profiling the gaze pipeline (" << g.processes().size() << " processes)\n";
  RunOptions ro = c.in.run_options();
  ro.trace = true;
  ro.trace_event_cap = c.trace_cap;
  const double cpu0 = process_cpu_ns();
  const RunResult run = mcpl::run(g, ro);
  if (!run.ok()) throw DeadlockError(*run.deadlock);
  ProfileReport rep = analyse(run.profile, run.trace ? &*run.trace : nullptr);
  rep.process_cpu_ns = process_cpu_ns() - cpu0;
  std::ostringstream text;
  const double frames = static_cast<double>(std::max<std::size_t>(1, res.frames.size()));
  char line[200];
  std::snprintf(line, sizeof line, "gaze pipeline: %zu frames of %d x %d, %.2f ms per frame (%.1f fps)\n\n", res.frames.size(), res.width, res.height,
                run.profile.wall_ns / 1e6 / frames, frames / (run.profile.wall_ns / 1e9));
  text << line << rep.to_text();
  write_profile_folder(c.out, text.str(), rep, run, true, c.in.quiet);
  return kOk;
}

struct BalanceGazeCli {
  GazeInputs in;
  std::string out, model = "desktop";
  std::size_t per_stage = 4;
  double target_ms = 0, min_gain = 0.03;
  int repeat = 1;
};

int run_balance_gaze(const BalanceGazeCli& c) {
  const gaze::PipelineOptions base = c.in.options();
  {
    gaze::PipelineResult probe;
    (void)gaze::build_gaze_graph(base, probe);  // every input checked before any trial runs
  }
  make_out_dir(c.out);
  std::vector<BalanceStage> stages;
  const bool recognition = !base.weights.empty();
  for (const std::string& s : gaze::replicable_stages()) {
    if (!recognition && s != "noise_reduction" && s != "proposals") continue;
    const auto it = base.replicas.find(s);
    stages.push_back({s, "cpu_stage", it == base.replicas.end() ? std::size_t{1} : it->second, StageShape::round_robin});
  }
  BalanceOptions bo;
  bo.model = parse_balance_model(c.model);
  bo.budget.per_stage["cpu_stage"] = c.per_stage;
  if (c.target_ms > 0) bo.target_ms = c.target_ms;
  bo.min_gain = c.min_gain;
  bo.repeat = c.repeat;
  int runs = 0;
  const BalanceMeasure measure = [&](const Replicas& reps, bool record) {
    gaze::PipelineOptions o = base;
    o.progress = {};
    o.replicas.clear();
    for (const auto& [name, k] : reps)
      if (k != 1) o.replicas[name] = k;
    gaze::PipelineResult res;
    Graph g = gaze::build_gaze_graph(o, res);
    RunOptions ro = c.in.run_options();
    ro.record_service = record;
    ++runs;
    BalanceRun br;
    br.run = mcpl::run(g, ro);
    if (!br.run.ok()) throw DeadlockError(*br.run.deadlock);
    br.iterations = static_cast<int>(std::max<std::size_t>(1, res.frames.size()));
    br.wall_ms_per_iteration = br.run.profile.wall_ns / 1e6 / br.iterations;
    br.output_hash = results_hash(res);
    return br;
  };
  const auto progress = [&](const std::string& l) {
    if (!c.in.quiet) std::cerr << "mcpl: " << l << "\n";
  };
  const BalanceResult r = balance(stages, measure, bo, progress);
  std::ostringstream text;
  text << "gaze pipeline, time per frame (ms); " << c.model << " model; at most " << c.per_stage << " copies of a stage\n" << r.to_text();
  std::string flag;
  for (const auto& [name, k] : r.final.replicas)
    if (k > 1) flag += (flag.empty() ? "" : ",") + name + "=" + std::to_string(k);
  text << "balanced: " << (flag.empty() ? std::string("no stage replicated") : "mcpl gaze run ... --replicas " + flag) << "\n";
  const fs::path dir(c.out);
  write_file((dir / "balance.txt").string(), text.str());
  write_file((dir / "balance.json").string(), r.to_json());
  std::cout << text.str();
  if (!c.in.quiet) std::cerr << "mcpl: " << runs << " runs; wrote " << (dir / "balance.txt").string() << ", balance.json\n";
  return kOk;
}

}  // namespace

void add_gaze_tuning(CLI::App* g, Command& selected) {
  auto pc = std::make_shared<ProfileGazeCli>();
  CLI::App* p = g->add_subcommand("profile",
                                  "Profile the gaze pipeline's graph as mcpl profile does a pose design: the bottleneck and its evidence, "
                                  "report.txt/json, profile.json, trace.json, graph.dot/svg, occupancy.svg");
  add_gaze_inputs(p, pc->in);
  p->add_option("--out", pc->out, "Folder for the files")->required();
  p->add_option("--trace-cap", pc->trace_cap, "Most events the trace records")->check(CLI::PositiveNumber);
  p->callback([pc, &selected] { selected = [pc] { return run_profile_gaze(*pc); }; });

  auto bc = std::make_shared<BalanceGazeCli>();
  CLI::App* b = g->add_subcommand("balance",
                                  "Balance the gaze pipeline as mcpl balance does a pose design: replicate its bottleneck stage while it "
                                  "pays (the results checked unchanged at every trial); balance.txt/json and the --replicas to run with");
  add_gaze_inputs(b, bc->in);
  b->add_option("--out", bc->out, "Folder for balance.txt and balance.json")->required();
  b->add_option("--model", bc->model, "desktop: measured on this machine's threads; dataflow: every stage its own processor, predicted from one recorded run")
      ->check(CLI::IsMember({"desktop", "dataflow"}));
  b->add_option("--max-copies", bc->per_stage, "The most copies of one stage")->check(CLI::Range(1, 16));
  b->add_option("--target-ms", bc->target_ms, "Stop when the time per frame is at most this")->check(CLI::PositiveNumber);
  b->add_option("--min-gain", bc->min_gain, "A step is kept if it saves at least this share of the time per frame")->check(CLI::Range(0.0, 1.0));
  b->add_option("--repeat", bc->repeat, "Runs per design; its fastest counts")->check(CLI::Range(1, 20));
  b->callback([bc, &selected] { selected = [bc] { return run_balance_gaze(*bc); }; });
}

}  // namespace mcpl::cli
