// The DDS messages in one process on loopback: a calibration comes back as the same camera
// (tf's convention: the camera's pose in the world, metres), skeletons as the same keypoints (a
// keypoint that is not finite dropped and counted), a clean end is told apart; a calibration
// that cannot be a camera is refused with the field named; the master's intake drops and counts
// the keypoints outside a camera's image.
#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <memory>
#include <thread>
#include <unistd.h>

#include <Eigen/Geometry>

#include "mcpl/dds/messages.hpp"
#include "mcpl/hpe/dds_nodes.hpp"

namespace mcpl::dds {
namespace {

multiview::Camera a_camera() {
  multiview::Camera c;
  c.name = "cam_7";
  c.K << 1400, 0, 950, 0, 1410, 530, 0, 0, 1;
  c.R = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 1, 0.3).normalized()).toRotationMatrix();
  c.t = Eigen::Vector3d(120, -340, 2800);
  c.distortion = {-0.2, 0.05, 0.001, -0.002, 0.01};
  return c;
}

template <class F>
bool eventually(F f) {
  for (int i = 0; i < 300; ++i) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(DdsMessages, CalibrationAndSkeletonsComeBackAsSent) {
  Participant p({static_cast<int>(200 + ::getpid() % 30), true});
  CalibrationReader calib_in(p);
  SkeletonReader skel_in(p, "cam_7", 8);
  CalibrationWriter calib_out(p);
  auto skel_out = std::make_unique<SkeletonWriter>(p, "cam_7", 8);
  const multiview::Camera c = a_camera();
  calib_out.write(c);
  std::vector<CalibrationMessage> got;
  ASSERT_TRUE(eventually([&] {
    for (auto& m : calib_in.take()) got.push_back(m);
    return !got.empty();
  }));
  ASSERT_TRUE(got[0].camera) << got[0].problem;
  const multiview::Camera& r = *got[0].camera;
  EXPECT_EQ(r.name, "cam_7");
  EXPECT_LT((r.K - c.K).norm(), 1e-9);
  EXPECT_LT((r.R - c.R).norm(), 1e-9);
  EXPECT_LT((r.t - c.t).norm(), 1e-6);
  EXPECT_EQ(r.distortion, c.distortion);

  ASSERT_TRUE(eventually([&] { return skel_out->readers() > 0; }));
  multiview::Skeleton2d s;
  for (int j = 0; j < multiview::kJoints; ++j) s.joints[static_cast<std::size_t>(j)] = {Eigen::Vector2d(100 + j, 200 + 2 * j), j == 3 ? 0.0 : 0.5};
  multiview::Skeleton2d bad = s;  // a keypoint that cannot be an observation
  bad.joints[5].pixel.x() = std::numeric_limits<double>::quiet_NaN();
  skel_out->write(12.25, {s, bad});
  std::vector<SkeletonMessage> msgs;
  std::size_t foreign = 0, dropped = 0;
  WriterEnd end = WriterEnd::none;
  ASSERT_TRUE(eventually([&] {
    for (auto& m : skel_in.take(end, foreign, dropped)) msgs.push_back(m);
    return !msgs.empty();
  }));
  EXPECT_DOUBLE_EQ(msgs[0].stamp, 12.25);
  EXPECT_EQ(msgs[0].camera, "cam_7");
  ASSERT_EQ(msgs[0].people.size(), 2u);
  EXPECT_FLOAT_EQ(static_cast<float>(msgs[0].people[1].joints[16].pixel.y()), 232.0f);
  EXPECT_EQ(msgs[0].people[0].joints[3].confidence, 0.0);
  EXPECT_EQ(foreign, 0u);
  EXPECT_EQ(dropped, 1u);
  EXPECT_EQ(msgs[0].people[1].joints[5].confidence, 0.0);
  EXPECT_EQ(msgs[0].people[0].joints[5].confidence, 0.5);
  // A clean end disposes the instance: the reader sees `ended`, not `gone`.
  skel_out.reset();
  bool ended = false;
  ASSERT_TRUE(eventually([&] {
    (void)skel_in.take(end, foreign, dropped);
    ended = ended || end == WriterEnd::ended;
    return ended;
  }));
}

TEST(DdsMessages, TheIntakeDropsKeypointsOutsideTheImage) {
  const int domain = static_cast<int>(170 + ::getpid() % 30);
  multiview::Camera cam = a_camera();
  cam.width = 1000;
  cam.height = 800;
  hpe::DdsMasterOptions mo;
  mo.dds = {domain, true};
  mo.calibration = {cam};
  mo.expect_cameras = 1;
  hpe::Master master({}, mo.master);
  hpe::DdsIntake intake(mo, master, {});
  hpe::DdsCameraOptions co;
  co.camera = cam;
  co.dds = {domain, true};
  co.wait_master_s = 5;
  // The camera's constructor returns once the intake's reader matched: poll meanwhile.
  std::unique_ptr<hpe::DdsCamera> camera;
  std::thread t([&] { camera = std::make_unique<hpe::DdsCamera>(co); });
  for (int i = 0; i < 500 && !camera; ++i) {
    (void)intake.poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  t.join();
  ASSERT_TRUE(camera);
  multiview::Skeleton2d s;
  for (int j = 0; j < multiview::kJoints; ++j) s.joints[static_cast<std::size_t>(j)] = {Eigen::Vector2d(100 + j, 200), 0.8};
  s.joints[2].pixel.x() = 1500;  // beyond the 1000 px of the image
  camera->publish(1.0, {s});
  camera->publish(1.1, {s});
  std::vector<std::vector<hpe::Detection>> sets;
  ASSERT_TRUE(eventually([&] {
    for (auto& v : intake.poll()) sets.push_back(v);
    return !sets.empty();
  }));
  ASSERT_EQ(sets[0].size(), 1u);
  EXPECT_EQ(sets[0][0].people.at(0).joints[2].confidence, 0.0);
  EXPECT_EQ(sets[0][0].people.at(0).joints[3].confidence, 0.8f);
  EXPECT_EQ(intake.report().keypoints_dropped, 2u);  // one in each of the two messages
}

TEST(DdsMessages, ACalibrationThatIsNotACameraIsRefused) {
  const double t[3] = {0, 0, 3};
  const double q[4] = {0, 0, 0, 1};
  const double bad_q[4] = {0, 0, 0, 2};
  EXPECT_NO_THROW((void)camera_of_pose("c", t, q, {1000, 0, 500, 0, 1000, 400, 0, 0, 1}, {}));
  try {
    (void)camera_of_pose("c", t, q, {1, 2, 3}, {});
    FAIL();
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("camera_matrix holds 3 values"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)camera_of_pose("c", t, bad_q, {1000, 0, 500, 0, 1000, 400, 0, 0, 1}, {}), DdsError);
  EXPECT_THROW((void)camera_of_pose("c", t, q, {-1000, 0, 500, 0, 1000, 400, 0, 0, 1}, {}), DdsError);
  EXPECT_THROW(check_camera_name("c-0"), DdsError);
  EXPECT_THROW(check_camera_name(""), DdsError);
  EXPECT_NO_THROW(check_camera_name("00_03"));
}

}  // namespace
}  // namespace mcpl::dds
