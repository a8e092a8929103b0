// The ONNX backbone: what it computes, and the files it refuses.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "mcpl/dnn/backbone.hpp"

namespace mcpl::dnn {
namespace {

namespace fs = std::filesystem;
const fs::path kData = fs::path(MCPL_SOURCE_DIR) / "tests/data/dnn";

void expect_refused(const fs::path& f, const std::string& words, BackboneOptions o = {}) {
  try {
    Backbone b(f, o);
    FAIL() << "no error for " << f;
  } catch (const BackboneError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(Backbone, GivesTheMapOfASmallNetwork) {
  BackboneOptions o;
  o.input_side = 32;
  o.scale = 1.0;
  Backbone b(kData / "map.onnx", o);
  EXPECT_EQ(b.channels(), 4);
  EXPECT_EQ(b.map_side(), 8);
  // A uniform image: channel k at an interior cell is the kernel's sum times the value, plus the
  // bias (the RGB order does not matter for a grey image).
  const cv::Mat grey(64, 64, CV_8UC3, cv::Scalar(10, 10, 10));  // resized to 32 x 32 first
  const FeatureMap m = b.forward(grey);
  ASSERT_EQ(m.channels, 4);
  ASSERT_EQ(m.height, 8);
  const float bias[4] = {0.5f, -0.5f, 0.0f, 1.0f};
  for (int k = 0; k < 4; ++k) {
    double sum = 0;
    for (int i = 0; i < 27; ++i) sum += (k * 27 + i) / 100.0;
    EXPECT_NEAR(m.at(3, 3)[k], 10 * sum + bias[k], 1e-3) << k;
  }
}

TEST(Backbone, RefusesWhatIsNotAFeatureMapNetwork) {
  BackboneOptions o;
  o.input_side = 32;
  expect_refused(kData / "vector.onnx", "[1, 3]", o);
  expect_refused(kData / "absent.onnx", "no such backbone file", o);
  const fs::path junk = fs::temp_directory_path() / "mcpl_junk.onnx";
  std::ofstream(junk) << "this is not a network";
  expect_refused(junk, "does not load", o);
  fs::remove(junk);
  o.input_side = 8;
  expect_refused(kData / "map.onnx", "input side", o);
}

// The converted default backbone (scripts/models.sh) against the converter's reference: the
// numpy run of the original TF.js graph, in TensorFlow's layout and padding rules.
TEST(Backbone, ConvertedModelMatchesTheOriginalGraph) {
  const fs::path onnx = default_backbone();
  fs::path check = onnx;
  check.replace_extension(".check");
  ASSERT_TRUE(fs::exists(onnx) && fs::exists(check)) << onnx << ": missing; scripts/models.sh converts it (scripts/test.sh runs it)";
  std::ifstream f(check, std::ios::binary);
  std::string header;
  std::getline(f, header);
  std::istringstream hs(header);
  std::string in_dims, out_dims;
  hs >> in_dims >> out_dims;
  int side = 0;
  ASSERT_EQ(std::sscanf(in_dims.c_str(), "1x3x%dx%*d", &side), 1) << in_dims;
  const std::size_t plane = static_cast<std::size_t>(side) * side;
  std::vector<float> input(3 * plane);
  f.read(reinterpret_cast<char*>(input.data()), static_cast<std::streamsize>(input.size() * sizeof(float)));
  BackboneOptions o;
  o.input_side = side;
  Backbone b(onnx, o);
  ASSERT_EQ(out_dims, "1x" + std::to_string(b.channels()) + "x" + std::to_string(b.map_side()) + "x" + std::to_string(b.map_side()));
  std::vector<float> ref(static_cast<std::size_t>(b.channels()) * b.map_side() * b.map_side());
  f.read(reinterpret_cast<char*>(ref.data()), static_cast<std::streamsize>(ref.size() * sizeof(float)));
  ASSERT_TRUE(f) << check << ": shorter than its header says";
  // The reference input is whole pixel values, RGB 0 to 255 (scripts/models.sh): as an 8-bit
  // BGR image through the default preprocessing it is the same input.
  cv::Mat bgr(side, side, CV_8UC3);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      for (int c = 0; c < 3; ++c)
        bgr.at<cv::Vec3b>(y, x)[2 - c] =
            cv::saturate_cast<uchar>(std::lround(input[static_cast<std::size_t>(c) * plane + static_cast<std::size_t>(y) * side + x]));
  const FeatureMap m = b.forward(bgr);
  double worst = 0, scale = 0, dot = 0, n1 = 0, n2 = 0;
  for (int c = 0; c < m.channels; ++c)
    for (int y = 0; y < m.height; ++y)
      for (int x = 0; x < m.width; ++x) {
        const double r = ref[static_cast<std::size_t>(c) * m.height * m.width + y * m.width + x], v = m.at(y, x)[c];
        worst = std::max(worst, std::abs(r - v));
        scale = std::max(scale, std::abs(r));
        dot += r * v;
        n1 += r * r;
        n2 += v * v;
      }
  // Float arithmetic in another order (OpenCV's kernels against numpy's): close, not equal.
  EXPECT_GT(dot / std::sqrt(n1 * n2), 0.99999) << "the maps' correlation";
  EXPECT_LT(worst, 1e-4 * scale) << "largest difference " << worst << " of " << scale;
}

}  // namespace
}  // namespace mcpl::dnn
