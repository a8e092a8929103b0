#pragma once
// The options every mcpl gaze command that runs the pipeline shares (run, eval, profile,
// balance): the recording, the noise reduction, the recognition's files, how to execute. One
// place registers them, so they read the same in every command.
#include <CLI/CLI.hpp>

#include <string>

#include "mcpl/gaze/pipeline.hpp"
#include "mcpl/runtime.hpp"

namespace mcpl::cli {

struct GazeInputs {
  gaze::PipelineOptions o;
  std::string backbone, weights, replicas, executor = "tbb", numeric = "double";
  // What --replicas is when not given: run and eval replicate the backbone (its work is ~80% of
  // a frame's period at 25 fps, so one slow pass would hold every frame behind it: docs/gaze.md,
  // "The latency"); profile, balance and partition start from the plain graph. "none": no copies.
  std::string default_replicas;
  int channels = 128;
  bool no_recognition = false, no_rejection = false, quiet = false;
  int threads = 0;

  // The pipeline's options: the recognition's files resolved (the converted backbone and the
  // committed weights by default), --replicas parsed. Throws naming what is missing or wrong.
  gaze::PipelineOptions options() const;
  RunOptions run_options() const;
};

// --video --gaze (required), --bandwidth --cluster-radius --no-rejection --window --frames
// --pace, --backbone --channels --weights --no-recognition, --replicas, --executor --threads,
// --quiet.
void add_gaze_inputs(CLI::App* a, GazeInputs& in);

}  // namespace mcpl::cli
