// The camera node as a graph, on a real photograph (opencv-doc's messi5.jpg) repeated as a
// six-frame recording: the detector runs on the frames its period and the lag say, the others
// follow the person by the skeleton's box, and the skeletons are the same on one thread
// (sequential executor) and on two (TBB, two pose copies).
#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

#include "mcpl/hpe/camera_graph.hpp"

namespace mcpl::hpe {
namespace {

namespace fs = std::filesystem;

struct CameraRun {
  std::vector<CameraFrame> frames;
  CameraRunStats stats;
};

CameraRun run_on(const fs::path& dir, ExecutorKind ex, int threads, int copies, int detect_every = 3, int pose_every = 1, int frames = 0) {
  CameraGraphOptions o;
  o.images = dir;
  o.detect_every = detect_every;
  o.pose_every = pose_every;
  o.max_frames = frames;
  o.pose_copies = copies;
  CameraRun r;
  Graph g = build_camera_graph(o, [&r](const CameraFrame& f) { r.frames.push_back(f); }, r.stats);
  RunOptions ro;
  ro.executor = ex;
  ro.threads = threads;
  (void)run(g, ro);
  return r;
}

TEST(CameraGraph, DetectsOnItsPeriodFollowsBetweenAndIsTheSameOnAnyThreads) {
  const fs::path photo = "/usr/share/doc/opencv-doc/examples/data/messi5.jpg";
  ASSERT_TRUE(fs::exists(photo)) << "opencv-doc's messi5.jpg (package opencv-doc)";
  const fs::path dir = fs::temp_directory_path() / ("mcpl_camera_graph_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (int f = 0; f < 6; ++f) fs::copy_file(photo, dir / ("cam_" + std::to_string(100 + f) + ".jpg"), fs::copy_options::overwrite_existing);
  const CameraRun one = run_on(dir, ExecutorKind::sequential, 1, 1);
  const CameraRun two = run_on(dir, ExecutorKind::tbb, 2, 2);
  fs::remove_all(dir);
  ASSERT_EQ(one.frames.size(), 6u);
  // Frames 0 and 1 (no skeleton back yet: the lag is 2) and 3 (the period) see the detector.
  std::vector<bool> detected;
  for (const CameraFrame& f : one.frames) detected.push_back(f.detected);
  EXPECT_EQ(detected, (std::vector<bool>{true, true, false, true, false, false}));
  EXPECT_EQ(one.stats.detector_frames, 3);
  // The file names number the frames, and the stamps follow.
  EXPECT_EQ(one.frames[2].frame, 102);
  EXPECT_DOUBLE_EQ(one.frames[2].stamp, 102 / 30.0);
  for (const CameraFrame& f : one.frames) {
    ASSERT_GE(f.people.size(), 1u) << "frame " << f.frame;
    // The player, followed or detected: his sure keypoints in the same place on every frame.
    int sure = 0;
    for (const auto& k : f.people[0].joints) sure += k.confidence >= 0.3 ? 1 : 0;
    EXPECT_GE(sure, 10) << "frame " << f.frame;
  }
  ASSERT_EQ(two.frames.size(), one.frames.size());
  for (std::size_t i = 0; i < one.frames.size(); ++i) {
    ASSERT_EQ(two.frames[i].people.size(), one.frames[i].people.size()) << i;
    for (std::size_t p = 0; p < one.frames[i].people.size(); ++p)
      for (int j = 0; j < multiview::kJoints; ++j) {
        const auto& a = one.frames[i].people[p].joints[static_cast<std::size_t>(j)];
        const auto& b = two.frames[i].people[p].joints[static_cast<std::size_t>(j)];
        EXPECT_EQ(a.pixel, b.pixel) << "frame " << i << " joint " << j;
        EXPECT_EQ(a.confidence, b.confidence);
      }
  }
}

// A real recording of people walking (opencv-doc's vtest.avi, about five a frame): with the
// pose network on every other step, the flow carries the people between, the network sees far
// fewer crops, the keypoints stay where the network on every frame puts them, and the run is
// the same on one thread and on two.
TEST(CameraGraph, TheFlowCarriesPeopleBetweenPoseNetworkPasses) {
  const fs::path video = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
  ASSERT_TRUE(fs::exists(video)) << "opencv-doc's vtest.avi (package opencv-doc)";
  const CameraRun every = run_on(video, ExecutorKind::sequential, 1, 1, 8, 1, 16);
  const CameraRun flow = run_on(video, ExecutorKind::sequential, 1, 1, 8, 2, 16);
  const CameraRun flow2 = run_on(video, ExecutorKind::tbb, 2, 2, 8, 2, 16);
  ASSERT_EQ(every.frames.size(), 16u);
  ASSERT_EQ(flow.frames.size(), 16u);
  EXPECT_EQ(every.stats.tracked, 0);
  EXPECT_GT(flow.stats.tracked, 10);
  // Each person published was either carried or seen by the network.
  EXPECT_GE(flow.stats.pose_passes + flow.stats.tracked, flow.stats.people);
  EXPECT_LE(flow.stats.pose_passes, 0.7 * every.stats.pose_passes);
  const double agree = keypoint_agreement(every.frames, flow.frames, 10);
  std::printf("flow: %ld network passes against %ld, %ld carried; %.3f of the keypoints within 10 px\n", flow.stats.pose_passes,
              every.stats.pose_passes, flow.stats.tracked, agree);
  EXPECT_GE(agree, 0.8);  // 0.844 measured; the network on every frame kept 0.95 (docs/hpe.md)
  // The detector's frames see the network for everyone.
  for (const CameraFrame& f : flow.frames)
    if (f.detected) {
      EXPECT_EQ(f.tracked, 0) << f.frame;
    }
  ASSERT_EQ(flow2.frames.size(), flow.frames.size());
  for (std::size_t i = 0; i < flow.frames.size(); ++i) {
    ASSERT_EQ(flow2.frames[i].people.size(), flow.frames[i].people.size()) << i;
    EXPECT_EQ(flow2.frames[i].tracked, flow.frames[i].tracked) << i;
    for (std::size_t p = 0; p < flow.frames[i].people.size(); ++p)
      for (std::size_t j = 0; j < flow.frames[i].people[p].joints.size(); ++j)
        EXPECT_EQ(flow2.frames[i].people[p].joints[j].pixel, flow.frames[i].people[p].joints[j].pixel) << i << " " << p << " " << j;
  }
}

TEST(CameraGraph, BadOptionsAreRefused) {
  CameraGraphOptions o;
  o.images = "/usr/share/doc/opencv-doc/examples/data";
  CameraRunStats s;
  o.detect_every = 0;
  EXPECT_THROW((void)build_camera_graph(o, {}, s), std::invalid_argument);
  o.detect_every = 1;
  o.lag = 0;
  EXPECT_THROW((void)build_camera_graph(o, {}, s), std::invalid_argument);
  o.lag = 2;
  o.pose_every = 0;
  EXPECT_THROW((void)build_camera_graph(o, {}, s), std::invalid_argument);
  o.pose_every = 1;
  o.images = "/no/such/folder";
  EXPECT_THROW((void)build_camera_graph(o, {}, s), std::runtime_error);
}

}  // namespace
}  // namespace mcpl::hpe
