// The depth-camera noise model against its own definition: the spread grows with distance as
// sigma(z) = a + b (z - z0)^2, readings are whole millimetres, grazing angles and edges lose
// readings, out-of-range depth is dropped, and a seed fixes every pixel.
#include <gtest/gtest.h>

#include <cmath>

#include "mcpl/datagen/depth_noise.hpp"

namespace mcpl::datagen {
namespace {

struct Stats {
  double mean = 0, sd = 0, missing = 0;
};

Stats flat(double z, double cosine, const DepthNoise& n, std::uint64_t seed = 3) {
  cv::Mat ideal(240, 320, CV_32FC1, cv::Scalar(z)), cos(240, 320, CV_32FC1, cv::Scalar(cosine));
  const cv::Mat d = apply_depth_noise(ideal, cos, n, seed);
  double s = 0, s2 = 0, k = 0, miss = 0;
  for (int v = 0; v < d.rows; ++v)
    for (int u = 0; u < d.cols; ++u) {
      const double x = d.at<std::uint16_t>(v, u) * 1e-3;
      if (x == 0) {
        ++miss;
        continue;
      }
      s += x;
      s2 += x * x;
      ++k;
    }
  Stats st;
  st.mean = s / k;
  st.sd = std::sqrt(s2 / k - st.mean * st.mean);
  st.missing = miss / (d.rows * d.cols);
  return st;
}

TEST(DepthNoise, SpreadGrowsWithDistanceAsTheModelSays) {
  DepthNoise n;
  for (double z : {0.6, 1.0, 2.0, 3.0}) {
    const Stats st = flat(z, 1.0, n);
    const double sigma = n.axial_a_m + n.axial_b_m * (z - n.axial_z0_m) * (z - n.axial_z0_m);
    // Quantisation to 1 mm adds 1/12 mm^2 of variance.
    const double expected = std::sqrt(sigma * sigma + 1e-6 / 12);
    EXPECT_NEAR(st.sd, expected, 0.1 * expected) << "z = " << z;
    EXPECT_NEAR(st.mean, z, 0.2e-3 + 0.1 * sigma) << "z = " << z;
    EXPECT_NEAR(st.missing, n.dropout_p, 0.002) << "z = " << z;
  }
}

TEST(DepthNoise, GrazingAnglesAndOutOfRangeLoseTheirReadings) {
  DepthNoise n;
  EXPECT_DOUBLE_EQ(flat(1.0, std::cos(88 * M_PI / 180), n).missing, 1.0);
  EXPECT_LT(flat(1.0, std::cos(60 * M_PI / 180), n).missing, 0.01);
  const double half = flat(1.0, std::cos(80 * M_PI / 180), n).missing;  // halfway up the ramp
  EXPECT_NEAR(half, 0.5, 0.05);
  EXPECT_DOUBLE_EQ(flat(5.0, 1.0, n).missing, 1.0);
  EXPECT_DOUBLE_EQ(flat(0.2, 1.0, n).missing, 1.0);
}

TEST(DepthNoise, ReadingsAreWholeMillimetresAndTheSeedFixesThem) {
  DepthNoise n;
  cv::Mat ideal(60, 80, CV_32FC1, cv::Scalar(0.8)), cos(60, 80, CV_32FC1, cv::Scalar(1.0));
  const cv::Mat a = apply_depth_noise(ideal, cos, n, 5), b = apply_depth_noise(ideal, cos, n, 5), c = apply_depth_noise(ideal, cos, n, 6);
  EXPECT_EQ(a.type(), CV_16UC1);
  EXPECT_EQ(cv::countNonZero(a != b), 0);
  EXPECT_GT(cv::countNonZero(a != c), 100);
}

TEST(DepthNoise, AStepLosesReadingsOnItsFarSideAndMakesFewFlyingPixels) {
  DepthNoise n;
  // Left half a box top at 0.70 m, right half the table at 0.80 m.
  cv::Mat ideal(100, 200, CV_32FC1, cv::Scalar(0.80)), cos(100, 200, CV_32FC1, cv::Scalar(1.0));
  ideal(cv::Rect(0, 0, 100, 100)).setTo(0.70);
  const cv::Mat d = apply_depth_noise(ideal, cos, n, 9);
  int far_missing = 0, near_missing = 0, flying = 0;
  for (int v = 0; v < 100; ++v) {
    far_missing += d.at<std::uint16_t>(v, 101) == 0;   // just right of the step
    near_missing += d.at<std::uint16_t>(v, 97) == 0;   // just left of it
    for (int u = 95; u < 105; ++u) {
      const int mm = d.at<std::uint16_t>(v, u);
      if (mm > 720 && mm < 780) ++flying;  // between the surfaces
    }
  }
  EXPECT_GT(far_missing, 50);   // the shadow
  EXPECT_LT(near_missing, 10);
  EXPECT_GT(flying, 0);
  EXPECT_LT(flying, 100);
}

TEST(DepthNoise, TheGroundTruthIsRoundedToMillimetres) {
  cv::Mat ideal(2, 2, CV_32FC1, cv::Scalar(0));
  ideal.at<float>(0, 0) = 0.8124f;
  ideal.at<float>(0, 1) = 0.8126f;
  const cv::Mat mm = depth_to_mm(ideal);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 0), 812);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 1), 813);
  EXPECT_EQ(mm.at<std::uint16_t>(1, 1), 0);
}

}  // namespace
}  // namespace mcpl::datagen
