// mcpl gaze: the gaze-driven object recognition pipeline (the second seed paper, docs/gaze.md).
//   mcpl gaze sequence --out DIR [--seed N] ...: an egocentric sequence with ground truth.
//   mcpl gaze train --out DIR [--channels 32,64,...]: the recognition head, per CH.
//   mcpl gaze run --video V --gaze G --out F.jsonl: the pipeline on a recording.
//   mcpl gaze eval --video V --gaze G --truth T: its errors against the truth.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "mcpl/commands.hpp"
#include "mcpl/gaze/evaluate.hpp"
#include "mcpl/gaze/pipeline.hpp"
#include "mcpl/gaze/train.hpp"
#include "mcpl/gaze_args.hpp"
#include "mcpl/gazegen/sequence.hpp"
#include "mcpl/io/atomic_file.hpp"
#include "mcpl/output.hpp"
#include "mcpl/viz/scatter.hpp"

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

struct TrainCli {
  std::string out;
  std::vector<int> channels = {128};
  std::string backbone;
  int input_side = dnn::BackboneOptions{}.input_side;
  double input_scale = dnn::BackboneOptions{}.scale;
  std::vector<double> input_mean = {0, 0, 0};
  gaze::SampleOptions train, test;
  dnn::TrainOptions t;
  bool quiet = false;
};

std::string weights_name(int ch) { return "head-ch" + std::to_string(ch) + ".bin"; }

