// The rasteriser against geometry worked out by hand: coverage of shared edges, exact depth on
// planes, occlusion, near-plane clipping, windows.
#include <gtest/gtest.h>

#include <map>

#include "mcpl/raster/depth_renderer.hpp"

namespace mcpl::raster {
namespace {

const Intrinsics<double> kCam{536.544, 537.666, 324.150, 224.299};  // the ToolParts camera

// A square of side s at depth z facing the camera, centred on the optical axis, as 2 triangles.
struct Quad {
  std::vector<Eigen::Vector3f> v;
  std::vector<Triangle> t{{0, 1, 2}, {0, 2, 3}};
  Quad(float s, float z) : v{{-s / 2, -s / 2, z}, {s / 2, -s / 2, z}, {s / 2, s / 2, z}, {-s / 2, s / 2, z}} {}
};

TEST(Rasterizer, TwoTrianglesSharingAnEdgeCoverEachPixelOnce) {
  Quad q(0.2f, 1.0f);
  std::map<std::pair<int, int>, int> hits;
  const Window w{0, 0, 640, 480};
  for (const Triangle& tri : q.t) {
    Vertex3<double> v[3];
    for (int i = 0; i < 3; ++i) {
      const auto& p = q.v[tri[static_cast<std::size_t>(i)]];
      v[i] = {p.x(), p.y(), p.z()};
    }
    rasterize_triangle(kCam, w, v, 0.05, [&](int u, int vv, double) { ++hits[{u, vv}]; });
  }
  for (const auto& [px, n] : hits) ASSERT_EQ(n, 1) << "pixel " << px.first << "," << px.second;
  // The square spans fx*0.2 = 107.3 pixels: between 107 and 108 columns and fy*0.2 rows.
  int umin = 1 << 30, umax = -1, vmin = 1 << 30, vmax = -1;
  for (const auto& [px, n] : hits) {
    umin = std::min(umin, px.first);
    umax = std::max(umax, px.first);
    vmin = std::min(vmin, px.second);
    vmax = std::max(vmax, px.second);
  }
  EXPECT_NEAR(umax - umin + 1, 0.2 * kCam.fx, 1.0);
  EXPECT_NEAR(vmax - vmin + 1, 0.2 * kCam.fy, 1.0);
  EXPECT_EQ(hits.size(), static_cast<std::size_t>((umax - umin + 1) * (vmax - vmin + 1)));
}

TEST(Rasterizer, DepthOnATiltedPlaneIsExact) {
  // Plane z = 1 + 0.5 x, as one big triangle; depth at every pixel from the ray-plane
  // intersection: z = 1 / (1 - 0.5 (u - cx) / fx).
  std::vector<Eigen::Vector3f> v{{-0.3f, -0.3f, 0.85f}, {0.3f, -0.3f, 1.15f}, {0.0f, 0.3f, 1.0f}};
  std::vector<Triangle> t{{0, 1, 2}};
  DepthRenderer r(640, 480, kCam);
  ASSERT_GT(r.draw(v, t, Eigen::Isometry3d::Identity(), 7), 1000u);
  int checked = 0;
  for (int vv = 0; vv < 480; ++vv)
    for (int u = 0; u < 640; ++u) {
      const float d = r.depth()[static_cast<std::size_t>(vv * 640 + u)];
      if (d == 0) continue;
      const double expect = 1.0 / (1.0 - 0.5 * (u - kCam.cx) / kCam.fx);
      ASSERT_NEAR(d, expect, 1e-5) << u << "," << vv;
      ASSERT_EQ(r.labels()[static_cast<std::size_t>(vv * 640 + u)], 7);
      ++checked;
    }
  EXPECT_GT(checked, 1000);
}

TEST(Rasterizer, TheNearestSurfaceWinsWhateverTheDrawingOrder) {
  Quad front(0.1f, 0.8f), back(0.3f, 1.2f);
  for (int order = 0; order < 2; ++order) {
    DepthRenderer r(640, 480, kCam);
    if (order == 0) {
      r.draw(front.v, front.t, Eigen::Isometry3d::Identity(), 1);
      r.draw(back.v, back.t, Eigen::Isometry3d::Identity(), 2);
    } else {
      r.draw(back.v, back.t, Eigen::Isometry3d::Identity(), 2);
      r.draw(front.v, front.t, Eigen::Isometry3d::Identity(), 1);
    }
    const std::size_t centre = static_cast<std::size_t>(224 * 640 + 324);
    EXPECT_FLOAT_EQ(r.depth()[centre], 0.8f);
    EXPECT_EQ(r.labels()[centre], 1);
    // 50 px right of the centre: outside the front square (+-33 px), inside the back one (+-67 px).
    const std::size_t side = static_cast<std::size_t>(224 * 640 + 324 + 50);
    EXPECT_FLOAT_EQ(r.depth()[side], 1.2f);
    EXPECT_EQ(r.labels()[side], 2);
    EXPECT_NEAR(r.cosines()[centre], 1.0, 1e-6);
  }
}

TEST(Rasterizer, PosesMoveTheMesh) {
  Quad q(0.1f, 0.0f);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.1, 0.0, 1.0);
  DepthRenderer r(640, 480, kCam);
  r.draw(q.v, q.t, pose, 3);
  // The centre of the square projects to u = cx + fx * 0.1.
  const int u = static_cast<int>(std::lround(kCam.cx + kCam.fx * 0.1));
  EXPECT_FLOAT_EQ(r.depth()[static_cast<std::size_t>(224 * 640 + u)], 1.0f);
  EXPECT_EQ(r.depth()[static_cast<std::size_t>(224 * 640 + 324)], 0.0f);
}

TEST(Rasterizer, TrianglesCrossingTheNearPlaneAreClipped) {
  // A floor-like triangle from z = -1 (behind the camera) to z = 2: only z >= near is drawn.
  std::vector<Eigen::Vector3f> v{{-0.5f, 0.2f, -1.0f}, {0.5f, 0.2f, -1.0f}, {0.0f, 0.2f, 2.0f}};
  std::vector<Triangle> t{{0, 1, 2}};
  DepthRenderer r(640, 480, kCam, 0.1);
  const auto won = r.draw(v, t, Eigen::Isometry3d::Identity(), 1);
  EXPECT_GT(won, 100u);
  for (float d : r.depth())
    if (d != 0) {
      ASSERT_GE(d, 0.1f - 1e-6f);
      ASSERT_LE(d, 2.0f + 1e-5f);
    }
  // Entirely behind the camera: nothing.
  std::vector<Eigen::Vector3f> behind{{-0.5f, 0.0f, -1.0f}, {0.5f, 0.0f, -1.0f}, {0.0f, 0.5f, -2.0f}};
  DepthRenderer r2(640, 480, kCam);
  EXPECT_EQ(r2.draw(behind, t, Eigen::Isometry3d::Identity(), 1), 0u);
}

TEST(Rasterizer, AWindowLimitsThePixelsVisited) {
  Quad q(0.4f, 1.0f);
  const Window w{300, 200, 50, 40};
  int n = 0;
  for (const Triangle& tri : q.t) {
    Vertex3<double> v[3];
    for (int i = 0; i < 3; ++i) {
      const auto& p = q.v[tri[static_cast<std::size_t>(i)]];
      v[i] = {p.x(), p.y(), p.z()};
    }
    rasterize_triangle(kCam, w, v, 0.05, [&](int u, int vv, double) {
      EXPECT_GE(u, 300);
      EXPECT_LT(u, 350);
      EXPECT_GE(vv, 200);
      EXPECT_LT(vv, 240);
      ++n;
    });
  }
  EXPECT_EQ(n, 50 * 40);  // the square covers the whole window
}

TEST(Rasterizer, DegenerateAndNonFiniteTrianglesDrawNothing) {
  std::vector<Eigen::Vector3f> v{{0, 0, 1}, {0.1f, 0, 1}, {0.2f, 0, 1}, {std::nanf(""), 0, 1}};
  std::vector<Triangle> t{{0, 1, 2}, {0, 1, 3}};
  DepthRenderer r(640, 480, kCam);
  EXPECT_EQ(r.draw(v, t, Eigen::Isometry3d::Identity(), 1), 0u);
}

}  // namespace
}  // namespace mcpl::raster
