// Frames round-trip through both layouts, and bad frames are rejected naming file and problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "mcpl/scene/bop.hpp"
#include "mcpl/scene/toolparts.hpp"

namespace mcpl::scene {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mcpl_scene_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string bytes_of(const fs::path& p) {
  std::string s(static_cast<std::size_t>(fs::file_size(p)), '\0');
  std::ifstream(p, std::ios::binary).read(s.data(), static_cast<std::streamsize>(s.size()));
  return s;
}

Frame sample_frame() {
  Frame f;
  f.id = "scene0007_0000000003";
  f.rgb = cv::Mat(480, 640, CV_8UC3, cv::Scalar(10, 20, 30));
  f.depth = cv::Mat(480, 640, CV_16UC1, cv::Scalar(0));
  f.labels = cv::Mat(480, 640, CV_16UC1, cv::Scalar(0));
  f.depth(cv::Rect(100, 100, 50, 40)).setTo(812);
  f.labels(cv::Rect(100, 100, 50, 40)).setTo(3);
  PartAnnotation a;
  a.name = "clamp_bar";
  a.label = 3;
  a.camera_T_part.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 0.9, -0.3).normalized()).toRotationMatrix();
  a.camera_T_part.translation() = Eigen::Vector3d(0.05, -0.02, 0.81);
  f.parts.push_back(a);
  f.objects.push_back({"clamp", "../../objects/clamp/clamp.urdf", {{"bottom_clamp_slide", 0.123}}, true});
  f.objects.push_back({"screwdriver", "../../objects/screwdriver/screwdriver.urdf", {}, false});
  f.table = Plane{Eigen::Vector3d(0, -0.8, -0.6), 0.7};
  f.depth_gt = f.depth.clone();
  return f;
}

void expect_same_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  EXPECT_LT((a.translation() - b.translation()).norm(), 1e-9);
  EXPECT_LT((a.linear() - b.linear()).norm(), 1e-8);
}

TEST(ToolParts, AFrameRoundTripsFromAnyOfItsFiles) {
  const fs::path root = fresh_dir("tp");
  const Frame f = sample_frame();
  write_toolparts(root, "test", f);
  for (const fs::path& p : {root / "images/test/scene0007_0000000003_rgb.png", root / "images/test/scene0007_0000000003_depth.png",
                           root / "annotations/scene0007_0000000003_poses.yaml", root / "annotations/scene0007_0000000003_labels.png",
                           root / "annotations/scene0007_0000000003_depth_gt.png", root / "images/test/scene0007_0000000003"}) {
    SCOPED_TRACE(p.string());
    const Frame g = read_toolparts(p);
    EXPECT_EQ(g.id, f.id);
    EXPECT_EQ(cv::countNonZero(g.depth != f.depth), 0);
    EXPECT_EQ(cv::countNonZero(g.labels != f.labels), 0);
    ASSERT_EQ(g.parts.size(), 1u);
    EXPECT_EQ(g.parts[0].name, "clamp_bar");
    EXPECT_EQ(g.parts[0].label, 3);
    expect_same_pose(g.parts[0].camera_T_part, f.parts[0].camera_T_part);
    ASSERT_EQ(g.objects.size(), 2u);
    ASSERT_NE(g.target(), nullptr);
    EXPECT_EQ(g.target()->name, "clamp");
    EXPECT_EQ(g.target()->urdf, f.objects[0].urdf);
    EXPECT_DOUBLE_EQ(g.target()->joints.at("bottom_clamp_slide"), 0.123);
    EXPECT_FALSE(g.objects[1].target);
    ASSERT_TRUE(g.table);
    EXPECT_DOUBLE_EQ(g.table->offset, 0.7);
    EXPECT_EQ(cv::countNonZero(g.depth_gt != f.depth), 0);
    EXPECT_DOUBLE_EQ(g.camera.fx, 536.544);
    EXPECT_DOUBLE_EQ(g.depth_m(120, 120), 0.812);
  }
  EXPECT_EQ(list_toolparts(root).size(), 1u);
  fs::remove_all(root);
}

