// The gaze file: what it holds, and every malformed line refused with its file and line named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "mcpl/gaze/gaze_file.hpp"

namespace mcpl::gaze {
namespace {

namespace fs = std::filesystem;

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("mcpl_gaze_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p;
}

void refused(const std::string& text, const std::string& says) {
  const fs::path p = write("bad.csv", text);
  try {
    (void)read_gaze_csv(p);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const GazeFileError& e) {
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
  }
  fs::remove(p);
}

TEST(GazeFile, FramesFixationsAndSeveralSamplesAveraged) {
  const fs::path p = write("ok.csv", "frame,x,y\r\n0,10.5,20\n2, 30 ,40\n2,50,60\n\n7,-5,100\n9,2000,10\n");
  GazeTrack t = read_gaze_csv(p);
  fs::remove(p);
  EXPECT_EQ(t.rows, 5u);
  EXPECT_EQ(t.frames.size(), 4u);
  EXPECT_EQ(t.last_frame(), 9);
  ASSERT_TRUE(fixation_at(t, 0, 1280, 720).has_value());
  EXPECT_DOUBLE_EQ(fixation_at(t, 0, 1280, 720)->x, 10.5);
  const auto two = fixation_at(t, 2, 1280, 720);
  ASSERT_TRUE(two.has_value());
  EXPECT_DOUBLE_EQ(two->x, 40);
  EXPECT_DOUBLE_EQ(two->y, 50);
  EXPECT_EQ(two->samples, 2);
  EXPECT_FALSE(fixation_at(t, 1, 1280, 720).has_value());  // no row: no fixation, not counted
  EXPECT_EQ(t.outside, 0u);
  EXPECT_FALSE(fixation_at(t, 7, 1280, 720).has_value());  // outside the frame: counted
  EXPECT_FALSE(fixation_at(t, 9, 1280, 720).has_value());
  EXPECT_EQ(t.outside, 2u);
}

TEST(GazeFile, BadFilesAreRefusedNamingTheLine) {
  refused("", "empty");
  refused("time,x,y\n0,1,2\n", ":1: the header must be 'frame,x,y'");
  refused("frame,x,y\n0,1,2\n1,2\n", ":3: expected 3 fields");
  refused("frame,x,y\n0,1,2,3\n", ":2: expected 3 fields");
  refused("frame,x,y\nzero,1,2\n", ":2: frame 'zero' is not a whole number");
  refused("frame,x,y\n1.5,1,2\n", ":2: frame '1.5' is not a whole number");
  refused("frame,x,y\n-3,1,2\n", ":2: frame -3 is negative");
  refused("frame,x,y\n0,nan,2\n", ":2: x 'nan' is not a finite number");
  refused("frame,x,y\n0,1,\n", ":2: y '' is not a finite number");
  refused("frame,x,y\n0,1,inf\n", ":2: y 'inf' is not a finite number");
  refused("frame,x,y\n0,1,2e\n", ":2: y '2e' is not a finite number");
  EXPECT_THROW((void)read_gaze_csv("/nonexistent/gaze.csv"), GazeFileError);
}

}  // namespace
}  // namespace mcpl::gaze
