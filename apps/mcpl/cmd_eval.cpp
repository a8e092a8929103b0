// mcpl eval: every frame of a dataset made by `mcpl dataset`, each estimated with the default
// design of its own object (`mcpl configure`'s), then per object the median errors and the
// success rate (every part's ADD-S under 2 cm); a table is written too.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "mcpl/commands.hpp"
#include "mcpl/runtime/interrupt.hpp"
#include "mcpl/output.hpp"
#include "mcpl/pose/numeric.hpp"
#include "mcpl/pose/report.hpp"
#include "mcpl/scene/toolparts.hpp"

namespace mcpl::cli {

namespace fs = std::filesystem;

namespace {
struct EvalCli {
  std::string scenes, algorithm = "nbp", executor = "tbb", table, numeric = "double";
  int particles = 256, iterations = 100, threads = 0;
  double mesh_tolerance_px = pose::ConfigureOptions{}.mesh_tolerance_px;
  int pixel_step = pose::ConfigureOptions{}.pixel_step;
  std::uint64_t seed = 1;
  bool json = false, quiet = false;
  std::vector<std::string> objects;  // only these targets
  std::vector<std::string> package_paths;
};

struct ObjectStats {
  int scenes = 0, found = 0;
  std::vector<double> trans, rot, add_s, ms;
};

int run_eval(const EvalCli& c) {
  const auto frames = scene::list_toolparts(c.scenes);
  if (frames.empty()) throw std::runtime_error(c.scenes + ": no frames (expected a dataset made by 'mcpl dataset': images/, annotations/)");
  const pose::Algorithm algorithm = pose::parse_algorithm(c.algorithm);
  const pose::Numeric numeric = pose::parse_numeric(c.numeric);
  std::map<std::string, ObjectStats> stats;
  std::map<std::string, std::vector<metrics::PartModelInfo>> info;
  nlohmann::json runs = nlohmann::json::array();
  int done = 0;
  for (const fs::path& path : frames) {
    throw_if_stopped();  // Ctrl-C: between frames (and within a frame's graph run)
    scene::Frame f = scene::read_toolparts(path);
    const scene::ObjectInstance* target = f.target();
    if (!target) throw scene::SceneError(path.string() + ": the frame does not say which object is its target (no mcpl: objects)");
    if (!c.objects.empty() && std::find(c.objects.begin(), c.objects.end(), target->name) == c.objects.end()) continue;
    fs::path urdf = target->urdf;
    if (urdf.is_relative()) urdf = f.annotation_dir / urdf;
    const model::ArticulatedModel m = model::load_urdf(urdf, load_options(c.package_paths));
    pose::ConfigureOptions co;
    co.algorithm = algorithm;
    co.particles = c.particles;
    co.iterations = c.iterations;
    co.seed = c.seed;
    co.mesh_tolerance_px = c.mesh_tolerance_px;
    co.pixel_step = c.pixel_step;
    const pose::Design d = pose::configure(m, urdf, co);
    pose::Problem p = pose::make_problem(d, urdf.parent_path(), f, load_options(c.package_paths));
    pose::GraphOptions go;
    go.run.executor = parse_executor(c.executor);
    go.run.threads = c.threads;
    go.burst = 0;  // the CPU's bursts: the same results, fewer hand-overs
    pose::EstimateResult r = numeric == pose::Numeric::double_ ? pose::estimate_graph(p, go) : pose::estimate_numeric(p, numeric, c.threads);
    if (!info.count(m.name())) info[m.name()] = metrics::make_model_info(p.model);
    const pose::Report rep = pose::make_report(p, r, info[m.name()]);
    if (!rep.has_truth) throw scene::SceneError(path.string() + ": no ground truth for every part; eval needs it");
    ObjectStats& s = stats[m.name()];
    ++s.scenes;
    s.found += rep.success;
    s.ms.push_back(rep.per_iteration_ms);
    double worst = 0;
    for (const pose::PartResult& pr : rep.parts) {
      s.trans.push_back(pr.errors.trans_err_cm);
      s.rot.push_back(pr.errors.rot_err_sym_deg);
      s.add_s.push_back(pr.errors.add_s_cm);
      worst = std::max(worst, pr.errors.add_s_cm);
    }
    ++done;
    if (!c.quiet)
      std::fprintf(stderr, "mcpl: eval %d: %s  %s  worst ADD-S %.2f cm  %.1f ms/iteration\n", done, f.id.c_str(), rep.success ? "found" : "NOT found",
                   worst, rep.per_iteration_ms);
    nlohmann::json one = pose::report_json(p, r, rep);
    one.erase("iteration_ms");
    runs.push_back(one);
  }
  if (stats.empty()) throw std::runtime_error(c.scenes + ": no frame of the objects asked for");

  nlohmann::json objects = nlohmann::json::array();
  std::ostringstream t;
  t << "| object | scenes | median trans err (cm) | median rot err (deg) | median ADD-S (cm) | success rate | ms per iteration (steady state) |\n"
    << "|---|---|---|---|---|---|---|\n";
  t << std::fixed;
  for (const auto& [name, s] : stats) {
    const double rate = s.scenes ? static_cast<double>(s.found) / s.scenes : 0.0;
    objects.push_back({{"name", name},
                       {"scenes", s.scenes},
                       {"median_trans_err_cm", pose::median(s.trans)},
                       {"median_rot_err_deg", pose::median(s.rot)},
                       {"median_add_s_cm", pose::median(s.add_s)},
                       {"success_rate", rate},
                       {"per_iteration_ms", pose::median(s.ms)}});
    t << "| " << name << " | " << s.scenes << " | " << std::setprecision(2) << pose::median(s.trans) << " | " << pose::median(s.rot) << " | "
      << pose::median(s.add_s) << " | " << std::setprecision(0) << 100.0 * rate << "% | " << std::setprecision(1) << pose::median(s.ms) << " |\n";
  }
  std::ostringstream head;
  head << "# mcpl eval: " << c.algorithm << " in " << c.numeric << ", " << c.particles << " particles, " << c.iterations << " iterations, pixel step " << c.pixel_step << ", meshes within "
       << c.mesh_tolerance_px << " px, seed " << c.seed << ", scenes "
       << c.scenes << "\n\n";
  const std::string table_path = c.table.empty() ? "out/eval_" + c.algorithm + ".md" : c.table;
  write_file(table_path, head.str() + t.str());
  if (c.json) {
    nlohmann::json j;
    j["algorithm"] = c.algorithm;
    j["numeric"] = c.numeric;
    j["particles"] = c.particles;
    j["iterations"] = c.iterations;
    j["pixel_step"] = c.pixel_step;
    j["mesh_tolerance_px"] = c.mesh_tolerance_px;
    j["scenes"] = c.scenes;
    j["objects"] = objects;
    j["runs"] = runs;
    j["table"] = table_path;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << head.str() << t.str() << "table: " << table_path << "\n";
  }
  return kOk;
}
}  // namespace

void add_eval(CLI::App& app, Command& selected) {
  auto c = std::make_shared<EvalCli>();
  CLI::App* s = app.add_subcommand("eval", "Estimate every frame of a dataset and report per object the median errors and the success rate");
  s->add_option("--scenes", c->scenes, "A dataset made by 'mcpl dataset'")->required()->check(CLI::ExistingDirectory);
  s->add_option("--algorithm", c->algorithm, "nbp, pf or parts-pf")->check(CLI::IsMember({"nbp", "pf", "parts-pf"}));
  s->add_option("--particles", c->particles, "Particles per directed edge (NBP) or per filter")->check(CLI::PositiveNumber);
  s->add_option("--iterations", c->iterations, "Iterations")->check(CLI::PositiveNumber);
  s->add_option("--seed", c->seed, "Random seed of every run");
  s->add_option("--mesh-tolerance-px", c->mesh_tolerance_px, "The designs' mesh tolerance, as mcpl configure's (0: the meshes as they are)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  s->add_option("--pixel-step", c->pixel_step, "The designs' pixel step, as mcpl configure's (1: the camera's resolution)")
      ->check(CLI::Range(1, pose::kMaxPixelStep))
      ->capture_default_str();
  s->add_option("--objects", c->objects, "Only frames whose target is one of these (comma-separated)")->delimiter(',');
  s->add_option("--executor", c->executor, "tbb or sequential")->check(CLI::IsMember({"tbb", "sequential"}));
  s->add_option("--threads", c->threads, "Worker threads (0: one per core)")->check(CLI::NonNegativeNumber);
  s->add_option("--table", c->table, "Write the table (Markdown) here (default out/eval_<algorithm>.md)");
  s->add_option("--numeric", c->numeric, "Number formats: double (the graph), float or fixed (the paper's, in the kernels' loop)")
      ->check(CLI::IsMember({"double", "float", "fixed"}));
  s->add_flag("--json", c->json, "Print one JSON object");
  s->add_flag("--quiet", c->quiet, "No progress lines");
  s->add_option("--package-path", c->package_paths, "Where package:// URIs are looked up (repeatable)");
  s->callback([c, &selected] { selected = [c] { return run_eval(*c); }; });
}

}  // namespace mcpl::cli
