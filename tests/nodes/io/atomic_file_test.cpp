// Files written whole or not at all (mcpl/io/atomic_file.hpp): the file appears complete, an old
// one stays until its replacement is whole, a failed or abandoned write leaves neither a partial
// file nor its temporary, and every failure names the file.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "mcpl/io/atomic_file.hpp"

namespace mcpl::io {
namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mcpl_io_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t entries(const fs::path& d) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++n;
  return n;
}

TEST(AtomicFile, WritesTheWholeFileAndLeavesNoTemporary) {
  const fs::path d = fresh("whole");
  write_file(d / "sub" / "a.txt", "first");
  EXPECT_EQ(slurp(d / "sub" / "a.txt"), "first");
  write_file(d / "sub" / "a.txt", std::string(100000, 'x'));
  EXPECT_EQ(slurp(d / "sub" / "a.txt").size(), 100000u);
  EXPECT_EQ(entries(d / "sub"), 1u);  // no ".a.txt.part-..." left
  EXPECT_EQ(temporary_for(d / "a.txt").parent_path(), d);
  EXPECT_EQ(temporary_for(d / "a.txt").filename().string().rfind(".a.txt.part-", 0), 0u);
}

TEST(AtomicFile, AnAbandonedWriteKeepsTheOldFile) {
  const fs::path d = fresh("abandoned");
  write_file(d / "synth.yaml", "old: 1\n");
  {
    AtomicFile f(d / "synth.yaml");
    f.stream() << "new: 2\nhalf of it";
    // no commit: an exception or an interrupt unwound the writer
  }
  EXPECT_EQ(slurp(d / "synth.yaml"), "old: 1\n");
  EXPECT_EQ(entries(d), 1u);
  {
    AtomicFile f(d / "synth.yaml");
    f.stream() << "new: 2\n";
    EXPECT_EQ(slurp(d / "synth.yaml"), "old: 1\n");  // untouched until the commit
    f.commit();
  }
  EXPECT_EQ(slurp(d / "synth.yaml"), "new: 2\n");
}

TEST(AtomicFile, AFailedWriteNamesTheFileAndLeavesNothing) {
  const fs::path d = fresh("failed");
  write_file(d / "keep.json", "{}");
  // A file where its folder should be.
  try {
    write_file(d / "keep.json" / "inner.json", "{}");
    ADD_FAILURE() << "wrote under a file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write '" + (d / "keep.json" / "inner.json").string() + "'"), std::string::npos) << e.what();
  }
  // A folder where the file should be: the rename fails, the temporary goes.
  fs::create_directories(d / "is_a_folder.txt" / "x");
  EXPECT_THROW(write_file(d / "is_a_folder.txt", "text"), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(d / "is_a_folder.txt"));
  EXPECT_EQ(entries(d), 2u);
  EXPECT_EQ(slurp(d / "keep.json"), "{}");
}

TEST(AtomicFile, WritesPicturesByTheirExtensionAndRefusesUnknownOnes) {
  const fs::path d = fresh("pictures");
  cv::Mat m(8, 12, CV_16UC1, cv::Scalar(1234));
  write_image(d / "depth.png", m, {cv::IMWRITE_PNG_COMPRESSION, 6});
  const cv::Mat back = cv::imread((d / "depth.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_16UC1);
  EXPECT_EQ(back.at<std::uint16_t>(3, 5), 1234);
  try {
    write_image(d / "picture.nope", m);
    ADD_FAILURE() << "an unknown extension accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("picture.nope"), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_image(d / "empty.png", cv::Mat()), std::runtime_error);
  EXPECT_EQ(entries(d), 1u);
}

}  // namespace
}  // namespace mcpl::io
