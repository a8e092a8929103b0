#include "mcpl/design_args.hpp"

#include "mcpl/commands.hpp"

namespace mcpl::cli {

pose::Problem DesignArgs::problem() const { return pose::make_problem(synth, runtime, scene, load_options(package_paths)); }

pose::GraphOptions DesignArgs::graph_options() const {
  pose::GraphOptions go;
  go.run.executor = parse_executor(executor);
  go.run.threads = threads;
  return go;
}

void add_design_options(CLI::App* s, DesignArgs& a, bool scene_required, bool design_required) {
  auto* synth = s->add_option("--synth", a.synth, "synth.yaml")->check(CLI::ExistingFile);
  auto* runtime = s->add_option("--runtime", a.runtime, "runtime.yaml")->check(CLI::ExistingFile);
  if (design_required) {
    synth->required();
    runtime->required();
  }
  auto* scene = s->add_option("--scene", a.scene, "The frame: any of its files (rgb, depth, poses, labels) or its prefix");
  if (scene_required) scene->required();
  s->add_option("--executor", a.executor, "tbb or sequential")->check(CLI::IsMember({"tbb", "sequential"}));
  s->add_option("--threads", a.threads, "Worker threads (0: one per core)")->check(CLI::NonNegativeNumber);
  s->add_flag("--quiet", a.quiet, "No progress lines");
  s->add_option("--package-path", a.package_paths, "Where package:// URIs are looked up (repeatable)");
}

}  // namespace mcpl::cli
