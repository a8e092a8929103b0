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

}  // namespace
}  // namespace mcpl::gaze
