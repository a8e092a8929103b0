// mcpl balance: replicate a pose-estimation design's bottleneck stage (raster cores, pairwise
// cores) and repeat until the target is met, the budget is spent or no step helps
// (runtime/include/mcpl/runtime/balance.hpp: the dataflow model predicts every trial from one
// recorded run and runs the balanced design to confirm it; the desktop model runs each trial);
// print each step and write the balanced synth.yaml.
#include <unistd.h>

#include <algorithm>
#include <cmath>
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
struct BalanceCli : DesignArgs {
  std::string out, model = "dataflow", work = "declared";
  std::string budget = "raster_cores=16,pairwise_cores=4";
  double target_ms = 0;
  double min_gain = 0.03;
  int iterations = 10;
  int repeat = 2;
  std::size_t candidates = 3, max_runs = 40;
};

// "raster_cores=16,pairwise_cores=4[,raster_cores_total=64]": per synth.yaml key the most one
// stage may have (the key's own meaning: cores per unit), with _total the most of all stages.
BalanceBudget parse_budget(const std::string& text, const std::vector<pose::ReplicableStage>& stages) {
  std::map<std::string, std::string> kind_of_key;
  for (const auto& s : stages) kind_of_key[s.synth_key] = s.kind;
  std::string keys;
  for (const auto& [k, v] : kind_of_key) keys += (keys.empty() ? "" : ", ") + k + ", " + k + "_total";
  BalanceBudget b;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw std::runtime_error("--budget: '" + item + "' is not key=count (keys: " + keys + ")");
    std::string key = item.substr(0, eq);
    const std::string val = item.substr(eq + 1);
    std::size_t used = 0;
    long n = 0;
    try {
      n = std::stol(val, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != val.size() || val.empty() || n < 1 || n > 1024)
      throw std::runtime_error("--budget: '" + item + "': the count must be a whole number in [1, 1024]");
    const bool total = key.size() > 6 && key.compare(key.size() - 6, 6, "_total") == 0;
    if (total) key.resize(key.size() - 6);
    const auto it = kind_of_key.find(key);
    if (it == kind_of_key.end()) {
      // A key of the design's synth.yaml that this design has no stage of is no error (a rigid
      // filter has no pairwise cores); anything else is.
      if (key == "raster_cores" || key == "pairwise_cores") continue;
      throw std::runtime_error("--budget: unknown key '" + item.substr(0, eq) + "' (keys: " + keys + ")");
    }
    (total ? b.total : b.per_stage)[it->second] = static_cast<std::size_t>(n);
  }
  return b;
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '<') o += "&lt;";
    else if (ch == '>') o += "&gt;";
    else if (ch == '&') o += "&amp;";
    else o += ch;
  }
  return o;
}

