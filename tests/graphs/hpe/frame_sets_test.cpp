// The live master's synchronisation on a virtual clock: sets complete when every camera still
// with us has spoken, a silent camera is lost and the sets go on, a camera one frame ahead does
// not lend its next frame, a camera that speaks again is back.
#include <gtest/gtest.h>

#include "mcpl/hpe/frame_sets.hpp"

namespace mcpl::hpe {
namespace {

Detection view(const std::string& cam, double stamp) {
  Detection d;
  d.camera = cam;
  d.stamp = stamp;
  return d;
}

std::vector<std::string> cameras_of(const std::vector<Detection>& set) {
  std::vector<std::string> c;
  for (const Detection& d : set) c.push_back(d.camera);
  return c;
}

TEST(FrameSets, ASetWaitsForEveryCameraStillWithUs) {
  FrameSetAssembler a({0.1, 1.0});
  a.join("a", 0);
  a.join("b", 0);
  a.push(view("a", 0.0), 0.01);
  EXPECT_TRUE(a.ready(0.02).empty()) << "b may still send its view of 0.0";
  a.push(view("b", 0.001), 0.03);
  const auto sets = a.ready(0.03);
  ASSERT_EQ(sets.size(), 1u);
  EXPECT_EQ(cameras_of(sets[0]), (std::vector<std::string>{"a", "b"}));
}

TEST(FrameSets, ASilentCameraIsLostAndTheSetsGoOnUntilItIsBack) {
  FrameSetAssembler a({0.1, 0.5});
  a.join("a", 0);
  a.join("b", 0);
  for (int f = 0; f < 3; ++f) {
    a.push(view("a", f * 0.05), f * 0.05);
    a.push(view("b", f * 0.05), f * 0.05);
  }
  EXPECT_EQ(a.ready(0.1).size(), 3u);
  // b goes silent; a goes on.
  for (int f = 3; f < 10; ++f) a.push(view("a", f * 0.05), f * 0.05);
  EXPECT_TRUE(a.ready(0.45).empty()) << "not lost yet: 0.35 s of silence";
  const auto sets = a.ready(0.7);
  EXPECT_EQ(sets.size(), 7u);
  EXPECT_TRUE(a.lost().at("b"));
  for (const auto& s : sets) EXPECT_EQ(cameras_of(s), std::vector<std::string>{"a"});
  a.push(view("a", 0.5), 0.71);
  a.push(view("b", 0.5), 0.72);
  const auto back = a.ready(0.72);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].size(), 2u);
  EXPECT_FALSE(a.lost().at("b"));
  std::vector<std::string> what;
  for (const CameraEvent& e : a.events())
    if (e.camera == "b") what.push_back(e.what);
  EXPECT_EQ(what, (std::vector<std::string>{"joined", "lost", "back"}));
}

TEST(FrameSets, ACameraAheadByAFrameDoesNotLendItsNextFrame) {
  FrameSetAssembler a({0.1, 1.0});
  a.join("a", 0);
  a.join("b", 0);
  for (int f = 0; f < 3; ++f) a.push(view("b", f * 0.05), 0);  // b's period: 0.05 s
  for (int f = 0; f < 3; ++f) a.push(view("a", f * 0.05), 0);
  (void)a.ready(0);
  // b's view of 0.15 is lost; its next is 0.2.
  a.push(view("a", 0.15), 0.2);
  a.push(view("b", 0.2), 0.2);
  a.push(view("a", 0.2), 0.25);
  const auto sets = a.ready(0.25);
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(cameras_of(sets[0]), std::vector<std::string>{"a"});
  EXPECT_EQ(cameras_of(sets[1]), (std::vector<std::string>{"a", "b"}));
}

// A camera that stalled (its process stopped) and then sends its backlog: the views whose sets
// went without it are dropped and counted; the sets stay in order and the camera is back.
TEST(FrameSets, AStalledCamerasBacklogIsDroppedAndTheSetsStayInOrder) {
  FrameSetAssembler a({0.1, 0.5});
  a.join("a", 0);
  a.join("b", 0);
  for (int f = 0; f < 2; ++f) {
    a.push(view("a", f * 0.05), f * 0.05);
    a.push(view("b", f * 0.05), f * 0.05);
  }
  EXPECT_EQ(a.ready(0.05).size(), 2u);
  for (int f = 2; f < 20; ++f) a.push(view("a", f * 0.05), f * 0.05);  // b stopped
  EXPECT_EQ(a.ready(1.0).size(), 18u);
  EXPECT_TRUE(a.lost().at("b"));
  for (int f = 2; f < 21; ++f) a.push(view("b", f * 0.05), 1.01);  // its backlog, all at once
  a.push(view("a", 1.0), 1.01);
  const auto sets = a.ready(1.01);
  ASSERT_EQ(sets.size(), 1u);
  EXPECT_EQ(cameras_of(sets[0]), (std::vector<std::string>{"a", "b"}));
  EXPECT_DOUBLE_EQ(sets[0][0].stamp, 1.0);
  EXPECT_EQ(a.late().at("b"), 18u);
  EXPECT_FALSE(a.lost().at("b"));
}

TEST(FrameSets, EndedCamerasFinishTheRun) {
  FrameSetAssembler a;
  a.join("a", 0);
  a.push(view("a", 0), 0);
  a.end("a", 0.1);
  EXPECT_FALSE(a.done()) << "a view is pending";
  EXPECT_EQ(a.ready(0.1).size(), 1u);
  EXPECT_TRUE(a.done());
}

}  // namespace
}  // namespace mcpl::hpe
