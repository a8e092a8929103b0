// mcpl dse: design-space exploration of the pose accelerator for one object on one frame
// (mcpl/pose/dse.hpp, docs/hardware-model.md): every configuration of the sweep predicted on the
// FPGA, its accuracy measured on the CPU in fixed point, the Pareto front printed and drawn, and
// with --pick the chosen configuration written as synth.yaml and runtime.yaml.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "mcpl/commands.hpp"
#include "mcpl/output.hpp"
#include "mcpl/pose/dse.hpp"
#include "mcpl/scene/toolparts.hpp"

namespace mcpl::cli {

namespace fs = std::filesystem;

namespace {
struct DseCli {
  std::string urdf, scene, out, pick;
  std::vector<std::string> algorithms{"nbp", "parts-pf", "pf"}, architectures{"shared"};
  std::vector<int> raster_cores{1, 2, 4, 8, 16}, pairwise_cores{0, 1, 2, 4}, raster_memory{70, 80, 150}, particles{64, 128, 256};
  int iterations = 20, threads = 0, pixel_step = 1;
  std::uint64_t seed = 1;
  bool quiet = false;
  std::vector<std::string> package_paths;
};

pose::Architecture parse_architecture(const std::string& s) {
  if (s == "shared") return pose::Architecture::shared;
  if (s == "per-stream") return pose::Architecture::per_stream;
  throw std::invalid_argument("--architectures: unknown datapath '" + s + "' (shared or per-stream)");
}

std::string clock_text(double s) {
  char b[32];
  if (s < 90) std::snprintf(b, sizeof b, "%.0f s", s);
  else std::snprintf(b, sizeof b, "%.1f min", s / 60);
  return b;
}

int run_dse(const DseCli& c) {
  pose::DseSpace space;
  space.algorithms.clear();
  for (const std::string& a : c.algorithms) {
    try {
      space.algorithms.push_back(pose::parse_algorithm(a));
    } catch (const pose::ConfigError&) {
      throw std::invalid_argument("--algorithms: unknown algorithm '" + a + "' (nbp, parts-pf or pf)");
    }
  }
  space.architectures.clear();
  for (const std::string& a : c.architectures) space.architectures.push_back(parse_architecture(a));
  space.raster_cores = c.raster_cores;
  space.pairwise_cores = c.pairwise_cores;
  space.raster_memory = c.raster_memory;
  space.particles = c.particles;
  space.pixel_step = c.pixel_step;
  space.iterations = c.iterations;
  space.seed = c.seed;
  space.threads = c.threads;
  // Everything the command line says is checked before the first run.
  const std::vector<pose::PickCriterion> criteria = c.pick.empty() ? std::vector<pose::PickCriterion>{} : pose::parse_pick(c.pick);
  const scene::Frame frame = scene::read_toolparts(c.scene);
  pose::check_space(space, frame);
  make_out_dir(c.out);

  const auto t0 = std::chrono::steady_clock::now();
  const pose::DseProgress progress = [&](std::size_t done, std::size_t total, double left, const std::string& what) {
    if (c.quiet) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string eta = left >= 0 && done < total ? ", about " + clock_text(left) + " left" : "";
    std::fprintf(stderr, "mcpl: dse %zu/%zu configurations (%s%s): %s\n", done, total, clock_text(s).c_str(), eta.c_str(), what.c_str());
  };
  const pose::DseResult r = pose::explore(c.urdf, frame, space, load_options(c.package_paths), progress);

  const fs::path dir(c.out);
  write_file((dir / "dse.csv").string(), pose::dse_csv(r));
  write_file((dir / "dse.json").string(), pose::dse_json(r).dump(2) + "\n");
  pose::write_dse_plots(r, dir / "dse.svg", dir / "dse.png");
  std::size_t usable = 0, skipped = 0, unfit = 0, stuck = 0;
  for (const pose::DsePoint& p : r.points) {
    if (!p.skipped.empty()) ++skipped;
    else if (p.deadlocked) ++stuck;
    else if (!p.fits) ++unfit;
    else ++usable;
  }
  std::cout << "mcpl dse: '" << r.object << "' on " << r.frame << ": " << r.points.size() << " configurations (" << usable << " fit the "
            << hw::xczu9eg().name << ", " << unfit << " do not, " << stuck << " deadlock, " << skipped << " skipped) from " << r.cpu_runs
            << " CPU runs in " << clock_text(r.seconds) << "\n"
            << pose::pareto_text(r);
  int rc = kOk;
  if (!criteria.empty()) {
    std::string why;
    const auto chosen = pose::pick(r.points, criteria, why);
    if (!chosen) {
      std::cerr << "mcpl: error: --pick " << c.pick << ": " << why << " (the sweep is in " << (dir / "dse.csv").string() << ")\n";
      rc = kError;
    } else {
      const pose::DsePoint& p = r.points[*chosen];
      const pose::Design d = pose::design_of(r, c.urdf, p.config, load_options(c.package_paths));
      pose::write_synth(d.synth, dir / "synth.yaml");
      pose::write_runtime(d.runtime, dir / "runtime.yaml");
      std::printf("picked (%s): %s: %.3f ms per iteration, %.2f W, %.3f mJ per iteration%s\n", c.pick.c_str(), p.config.name().c_str(), p.ms_per_iteration,
                  p.watts, p.mj_per_iteration,
                  p.accuracy.has_truth ? (", error " + std::to_string(p.accuracy.error_cm).substr(0, 5) + " cm").c_str() : "");
      std::cout << "wrote " << (dir / "synth.yaml").string() << " and " << (dir / "runtime.yaml").string() << " (mcpl lower --synth ... --runtime ...)\n";
      if (p.config.architecture == pose::Architecture::shared)
        std::cout << "note: predicted on the shared datapath (the first paper's accelerator); mcpl lower writes the per-stream one, "
                     "predict it with --architectures per-stream\n";
    }
  }
  std::cout << "wrote " << (dir / "dse.csv").string() << ", dse.json, dse.svg, dse.png\n";
  return rc;
}
}  // namespace

void add_dse(CLI::App& app, Command& selected) {
  auto c = std::make_shared<DseCli>();
  CLI::App* s = app.add_subcommand("dse",
                                   "Design-space exploration: every configuration of a sweep predicted on the FPGA (time, power, energy, "
                                   "resources) with its fixed-point accuracy on the frame; the Pareto front, dse.csv, dse.json, dse.svg/png; "
                                   "--pick writes the chosen synth.yaml and runtime.yaml");
  s->add_option("--urdf", c->urdf, "The object")->required()->check(CLI::ExistingFile);
  s->add_option("--scene", c->scene, "The frame: any of its files (rgb, depth, poses, labels) or its prefix")->required();
  s->add_option("--algorithms", c->algorithms, "Comma-separated: nbp, parts-pf, pf")->delimiter(',');
  s->add_option("--raster-cores", c->raster_cores, "Raster cores per unary unit, comma-separated")->delimiter(',');
  s->add_option("--pairwise-cores", c->pairwise_cores, "Pairwise-potential cores, comma-separated (NBP on an object with a part of two neighbours)")
      ->delimiter(',');
  s->add_option("--raster-mem", c->raster_memory, "Raster-core memories W (a W x W window of the decimated frame), comma-separated")->delimiter(',');
  s->add_option("--pixel-step", c->pixel_step, "Every design's pixel step, as mcpl configure's (1: the camera's resolution, as the hardware model was fitted)")
      ->capture_default_str();
  s->add_option("--particles", c->particles, "Particles per directed edge (NBP) or per filter, comma-separated")->delimiter(',');
  s->add_option("--architectures", c->architectures,
                "Datapaths, comma-separated: shared (one datapath takes the streams in turn, the first paper's) and per-stream (mcpl lower's)")
      ->delimiter(',');
  s->add_option("--iterations", c->iterations, "Iterations of each CPU run (accuracy and recorded work)");
  s->add_option("--seed", c->seed, "Random seed of the runs");
  s->add_option("--threads", c->threads, "Threads of the fixed-point runs (0: one per core)")->check(CLI::NonNegativeNumber);
  s->add_option("--pick", c->pick, "Choose a configuration: time=10ms, energy=min, power=4W, accuracy=1cm (comma-separated; bounds are upper)");
  s->add_option("--out", c->out, "Folder for the files")->required();
  s->add_flag("--quiet", c->quiet, "No progress lines");
  s->add_option("--package-path", c->package_paths, "Where package:// URIs are looked up (repeatable)");
  s->callback([c, &selected] { selected = [c] { return run_dse(*c); }; });
}

}  // namespace mcpl::cli