int run_train(TrainCli c) {
  for (int ch : c.channels)
    if (ch < 1 || ch > 4096) throw std::invalid_argument("gaze train: --channels: " + std::to_string(ch) + " is not a channel count (1 to 4096)");
  if (!std::filesystem::is_directory(c.train.media))
    throw std::runtime_error(c.train.media.string() + ": no such folder (the sequences use the photographs of Debian's opencv-doc: apt-get install opencv-doc)");
  const std::filesystem::path backbone_file = c.backbone.empty() ? dnn::default_backbone() : std::filesystem::path(c.backbone);
  dnn::BackboneOptions bo;
  bo.input_side = c.input_side;
  if (!(c.input_scale > 0) || !std::isfinite(c.input_scale)) throw std::invalid_argument("gaze train: --input-scale must be a positive number");
  if (c.input_mean.size() != 3) throw std::invalid_argument("gaze train: --input-mean takes three values, R,G,B");
  bo.scale = c.input_scale;
  for (int k = 0; k < 3; ++k) bo.mean[k] = c.input_mean[static_cast<std::size_t>(k)];
  dnn::Backbone net(backbone_file, bo);  // throws naming the file when it does not load or does not give a map
  make_out_dir(c.out);
  const auto t0 = std::chrono::steady_clock::now();
  const auto sequences = [&](const char* what) {
    return [&c, what](int done, int total) {
      if (!c.quiet) std::fprintf(stderr, "mcpl: gaze train: %s samples: %d/%d sequences\n", what, done, total);
    };
  };
  const std::vector<dnn::TrainingSample> train = gaze::collect_samples(net, c.train, c.t.bins, c.t.sampling, sequences("training"));
  const std::vector<dnn::TrainingSample> test = gaze::collect_samples(net, c.test, c.t.bins, c.t.sampling, sequences("test"));
  const double sampling_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!c.quiet) std::fprintf(stderr, "mcpl: gaze train: %zu training and %zu test samples in %.0f s\n", train.size(), test.size(), sampling_s);
  std::ostringstream command;
  command << "mcpl gaze train --seed " << c.train.seed << " --sequences " << c.train.sequences << " --test-seed " << c.test.seed << " --test-sequences "
          << c.test.sequences << " --frames " << c.train.frames << " --epochs " << c.t.epochs << " --hidden " << c.t.hidden << " --gamma " << c.t.gamma << " --box-weight " << c.t.box_weight
          << " --input-side " << c.input_side << " --input-scale " << c.input_scale;
  if (c.input_mean != std::vector<double>{0, 0, 0}) command << " --input-mean " << c.input_mean[0] << "," << c.input_mean[1] << "," << c.input_mean[2];
  nlohmann::json report = {{"backbone", backbone_file.filename().string()}, {"backbone_channels", net.channels()}, {"map_side", net.map_side()},
                           {"train_samples", train.size()}, {"test_samples", test.size()}, {"command", command.str()}, {"channels", nlohmann::json::array()}};
  viz::ScatterPlot plot;
  plot.title = "Recognition accuracy against the reduction layer's channels (Table 7)";
  plot.x_label = "channels CH after the reduction layer";
  plot.y_label = "mean per-class accuracy";
  plot.groups = {"training set", "test set"};
  plot.log_x = true;
  plot.join_marked = false;
  std::printf("%-6s %10s %10s %10s %18s %13s %8s\n", "CH", "train loss", "train acc", "test loss", "test acc (per class)", "test box IoU", "seconds");
  for (int ch : c.channels) {
    dnn::TrainOptions t = c.t;
    t.channels = ch;
    const auto s0 = std::chrono::steady_clock::now();
    dnn::HeadWeights w = dnn::train_head(train, net.channels(), gazegen::sequence_classes(), t, [&](const dnn::EpochStats& e) {
      if (!c.quiet && (e.epoch % 5 == 0 || e.epoch == t.epochs))
        std::fprintf(stderr, "mcpl: gaze train: CH %d epoch %d/%d: loss %.3f, accuracy %.3f\n", ch, e.epoch, t.epochs, e.loss, e.accuracy);
    });
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
    w.backbone = backbone_file.filename().string();
    w.input_side = net.options().input_side;
    w.input_scale = net.options().scale;
    for (int k = 0; k < 3; ++k) w.input_mean[k] = net.options().mean[k];
    const dnn::Evaluation tr = dnn::evaluate_head(w, train), te = dnn::evaluate_head(w, test);
    std::ostringstream how;
    how << command.str() << " --channels " << ch << "; " << train.size() << " training samples, test accuracy " << te.accuracy;
    w.trained = how.str();
    dnn::save_head(std::filesystem::path(c.out) / weights_name(ch), w);
    std::printf("%-6d %10.3f %10.3f %10.3f %11.3f +/- %.3f %6.3f/%.3f %8.1f\n", ch, tr.loss, tr.accuracy, te.loss, te.accuracy, te.accuracy_std, te.box_iou,
                te.best_box_iou, secs);
    std::fflush(stdout);
    nlohmann::json per = nlohmann::json::object();
    for (std::size_t k = 0; k < te.per_class.size(); ++k)
      per[k < w.classes.size() ? w.classes[k] : std::string(gaze::rejection_name())] = te.per_class[k];
    report["channels"].push_back({{"channels", ch}, {"weights", weights_name(ch)}, {"train_loss", tr.loss}, {"train_accuracy", tr.accuracy},
                                  {"test_loss", te.loss}, {"test_accuracy", te.accuracy}, {"test_accuracy_std", te.accuracy_std},
                                  {"test_sample_accuracy", te.sample_accuracy}, {"test_box_iou", te.box_iou},
                                  {"test_best_box_iou", te.best_box_iou}, {"test_per_class", per}, {"train_seconds", secs}});
    plot.points.push_back({static_cast<double>(ch), tr.accuracy, 0, false, ""});
    plot.points.push_back({static_cast<double>(ch), te.accuracy, 1, false, std::to_string(ch)});
  }
  const std::filesystem::path dir(c.out);
  write_file((dir / "training.json").string(), report.dump(2) + "\n");
  write_file((dir / "training.svg").string(), viz::scatter_svg(plot));
  viz::write_scatter_png(plot, (dir / "training.png").string());
  std::cout << "wrote " << c.channels.size() << " weight files, training.json and training.{svg,png} to " << c.out << "\n";
  return kOk;
}

struct RunCli {
  GazeInputs in;
  std::string out, picture;
  long picture_frame = -1;
};

