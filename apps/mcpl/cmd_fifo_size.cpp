// mcpl fifo-size: record one run of a pose-estimation design (every process's channel
// operations with the work before each), size every FIFO by replaying that record under
// candidate depths (runtime/include/mcpl/runtime/fifo_sizing.hpp), check the sized depths with
// a real run, and write them into synth.yaml's fifo_depths for the lowering.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include "mcpl/commands.hpp"
#include "mcpl/design_args.hpp"
#include "mcpl/output.hpp"
#include "mcpl/pose/config.hpp"
#include "mcpl/pose/estimator.hpp"
#include "mcpl/pose/problem.hpp"

namespace mcpl::cli {

namespace {
struct FifoSizeCli : DesignArgs {
  std::string out;
  double max_slowdown = 0.01;
  std::size_t op_cap = RunOptions{}.service_op_cap;
};

int run_fifo_size(const FifoSizeCli& c) {
  namespace fs = std::filesystem;
  make_out_dir(c.out);

  pose::Problem p = c.problem();
  const std::string algo = pose::to_string(p.design.synth.algorithm);
  const pose::Progress progress = iteration_progress(p, c.quiet);
  pose::GraphOptions go = c.graph_options();
  go.run.record_service = true;
  go.run.service_op_cap = c.op_cap;
  if (!c.quiet) std::cerr << "mcpl: recording " << algo << " on '" << p.frame.id << "' (" << p.particles() << " particles, " << p.iterations() << " iterations)\n";
  const pose::EstimateResult rec = pose::estimate_graph(p, go, progress);
  const ServiceRecord& record = *rec.run->service;
  if (record.truncated)
    throw std::runtime_error("the record reached its cap of " + std::to_string(c.op_cap) + " channel operations; raise it with --op-cap");
  std::size_t ops = 0;
  for (const auto& v : record.ops) ops += v.size();
  if (!c.quiet) std::cerr << "mcpl: recorded " << ops << " channel operations; replaying\n";

  FifoSizingOptions so;
  so.max_slowdown = c.max_slowdown;
  const auto t0 = std::chrono::steady_clock::now();
  const FifoSizing s = size_fifos(record, so);
  const double sizing_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!s.sized) {
    std::cout << s.to_text();
    return kError;
  }

  // fifo_depths by producing port, every channel (those inside replicated stages too); the
  // design's "default" stays for channels this run did not have.
  std::map<std::string, std::size_t> depths = p.design.synth.fifo_depths;
  for (const auto& ch : s.channels) depths[ch.out_port] = ch.depth_needed;
  p.design.synth.fifo_depths = depths;
  pose::GraphOptions check = go;
  check.run.record_service = false;
  if (!c.quiet) std::cerr << "mcpl: checking the sized depths with a real run\n";
  bool deadlocked = false;
  std::string deadlock_message;
  pose::EstimateResult at;
  try {
    at = pose::estimate_graph(p, check, progress);
  } catch (const DeadlockError& e) {
    deadlocked = true;
    deadlock_message = e.what();
  }

  std::ostringstream text;
  text << "design: " << algo << " on '" << p.frame.id << "' (" << p.model.name() << "), " << p.particles() << " particles, "
       << p.iterations() << " iterations; " << c.synth << "\n";
  text << "recorded " << ops << " channel operations; a depth is enough if the replay neither deadlocks nor runs more than "
       << 100.0 * c.max_slowdown << " % longer than with unbounded channels; the sizing took " << sizing_s << " s\n\n";
  text << s.to_text();
  if (!deadlocked) {
    std::size_t off = 0;  // every channel must have run at its sized depth
    for (const auto& cp : at.run->profile.channels)
      if (cp.initial_depth != s.channel(cp.name).depth_needed) ++off;
    if (off > 0) throw std::logic_error(std::to_string(off) + " channels of the check run were not built at their sized depth");
    text << "check: a real run at the sized depths completed: time per iteration (steady state) " << pose::steady_ms(at.iteration_ms)
         << " ms, as built " << pose::steady_ms(rec.iteration_ms) << " ms\n";
  } else {
    text << "check: the real run at the sized depths DEADLOCKED:\n" << deadlock_message << "\n";
  }
  const fs::path dir(c.out);
  write_file((dir / "fifo_sizing.txt").string(), text.str());
  pose::write_synth(p.design.synth, dir / "synth.yaml");
  std::cout << text.str();
  if (!c.quiet) std::cerr << "mcpl: wrote " << (dir / "fifo_sizing.txt").string() << ", " << (dir / "synth.yaml").string() << "\n";
  return deadlocked ? kDeadlock : kOk;
}
}  // namespace

void add_fifo_size(CLI::App& app, Command& selected) {
  auto c = std::make_shared<FifoSizeCli>();
  CLI::App* s = app.add_subcommand("fifo-size",
                                   "Size every FIFO of a pose-estimation design: record one run, replay it under candidate "
                                   "depths, check with a real run, write synth.yaml (fifo_depths) and fifo_sizing.txt");
  add_design_options(s, *c);
  s->add_option("--out", c->out, "Folder for the files")->required();
  s->add_option("--max-slowdown", c->max_slowdown, "Largest slowdown a depth may cost against unbounded channels (0.01: 1 %)")
      ->check(CLI::Range(0.0, 10.0));
  s->add_option("--op-cap", c->op_cap, "Most channel operations the record keeps")->check(CLI::PositiveNumber);
  s->callback([c, &selected] { selected = [c] { return run_fifo_size(*c); }; });
}

}  // namespace mcpl::cli
