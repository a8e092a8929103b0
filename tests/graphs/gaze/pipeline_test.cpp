// The gaze pipeline as a graph on a generated sequence: a result per frame in order, the same on
// both executors, the estimate on the true target once the wearer has found it, the saccades
// rejected by the clustering, and bad inputs refused before anything runs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "mcpl/dnn/recognition_head.hpp"
#include "mcpl/gaze/pipeline.hpp"
#include "mcpl/gazegen/sequence.hpp"

namespace mcpl::gaze {
namespace {

namespace fs = std::filesystem;

const fs::path& sequence() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("mcpl_gaze_pipeline_" + std::to_string(::getpid()));
    gazegen::SequenceOptions o;
    o.seed = 21;
    o.frames = 40;
    o.exploration_frames = 6;
    o.saccade_rate = 0.1;
    (void)gazegen::write_sequence(d, o);
    return d;
  }();
  return dir;
}

std::map<long, std::pair<double, double>> truth() {
  std::ifstream in(sequence() / "truth.csv");
  std::string line;
  std::getline(in, line);
  std::map<long, std::pair<double, double>> t;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string f, x, y;
    std::getline(s, f, ',');
    std::getline(s, x, ',');
    std::getline(s, y, ',');
    t[std::stol(f)] = {std::stod(x), std::stod(y)};
  }
  return t;
}

PipelineResult run_pipeline(ExecutorKind e, bool reject, std::vector<std::size_t>* progress = nullptr) {
  PipelineOptions o;
  if (progress) {
    o.progress = [progress](std::size_t frames, double) { progress->push_back(frames); };
    o.progress_every = 10;
  }
  o.video = sequence() / "frames";
  o.gaze = sequence() / "gaze.csv";
  o.reject_outliers = reject;
  PipelineResult r;
  Graph g = build_gaze_graph(o, r);
  RunOptions ro;
  ro.executor = e;
  ro.threads = 2;
  const RunResult rr = run(g, ro);
  EXPECT_TRUE(rr.ok());
  return r;
}

TEST(GazePipeline, EveryFrameInOrderOnTheTargetOnBothExecutors) {
  std::vector<std::size_t> progress;
  const PipelineResult seq = run_pipeline(ExecutorKind::sequential, true, &progress);
  EXPECT_EQ(progress, (std::vector<std::size_t>{10, 20, 30, 40}));
  const PipelineResult tbb = run_pipeline(ExecutorKind::tbb, true);
  ASSERT_EQ(seq.frames.size(), 40u);
  ASSERT_EQ(tbb.frames.size(), 40u);
  EXPECT_EQ(seq.width, 1280);
  const auto t = truth();
  int near = 0, late = 0, rejected = 0;
  for (std::size_t i = 0; i < seq.frames.size(); ++i) {
    const FrameResult& a = seq.frames[i];
    const FrameResult& b = tbb.frames[i];
    EXPECT_EQ(a.frame, static_cast<long>(i));
    EXPECT_EQ(a.gaze, b.gaze) << i;  // Kahn: the same answer on any executor
    EXPECT_EQ(a.points_used, b.points_used) << i;
    rejected += a.points_rejected;
    if (a.frame < 12 || !a.gaze) continue;  // exploring, and the window still holds its points
    ++late;
    const auto& [tx, ty] = t.at(a.frame);
    if (std::hypot(a.gaze->first - tx, a.gaze->second - ty) < 10) ++near;
    EXPECT_EQ(a.boxes.size(), 9u);
  }
  EXPECT_GT(late, 20);
  EXPECT_GE(near, late * 8 / 10) << near << " of " << late << " frames within 10 px of the target";
  EXPECT_GT(rejected, 0);  // the saccades to distractors
  EXPECT_NE(frame_json(seq.frames.back()).find("\"points_used\""), std::string::npos);
}

TEST(GazePipeline, BadInputsAreRefusedNamingThem) {
  PipelineOptions o;
  o.gaze = sequence() / "gaze.csv";
  PipelineResult r;
  o.video = sequence() / "nope.avi";
  EXPECT_THROW((void)build_gaze_graph(o, r), std::runtime_error);
  const fs::path empty = fs::temp_directory_path() / ("mcpl_gaze_empty_" + std::to_string(::getpid()));
  fs::create_directories(empty);
  o.video = empty;
  try {
    (void)build_gaze_graph(o, r);
    ADD_FAILURE() << "an empty folder accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no images"), std::string::npos) << e.what();
  }
  fs::remove_all(empty);
  o.video = sequence() / "frames";
  o.gaze = sequence() / "truth.csv";  // the wrong header
  EXPECT_THROW((void)build_gaze_graph(o, r), GazeFileError);
  o.gaze = sequence() / "gaze.csv";
  o.bandwidth_px = 0;
  EXPECT_THROW((void)build_gaze_graph(o, r), std::invalid_argument);
}

// Recognition in the graph with a small backbone (tests/data/dnn/map.onnx: a 32 x 32 input,
// 4 channels) and untrained weights: the four stages run on every frame with an estimate, the
// chosen box is one of the proposals, the JSON carries class, box and probabilities, and the
// answer is the same on both executors.
fs::path small_weights(int in_channels) {
  dnn::HeadWeights w = dnn::HeadWeights::random(in_channels, 6, 5, 3, {"apple", "orange", "box"}, 3);
  w.input_side = 32;
  const fs::path f = fs::temp_directory_path() / ("mcpl_gaze_head_" + std::to_string(::getpid()) + "_" + std::to_string(in_channels) + ".bin");
  dnn::save_head(f, w);
  return f;
}

