// mcpl lower: a pose-estimation design as a Vitis HLS project (docs/lowering.md) and a recorded
// CPU run for its testbench, on the --scene frame or, without one, on a frame rendered of the
// design's object with mcpl dataset's generator (its camera sets the region's image size).
#include <cstdlib>
#include <iostream>

#include "mcpl/datagen/scenes.hpp"

#include "mcpl/commands.hpp"
#include "mcpl/design_args.hpp"
#include "mcpl/pose/lower.hpp"

#ifndef MCPL_SOURCE_DIR
#define MCPL_SOURCE_DIR "."
#endif

namespace mcpl::cli {

namespace {
struct LowerCli : DesignArgs {
  std::string out, numeric = "fixed";
};

constexpr std::uint64_t kRenderedSeed = 1;

// A frame of the design's object alone (with the generator's primitive clutter), as
// `mcpl dataset --urdf U --scenes 1 --seed 1` renders it.
pose::Problem problem_on_rendered_frame(const LowerCli& c) {
  const pose::Design d = pose::read_design(c.synth, c.runtime);
  datagen::LibraryObject obj;
  obj.urdf = std::filesystem::absolute(pose::urdf_of(d, c.runtime));
  obj.model = model::load_urdf(obj.urdf, load_options(c.package_paths));
  obj.name = obj.model.name();
  const std::string target = obj.name;
  datagen::SceneGenerator gen({std::move(obj)}, datagen::SceneOptions{});
  scene::Frame f = gen.generate(target, 0, kRenderedSeed, std::filesystem::absolute(c.out).parent_path());
  f.id = target + "_rendered";
  pose::Problem p = pose::make_problem(d, std::filesystem::path(c.runtime).parent_path(), f, load_options(c.package_paths));
  p.synth_file = c.synth;
  p.runtime_file = c.runtime;
  return p;
}

int run_lower(const LowerCli& c) {
  const pose::Problem p = c.scene.empty() ? problem_on_rendered_frame(c) : c.problem();
  if (c.scene.empty())
    std::cout << "no --scene: a frame of '" << p.model.name() << "' rendered by the dataset generator (seed " << kRenderedSeed << ", " << p.frame.camera.width << "x"
              << p.frame.camera.height << " camera)\n";
  const pose::Numeric numeric = pose::parse_numeric(c.numeric);
  if (numeric == pose::Numeric::fixed) pose::check_fixed_formats(p);  // before anything is written
  pose::LowerOptions o;
  o.out = c.out;
  o.numeric = numeric;
  const char* env = std::getenv("MCPL_SOURCE_DIR");
  o.source_dir = env && *env ? env : MCPL_SOURCE_DIR;
  pose::write_project(p, o);
  const std::string region = (std::filesystem::path(c.out) / "src/region.cpp").string();
  std::cout << "lowered: " << c.out << " (" << region << ", run_hls.tcl, README.md)\n";
  const pose::EstimateResult r = pose::record_run(p, std::filesystem::path(c.out) / "tb/record.bin", c.threads, numeric);
  std::cout << "recorded: " << p.iterations() << " calls of the CPU run in " << c.numeric << " on '" << p.frame.id << "' in " << c.out << "/tb/record.bin (output hash "
            << std::hex << r.output_hash << std::dec << ")\n"
            << "simulate: scripts/csim.sh " << c.out << " [--concurrent]\n";
  return kOk;
}
}  // namespace

void add_lower(CLI::App& app, Command& selected) {
  auto c = std::make_shared<LowerCli>();
  CLI::App* s = app.add_subcommand("lower", "Write a Vitis HLS project of a pose-estimation design (one dataflow region per iteration, a testbench replaying a CPU run on the --scene frame, or without one on a frame rendered of the object)");
  add_design_options(s, *c, /*scene_required=*/false);
  s->add_option("--out", c->out, "The project's folder")->required();
  s->add_option("--numeric", c->numeric, "The formats of the recorded CPU run the testbench checks: fixed (synth.yaml's, the design's own), float or double")
      ->check(CLI::IsMember({"fixed", "float", "double"}));
  s->callback([c, &selected] { selected = [c] { return run_lower(*c); }; });
}

}  // namespace mcpl::cli