int run_gaze(const RunCli& c) {
  gaze::PipelineOptions o = c.in.options();
  if (!c.in.quiet)
    o.progress = [](std::size_t frames, double s) {
      std::fprintf(stderr, "mcpl: gaze run: %zu frames (%.1f fps)\n", frames, s > 0 ? static_cast<double>(frames - 1) / s : 0.0);
    };
  gaze::PipelineResult r;
  Graph g = gaze::build_gaze_graph(o, r);  // the video and the gaze file are checked here
  const RunResult rr = run(g, c.in.run_options());
  if (!rr.ok()) throw DeadlockError(*rr.deadlock);
  {
    io::AtomicFile f(c.out);
    for (const gaze::FrameResult& fr : r.frames) f.stream() << gaze::frame_json(fr, r.classes) << "\n";
    f.commit();
  }
  if (!c.picture.empty()) {
    // The frame asked for, else the last one the recognition named an object in (else the last).
    long at = c.picture_frame;
    if (at < 0) {
      at = r.frames.empty() ? 0 : r.frames.back().frame;
      for (const gaze::FrameResult& fr : r.frames)
        if (fr.cls >= 0 && fr.cls < static_cast<int>(r.classes.size())) at = fr.frame;
    }
    if (at >= static_cast<long>(r.frames.size())) throw std::runtime_error("--picture-frame " + std::to_string(at) + ": the run has " + std::to_string(r.frames.size()) + " frames");
    const cv::Mat pic = gaze::draw_frame(gaze::read_frame(o.video, at), r.frames[static_cast<std::size_t>(at)], r.classes);
    write_image(c.picture, pic);
  }
  int with = 0, restarts = 0, recognised = 0;
  for (const gaze::FrameResult& fr : r.frames) {
    with += fr.gaze ? 1 : 0;
    restarts += fr.restarted ? 1 : 0;
    recognised += fr.cls >= 0 && fr.cls < static_cast<int>(r.classes.size()) ? 1 : 0;
  }
  std::cout << "mcpl gaze run: " << r.frames.size() << " frames of " << r.width << " x " << r.height << ", an estimate in " << with << ", "
            << restarts << " alignment restarts, " << r.gaze_outside << " fixations outside the frame, " << r.gaze_beyond
            << " gaze rows beyond the frames read";
  if (!r.classes.empty()) std::cout << ", an object recognised in " << recognised;
  std::cout << "; wrote " << c.out << (c.picture.empty() ? "" : " and " + c.picture) << "\n";
  return kOk;
}

struct EvalCli {
  GazeInputs in;
  std::string truth;
  long skip = 0;
  bool json = false;
};

