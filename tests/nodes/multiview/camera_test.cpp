// The camera model and the calibration files: the lens model inverted to 1e-9, the readers of
// both formats, and every malformed calibration refused with the file and camera named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "mcpl/multiview/calibration.hpp"
#include "rig.hpp"

namespace mcpl::multiview {
namespace {

namespace fs = std::filesystem;

TEST(MultiviewCamera, TheLensModelIsInvertedAcrossTheImage) {
  const Camera c = test::ring_camera(2, 8);
  EXPECT_EQ(camera_problem(c), "");
  for (int y = 0; y < 1080; y += 60)
    for (int x = 0; x < 1920; x += 80) {
      const Eigen::Vector2d px(x, y);
      const auto u = c.normalised(px);
      ASSERT_TRUE(u.has_value()) << x << ", " << y;
      // Back through the lens and K: the same pixel.
      const Eigen::Vector2d d = c.distort(*u);
      const Eigen::Vector3d back = c.K * Eigen::Vector3d(d.x(), d.y(), 1);
      EXPECT_NEAR(back.x(), x, 1e-6);
      EXPECT_NEAR(back.y(), y, 1e-6);
    }
  // A world point projects where its undistorted ray says.
  const Eigen::Vector3d p(100, -200, 1300);
  const auto px = c.project(p);
  ASSERT_TRUE(px.has_value());
  const Eigen::Vector3d cam = c.to_camera(p);
  const auto u = c.normalised(*px);
  ASSERT_TRUE(u.has_value());
  EXPECT_NEAR(u->x(), cam.x() / cam.z(), 1e-9);
  EXPECT_NEAR(u->y(), cam.y() / cam.z(), 1e-9);
  EXPECT_FALSE(c.project(c.centre() - 1000 * c.R.row(2).transpose()).has_value());  // behind it
}

TEST(MultiviewCamera, WhatIsNotACameraIsNamed) {
  Camera c = test::ring_camera(0, 4);
  c.R(0, 0) += 0.1;
  EXPECT_NE(camera_problem(c).find("not a rotation"), std::string::npos);
  c = test::ring_camera(0, 4);
  c.R.row(2) *= -1;  // a reflection: orthogonal, det -1
  EXPECT_NE(camera_problem(c).find("det R"), std::string::npos);
  c = test::ring_camera(0, 4);
  c.K(0, 0) = 0;
  EXPECT_NE(camera_problem(c).find("focal"), std::string::npos);
  c = test::ring_camera(0, 4);
  c.t.x() = std::nan("");
  EXPECT_NE(camera_problem(c).find("finite"), std::string::npos);
}

struct TempFile {
  fs::path path;
  explicit TempFile(const std::string& text) : path(fs::temp_directory_path() / ("mcpl_calib_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++) + ".json")) {
    std::ofstream(path) << text;
  }
  ~TempFile() { fs::remove(path); }
  static int& counter() {
    static int n = 0;
    return n;
  }
};

std::string panoptic_camera(const std::string& name, const std::string& type, const std::string& r) {
  return R"({"name": ")" + name + R"(", "type": ")" + type + R"(", "resolution": [1920, 1080],
    "K": [[1600, 0, 960], [0, 1600, 540], [0, 0, 1]], "distCoef": [-0.2, 0.1, 0.0001, 0.0002, 0.01],
    "R": )" + r + R"(, "t": [[10], [-20], [300]]})";
}
const std::string kIdentity = "[[1, 0, 0], [0, 1, 0], [0, 0, 1]]";

TEST(MultiviewCalibration, PanopticAndTheSeedsFormatAreRead) {
  const TempFile f(R"({"calibDataSource": "x", "cameras": [)" + panoptic_camera("00_03", "hd", kIdentity) + ", " + panoptic_camera("01_01", "vga", kIdentity) + "]}");
  const std::vector<Camera> cams = read_calibration(f.path);
  ASSERT_EQ(cams.size(), 1u);  // the HD camera only, by default
  EXPECT_EQ(cams[0].name, "00_03");
  EXPECT_EQ(cams[0].width, 1920);
  EXPECT_DOUBLE_EQ(cams[0].t.z(), 3000);  // centimetres -> millimetres
  EXPECT_DOUBLE_EQ(cams[0].distortion[4], 0.01);
  CalibrationOptions all;
  all.type = "";
  EXPECT_EQ(read_calibration(f.path, all).size(), 2u);
  // The seed's format round trip (metres in the file).
  const std::vector<Camera> ring = test::ring(3);
  const TempFile s(seed_calibration_json(ring));
  const std::vector<Camera> back = read_calibration(s.path);
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const Camera* c = find_camera(back, ring[i].name);
    ASSERT_NE(c, nullptr);
    EXPECT_LT((c->t - ring[i].t).norm(), 1e-6);
    EXPECT_LT((c->R - ring[i].R).norm(), 1e-12);
    EXPECT_LT((c->K - ring[i].K).norm(), 1e-12);
    EXPECT_EQ(c->width, 1920);
  }
}

void expect_refused(const std::string& text, const std::string& what) {
  const TempFile f(text);
  try {
    (void)read_calibration(f.path);
    ADD_FAILURE() << "read: " << text;
  } catch (const CalibrationError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(f.path.string()), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  }
}

TEST(MultiviewCalibration, MalformedCalibrationsAreRefusedNamingTheCamera) {
  expect_refused("{\"cameras\": [" + panoptic_camera("00_03", "hd", "[[1, 0, 0], [0, 1, 0], [0, 0, 2]]") + "]}", "camera 00_03: an R that is not a rotation");
  expect_refused("{\"cameras\": [" + panoptic_camera("00_03", "hd", "[[1, 0, 0], [0, 0, 0], [0, 0, 1]]") + "]}", "not a rotation");
  expect_refused("{\"cameras\": [" + panoptic_camera("00_03", "hd", "[[1, 0], [0, 1]]") + "]}", "'R' has 4 numbers, not 9");
  expect_refused("{\"cameras\": [" + panoptic_camera("00_03", "hd", kIdentity) + ", " + panoptic_camera("00_03", "hd", kIdentity) + "]}", "a second camera");
  expect_refused(R"({"cameras": [{"name": "00_04", "type": "hd", "K": [[1600, 0, 960], [0, 1600, 540], [0, 0, 1]], "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "t": [1, 2, 3]}]})",
                 "camera 00_04: no 'distCoef'");
  expect_refused(R"({"cameras": [{"name": "00_04", "type": "hd", "K": [[1600, 0, 960], [0, 1600, 540], [0, 0, 1]], "distCoef": [0, 0, 0, 0, 0], "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "t": [1, "x", 3]}]})",
                 "'t' holds \"x\", not a number");
  expect_refused(R"({"cam": {"intrinsic": [[1600, 0, 960], [0, 1600, 540], [0, 0, 1]], "extrinsic": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]], "distortion": [0, 0, 0, 0, 0]}})",
                 "camera cam: an extrinsic matrix whose last row");
  expect_refused(R"({"cam": 3})", "camera cam: not a camera");
  expect_refused("[1, 2]", "neither a Panoptic calibration");
  expect_refused("{\"cameras\": [", "not JSON");
  expect_refused("{\"cameras\": []}", "no camera of type 'hd'");
  EXPECT_THROW((void)read_calibration("/nonexistent/calibration.json"), CalibrationError);
}

}  // namespace
}  // namespace mcpl::multiview
