// mcpl gaze: the gaze-driven object recognition pipeline (the second seed paper, docs/gaze.md).
//   mcpl gaze sequence --out DIR [--seed N] ...: an egocentric sequence with ground truth.
#include <cstdio>
#include <iostream>

#include "mcpl/commands.hpp"
#include "mcpl/gazegen/sequence.hpp"
#include "mcpl/output.hpp"

namespace mcpl::cli {

namespace {

struct SequenceCli {
  std::string out;
  gazegen::SequenceOptions o;
  std::string media;
  bool quiet = false;
};

int run_sequence(const SequenceCli& c) {
  gazegen::SequenceOptions o = c.o;
  if (!c.media.empty()) o.media = c.media;
  make_out_dir(c.out);
  const auto progress = [&](int done, int total) {
    if (!c.quiet && (done % 25 == 0 || done == total)) std::fprintf(stderr, "mcpl: gaze sequence: %d/%d frames\n", done, total);
  };
  const gazegen::SequenceSummary s = gazegen::write_sequence(c.out, o, progress);
  std::cout << "wrote " << s.frames << " frames of " << o.width << " x " << o.height << " at " << o.fps << " fps to " << c.out << "/frames/ (scene "
            << s.scene << ", target '" << s.target_class << "'; gaze in " << s.with_gaze << " frames: " << s.exploration_frames << " exploring, "
            << s.saccade_frames << " on distractors), gaze.csv, truth.csv, classes.txt, sequence.json\n";
  return kOk;
}

}  // namespace

void add_gaze(CLI::App& app, Command& selected) {
  CLI::App* g = app.add_subcommand("gaze", "Gaze-driven object recognition (the second seed paper): sequences with ground truth, and the pipeline");
  g->require_subcommand(1);
  auto c = std::make_shared<SequenceCli>();
  CLI::App* s = g->add_subcommand("sequence",
                                  "Generate an egocentric sequence: a real photograph as the scene, real object photographs placed in it, a "
                                  "moving head (known homographies), the wearer's gaze with its noise; frames/, gaze.csv, truth.csv");
  s->add_option("--out", c->out, "Output folder")->required();
  s->add_option("--seed", c->o.seed, "Random seed: the same seed gives the same files");
  s->add_option("--frames", c->o.frames, "Frames (25 fps: 100 is 4 s)")->check(CLI::PositiveNumber);
  s->add_option("--width", c->o.width, "Frame width")->check(CLI::Range(320, 7680));
  s->add_option("--height", c->o.height, "Frame height")->check(CLI::Range(240, 4320));
  s->add_option("--fps", c->o.fps, "Frames per second")->check(CLI::Range(1, 240));
  s->add_option("--distractors", c->o.distractors, "Objects besides the target")->check(CLI::Range(0, 8));
  s->add_option("--exploration-frames", c->o.exploration_frames, "Frames of scattered exploration before the target is found")->check(CLI::NonNegativeNumber);
  s->add_option("--saccade-rate", c->o.saccade_rate, "Chance per frame of a glance at a distractor")->check(CLI::Range(0.0, 1.0));
  s->add_option("--missing-rate", c->o.missing_rate, "Chance per frame of no gaze sample")->check(CLI::Range(0.0, 1.0));
  s->add_option("--jitter", c->o.micro_saccade_px, "Micro-saccades: the fixation's standard deviation in pixels")->check(CLI::NonNegativeNumber);
  s->add_option("--media", c->media, "The photographs (default: Debian's opencv-doc examples)");
  s->add_flag("--quiet", c->quiet, "No progress lines");
  s->callback([c, &selected] { selected = [c] { return run_sequence(*c); }; });
}

}  // namespace mcpl::cli
