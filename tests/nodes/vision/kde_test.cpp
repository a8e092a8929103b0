// The KDE peak against the paper's full search (the same pixel, the same density bits) on
// scatters of every kind, in double, float and fixed point; its work bounded whatever the
// scatter; the clustering that rejects a saccade; the crop and the 9 proposals.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "mcpl/vision/gaze_clusters.hpp"
#include "mcpl/vision/kde.hpp"
#include "mcpl/vision/proposals.hpp"

namespace mcpl::vision {
namespace {

constexpr int kMax = 16, kMaxR = 24;
constexpr int kWidth = 1280, kHeight = 720;

// Points of a fixation (a tight cluster), some far saccades, and duplicates (exact ties).
template <class T>
std::vector<GazePoint<T>> scatter(std::mt19937_64& rng, int n, double spread, int saccades, bool duplicates) {
  std::uniform_real_distribution<double> fx(0, kWidth - 1), fy(0, kHeight - 1);
  std::normal_distribution<double> g(0, spread);
  const double cx = fx(rng), cy = fy(rng);
  std::vector<GazePoint<T>> pts;
  for (int i = 0; i < n; ++i) {
    double x = cx + g(rng), y = cy + g(rng);
    if (i < saccades) {  // a saccade up to 120 px away (the full search's box grows with it)
      std::uniform_real_distribution<double> jump(-120, 120);
      x = cx + jump(rng);
      y = cy + jump(rng);
    }
    x = std::min(std::max(x, 0.0), kWidth - 1.0);
    y = std::min(std::max(y, 0.0), kHeight - 1.0);
    pts.push_back({numeric::lit<T>(x), numeric::lit<T>(y)});
  }
  if (duplicates && n >= 2) pts[1] = pts[0];
  return pts;
}

template <class T>
void same_as_full_search(int cases, double h_px, bool saccades_too = true) {
  std::mt19937_64 rng(7);
  const T h = numeric::lit<T>(h_px);
  int checked = 0;
  for (int c = 0; c < cases; ++c) {
    const int n = 1 + static_cast<int>(rng() % kMax);
    const double spread = (c % 3 == 0) ? 0.4 : (c % 3 == 1 ? 3.0 : 12.0);
    // Saccades make the full search's box large: keep some cases small enough to search.
    const int saccades = (saccades_too && c % 4 == 0 && n > 2) ? 1 : 0;
    const auto pts = scatter<T>(rng, n, spread, saccades, c % 5 == 0);
    const KdePeak<T> fast = kde_peak<T, kMax, kMaxR>(pts.data(), n, h, kWidth, kHeight);
    ASSERT_TRUE(fast.found && fast.exact);
    const KdePeak<T> full = kde_full_search<T, kMax>(pts.data(), n, h, kWidth, kHeight);
    ASSERT_EQ(fast.x, full.x) << "case " << c << ", " << n << " points";
    ASSERT_EQ(fast.y, full.y) << "case " << c;
    ASSERT_TRUE(fast.density == full.density) << "case " << c;
    // Bounded work: n + n (2R + 3)^2 at most, R proven under kMaxR.
    EXPECT_LE(fast.evaluated, static_cast<uint32_t>(n + n * (2 * kMaxR + 3) * (2 * kMaxR + 3)));
    ++checked;
  }
  EXPECT_EQ(checked, cases);
}

TEST(Kde, ThePeakIsTheFullSearchsPixelInDouble) { same_as_full_search<double>(300, 1.0); }
TEST(Kde, ThePeakIsTheFullSearchsPixelInFloat) { same_as_full_search<float>(200, 1.0); }
TEST(Kde, ThePeakIsTheFullSearchsPixelInFixedPoint) { same_as_full_search<ap_fixed<32, 13>>(40, 1.0, false); }
TEST(Kde, AWiderBandwidthIsStillExact) { same_as_full_search<double>(60, 4.0); }

TEST(Kde, TheWorkDoesNotGrowWithTheScatter) {
  // Ten points at the frame's corners and centre: the paper's full search visits the whole frame.
  std::vector<GazePoint<double>> pts = {{0, 0}, {1279, 0}, {0, 719}, {1279, 719}, {640, 360}, {641, 360}, {640, 361}, {10, 700}, {1200, 50}, {300, 500}};
  const auto fast = kde_peak<double, kMax, kMaxR>(pts.data(), 10, 1.0, kWidth, kHeight);
  const auto full = kde_full_search<double, kMax>(pts.data(), 10, 1.0, kWidth, kHeight);
  EXPECT_EQ(full.evaluated, static_cast<uint32_t>(kWidth * kHeight));
  EXPECT_EQ(fast.x, full.x);
  EXPECT_EQ(fast.y, full.y);
  EXPECT_LT(fast.evaluated, 500u);  // 10 points, R = 3 at h = 1: 10 + 10 x 9 x 9 at most
  // The three points together win.
  EXPECT_EQ(fast.x, 640);
  EXPECT_EQ(fast.y, 360);
}

TEST(Kde, NoPointsNoPeakAndABandwidthTooWideIsSaid) {
  // Two points far apart, h = 50 px: the radius that proves the peak is about 59 px, past MaxR = 4.
  std::vector<GazePoint<double>> pts = {{10, 10}, {1010, 10}};
  EXPECT_FALSE((kde_peak<double, kMax, kMaxR>(pts.data(), 0, 1.0, kWidth, kHeight).found));
  const auto wide = kde_peak<double, kMax, 4>(pts.data(), 2, 50.0, kWidth, kHeight);
  EXPECT_TRUE(wide.found);
  EXPECT_FALSE(wide.exact);  // the caller runs the full search
}

TEST(GazeClusters, ASaccadeToADistractorIsRejected) {
  // Eight fixations on the target, one saccade far away, one more near the target.
  std::vector<GazePoint<double>> pts = {{500, 300}, {502, 301}, {499, 303}, {501, 299}, {900, 100}, {503, 302}, {498, 300}, {500, 304}, {502, 298}};
  uint8_t keep[kMax];
  EXPECT_EQ((keep_main_cluster<double, kMax>(pts.data(), static_cast<int>(pts.size()), 15.0, keep)), 8);
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(keep[i], i == 4 ? 0 : 1) << i;
  // A chain links through its middle point (single linkage), wherever it starts.
  std::vector<GazePoint<double>> chain = {{0, 0}, {100, 0}, {10, 0}, {20, 0}, {30, 0}};
  EXPECT_EQ((keep_main_cluster<double, kMax>(chain.data(), 5, 12.0, keep)), 4);
  EXPECT_EQ(keep[1], 0);
  // Two clusters of the same size: the one with the newest point is the wearer's gaze now.
  std::vector<GazePoint<double>> two = {{0, 0}, {1, 1}, {300, 300}, {301, 301}};
  EXPECT_EQ((keep_main_cluster<double, kMax>(two.data(), 4, 5.0, keep)), 2);
  EXPECT_EQ(keep[0], 0);
  EXPECT_EQ(keep[3], 1);
  // Fixed point: far points do not overflow the squared distance.
  std::vector<GazePoint<ap_fixed<32, 13>>> fx = {{0, 0}, {1279, 719}, {1, 0}};
  EXPECT_EQ((keep_main_cluster<ap_fixed<32, 13>, kMax>(fx.data(), 3, ap_fixed<32, 13>(15), keep)), 2);
  EXPECT_EQ(keep[1], 0);
}

TEST(Proposals, NineBoxesOfThreeScalesAndShapesWithinThePapersSides) {
  int w[kProposals], h[kProposals];
  proposal_sides(w, h);
  for (int i = 0; i < kProposals; ++i) {
    EXPECT_GE(std::min(w[i], h[i]), 67);
    EXPECT_LE(std::max(w[i], h[i]), 223);
  }
  EXPECT_EQ(w[0], 67);
  EXPECT_EQ(h[6], 223);
  // The crop: 300 x 300 centred, moved inside the frame at an edge.
  const PixelBox c = crop_around(640, 360, kWidth, kHeight);
  EXPECT_EQ(c.x0, 490);
  EXPECT_EQ(c.y1 - c.y0, 300);
  const PixelBox edge = crop_around(5, 715, kWidth, kHeight);
  EXPECT_EQ(edge.x0, 0);
  EXPECT_EQ(edge.y1, kHeight);
  PixelBox b[kProposals];
  proposals_around(640, 360, c, b);
  EXPECT_EQ(b[4].x0, 150 - 61);  // the 122 px square centred on the crop's centre
  EXPECT_EQ(b[4].x1 - b[4].x0, 122);
  proposals_around(5, 715, edge, b);
  for (const PixelBox& q : b) {
    EXPECT_GE(q.x0, 0);
    EXPECT_LE(q.y1, 300);
    EXPECT_LT(q.x0, q.x1);
  }
  // A frame smaller than the crop: the crop is the frame.
  const PixelBox small = crop_around(100, 100, 200, 150);
  EXPECT_EQ(small.x1 - small.x0, 200);
  EXPECT_EQ(small.y1 - small.y0, 150);
}

}  // namespace
}  // namespace mcpl::vision
