// The reduction layer, RoI-align, the ROI heads and the MIL aggregation; the weights file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <random>

#include <nlohmann/json.hpp>

#include "mcpl/dnn/recognition_head.hpp"

namespace mcpl::dnn {
namespace {

namespace fs = std::filesystem;

FeatureMap random_map(int side, int channels, unsigned seed) {
  FeatureMap m;
  m.height = m.width = side;
  m.channels = channels;
  m.data.resize(static_cast<std::size_t>(side) * side * channels);
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0, 1);
  for (float& v : m.data) v = n(rng);
  return m;
}

TEST(RoiAlign, IsExactOnAnAffineMap) {
  // Bilinear sampling reproduces an affine function, so every bin is the function at the bin's
  // centre: the check of the half-pixel alignment and of the bin layout.
  FeatureMap m;
  m.height = m.width = 19;
  m.channels = 2;
  m.data.resize(19 * 19 * 2);
  for (int y = 0; y < 19; ++y)
    for (int x = 0; x < 19; ++x) {
      m.at(y, x)[0] = 2.0f * static_cast<float>(x) + 1.0f;
      m.at(y, x)[1] = -0.5f * static_cast<float>(y);
    }
  const float scale = 19.0f / 300.0f;
  const Box b{60, 90, 180, 240};
  float out[3 * 3 * 2];
  roi_align(m, b, 3, 2, scale, out);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const float cx = (b.x0 + (static_cast<float>(j) + 0.5f) * (b.x1 - b.x0) / 3) * scale - 0.5f;
      const float cy = (b.y0 + (static_cast<float>(i) + 0.5f) * (b.y1 - b.y0) / 3) * scale - 0.5f;
      EXPECT_NEAR(out[(i * 3 + j) * 2 + 0], 2 * cx + 1, 1e-4) << i << "," << j;
      EXPECT_NEAR(out[(i * 3 + j) * 2 + 1], -0.5f * cy, 1e-4) << i << "," << j;
    }
}

TEST(RoiHeads, PoolingFirstGivesTheSameScores) {
  // The training pools the backbone's map, the pipeline the reduced one: the same scores.
  const FeatureMap map = random_map(19, 40, 3);
  HeadWeights w = HeadWeights::random(40, 16, 12, 3, {"a", "b", "c"}, 9);
  w.input_side = 300;  // the boxes below are in a 300 x 300 input's pixels
  std::mt19937 rng(5);
  std::normal_distribution<float> n(0, 0.3f);
  for (Eigen::Index i = 0; i < w.reduce_b.size(); ++i) w.reduce_b[i] = n(rng);
  std::vector<Box> boxes = {{0, 0, 300, 300}, {117, 83, 184, 217}, {10, 200, 233, 290}, {150, 150, 151, 152}};
  const RowMatrix direct = roi_heads(w, reduce(w, map), boxes);
  RowMatrix pooled(static_cast<Eigen::Index>(boxes.size()), 9 * 40);
  for (std::size_t b = 0; b < boxes.size(); ++b) roi_align(map, boxes[b], 3, 2, 19.0f / 300, pooled.row(static_cast<Eigen::Index>(b)).data());
  const RowMatrix viapool = roi_heads_pooled(w, pooled);
  ASSERT_EQ(direct.rows(), 4);
  ASSERT_EQ(direct.cols(), 4);
  EXPECT_LT((direct - viapool).cwiseAbs().maxCoeff(), 1e-3f * std::max(1.0f, direct.cwiseAbs().maxCoeff()));
}

TEST(RoiHeads, ChannelMismatchIsNamed) {
  const HeadWeights w = HeadWeights::random(40, 8, 4, 3, {"a"}, 1);
  try {
    (void)reduce(w, random_map(5, 39, 1));
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("39 channels"), std::string::npos) << e.what();
  }
}

TEST(Mil, IsEquationThree) {
  RowMatrix y(3, 2);
  y << 1.0f, 0.0f,  //
      2.0f, 0.5f,   //
      0.0f, 3.0f;
  const float gamma = 2.0f;
  const Recognition r = mil(y, gamma);
  const double f0 = std::log(std::exp(2.0) + std::exp(4.0) + std::exp(0.0)) / 2;
  const double f1 = std::log(std::exp(0.0) + std::exp(1.0) + std::exp(6.0)) / 2;
  EXPECT_NEAR(r.frame_scores[0], f0, 1e-5);
  EXPECT_NEAR(r.frame_scores[1], f1, 1e-5);
  EXPECT_NEAR(r.probabilities[0] + r.probabilities[1], 1.0, 1e-6);
  EXPECT_NEAR(r.probabilities[1], 1 / (1 + std::exp(f0 - f1)), 1e-5);
  EXPECT_EQ(r.cls, 1);
  EXPECT_EQ(r.box, 2);  // the box that scores class 1 highest
  // A large gamma is the maximum; large scores do not overflow.
  RowMatrix big = y * 1000.0f;
  const Recognition rb = mil(big, 50.0f);
  EXPECT_NEAR(rb.frame_scores[1], 3000.0f, 0.1f);
  EXPECT_TRUE(std::isfinite(rb.probabilities[0]));
}

fs::path temp(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mcpl_dnn_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

void expect_bad(const fs::path& f, const std::string& words) {
  try {
    (void)load_head(f);
    FAIL() << "no error for " << f;
  } catch (const HeadFileError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos) << e.what();
  }
}

