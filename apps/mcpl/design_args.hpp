#pragma once
// The arguments every command that runs one pose-estimation design on one frame shares (run,
// profile, fifo-size, balance): the two configuration files, the frame, how to execute, how
// loud to be. One place registers them, so the options read the same in every command.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "mcpl/pose/estimator.hpp"
#include "mcpl/pose/problem.hpp"

namespace mcpl::cli {

struct DesignArgs {
  std::string synth, runtime, scene, executor = "tbb";
  int threads = 0;
  bool quiet = false;
  std::vector<std::string> package_paths;

  // make_problem on these files (ConfigError, SceneError, ModelError name what is wrong).
  pose::Problem problem() const;
  // The executor and its threads.
  pose::GraphOptions graph_options() const;
};

// --synth --runtime --scene --executor --threads --quiet --package-path (--scene optional for a
// command that can make its own frame).
// `design_required` false: --synth and --runtime may be left out (a command that also lowers
// graphs other than a pose design checks them itself).
void add_design_options(CLI::App* s, DesignArgs& a, bool scene_required = true, bool design_required = true);

}  // namespace mcpl::cli
