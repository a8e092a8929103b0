// The gaze sequence generator (mcpl/gazegen/sequence.hpp): the same seed gives the same files;
// the truth follows the recorded homographies; the gaze, once on the target, lies within the
// micro-saccade noise of the truth except while it glances at a distractor; the gaze file reads
// back; bad options and missing media are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include "mcpl/gaze/gaze_file.hpp"
#include "mcpl/gazegen/sequence.hpp"

namespace mcpl::gazegen {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) { return fs::temp_directory_path() / ("mcpl_gazeseq_" + std::to_string(::getpid()) + "_" + name); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Truth {
  double x, y, x0, y0, x1, y1;
  std::string cls;
};
std::map<int, Truth> read_truth(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "frame,x,y,class,x0,y0,x1,y1");
  std::map<int, Truth> t;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string v[8];
    for (auto& f : v) std::getline(s, f, ',');
    t[std::stoi(v[0])] = {std::stod(v[1]), std::stod(v[2]), std::stod(v[4]), std::stod(v[5]), std::stod(v[6]), std::stod(v[7]), v[3]};
  }
  return t;
}

TEST(GazeSequence, RepeatableConsistentAndOnTarget) {
  SequenceOptions o;
  o.seed = 11;
  o.frames = 40;
  o.exploration_frames = 8;
  o.saccade_rate = 0.0;  // every frame after the exploration is on the target
  o.missing_rate = 0.1;
  const fs::path a = temp("a"), b = temp("b");
  const SequenceSummary sa = write_sequence(a, o);
  (void)write_sequence(b, o);
  EXPECT_EQ(slurp(a / "gaze.csv"), slurp(b / "gaze.csv"));
  EXPECT_EQ(slurp(a / "truth.csv"), slurp(b / "truth.csv"));
  EXPECT_EQ(sa.frames, 40);
  EXPECT_LT(sa.with_gaze, 40);  // some samples missing
  EXPECT_GT(sa.with_gaze, 25);
  const cv::Mat f0 = cv::imread((a / "frames/000000.jpg").string());
  EXPECT_EQ(f0.cols, 1280);
  EXPECT_EQ(f0.rows, 720);
  EXPECT_TRUE(fs::exists(a / "frames/000039.jpg"));
  // The truth moves as the homographies say: truth(t) = H_t H_{t-1}^-1 truth(t-1).
  const auto truth = read_truth(a / "truth.csv");
  ASSERT_EQ(truth.size(), 40u);
  const nlohmann::json meta = nlohmann::json::parse(slurp(a / "sequence.json"));
  const auto& hs = meta.at("homographies_world_to_frame");
  ASSERT_EQ(hs.size(), 40u);
  const auto mat = [&](int t) {
    cv::Matx33d m;
    for (int i = 0; i < 9; ++i) m.val[i] = hs[static_cast<std::size_t>(t)][static_cast<std::size_t>(i)].get<double>();
    return m;
  };
  for (int t = 1; t < 40; ++t) {
    const cv::Vec3d p = mat(t) * mat(t - 1).inv() * cv::Vec3d(truth.at(t - 1).x, truth.at(t - 1).y, 1);
    EXPECT_NEAR(p[0] / p[2], truth.at(t).x, 0.02) << t;
    EXPECT_NEAR(p[1] / p[2], truth.at(t).y, 0.02) << t;
    EXPECT_EQ(truth.at(t).cls, sa.target_class);
    EXPECT_TRUE(truth.at(t).x0 < truth.at(t).x && truth.at(t).x < truth.at(t).x1);
  }
  // The gaze after the exploration: within 4 sigma of the truth (sigma 3 px).
  gaze::GazeTrack g = gaze::read_gaze_csv(a / "gaze.csv");
  int on = 0;
  for (const auto& [frame, fix] : g.frames) {
    if (frame < o.exploration_frames) continue;
    EXPECT_LT(std::hypot(fix.x - truth.at(static_cast<int>(frame)).x, fix.y - truth.at(static_cast<int>(frame)).y), 4 * o.micro_saccade_px * std::sqrt(2.0)) << frame;
    ++on;
  }
  EXPECT_GT(on, 20);
  // objects.csv: every placed object per frame, the target's row the truth's box.
  EXPECT_EQ(slurp(a / "objects.csv"), slurp(b / "objects.csv"));
  std::ifstream objects(a / "objects.csv");
  std::string line;
  std::getline(objects, line);
  EXPECT_EQ(line, "frame,class,x0,y0,x1,y1,target");
  int rows = 0, targets = 0;
  while (std::getline(objects, line)) {
    std::stringstream ls(line);
    std::string v[7];
    for (auto& f : v) std::getline(ls, f, ',');
    ++rows;
    if (v[6] == "1") {
      ++targets;
      const Truth& t = truth.at(std::stoi(v[0]));
      EXPECT_EQ(v[1], t.cls);
      EXPECT_NEAR(std::stod(v[2]), t.x0, 0.06);
      EXPECT_NEAR(std::stod(v[5]), t.y1, 0.06);
    }
  }
  EXPECT_EQ(targets, 40);
  EXPECT_EQ(rows, 40 * (1 + o.distractors));
  // The renderer gives the same frames as the files, without writing anything.
  SequenceRenderer r(o);
  GeneratedFrame f;
  int n = 0;
  while (r.next(f)) {
    EXPECT_EQ(f.index, n);
    EXPECT_EQ(f.objects.size(), static_cast<std::size_t>(1 + o.distractors));
    EXPECT_TRUE(f.objects.front().target);
    EXPECT_NEAR(f.target.x, truth.at(n).x, 0.006);
    ++n;
  }
  EXPECT_EQ(n, 40);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(GazeSequence, SaccadesGoToDistractorsAndBadOptionsAreRefused) {
  SequenceOptions o;
  o.seed = 5;
  o.frames = 60;
  o.saccade_rate = 0.2;
  const fs::path a = temp("s");
  const SequenceSummary s = write_sequence(a, o);
  EXPECT_GT(s.saccade_frames, 4);
  fs::remove_all(a);
  SequenceOptions bad = o;
  bad.frames = 0;
  EXPECT_THROW((void)write_sequence(temp("x"), bad), std::invalid_argument);
  bad = o;
  bad.missing_rate = 1.5;
  EXPECT_THROW((void)write_sequence(temp("x"), bad), std::invalid_argument);
  bad = o;
  bad.media = "/nonexistent/media";
  try {
    (void)write_sequence(temp("m"), bad);
    ADD_FAILURE() << "missing media accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/media"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("opencv-doc"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(temp("x")));
}

}  // namespace
}  // namespace mcpl::gazegen
