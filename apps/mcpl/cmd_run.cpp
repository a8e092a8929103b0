// mcpl run: one pose-estimation design on one frame — progress per iteration, then each part's
// estimated pose and, with ground truth, its errors; optionally the profile, the trace and an
// overlay of the estimate.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "mcpl/commands.hpp"
#include "mcpl/design_args.hpp"
#include "mcpl/output.hpp"
#include "mcpl/pose/lower.hpp"
#include "mcpl/pose/numeric.hpp"
#include "mcpl/pose/report.hpp"
#include "mcpl/runtime/burst.hpp"

namespace mcpl::cli {

namespace {
struct RunCli : DesignArgs {
  std::size_t trace_cap = RunOptions{}.trace_event_cap;
  std::size_t burst = 0;
  bool json = false, fused = false, full = false;
  std::string profile, trace, overlay, dot, svg, record, numeric = "double";
};

int run_run(const RunCli& c) {
  pose::Problem p = c.problem();
  const bool progress_lines = !c.quiet;
  const pose::Progress progress = iteration_progress(p, c.quiet);
  if (progress_lines)
    std::cerr << "mcpl: " << pose::to_string(p.design.synth.algorithm) << " on '" << p.frame.id << "' (" << p.model.name() << ", "
              << p.nodes.size() << " nodes, " << p.streams.size() << " message streams, " << p.particles() << " particles, "
              << p.iterations() << " iterations, "
              << (c.fused ? std::string("fused loop") : c.executor + ", " + std::to_string(c.burst == 0 ? pose::auto_burst(p) : c.burst) + " particles a token")
              << ")\n";
  const pose::Numeric numeric = pose::parse_numeric(c.numeric);
  if (numeric != pose::Numeric::double_ && (!c.profile.empty() || !c.trace.empty() || !c.dot.empty() || !c.svg.empty()))
    throw pose::ConfigError("--numeric " + c.numeric + " runs the kernels' loop, not the graph: --profile, --trace, --dot and --svg need --numeric double");
  pose::EstimateResult r;
  if (!c.record.empty()) {
    const std::filesystem::path file = std::filesystem::path(c.record) / "record.bin";
    r = pose::record_run(p, file, c.threads, numeric);
    if (progress_lines) std::cerr << "mcpl: recorded " << p.iterations() << " calls of the region to " << file.string() << "\n";
  } else if (numeric != pose::Numeric::double_) {
    r = pose::estimate_numeric(p, numeric, c.threads, progress);
  } else if (c.fused) {
    r = pose::estimate_fused(p, c.threads, progress);
  } else {
    pose::GraphOptions go = c.graph_options();
    go.run.trace = !c.trace.empty();
    go.run.trace_event_cap = c.trace_cap;
    go.burst = c.burst;
    try {
      r = pose::estimate_graph(p, go, progress);
    } catch (const ProcessFailure& f) {
      // The profile and trace up to the failure, for looking at what went wrong.
      if (f.partial() && (!c.profile.empty() || !c.trace.empty() || !c.dot.empty() || !c.svg.empty())) {
        std::cerr << "mcpl: the run failed; writing what it did until then\n";
        write_artefacts(*f.partial(), c.profile, c.trace, c.dot, c.svg, c.full);
      }
      throw;
    }
    write_artefacts(*r.run, c.profile, c.trace, c.dot, c.svg, c.full);
  }
  const pose::Report rep = pose::make_report(p, r);
  if (!c.overlay.empty()) pose::write_overlay(p, rep, c.overlay);
  if (c.json) {
    std::cout << pose::report_json(p, r, rep).dump(2) << "\n";
    return kOk;
  }
  std::cout << pose::report_text(p, r, rep);
  if (!c.overlay.empty()) std::cout << "overlay: " << c.overlay << "\n";
  return kOk;
}
}  // namespace

void add_run(CLI::App& app, Command& selected) {
  auto c = std::make_shared<RunCli>();
  CLI::App* s = app.add_subcommand("run", "Estimate an object's pose in one frame with a design made by 'mcpl configure'");
  add_design_options(s, *c);
  s->add_option("--burst", c->burst,
                "Particles a token on the per-particle streams: 0 (default) the largest that divides M up to 8, 1 the FPGA's stream (a "
                "particle a token, as --profile of `mcpl profile` sees it); the results do not depend on it")
      ->check(CLI::Range(std::size_t{0}, kBurstMax));
  s->add_flag("--fused", c->fused, "Run the fused-loop baseline (the same kernels, no runtime) instead of the graph");
  s->add_flag("--json", c->json, "Print one JSON object");
  s->add_option("--profile", c->profile, "Write the graph's profile (JSON) to this file");
  s->add_option("--trace", c->trace, "Write a Chrome trace (Perfetto) to this file");
  s->add_option("--trace-cap", c->trace_cap, "Most events the trace records")->check(CLI::PositiveNumber);
  s->add_option("--dot", c->dot, "Write the graph, coloured by stall, as Graphviz");
  s->add_option("--svg", c->svg, "Render the coloured graph to SVG (needs Graphviz)");
  s->add_flag("--full", c->full, "--dot/--svg with every process and channel (default: a box per message stream, a node per replicated stage)");
  s->add_option("--overlay", c->overlay, "Draw the estimate over the image into this PNG");
  s->add_option("--numeric", c->numeric,
                "Number formats of the kernels: double (the graph, or --fused), float, or fixed (synth.yaml's number_formats, the paper's "
                "mixed precision); float and fixed run the kernels' loop")
      ->check(CLI::IsMember({"double", "float", "fixed"}));
  s->add_option("--record", c->record,
                "Record what each iteration reads and writes into DIR/record.bin, for a lowered project's testbench (runs the fused loop, "
                "whose numbers are the graph's)");
  s->callback([c, &selected] { selected = [c] { return run_run(*c); }; });
}

}  // namespace mcpl::cli
