// mcpl gaze partition: which modules of the gaze pipeline to put on the FPGA's logic to meet a
// frame time and a latency (graphs/gaze/include/mcpl/gaze/partition.hpp): the graph is run once
// on the recording to measure every module here, the PL times come from the model of the lowered
// region and from the paper's Table 9, and every assignment is evaluated.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "mcpl/commands.hpp"
#include "mcpl/gaze/partition.hpp"
#include "mcpl/gaze_args.hpp"
#include "mcpl/output.hpp"

namespace mcpl::cli {

namespace {

struct PartitionCli {
  GazeInputs in;
  gaze::PartitionOptions p;
  std::string ps = "here", json, picture;
};

int run_partition(const PartitionCli& c) {
  gaze::PipelineOptions o = c.in.options();
  if (o.backbone.empty())
    throw std::invalid_argument("gaze partition: the recognition's modules are part of the partition; drop --no-recognition");
  gaze::PipelineResult res;
  Graph g = gaze::build_gaze_graph(o, res);
  if (!c.in.quiet)
    std::cerr << "mcpl: gaze partition: measuring every module on the recording (" << c.in.run_options().threads << " thread"
              << (c.in.run_options().threads == 1 ? "" : "s") << ")\n";
  const RunResult rr = mcpl::run(g, c.in.run_options());
  if (!rr.ok()) throw DeadlockError(*rr.deadlock);
  if (res.frames.empty()) throw std::runtime_error(o.video.string() + ": no frame was read");
  gaze::PartitionOptions p = c.p;
  p.ps_a53 = c.ps == "a53";
  double cycles = 0;
  gaze::PartitionResult r = gaze::partition(gaze::module_times(res, o, p, &cycles), p);
  r.frames = static_cast<long>(res.frames.size());
  r.kde_cycles_p95 = cycles;
  std::cout << gaze::partition_text(r);
  if (!c.json.empty()) {
    write_file(c.json, gaze::partition_json(r));
    std::cout << "wrote " << c.json << "\n";
  }
  if (!c.picture.empty()) {
    gaze::write_partition_picture(r, c.picture);
    std::cout << "wrote " << c.picture << "\n";
  }
  return kOk;
}

}  // namespace

void add_gaze_partition(CLI::App* g, Command& selected) {
  auto c = std::make_shared<PartitionCli>();
  c->in.threads = 1;  // each module's time without the other stages' contention
  CLI::App* s = g->add_subcommand("partition",
                                  "Assign the gaze pipeline's modules to the processors (PS) or the FPGA logic (PL) to meet a frame time and a latency: "
                                  "each module measured here, its PL time from our model of the lowered region or the paper's Table 9, every assignment "
                                  "evaluated, the paper's Tables 1-2 beside");
  add_gaze_inputs(s, c->in);
  s->add_option("--frame-ms", c->p.frame_ms, "The target frame time (40: 25 fps)")->check(CLI::PositiveNumber);
  s->add_option("--latency-ms", c->p.latency_ms, "The target latency")->check(CLI::PositiveNumber);
  s->add_option("--ps", c->ps, "The PS's times: here (measured on this machine) or a53 (the paper's ARM A53 column)")->check(CLI::IsMember({"here", "a53"}));
  s->add_option("--ps-cores", c->p.ps_cores, "The PS's cores sharing its modules (this machine 2, the ZCU102's A53 4)")->check(CLI::Range(1, 64));
  s->add_option("--axi-gbps", c->p.axi_gb_per_s, "PS <-> PL bandwidth in GB/s")->check(CLI::PositiveNumber);
  s->add_option("--axi-setup-us", c->p.axi_setup_us, "Per transfer, in microseconds")->check(CLI::NonNegativeNumber);
  s->add_option("--clock-mhz", c->p.pl_clock_mhz, "The lowered region's clock in the model")->check(CLI::PositiveNumber);
  s->add_option("--json", c->json, "Write the modules and every assignment as JSON");
  s->add_option("--picture", c->picture, "Write a PNG: one frame's timeline on the PS, AXI and PL lanes, chosen and paper's");
  s->callback([c, &selected] { selected = [c] { return run_partition(*c); }; });
}

}  // namespace mcpl::cli
