// mcpl example: runs the example tracking graph and prints its profile.
#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <iostream>

#include "example/tracking.hpp"
#include "mcpl/commands.hpp"
#include "mcpl/output.hpp"

namespace mcpl::cli {

namespace {
struct ExampleOptions {
  example::TrackingConfig cfg;
  std::string executor = "tbb";
  int threads = 0;
  std::uint64_t seed = 1;
  bool json = false;
  bool grow = false;
  std::size_t trace_cap = RunOptions{}.trace_event_cap;
  std::string profile, trace, dot, svg, report;
};

int run_example(const ExampleOptions& o) {
  example::TrackingResult result;
  Graph g = example::build_tracking_graph(o.cfg, result);
  RunOptions ro;
  ro.executor = parse_executor(o.executor);
  ro.threads = o.threads;
  ro.seed = o.seed;
  ro.grow_full_channels = o.grow;
  ro.trace = !o.trace.empty();
  ro.trace_event_cap = o.trace_cap;
  if (!o.json)
    std::cerr << "mcpl: running graph 'tracking' (" << o.cfg.frames << " frames, " << o.cfg.particles << " particles, "
              << o.cfg.replicas << " likelihood replicas) on " << o.executor << "...\n";
  const double cpu0 = process_cpu_ns();
  RunResult r = run(g, ro);
  const double cpu = process_cpu_ns() - cpu0;
  if (!r.ok()) throw DeadlockError(*r.deadlock);
  write_artefacts(r, o.profile, o.trace, o.dot, o.svg);
  if (!o.report.empty()) {
    ProfileReport rep = analyse(r.profile, r.trace ? &*r.trace : nullptr);
    rep.process_cpu_ns = cpu;
    const bool as_json = o.report.size() >= 5 && o.report.compare(o.report.size() - 5, 5, ".json") == 0;
    write_file(o.report, as_json ? rep.to_json() : rep.to_text());
    std::cerr << "mcpl: report written to " << o.report << " (bottleneck: " << (rep.bottleneck.found ? rep.bottleneck.unit : "none")
              << ")\n";
  }
  if (o.json) {
    nlohmann::json j;
    j["graph"] = "tracking";
    j["executor"] = r.profile.executor;
    j["threads"] = r.profile.threads;
    j["frames"] = o.cfg.frames;
    j["particles"] = o.cfg.particles;
    j["replicas"] = o.cfg.replicas;
    j["rmse"] = result.rmse;
    j["wall_ms"] = r.profile.wall_ns / 1e6;
    j["output_hash"] = result.output_hash;
    j["profile"] = nlohmann::json::parse(r.profile.to_json());
    std::cout << j.dump(2) << "\n";
    return kOk;
  }
  std::cout << r.profile.to_text() << "\n";
  for (const auto& gch : r.grown)
    std::cout << "grown: " << gch.channel << " from depth " << gch.initial_depth << " to " << gch.needed_depth << "\n";
  std::cout << std::fixed << std::setprecision(4) << "tracking RMSE over " << result.estimate_x.size() << " frames: " << result.rmse
            << " (the raw measurements: " << o.cfg.measurement_sigma * std::sqrt(2.0) << ")\n"
            << "output hash: " << std::hex << result.output_hash << std::dec << "\n";
  return kOk;
}
}  // namespace

void add_example(CLI::App& app, Command& selected) {
  auto opts = std::make_shared<ExampleOptions>();
  CLI::App* c = app.add_subcommand("example", "Run the example graph (a particle-filter tracker) and print its profile");
  c->add_option("--executor", opts->executor, "tbb or sequential")->check(CLI::IsMember({"tbb", "sequential"}));
  c->add_option("--threads", opts->threads, "TBB worker threads (0: one per core)")->check(CLI::NonNegativeNumber);
  c->add_option("--frames", opts->cfg.frames, "Frames to track")->check(CLI::PositiveNumber);
  c->add_option("--particles", opts->cfg.particles, "Particles per frame")->check(CLI::PositiveNumber);
  c->add_option("--replicas", opts->cfg.replicas, "Copies of the likelihood stage")->check(CLI::PositiveNumber);
  c->add_option("--work", opts->cfg.likelihood_work, "Synthetic work per particle in the likelihood")->check(CLI::PositiveNumber);
  c->add_option("--depth", opts->cfg.depth, "Depth of the particle channels")->check(CLI::PositiveNumber);
  c->add_option("--seed", opts->seed, "Random seed");
  c->add_flag("--grow-fifos", opts->grow, "On an artificial deadlock grow the full channel and go on (Parks)");
  c->add_option("--profile", opts->profile, "Write the profile as JSON to this file");
  c->add_option("--trace", opts->trace, "Write a Chrome trace (Perfetto) to this file");
  c->add_option("--trace-cap", opts->trace_cap, "Most events the trace records")->check(CLI::PositiveNumber);
  c->add_option("--dot", opts->dot, "Write the graph, coloured by stall, as Graphviz to this file");
  c->add_option("--svg", opts->svg, "Render the coloured graph to this SVG file (needs Graphviz)");
  c->add_option("--report", opts->report,
                 "Write the profile report (bottleneck and its evidence) to this file; JSON when it ends in .json");
  c->add_flag("--json", opts->json, "Print one JSON object instead of tables");
  c->callback([opts, &selected] { selected = [opts] { return run_example(*opts); }; });
}

}  // namespace mcpl::cli