TEST(ToolParts, WritingTwiceGivesTheSameBytes) {
  const fs::path a = fresh_dir("bytes_a"), b = fresh_dir("bytes_b");
  write_toolparts(a, "test", sample_frame());
  write_toolparts(b, "test", sample_frame());
  for (const char* rel : {"images/test/scene0007_0000000003_depth.png", "annotations/scene0007_0000000003_poses.yaml"}) {
    const std::string sa = bytes_of(a / rel), sb = bytes_of(b / rel);
    EXPECT_FALSE(sa.empty());
    EXPECT_EQ(sa, sb) << rel;
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

#define EXPECT_THROW_HAS(stmt, part)                                                                     \
  do {                                                                                                   \
    try {                                                                                                \
      stmt;                                                                                              \
      ADD_FAILURE() << "no SceneError";                                                                  \
    } catch (const SceneError& e) {                                                                      \
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << "message: " << e.what();       \
    }                                                                                                    \
  } while (0)

TEST(ToolParts, BadFramesAreRejectedNamingTheFileAndTheProblem) {
  const fs::path root = fresh_dir("bad");
  write_toolparts(root, "test", sample_frame());
  const fs::path depth = root / "images/test/scene0007_0000000003_depth.png";
  const fs::path poses = root / "annotations/scene0007_0000000003_poses.yaml";
  // A depth image of the wrong size.
  cv::imwrite(depth.string(), cv::Mat(240, 320, CV_16UC1, cv::Scalar(0)));
  EXPECT_THROW_HAS(read_toolparts(depth), "320 x 240 but the camera is 640 x 480");
  // A depth image of the wrong type (8-bit).
  cv::imwrite(depth.string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(0)));
  EXPECT_THROW_HAS(read_toolparts(depth), "expected 16-bit unsigned");
  // A corrupt depth file.
  std::ofstream(depth, std::ios::binary) << "not a png";
  EXPECT_THROW_HAS(read_toolparts(depth), "not a PNG, JPEG, BMP, TIFF, PNM or WebP image");
  // A missing depth file.
  fs::remove(depth);
  EXPECT_THROW_HAS(read_toolparts(poses), "scene0007_0000000003_depth.png is missing");
  write_toolparts(root, "test", sample_frame());
  // NaN in a pose; a quaternion that is not unit; a short pose; broken YAML.
  std::ofstream(poses) << "clamp_bar:\n  pose: [0, 0, .nan, 1, 0, 0, 0]\n  label: 3\n";
  EXPECT_THROW_HAS(read_toolparts(poses), "non-finite");
  std::ofstream(poses) << "clamp_bar:\n  pose: [0, 0, 1, 2, 0, 0, 0]\n  label: 3\n";
  EXPECT_THROW_HAS(read_toolparts(poses), "norm 2");
  std::ofstream(poses) << "clamp_bar:\n  pose: [0, 0, 1]\n";
  EXPECT_THROW_HAS(read_toolparts(poses), "has 3 numbers");
  std::ofstream(poses) << "clamp_bar: [unclosed\n";
  EXPECT_THROW_HAS(read_toolparts(poses), "not valid YAML");
  EXPECT_THROW_HAS(read_toolparts(root / "nowhere.png"), "nowhere.png: no such file");
  // A frame that is not there, named by one of its files: the message names the frame.
  EXPECT_THROW_HAS(read_toolparts(root / "annotations/scene0007_0000000099_poses.yaml"), "no such file (no frame scene0007_0000000099 there)");
  std::ofstream(root / "stray.png") << "x";
  EXPECT_THROW_HAS(read_toolparts(root / "stray.png"), "no such file");
  fs::remove_all(root);
}

// A coarser sensor: every step-th pixel of every step-th row, the camera scaled so that a point
// projects onto the pixel that was kept for it.
TEST(Frame, DecimationKeepsEveryStepthPixelAndScalesTheCamera) {
  Frame f = sample_frame();
  f.camera.width = 641;  // odd: the last column is kept
  f.depth = cv::Mat(480, 641, CV_16UC1);
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 641; ++u) f.depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(u + 7 * v);
  f.rgb = cv::Mat(480, 641, CV_8UC3, cv::Scalar(1, 2, 3));
  f.labels = cv::Mat(480, 641, CV_16UC1, cv::Scalar(0));
  f.labels.at<std::uint16_t>(100, 300) = 9;
  f.depth_gt = f.depth.clone();
  validate(f, "sample");
  for (const int step : {2, 3}) {
    const Frame d = decimate(f, step);
    validate(d, "decimated");
    EXPECT_EQ(d.camera.width, (641 + step - 1) / step);
    EXPECT_EQ(d.camera.height, 480 / step);
    EXPECT_DOUBLE_EQ(d.camera.fx, f.camera.fx / step);
    EXPECT_DOUBLE_EQ(d.camera.cy, f.camera.cy / step);
    for (int v = 0; v < d.camera.height; v += 7)
      for (int u = 0; u < d.camera.width; u += 5) {
        ASSERT_EQ(d.depth.at<std::uint16_t>(v, u), f.depth.at<std::uint16_t>(v * step, u * step)) << u << "," << v;
        ASSERT_EQ(d.depth_gt.at<std::uint16_t>(v, u), f.depth.at<std::uint16_t>(v * step, u * step));
      }
    EXPECT_EQ(d.labels.at<std::uint16_t>(100 / step, 300 / step), step == 2 ? 9 : 0);  // (300, 100) is kept at 2, not at 3
    // A point on the ray of kept pixel (step u, step v) projects onto (u, v) in the coarse camera.
    const double z = 0.8, u = 40, v = 30;
    const double x = (step * u - f.camera.cx) * z / f.camera.fx, y = (step * v - f.camera.cy) * z / f.camera.fy;
    EXPECT_NEAR(d.camera.fx * x / z + d.camera.cx, u, 1e-9);
    EXPECT_NEAR(d.camera.fy * y / z + d.camera.cy, v, 1e-9);
    ASSERT_EQ(d.parts.size(), 1u);
    EXPECT_TRUE(d.parts[0].camera_T_part.isApprox(f.parts[0].camera_T_part));
  }
  EXPECT_EQ(decimate(f, 1).depth.data, f.depth.data);  // step 1 is the frame itself
  EXPECT_THROW(decimate(f, 0), SceneError);
}

