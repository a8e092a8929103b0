// mcpl profile: one pose-estimation design on one frame, run as a graph with the trace on, and
// everything a designer needs to read its channels: the report (bottleneck and evidence), the
// profile, the trace, the coloured graph and the occupancy of the busiest channels over time.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "mcpl/commands.hpp"
#include "mcpl/design_args.hpp"
#include "mcpl/output.hpp"
#include "mcpl/pose/estimator.hpp"
#include "mcpl/hw/power.hpp"
#include "mcpl/pose/hw_model.hpp"
#include "mcpl/pose/problem.hpp"

namespace mcpl::cli {

namespace {
struct ProfileCli : DesignArgs {
  std::string out, model;
  bool full = false;
  std::size_t trace_cap = RunOptions{}.trace_event_cap;
};

int run_profile(const ProfileCli& c) {
  namespace fs = std::filesystem;
  make_out_dir(c.out);

  pose::Problem p = c.problem();
  const std::string algo = pose::to_string(p.design.synth.algorithm);
  if (!c.quiet)
    std::cerr << "mcpl: profiling " << algo << " on '" << p.frame.id << "' (" << p.model.name() << ", " << p.nodes.size() << " nodes, "
              << p.streams.size() << " message streams, " << p.particles() << " particles, " << p.iterations() << " iterations, "
              << c.executor << ")\n";
  const pose::Progress progress = iteration_progress(p, c.quiet);
  pose::GraphOptions go = c.graph_options();
  go.run.trace = true;
  go.run.trace_event_cap = c.trace_cap;
  const double cpu0 = process_cpu_ns();
  const pose::EstimateResult r = pose::estimate_graph(p, go, progress);
  const double cpu = process_cpu_ns() - cpu0;
  const RunResult& run = *r.run;
  AnalysisOptions ao;
  ao.claim = pose::critical_path_claim(p);
  ProfileReport rep = analyse(run.profile, run.trace ? &*run.trace : nullptr, ao);
  rep.process_cpu_ns = cpu;

  std::ostringstream text;
  text << "design: " << algo << " on '" << p.frame.id << "' (" << p.model.name() << "), " << p.particles() << " particles, "
       << p.iterations() << " iterations; " << c.synth << ", " << c.runtime << "\n";
  text << "time per iteration (steady state): " << pose::steady_ms(r.iteration_ms) << " ms\n\n" << rep.to_text();
  if (c.model == "fpga") {
    // The same design as the lowered accelerator would run it: a second, recorded run priced in
    // the FPGA's cycles (docs/hardware-model.md).
    if (!c.quiet) std::cerr << "mcpl: predicting the FPGA's time (a recorded run on the sequential executor)\n";
    // Both mappings of the streams to hardware, from one recorded run.
    const ServiceRecord rec = pose::record_for_hardware(p);
    for (pose::Architecture a : {pose::Architecture::per_stream, pose::Architecture::shared}) {
      const pose::HardwareTiming hwt = pose::predict_hardware(p, rec, {}, hw::xczu9eg(), a);
      const pose::DesignResources res = pose::predict_resources(p, hw::xczu9eg(), a);
      const hw::PowerModel pm;
      const double watts = pm.watts(res.total, hw::xczu9eg().clock_mhz);
      text << "\n" << hwt.to_text() << res.to_text();
      char line[200];
      std::snprintf(line, sizeof line, "power: %.2f W (static %.2f W, dynamic %.2f W); energy per iteration: %.2f mJ\n", watts, pm.static_w,
                    watts - pm.static_w, watts * hwt.timing.ms_per_iteration);
      text << line;
      const auto stages = hwt.critical_stages();
      if (!stages.empty()) text << "bottleneck on the FPGA (" << pose::to_string(a) << "): " << stages.front().first << "\n";
    }
  }

  write_profile_folder(c.out, text.str(), rep, run, c.full, c.quiet);
  return kOk;
}
}  // namespace

void add_profile(CLI::App& app, Command& selected) {
  auto c = std::make_shared<ProfileCli>();
  CLI::App* s = app.add_subcommand("profile",
                                   "Run a pose-estimation design as a graph and report its channels and its bottleneck "
                                   "(report.txt, report.json, profile.json, trace.json, graph.dot/svg, occupancy.svg)");
  add_design_options(s, *c);
  s->add_option("--out", c->out, "Folder for the files")->required();
  s->add_flag("--full", c->full, "graph.dot/svg with every process and channel (default: a box per message stream, a node per replicated stage)");
  s->add_option("--trace-cap", c->trace_cap, "Most events the trace records")->check(CLI::PositiveNumber);
  s->add_option("--model", c->model, "Also predict the design on the FPGA (fpga: its cycles at 200 MHz and its resources, each stream its own datapath as mcpl lower writes it, and one datapath shared by the streams as the first paper's; docs/hardware-model.md)")
      ->check(CLI::IsMember({"fpga"}));
  s->callback([c, &selected] { selected = [c] { return run_profile(*c); }; });
}

}  // namespace mcpl::cli