TEST(HeadFile, RoundTripsBitForBit) {
  HeadWeights w = HeadWeights::random(30, 8, 5, 3, {"apple", "fish"}, 4);
  w.gamma = 2.5f;
  w.trained = "a test";
  const fs::path f = temp("w.bin");
  save_head(f, w);
  const HeadWeights r = load_head(f);
  EXPECT_EQ(r.classes, w.classes);
  EXPECT_EQ(r.gamma, 2.5f);
  EXPECT_EQ(r.trained, "a test");
  EXPECT_TRUE(r.reduce_w == w.reduce_w);
  EXPECT_TRUE(r.fc1_w == w.fc1_w);
  EXPECT_TRUE(r.fc2_b == w.fc2_b);
  EXPECT_FALSE(fs::exists(f.string() + ".part"));
}

// The backbone's preprocessing travels with the weights: the pipeline feeds the backbone as the
// head was trained, and a file from before the scale was recorded reads as the [0, 1] it had.
TEST(HeadFile, KeepsTheBackbonesInputScale) {
  HeadWeights w = HeadWeights::random(30, 8, 5, 3, {"apple"}, 4);
  w.input_scale = 0.0171;
  w.input_mean[0] = 123.7;
  w.input_mean[2] = 103.5;
  const fs::path f = temp("scale.bin");
  save_head(f, w);
  const HeadWeights r = load_head(f);
  EXPECT_EQ(r.input_scale, 0.0171);
  EXPECT_EQ(r.input_mean[0], 123.7);
  EXPECT_EQ(r.input_mean[1], 0.0);
  EXPECT_EQ(r.input_mean[2], 103.5);
  EXPECT_EQ(HeadWeights{}.input_scale, BackboneOptions{}.scale);  // a new head is for the default input

  // The same file with the two keys taken out of its header line.
  std::ifstream in(f, std::ios::binary);
  std::string magic, header;
  std::getline(in, magic);
  std::getline(in, header);
  std::ostringstream arrays;
  arrays << in.rdbuf();
  const std::string rest = arrays.str();
  nlohmann::json h = nlohmann::json::parse(header);
  h.erase("input_scale");
  h.erase("input_mean");
  const fs::path old = temp("old.bin");
  std::ofstream(old, std::ios::binary) << magic << "\n" << h.dump() << "\n" << rest;
  const HeadWeights o = load_head(old);
  EXPECT_DOUBLE_EQ(o.input_scale, 1.0 / 255);
  EXPECT_EQ(o.input_mean[1], 0.0);
  EXPECT_TRUE(o.fc2_w == w.fc2_w);

  h["input_mean"] = {1, 2};
  const fs::path two = temp("two.bin");
  std::ofstream(two, std::ios::binary) << magic << "\n" << h.dump() << "\n" << rest;
  expect_bad(two, "input_mean");
  h["input_mean"] = {0, 0, 0};
  h["input_scale"] = -1;
  const fs::path negative = temp("negative.bin");
  std::ofstream(negative, std::ios::binary) << magic << "\n" << h.dump() << "\n" << rest;
  expect_bad(negative, "out of range");
}

TEST(HeadFile, BadFilesAreNamed) {
  const HeadWeights w = HeadWeights::random(30, 8, 5, 3, {"apple"}, 4);
  const fs::path good = temp("good.bin");
  save_head(good, w);
  const auto size = fs::file_size(good);
  expect_bad(temp("missing.bin"), "no such");
  const fs::path cut = temp("cut.bin");
  fs::copy_file(good, cut, fs::copy_options::overwrite_existing);
  fs::resize_file(cut, size - 10);
  expect_bad(cut, "but its header's sizes need");
  const fs::path longer = temp("long.bin");
  fs::copy_file(good, longer, fs::copy_options::overwrite_existing);
  std::ofstream(longer, std::ios::app) << "xx";
  expect_bad(longer, "but its header's sizes need");
  const fs::path text = temp("text.bin");
  std::ofstream(text) << "hello\n";
  expect_bad(text, "not a recognition weights file");
  const fs::path header = temp("header.bin");
  std::ofstream(header) << "mcpl-recognition-head 1\n{\"channels\": 3}\n";
  expect_bad(header, "header");
  // Found by fuzzing: sizes within the ranges whose arrays would need 64 GB, refused from the
  // file's size before anything is allocated; a size that is not a whole int (1e300 made
  // nlohmann's get<int> convert out of range).
  const fs::path huge = temp("huge.bin");
  std::ofstream(huge) << "mcpl-recognition-head 1\n"
                      << R"({"in_channels": 8192, "channels": 8192, "bins": 16, "sampling": 1, "hidden": 8192, "gamma": 2, "classes": ["a"]})"
                      << "\n" << std::string(64, '\0');
  expect_bad(huge, "holds 64 bytes of weights, but its header's sizes need 68988043272");
  const fs::path big = temp("big.bin");
  std::ofstream(big) << "mcpl-recognition-head 1\n"
                     << R"({"in_channels": 3, "channels": 2, "bins": 1e300, "sampling": 1, "hidden": 3, "gamma": 2, "classes": ["a"]})" << "\n";
  expect_bad(big, "bins is 1e+300, not a whole number");
}

}  // namespace
}  // namespace mcpl::dnn