TEST(Bop, AFrameRoundTrips) {
  const fs::path root = fresh_dir("bop");
  const Frame f = sample_frame();
  fs::path dir;
  {
    BopWriter w(root, "test", 2);
    w.add(f, 5);
    dir = w.scene_dir();
  }
  EXPECT_TRUE(fs::exists(dir / "scene_camera.json"));
  EXPECT_TRUE(fs::exists(dir / "scene_gt.json"));
  EXPECT_TRUE(fs::exists(dir / "depth/000005.png"));
  EXPECT_TRUE(fs::exists(dir / "mask_visib/000005_000000.png"));
  const Frame g = read_bop(dir, 5);
  EXPECT_EQ(cv::countNonZero(g.depth != f.depth), 0);
  EXPECT_EQ(cv::countNonZero(g.labels != f.labels), 0);
  ASSERT_EQ(g.parts.size(), 1u);
  EXPECT_EQ(g.parts[0].label, 3);
  expect_same_pose(g.parts[0].camera_T_part, f.parts[0].camera_T_part);
  EXPECT_DOUBLE_EQ(g.camera.cy, 224.299);
  EXPECT_THROW_HAS(read_bop(dir, 6), "no image 6");
  fs::remove_all(root);
}

}  // namespace
}  // namespace mcpl::scene