TEST(GazePipeline, RecognitionStagesRunOnEveryEstimate) {
  PipelineOptions o;
  o.video = sequence() / "frames";
  o.gaze = sequence() / "gaze.csv";
  o.backbone = fs::path(MCPL_SOURCE_DIR) / "tests/data/dnn/map.onnx";
  o.weights = small_weights(4);
  o.max_frames = 20;
  std::vector<PipelineResult> runs;
  for (ExecutorKind e : {ExecutorKind::sequential, ExecutorKind::tbb}) {
    PipelineResult r;
    Graph g = build_gaze_graph(o, r);
    RunOptions ro;
    ro.executor = e;
    ro.threads = 2;
    ASSERT_TRUE(run(g, ro).ok());
    runs.push_back(std::move(r));
  }
  const PipelineResult& r = runs[0];
  ASSERT_EQ(r.frames.size(), 20u);
  ASSERT_EQ(r.classes, (std::vector<std::string>{"apple", "orange", "box"}));
  int recognised = 0;
  for (std::size_t i = 0; i < r.frames.size(); ++i) {
    const FrameResult& f = r.frames[i];
    EXPECT_EQ(f.cls, runs[1].frames[i].cls) << i;
    EXPECT_EQ(f.probabilities, runs[1].frames[i].probabilities) << i;
    const nlohmann::json j = nlohmann::json::parse(frame_json(f, r.classes));
    if (!f.gaze) {
      EXPECT_EQ(f.cls, -1);
      EXPECT_TRUE(j.at("class").is_null());
      continue;
    }
    ++recognised;
    ASSERT_GE(f.cls, 0);
    ASSERT_LE(f.cls, 3);
    ASSERT_EQ(f.probabilities.size(), 4u);
    double sum = 0;
    for (float p : f.probabilities) sum += p;
    EXPECT_NEAR(sum, 1.0, 1e-5);
    EXPECT_EQ(j.at("probabilities").size(), 4u);
    EXPECT_TRUE(j.at("probabilities").contains("none"));
    EXPECT_GE(f.ms_backbone, 0.0);
    if (f.cls < 3) {
      bool among = false;
      for (const vision::PixelBox& b : f.boxes)
        among = among || (b.x0 + f.crop.x0 == f.box.x0 && b.y0 + f.crop.y0 == f.box.y0 && b.x1 + f.crop.x0 == f.box.x1 && b.y1 + f.crop.y0 == f.box.y1);
      EXPECT_TRUE(among) << i;
      EXPECT_EQ(j.at("box").size(), 4u);
      EXPECT_EQ(j.at("class").get<std::string>(), r.classes[static_cast<std::size_t>(f.cls)]);
    } else {
      EXPECT_EQ(j.at("class").get<std::string>(), "none");
      EXPECT_TRUE(j.at("box").is_null());
    }
    EXPECT_TRUE(j.at("ms").contains("roi_heads"));
  }
  EXPECT_GT(recognised, 10);
}

TEST(GazePipeline, ReplicatedStagesGiveTheSameResults) {
  PipelineOptions o;
  o.video = sequence() / "frames";
  o.gaze = sequence() / "gaze.csv";
  o.backbone = fs::path(MCPL_SOURCE_DIR) / "tests/data/dnn/map.onnx";
  o.weights = small_weights(4);
  o.max_frames = 16;
  const auto once = [&](const std::map<std::string, std::size_t>& reps) {
    PipelineOptions p = o;
    p.replicas = reps;
    PipelineResult r;
    Graph g = build_gaze_graph(p, r);
    RunOptions ro;
    ro.threads = 2;
    EXPECT_TRUE(run(g, ro).ok());
    return r;
  };
  const PipelineResult a = once({});
  const PipelineResult b = once({{"backbone", 3}, {"noise_reduction", 2}, {"roi_heads", 2}});
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    EXPECT_EQ(a.frames[i].frame, b.frames[i].frame);
    EXPECT_EQ(a.frames[i].gaze, b.frames[i].gaze) << i;
    EXPECT_EQ(a.frames[i].cls, b.frames[i].cls) << i;
    EXPECT_EQ(a.frames[i].probabilities, b.frames[i].probabilities) << i;
  }
  PipelineOptions bad = o;
  bad.replicas = {{"gaze_alignment", 2}};  // keeps the previous frames: not a per-frame map
  PipelineResult r;
  EXPECT_THROW((void)build_gaze_graph(bad, r), std::invalid_argument);
  bad.replicas = {{"backbone", 0}};
  EXPECT_THROW((void)build_gaze_graph(bad, r), std::invalid_argument);
}

TEST(GazePipeline, ABackboneThatDoesNotFitTheWeightsIsRefused) {
  PipelineOptions o;
  o.video = sequence() / "frames";
  o.gaze = sequence() / "gaze.csv";
  o.backbone = fs::path(MCPL_SOURCE_DIR) / "tests/data/dnn/map.onnx";
  o.weights = small_weights(5);
  PipelineResult r;
  try {
    (void)build_gaze_graph(o, r);
    ADD_FAILURE() << "a backbone of 4 channels accepted for weights of 5";
  } catch (const dnn::BackboneError& e) {
    EXPECT_NE(std::string(e.what()).find("gives 4 channels"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("trained on 5"), std::string::npos) << e.what();
  }
  o.backbone = fs::path(MCPL_SOURCE_DIR) / "tests/data/dnn/vector.onnx";
  EXPECT_THROW((void)build_gaze_graph(o, r), dnn::BackboneError);
  o.weights = fs::path(MCPL_SOURCE_DIR) / "tests/data/dnn/map.onnx";  // not a weights file
  EXPECT_THROW((void)build_gaze_graph(o, r), dnn::HeadFileError);
  o.weights.clear();
  EXPECT_THROW((void)build_gaze_graph(o, r), std::invalid_argument);  // a backbone without weights
}

}  // namespace
}  // namespace mcpl::gaze