int run_eval(const EvalCli& c) {
  const gaze::PipelineOptions o = c.in.options();
  const gaze::GazeEvaluation e = gaze::evaluate_gaze(o, c.truth, c.in.threads, c.skip);
  const gaze::RecognitionScores& rs = e.recognition;
  nlohmann::json rec = nullptr;
  if (rs.ran) {
    rec = {{"frames", rs.frames},     {"accuracy", rs.accuracy}, {"correct", rs.correct},   {"rejected", rs.rejected},
           {"no_estimate", rs.no_estimate}, {"mean_iou", rs.mean_iou}, {"iou_at_least_0.5", rs.iou50}, {"best_proposal_iou", rs.best_iou}, {"channels", o.weights.filename().string()}};
    std::vector<std::string> names = rs.classes;
    names.push_back(gaze::rejection_name());
    nlohmann::json conf = nlohmann::json::object();
    for (std::size_t t = 0; t < names.size(); ++t) {
      nlohmann::json row = nlohmann::json::object();
      for (std::size_t g = 0; g < names.size(); ++g)
        if (rs.confusion[t * names.size() + g] > 0) row[names[g]] = rs.confusion[t * names.size() + g];
      if (!row.empty()) conf[names[t]] = row;
    }
    rec["confusion"] = conf;
    rec.erase("channels");
    rec["weights"] = o.weights.string();
  }
  const auto row = [](const gaze::GazeErrors& g) {
    return nlohmann::json{{"frames", g.frames}, {"no_estimate", g.no_estimate}, {"median_px", g.median_px}, {"p95_px", g.p95_px}};
  };
  if (c.json) {
    std::cout << nlohmann::json{{"frames", e.frames},
                                {"gaze_error", {{"kde_with_rejection", row(e.ours)}, {"kde_paper", row(e.paper)}, {"last_fixation", row(e.last_fixation)}}},
                                {"recognition", rec}}
                     .dump(2)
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
  if (rs.ran)
    std::printf("recognition over %zu frames: accuracy %.3f (%zu right, %zu rejected, %zu without an estimate); chosen box: mean IoU %.3f, "
                "IoU >= 0.5 in %.1f%% (the best of the 9 proposals: mean IoU %.3f)\n",
                rs.frames, rs.accuracy, rs.correct, rs.rejected, rs.no_estimate, rs.mean_iou, 100 * rs.iou50, rs.best_iou);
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

  auto tc = std::make_shared<TrainCli>();
  tc->test.seed = 1001;
  tc->test.sequences = 10;
  CLI::App* t = g->add_subcommand("train",
                                  "Train the recognition head (reduction layer, ROI heads, MIL) on generated sequences, one weights file per CH, "
                                  "with the training and test figures (the paper's Table 7)");
  t->add_option("--out", tc->out, "Output folder")->required();
  t->add_option("--channels", tc->channels, "The reduction layer's channel counts, comma separated")->delimiter(',');
  t->add_option("--backbone", tc->backbone, "The backbone CNN as ONNX (default: the converted MobileNetV3)");
  t->add_option("--input-side", tc->input_side, "The side the crop is resized to for the backbone (224: the converted MobileNetV3's)")->check(CLI::Range(32, 2048));
  t->add_option("--input-scale", tc->input_scale, "The backbone's input = (pixel - mean) x scale, RGB (1: MobileNetV3's 0 to 255; 1/255 for [0, 1])");
  t->add_option("--input-mean", tc->input_mean, "The backbone's per-channel mean R,G,B, in pixel values (0,0,0)")->delimiter(',')->expected(3);
  t->add_option("--seed", tc->train.seed, "The first training sequence's seed");
  t->add_option("--sequences", tc->train.sequences, "Training sequences")->check(CLI::PositiveNumber);
  t->add_option("--test-seed", tc->test.seed, "The first test sequence's seed (keep the two ranges apart)");
  t->add_option("--test-sequences", tc->test.sequences, "Test sequences")->check(CLI::PositiveNumber);
  t->add_option("--frames", tc->train.frames, "Frames per sequence (a sample every 3rd)")->check(CLI::PositiveNumber);
  t->add_option("--epochs", tc->t.epochs, "Epochs (the paper's 30)")->check(CLI::PositiveNumber);
  t->add_option("--hidden", tc->t.hidden, "The ROI heads' hidden units")->check(CLI::PositiveNumber);
  t->add_option("--gamma", tc->t.gamma, "Eq. 3's gamma")->check(CLI::PositiveNumber);
  t->add_option("--box-weight", tc->t.box_weight,
                "Weight of the loss that makes the best-scored box the one overlapping the object most (0: the frame's label only)")
      ->check(CLI::NonNegativeNumber);
  t->add_option("--media", tc->train.media, "The photographs (default: Debian's opencv-doc examples)");
  t->add_flag("--quiet", tc->quiet, "No progress lines");
  t->callback([tc, &selected] {
    selected = [tc] {
      TrainCli tr = *tc;
      tr.test.frames = tr.train.frames;
      tr.test.media = tr.train.media;
      if (tr.test.seed < tr.train.seed + static_cast<std::uint64_t>(tr.train.sequences) && tr.train.seed < tr.test.seed + static_cast<std::uint64_t>(tr.test.sequences))
        throw std::invalid_argument("gaze train: the test seeds overlap the training seeds; move --test-seed");
      return run_train(tr);
    };
  });

  auto rc = std::make_shared<RunCli>();
  CLI::App* r = g->add_subcommand("run",
                                  "Run the gaze pipeline on a recording: alignment, outlier rejection, the KDE estimate, the crop and the 9 "
                                  "proposals, then the CNN (backbone, reduction layer, ROI heads, MIL): class, box and probabilities per frame, one "
                                  "JSON line each");
  rc->in.default_replicas = "backbone=2";
  add_gaze_inputs(r, rc->in);
  r->add_option("--out", rc->out, "The JSON-lines file to write")->required();
  r->add_option("--picture", rc->picture, "Also draw a frame (PNG): the aligned gaze points, the estimate, the 9 boxes, the chosen one and its class");
  r->add_option("--picture-frame", rc->picture_frame, "The frame drawn (default: the last with an object recognised)")->check(CLI::NonNegativeNumber);
  r->callback([rc, &selected] { selected = [rc] { return run_gaze(*rc); }; });

  auto ec = std::make_shared<EvalCli>();
  CLI::App* e = g->add_subcommand("eval", "Evaluate against truth.csv: the gaze estimate (ours, the paper's KDE, the last fixation) and the recognition (class accuracy, box IoU)");
  ec->in.default_replicas = "backbone=2";
  add_gaze_inputs(e, ec->in);
  e->add_option("--truth", ec->truth, "truth.csv: frame,x,y,class,x0,y0,x1,y1 (mcpl gaze sequence writes it)")->required();
  e->add_option("--skip", ec->skip, "Frames at the start not counted (the wearer exploring; mcpl gaze sequence's default is 12)")
      ->check(CLI::NonNegativeNumber);
  e->add_flag("--json", ec->json, "One JSON object on stdout");
  e->callback([ec, &selected] { selected = [ec] { return run_eval(*ec); }; });
  add_gaze_tuning(g, selected);
  add_gaze_partition(g, selected);
}

}  // namespace mcpl::cli