// The balance's trials as a bar chart: time per iteration of each trial, kept ones green.
std::string balance_svg(const BalanceResult& r) {
  const double W = 760, H = 300, left = 60, right = 20, top = 30, bottom = 60;
  const std::size_t n = r.steps.size() + 1;
  double ymax = r.initial.ms_per_iteration;
  for (const auto& s : r.steps) ymax = std::max(ymax, s.point.ms_per_iteration);
  ymax = ymax > 0 ? ymax * 1.1 : 1.0;
  const double bw = (W - left - right) / static_cast<double>(n);
  std::ostringstream o;
  char buf[512];
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"18\" font-size=\"13\">mcpl balance (%s model): time per iteration of each trial (green: kept)</text>\n",
                left, to_string(r.model).c_str());
  o << buf;
  auto y_of = [&](double v) { return top + (H - top - bottom) * (1.0 - v / ymax); };
  for (int t = 0; t <= 4; ++t) {
    const double v = ymax * t / 4.0;
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%g\" x2=\"%g\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/><text x=\"%g\" y=\"%.1f\" text-anchor=\"end\">%.0f</text>\n", left,
                  W - right, y_of(v), y_of(v), left - 4, y_of(v) + 4, v);
    o << buf;
  }
  std::snprintf(buf, sizeof buf, "<text x=\"14\" y=\"%g\" transform=\"rotate(-90 14 %g)\" text-anchor=\"middle\">ms per iteration</text>\n",
                (top + H - bottom) / 2, (top + H - bottom) / 2);
  o << buf;
  double best = r.initial.ms_per_iteration;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = i == 0 ? r.initial.ms_per_iteration : r.steps[i - 1].point.ms_per_iteration;
    const bool kept = i == 0 || r.steps[i - 1].accepted;
    const std::string colour = i == 0 ? "#6b7fa8" : kept ? "#3c9a48" : "#b9b9b9";
    const double x = left + bw * static_cast<double>(i) + bw * 0.15;
    std::snprintf(buf, sizeof buf, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\">", x, y_of(v), bw * 0.7,
                  y_of(0) - y_of(v), colour.c_str());
    o << buf << "<title>" << xml_escape(i == 0 ? std::string("start") : r.steps[i - 1].label()) << "</title></rect>\n";
    std::snprintf(buf, sizeof buf, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%.1f</text>\n", x + bw * 0.35, y_of(v) - 3, v);
    o << buf;
    std::snprintf(buf, sizeof buf, "<text x=\"%.1f\" y=\"%g\" text-anchor=\"middle\">%s</text>\n", x + bw * 0.35, H - bottom + 14,
                  i == 0 ? "start" : std::to_string(i).c_str());
    o << buf;
    if (kept) best = v;
  }
  std::snprintf(buf, sizeof buf, "<line x1=\"%g\" x2=\"%g\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#3c9a48\" stroke-dasharray=\"4 3\"/>\n", left, W - right,
                y_of(best), y_of(best));
  o << buf;
  if (r.target_ms) {
    std::snprintf(buf, sizeof buf, "<line x1=\"%g\" x2=\"%g\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#c0392b\" stroke-dasharray=\"2 2\"/><text x=\"%g\" y=\"%.1f\" fill=\"#c0392b\" text-anchor=\"end\">target</text>\n",
                  left, W - right, y_of(*r.target_ms), y_of(*r.target_ms), W - right, y_of(*r.target_ms) - 3);
    o << buf;
  }
  std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"%g\">trial; %s</text>\n", left, H - bottom + 32, xml_escape(r.stop_reason.substr(0, 110)).c_str());
  o << buf;
  o << "</svg>\n";
  return o.str();
}

int run_balance(const BalanceCli& c) {
  namespace fs = std::filesystem;
  make_out_dir(c.out);
  pose::Problem p = c.problem();
  p.design.runtime.iterations = c.iterations;
  const std::vector<pose::ReplicableStage> rstages = pose::replicable_stages(p);
  BalanceOptions o;
  o.model = parse_balance_model(c.model);
  o.budget = parse_budget(c.budget, rstages);
  if (c.target_ms > 0) o.target_ms = c.target_ms;
  o.min_gain = c.min_gain;
  o.candidates = c.candidates;
  o.max_runs = c.max_runs;
  o.repeat = c.repeat;
  std::vector<BalanceStage> stages;
  std::map<std::string, int> synth_wide;  // stage -> the synth.yaml-wide count it falls back to
  for (const auto& s : rstages) {
    stages.push_back({s.name, s.kind, static_cast<std::size_t>(s.replicas), s.split ? StageShape::split : StageShape::round_robin});
    synth_wide[s.name] = s.synth_wide;
  }
  const std::string algo = pose::to_string(p.design.synth.algorithm);
  if (!c.quiet)
    std::cerr << "mcpl: balancing " << algo << " on '" << p.frame.id << "' (" << p.model.name() << ", " << stages.size()
              << " replicable stages, " << p.particles() << " particles, " << p.iterations() << " iterations per run, " << c.model
              << " model)\n";

  auto replicas_for = [&](const Replicas& reps) {
    std::map<std::string, int> out;
    for (const auto& [name, k] : reps)
      if (static_cast<int>(k) != synth_wide[name]) out[name] = static_cast<int>(k);
    return out;
  };
  int runs = 0;
  const bool tty = isatty(fileno(stderr)) != 0;
  std::map<Replicas, Profile> profiles;  // of every run, for the balanced design's coloured graph
  const BalanceMeasure measure = [&](const Replicas& reps, bool record) {
    p.design.synth.replicas = replicas_for(reps);
    pose::GraphOptions go = c.graph_options();
    go.run.record_service = record;
    go.run.service_clock = c.work == "cpu" ? RunOptions::ServiceClock::thread_cpu : RunOptions::ServiceClock::declared;
    ++runs;
    if (!c.quiet && tty) std::cerr << "mcpl: run " << runs << " ...\r" << std::flush;  // overwritten by the next line
    pose::EstimateResult r = pose::estimate_graph(p, go, {});
    BalanceRun br;
    br.iterations = p.iterations();
    // The whole run over its iterations, as the dataflow model's makespan is: the median of the
    // per-iteration times says little where filters run ahead of each other (the part filters).
    br.wall_ms_per_iteration = r.run->profile.wall_ns / 1e6 / p.iterations();
    br.output_hash = r.output_hash;
    profiles[reps] = r.run->profile;
    br.run = std::move(*r.run);
    return br;
  };
  auto progress = [&](const std::string& line) {
    if (!c.quiet) std::cerr << "mcpl: " << line << "\n";
  };
  const BalanceResult res = balance(stages, measure, o, progress);

  std::ostringstream text;
  text << "design: " << algo << " on '" << p.frame.id << "' (" << p.model.name() << "), " << p.particles() << " particles, "
       << p.iterations() << " iterations per run; " << c.synth << "; budget " << c.budget << "\n";
  text << res.to_text();
  p.design.synth.replicas = replicas_for(res.final.replicas);
  const fs::path dir(c.out);
  pose::write_synth(p.design.synth, dir / "synth.yaml");
  write_file((dir / "balance.txt").string(), text.str());
  write_file((dir / "balance.json").string(), res.to_json());
  write_file((dir / "balance.svg").string(), balance_svg(res));
  bool svg = false;
  if (auto it = profiles.find(res.final.replicas); it != profiles.end()) {
    write_file((dir / "graph.dot").string(), it->second.to_dot());
    svg = render_svg((dir / "graph.dot").string(), (dir / "graph.svg").string());
  }
  std::cout << text.str();
  if (!c.quiet)
    std::cerr << "mcpl: wrote " << (dir / "synth.yaml").string() << " (balanced), balance.txt, balance.json, balance.svg, graph.dot"
              << (svg ? ", graph.svg" : "") << "\n";
  return kOk;
}
}  // namespace

