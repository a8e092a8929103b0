// mcpl configure: the synthesize-time and the runtime configuration of a pose-estimation design,
// from a URDF and a few knobs (the first paper's Fig. 6).
#include <filesystem>
#include <iostream>

#include "mcpl/commands.hpp"
#include "mcpl/pose/config.hpp"

namespace mcpl::cli {

namespace {
struct ConfigureCli {
  std::string urdf, out, algorithm = "nbp";
  std::vector<std::string> package_paths;
  pose::ConfigureOptions o;
};

int run_configure(const ConfigureCli& c) {
  pose::ConfigureOptions o = c.o;
  o.algorithm = pose::parse_algorithm(c.algorithm);
  const model::ArticulatedModel m = model::load_urdf(c.urdf, load_options(c.package_paths));
  const pose::Design d = pose::configure(m, c.urdf, o);
  const std::filesystem::path out(c.out);
  pose::write_synth(d.synth, out / "synth.yaml");
  pose::write_runtime(d.runtime, out / "runtime.yaml");
  std::cout << "object '" << d.synth.object << "': " << m.parts().size() << " parts, " << m.edges().size() << " edges\n"
            << "synth.yaml:   " << pose::to_string(d.synth.algorithm) << ", " << d.synth.raster_cores << " raster cores per unary unit, "
            << d.synth.pairwise_cores << " pairwise cores, pixel step " << d.synth.pixel_step << ", " << d.synth.raster_memory << " x "
            << d.synth.raster_memory << " raster memory, meshes within " << d.synth.mesh_tolerance_mm << " mm -> " << (out / "synth.yaml").string() << "\n"
            << "runtime.yaml: " << d.runtime.particles << " particles, " << d.runtime.iterations << " iterations, seed "
            << d.runtime.seed << " -> " << (out / "runtime.yaml").string() << "\n";
  return kOk;
}
}  // namespace

void add_configure(CLI::App& app, Command& selected) {
  auto c = std::make_shared<ConfigureCli>();
  CLI::App* s = app.add_subcommand("configure", "Write synth.yaml and runtime.yaml for a pose-estimation design of a URDF");
  s->add_option("--urdf", c->urdf, "The object")->required()->check(CLI::ExistingFile);
  s->add_option("--algorithm", c->algorithm, "nbp, pf (rigid object) or parts-pf (one filter per part)")
      ->check(CLI::IsMember({"nbp", "pf", "parts-pf"}));
  s->add_option("--raster-cores", c->o.raster_cores, "Raster cores per unary unit")->check(CLI::PositiveNumber);
  s->add_option("--pairwise-cores", c->o.pairwise_cores, "Pairwise-potential cores (default: 1 if a part has two neighbours, else 0)")
      ->check(CLI::NonNegativeNumber);
  s->add_option("--raster-mem", c->o.raster_memory, "W: the raster core's window is W x W pixels of the decimated frame (default: from the largest part)")
      ->check(CLI::PositiveNumber);
  s->add_option("--pixel-step", c->o.pixel_step,
                "The raster cores see every n-th pixel of every n-th row (1: the camera's resolution; 3: a ninth of the pixels)")
      ->check(CLI::Range(1, pose::kMaxPixelStep))
      ->capture_default_str();
  s->add_option("--mesh-tolerance-px", c->o.mesh_tolerance_px,
                 "Simplify each part's mesh as far as its surface moves by at most this many pixels (of the decimated frame) at the view distance (0: keep the meshes)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  s->add_option("--particles", c->o.particles, "Particles per directed edge (NBP) or per filter")->check(CLI::PositiveNumber);
  s->add_option("--iterations", c->o.iterations, "Iterations")->check(CLI::PositiveNumber);
  s->add_option("--seed", c->o.seed, "Random seed");
  s->add_option("--package-path", c->package_paths, "Where package:// URIs are looked up (repeatable)");
  s->add_option("--out", c->out, "Folder for synth.yaml and runtime.yaml")->required();
  s->callback([c, &selected] { selected = [c] { return run_configure(*c); }; });
}

}  // namespace mcpl::cli
