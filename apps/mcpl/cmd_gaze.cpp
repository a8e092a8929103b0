// mcpl gaze: the gaze-driven object recognition pipeline (the second seed paper, docs/gaze.md).
//   mcpl gaze sequence --out DIR [--seed N] ...: an egocentric sequence with ground truth.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <fstream>

#include <nlohmann/json.hpp>

#include "mcpl/commands.hpp"
#include "mcpl/gaze/evaluate.hpp"
#include "mcpl/gaze/pipeline.hpp"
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
  if (!std::filesystem::is_directory(o.media))
    throw std::runtime_error(o.media.string() + ": no such folder (the gaze sequences use the photographs of Debian's opencv-doc: apt-get install opencv-doc)");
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

struct RunCli {
  gaze::PipelineOptions o;
  std::string out;
  bool no_rejection = false;
  int threads = 0;
  bool quiet = false;
};

int run_gaze(const RunCli& c) {
  gaze::PipelineOptions o = c.o;
  o.reject_outliers = !c.no_rejection;
  if (!c.quiet)
    o.progress = [](std::size_t frames, double s) {
      std::fprintf(stderr, "mcpl: gaze run: %zu frames (%.1f fps)\n", frames, s > 0 ? static_cast<double>(frames - 1) / s : 0.0);
    };
  gaze::PipelineResult r;
  Graph g = gaze::build_gaze_graph(o, r);  // the video and the gaze file are checked here
  RunOptions ro;
  ro.executor = ExecutorKind::tbb;
  ro.threads = c.threads;
  const RunResult rr = run(g, ro);
  if (!rr.ok()) throw DeadlockError(*rr.deadlock);
  std::ofstream f(c.out + ".part");
  for (const gaze::FrameResult& fr : r.frames) f << gaze::frame_json(fr) << "\n";
  f.close();
  if (!f) throw std::runtime_error(c.out + ": cannot write the results");
  std::filesystem::rename(c.out + ".part", c.out);
  int with = 0, restarts = 0;
  for (const gaze::FrameResult& fr : r.frames) {
    with += fr.gaze ? 1 : 0;
    restarts += fr.restarted ? 1 : 0;
  }
  std::cout << "mcpl gaze run: " << r.frames.size() << " frames of " << r.width << " x " << r.height << ", an estimate in " << with << ", "
            << restarts << " alignment restarts, " << r.gaze_outside << " fixations outside the frame, " << r.gaze_beyond
            << " gaze rows beyond the frames read; wrote " << c.out << "\n";
  return kOk;
}

struct EvalCli {
  gaze::PipelineOptions o;
  std::string truth;
  long skip = 0;
  bool json = false;
  int threads = 0;
};

int run_eval(const EvalCli& c) {
  const gaze::GazeEvaluation e = gaze::evaluate_gaze(c.o, c.truth, c.threads, c.skip);
  const auto row = [](const gaze::GazeErrors& g) {
    return nlohmann::json{{"frames", g.frames}, {"no_estimate", g.no_estimate}, {"median_px", g.median_px}, {"p95_px", g.p95_px}};
  };
  if (c.json) {
    std::cout << nlohmann::json{{"frames", e.frames}, {"gaze_error", {{"kde_with_rejection", row(e.ours)}, {"kde_paper", row(e.paper)}, {"last_fixation", row(e.last_fixation)}}}}.dump(2)
              << "\n";
    return kOk;
  }
  std::printf("gaze error over %zu frames (distance to the true target):\n", e.frames);
  const auto line = [](const char* name, const gaze::GazeErrors& g) {
    std::printf("  %-34s median %7.1f px   95th percentile %7.1f px   (%zu frames, %zu without an estimate)\n", name, g.median_px, g.p95_px, g.frames,
                g.no_estimate);
  };
  line("KDE after outlier rejection (ours)", e.ours);
  line("KDE of every point (the paper's)", e.paper);
  line("the last fixation", e.last_fixation);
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

  auto rc = std::make_shared<RunCli>();
  CLI::App* r = g->add_subcommand("run",
                                  "Run the gaze pipeline on a recording: alignment, outlier rejection, the KDE estimate, the crop and the 9 "
                                  "proposals per frame, one JSON line each (the recognition stage is not in the graph yet)");
  r->add_option("--video", rc->o.video, "A video file or a folder of images")->required();
  r->add_option("--gaze", rc->o.gaze, "The gaze file: CSV with header frame,x,y")->required();
  r->add_option("--out", rc->out, "The JSON-lines file to write")->required();
  r->add_option("--bandwidth", rc->o.bandwidth_px, "The KDE's bandwidth h in pixels (the paper's 1)")->check(CLI::PositiveNumber);
  r->add_option("--cluster-radius", rc->o.cluster_radius_px, "Outlier rejection: the linking radius in pixels")->check(CLI::PositiveNumber);
  r->add_flag("--no-rejection", rc->no_rejection, "The paper's method: the KDE of every aligned point");
  r->add_option("--window", rc->o.alignment.window, "Frames of fixations aligned into the current one (10: 400 ms at 25 fps)")->check(CLI::Range(1, 16));
  r->add_option("--frames", rc->o.max_frames, "Stop after this many frames (0: all)")->check(CLI::NonNegativeNumber);
  r->add_option("--threads", rc->threads, "Threads (0: one per core)")->check(CLI::NonNegativeNumber);
  r->add_flag("--quiet", rc->quiet, "No progress lines");
  r->callback([rc, &selected] { selected = [rc] { return run_gaze(*rc); }; });

  auto ec = std::make_shared<EvalCli>();
  CLI::App* e = g->add_subcommand("eval", "Evaluate the gaze estimate against truth.csv: ours, the paper's KDE and the last fixation");
  e->add_option("--video", ec->o.video, "A video file or a folder of images")->required();
  e->add_option("--gaze", ec->o.gaze, "The gaze file: CSV with header frame,x,y")->required();
  e->add_option("--truth", ec->truth, "truth.csv: frame,x,y,class,x0,y0,x1,y1 (mcpl gaze sequence writes it)")->required();
  e->add_option("--bandwidth", ec->o.bandwidth_px, "The KDE's bandwidth h in pixels")->check(CLI::PositiveNumber);
  e->add_option("--cluster-radius", ec->o.cluster_radius_px, "Outlier rejection: the linking radius in pixels")->check(CLI::PositiveNumber);
  e->add_option("--threads", ec->threads, "Threads (0: one per core)")->check(CLI::NonNegativeNumber);
  e->add_option("--skip", ec->skip, "Frames at the start not counted (the wearer exploring; mcpl gaze sequence's default is 12)")
      ->check(CLI::NonNegativeNumber);
  e->add_flag("--json", ec->json, "One JSON object on stdout");
  e->callback([ec, &selected] { selected = [ec] { return run_eval(*ec); }; });
}

}  // namespace mcpl::cli