void add_balance(CLI::App& app, Command& selected) {
  auto c = std::make_shared<BalanceCli>();
  CLI::App* s = app.add_subcommand("balance",
                                   "Balance a pose-estimation design: replicate its bottleneck stage, repeat until the target, the "
                                   "budget or no gain (dataflow: every trial predicted from one recorded run, the result run to "
                                   "confirm); write the balanced synth.yaml and the steps");
  add_design_options(s, *c);
  s->add_option("--out", c->out, "Folder for synth.yaml (balanced), balance.txt/json/svg, graph.dot/svg")->required();
  s->add_option("--budget", c->budget,
                "Most replicas per stage by synth.yaml key (raster_cores=16,pairwise_cores=4), and of all stages with _total "
                "(raster_cores_total=64)")
      ->capture_default_str();
  s->add_option("--target-ms", c->target_ms, "Stop when the time per iteration is at most this")->check(CLI::PositiveNumber);
  s->add_option("--model", c->model,
                "dataflow: every process its own processor, as on the FPGA (trials predicted from one run's record, replayed); "
                "desktop: wall time on this machine's threads (a run per trial)")
      ->check(CLI::IsMember({"dataflow", "desktop"}))
      ->capture_default_str();
  s->add_option("--work", c->work,
                "What the dataflow model's record counts as work: declared (the raster and pairwise cores' cost models, "
                "the same on any machine and load; the other processes' CPU time) or cpu (every process's thread CPU time)")
      ->check(CLI::IsMember({"declared", "cpu"}))
      ->capture_default_str();
  s->add_option("--min-gain", c->min_gain, "A step is kept if it saves at least this share of the time per iteration")
      ->check(CLI::Range(0.0, 0.9))
      ->capture_default_str();
  s->add_option("--iterations", c->iterations, "Iterations per run (the design's own count is for accuracy, not needed here)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  s->add_option("--repeat", c->repeat, "Runs per measured design; its fastest counts (a busy machine only slows runs down)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  s->add_option("--candidates", c->candidates, "Moves (a stage, or a group of tied stages) tried per step before giving up")->check(CLI::Range(1, 100))->capture_default_str();
  s->add_option("--max-runs", c->max_runs, "Trials at most (desktop: each runs --repeat times; dataflow: each is a replay)")->check(CLI::Range(1, 10000))->capture_default_str();
  s->callback([c, &selected] { selected = [c] { return run_balance(*c); }; });
}

}  // namespace mcpl::cli
