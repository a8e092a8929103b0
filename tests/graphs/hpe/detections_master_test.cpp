// Recorded detections: read, their bad keypoints dropped and counted, malformed files refused
// naming the file; the master's frame sets: a stale view and a stamp going back in time
// rejected and counted, people followed by id from set to set.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "mcpl/hpe/detections.hpp"
#include "mcpl/hpe/master.hpp"
#include "rig.hpp"
#include "temp_file.hpp"

namespace mcpl::hpe {
namespace {

namespace fs = std::filesystem;

// A person's view as a detection of camera c at `stamp`.
Detection detection_of(const std::vector<multiview::Camera>& cams, int c, long frame, double stamp, const std::vector<std::array<Eigen::Vector3d, 17>>& people) {
  Detection d;
  d.camera = cams[static_cast<std::size_t>(c)].name;
  d.camera_index = c;
  d.frame = frame;
  d.stamp = stamp;
  for (const auto& p : people) d.people.push_back(multiview::test::seen(cams[static_cast<std::size_t>(c)], p));
  return d;
}

TEST(HpeDetections, FilesAreReadAndBadKeypointsCounted) {
  const std::vector<multiview::Camera> cams = multiview::test::ring(3);
  const auto person = multiview::test::person_at(0, 0, 0);
  Detection d = detection_of(cams, 1, 7, 0.28, {person});
  // Round trip through the file format.
  std::size_t dropped = 0;
  const Detection back = parse_detection(detection_json(d), "x.json", cams, dropped);
  EXPECT_EQ(back.camera, "cam1");
  EXPECT_EQ(back.camera_index, 1);
  EXPECT_EQ(back.frame, 7);
  EXPECT_DOUBLE_EQ(back.stamp, 0.28);
  ASSERT_EQ(back.people.size(), 1u);
  EXPECT_LT((back.people[0].joints[3].pixel - d.people[0].joints[3].pixel).norm(), 1e-9);
  EXPECT_EQ(dropped, 0u);
  // A null (NaN) keypoint and one outside the image: dropped, counted.
  std::string text = detection_json(d);
  const auto at = text.find("\"keypoints\":[[") + 13;
  text.replace(at, text.find(']', at) - at + 1, "[null, 5, 0.9]");
  const auto second = text.find("],[", at) + 2;
  text.replace(second, text.find(']', second) - second + 1, "[5000, 5, 0.9]");
  const Detection bad = parse_detection(text, "x.json", cams, dropped);
  EXPECT_EQ(dropped, 2u);
  EXPECT_EQ(bad.people[0].joints[0].confidence, 0);
  EXPECT_EQ(bad.people[0].joints[1].confidence, 0);
  EXPECT_GT(bad.people[0].joints[2].confidence, 0);
}

TEST(HpeDetections, MalformedFilesAreRefusedNamingThem) {
  const std::vector<multiview::Camera> cams = multiview::test::ring(2);
  std::size_t dropped = 0;
  const auto refused = [&](const std::string& text, const std::string& what) {
    try {
      (void)parse_detection(text, "det.json", cams, dropped);
      ADD_FAILURE() << text;
    } catch (const DetectionError& e) {
      EXPECT_NE(std::string(e.what()).find("det.json: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused(R"({"camera": "cam9", "frame": 1, "stamp": 0.1, "people": []})", "camera 'cam9' is not in the calibration");
  refused(R"({"camera": "cam0", "frame": -1, "stamp": 0.1, "people": []})", "no 'frame'");
  refused(R"({"camera": "cam0", "frame": 1, "people": []})", "no 'stamp'");
  refused(R"({"camera": "cam0", "frame": 1, "stamp": 0.1, "people": [{"keypoints": [[1, 2, 0.5]]}]})", "1 keypoints, not 17");
  refused(R"({"camera": "cam0", "frame": 1, "stamp": 0.1, "people": [{"box": [1, 2, 3, 4]}]})", "person 0: no 'keypoints'");
  refused("[1]", "not a detection object");
  refused("{", "not JSON");
  // A folder with the same camera and frame twice.
  const fs::path dir = fs::temp_directory_path() / ("mcpl_hpe_dets_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string one = R"({"camera": "cam0", "frame": 3, "stamp": 0.1, "people": []})";
  std::ofstream(dir / "a.json") << one;
  std::ofstream(dir / "b.json") << one;
  EXPECT_THROW((void)read_detections(dir, cams), DetectionError);
  fs::remove_all(dir);
  EXPECT_THROW((void)read_detections(dir, cams), DetectionError);  // no such folder
}

TEST(HpeMaster, StaleAndBackwardViewsAreRejectedAndPeopleFollowed) {
  const std::vector<multiview::Camera> cams = multiview::test::ring(4);
  const std::vector<std::array<Eigen::Vector3d, 17>> people = {multiview::test::person_at(-400, 0, 0.2), multiview::test::person_at(400, 100, 2.5)};
  Master m(cams, {});
  // Set 0: every camera at 0.00 s but camera 3, 0.5 s behind: stale.
  std::vector<Detection> set0;
  for (int c = 0; c < 4; ++c) set0.push_back(detection_of(cams, c, 0, c == 3 ? -0.5 : 0.0, people));
  const FrameSet f0 = m.step(0, set0);
  EXPECT_EQ(f0.stale, std::vector<std::string>{"cam3"});
  ASSERT_EQ(f0.reconstruction.people.size(), 2u);
  // Set 1: the people have moved 20 mm; camera 2's stamp goes back in time.
  std::vector<std::array<Eigen::Vector3d, 17>> moved = people;
  for (auto& p : moved)
    for (auto& j : p) j.x() += 20;
  std::vector<Detection> set1;
  for (int c = 0; c < 4; ++c) set1.push_back(detection_of(cams, c, 1, c == 2 ? -0.1 : 0.04, moved));
  const FrameSet f1 = m.step(1, set1);
  EXPECT_EQ(f1.backwards, std::vector<std::string>{"cam2"});
  ASSERT_EQ(f1.reconstruction.people.size(), 2u);
  // The same ids, each on the person it was on.
  for (std::size_t p = 0; p < 2; ++p)
    for (std::size_t q = 0; q < 2; ++q)
      if (f1.ids[p] == f0.ids[q]) {
        EXPECT_LT((*f1.reconstruction.people[p].joints[0] - *f0.reconstruction.people[q].joints[0]).norm(), 30.0);
      }
  EXPECT_NE(f1.ids[0], f1.ids[1]);
  EXPECT_TRUE((f1.ids[0] == f0.ids[0] || f1.ids[0] == f0.ids[1]));
  EXPECT_EQ(m.stats().stale, 1u);
  EXPECT_EQ(m.stats().backwards, 1u);
  EXPECT_EQ(m.stats().frame_sets, 2u);
  // The JSON line names what it did.
  const std::string line = frame_set_json(f1, cams);
  EXPECT_NE(line.find("\"backwards\":[\"cam2\"]"), std::string::npos) << line;
  EXPECT_THROW(Master(cams, [] {
                 MasterOptions o;
                 o.window_s = 0;
                 return o;
               }()),
               std::invalid_argument);
}

}  // namespace
}  // namespace mcpl::hpe
