// The raster core against the full-image renderer (the same pixels, counted after the whole mesh
// is drawn), and the unary likelihood's behaviour at and around the true pose.
#include <gtest/gtest.h>

#include <cmath>

#include "mcpl/raster/depth_renderer.hpp"
#include "mcpl/raster/raster_core.hpp"
#include "mcpl/raster/unary.hpp"
#include "mcpl/runtime/rng.hpp"

namespace mcpl::raster {
namespace {

const Intrinsics<double> kCam{536.544, 537.666, 324.150, 224.299};
constexpr int kW = 640, kH = 480;

// A closed, lumpy mesh (a UV sphere with a random radius per vertex): self-occluding, so pixels
// are covered more than once and the core must take back what hidden triangles added.
struct Blob {
  std::vector<Eigen::Vector3f> v;
  std::vector<Triangle> t;
  Blob(double radius, int seed) {
    Rng rng(static_cast<std::uint64_t>(seed));
    const int rings = 10, seg = 16;
    v.push_back({0, 0, static_cast<float>(radius)});
    for (int i = 1; i < rings; ++i)
      for (int j = 0; j < seg; ++j) {
        const double th = M_PI * i / rings, ph = 2 * M_PI * j / seg, r = radius * (0.7 + 0.5 * rng.uniform());
        v.push_back({static_cast<float>(r * std::sin(th) * std::cos(ph)), static_cast<float>(r * std::sin(th) * std::sin(ph)),
                     static_cast<float>(r * std::cos(th))});
      }
    v.push_back({0, 0, static_cast<float>(-radius)});
    const auto id = [&](int i, int j) { return static_cast<std::uint32_t>(1 + (i - 1) * seg + (j % seg)); };
    for (int j = 0; j < seg; ++j) t.push_back({0, id(1, j), id(1, j + 1)});
    for (int i = 1; i < rings - 1; ++i)
      for (int j = 0; j < seg; ++j) {
        t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    const auto last = static_cast<std::uint32_t>(v.size() - 1);
    for (int j = 0; j < seg; ++j) t.push_back({last, id(rings - 1, j + 1), id(rings - 1, j)});
  }
  std::vector<Vertex3<double>> vertices() const {
    std::vector<Vertex3<double>> out;
    for (const auto& p : v) out.push_back({p.x(), p.y(), p.z()});
    return out;
  }
};

struct Observation {
  std::vector<double> depth;
  std::vector<std::uint16_t> labels;
  ObservationView<double> view() const { return {kW, kH, depth.data(), labels.data()}; }
};

// The observation: the blob at `pose` (label 5) on a wall at 1.5 m, plus an optional occluder.
Observation observe(const Blob& b, const Eigen::Isometry3d& pose, bool occluder) {
  DepthRenderer r(kW, kH, kCam);
  const std::vector<Eigen::Vector3f> wall{{-3, -3, 1.5f}, {3, -3, 1.5f}, {3, 3, 1.5f}, {-3, 3, 1.5f}};
  const std::vector<Triangle> quad{{0, 1, 2}, {0, 2, 3}};
  r.draw(wall, quad, Eigen::Isometry3d::Identity(), 0);
  r.draw(b.v, b.t, pose, 5);
  if (occluder) {
    const float x = static_cast<float>(pose.translation().x());
    const std::vector<Eigen::Vector3f> card{{x - 0.1f, -0.5f, 0.5f}, {x + 0.01f, -0.5f, 0.5f}, {x + 0.01f, 0.5f, 0.5f}, {x - 0.1f, 0.5f, 0.5f}};
    r.draw(card, quad, Eigen::Isometry3d::Identity(), 9);
  }
  Observation o;
  o.depth.assign(r.depth().begin(), r.depth().end());
  o.labels = r.labels();
  return o;
}

void split(const Eigen::Isometry3d& p, double (&r)[3][3], double (&t)[3]) {
  for (int i = 0; i < 3; ++i) {
    t[i] = p.translation()[i];
    for (int j = 0; j < 3; ++j) r[i][j] = p.linear()(i, j);
  }
}

Eigen::Isometry3d pose_at(double x, double y, double z, double angle) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

TEST(RasterCore, CountsTheSamePixelsAsTheFullImageRendererAfterTheWholeMesh) {
  for (int seed = 1; seed <= 5; ++seed) {
    const Blob b(0.06, seed);
    const auto verts = b.vertices();
    const Eigen::Isometry3d truth = pose_at(0.02 * seed - 0.05, 0.01 * seed, 0.8, 0.3 * seed);
    const Observation obs = observe(b, truth, seed % 2 == 0);
    // A particle a little off the truth.
    const Eigen::Isometry3d particle = pose_at(0.02 * seed - 0.05 + 0.01, 0.01 * seed - 0.005, 0.81, 0.3 * seed + 0.1);
    double r[3][3], t[3];
    split(particle, r, t);
    RasterMemory<double> mem(150);
    const double thr = 0.01;
    const RasterCounts c = raster_core<double>(kCam, verts, b.t, r, t, {0, 0, 0}, obs.view(), 5, thr, 0.05, mem);
    // Reference: render the particle alone with a z-buffer, then count inside the same window.
    DepthRenderer ref(kW, kH, kCam);
    ref.draw(b.v, b.t, particle, 1);
    RasterCounts e;
    for (int v = c.window.y0; v < c.window.y0 + c.window.height; ++v)
      for (int u = c.window.x0; u < c.window.x0 + c.window.width; ++u) {
        const std::size_t i = static_cast<std::size_t>(v * kW + u);
        const double z = ref.depth()[i];
        if (z == 0) continue;
        ++e.rendered;
        const double zo = obs.depth[i];
        const bool own = obs.labels[i] == 5;
        if (zo == 0) ++e.missing;
        else if (std::abs(z - zo) <= thr) ++e.inliers;
        else if (zo < z && !own) ++e.occluded;  // hidden by something else
        e.overlap += own;
        e.overlap_inliers += own && zo != 0 && std::abs(z - zo) <= thr;
        e.overlap_missing += own && zo == 0;
      }
    SCOPED_TRACE(seed);
    EXPECT_GT(e.rendered, 500u);
    // The float depth of the reference renderer may put a pixel at the threshold on the other
    // side: allow a handful.
    EXPECT_EQ(c.rendered, e.rendered);
    EXPECT_NEAR(c.inliers, e.inliers, 3);
    EXPECT_NEAR(c.occluded, e.occluded, 3);
    EXPECT_EQ(c.missing, e.missing);
    EXPECT_EQ(c.overlap, e.overlap);
    EXPECT_NEAR(c.overlap_inliers, e.overlap_inliers, 3);
    EXPECT_EQ(c.overlap_missing, e.overlap_missing);
    // The blob is closed and outward: culling its back faces changes no count.
    ASSERT_TRUE(is_closed_outward_mesh<double>(verts, b.t));
    const RasterCounts culled = raster_core<double>(kCam, verts, b.t, r, t, {0, 0, 0}, obs.view(), 5, thr, 0.05, mem, Faces::front);
    EXPECT_EQ(culled.rendered, c.rendered);
    EXPECT_EQ(culled.inliers, c.inliers);
    EXPECT_EQ(culled.occluded, c.occluded);
    EXPECT_EQ(culled.missing, c.missing);
    EXPECT_EQ(culled.overlap, c.overlap);
    // The core's memory is reused: a second particle starts from a clean memory.
    const RasterCounts again = raster_core<double>(kCam, verts, b.t, r, t, {0, 0, 0}, obs.view(), 5, thr, 0.05, mem);
    EXPECT_EQ(again.rendered, c.rendered);
    EXPECT_EQ(again.inliers, c.inliers);
  }
}

TEST(RasterCore, TheWindowIsCentredOnThePartAndClippedToTheImage) {
  const Blob b(0.05, 3);
  const auto verts = b.vertices();
  const Observation obs = observe(b, pose_at(0, 0, 0.8, 0), false);
  double r[3][3], t[3];
  split(pose_at(0, 0, 0.8, 0), r, t);
  RasterMemory<double> mem(80);
  const RasterCounts c = raster_core<double>(kCam, verts, b.t, r, t, {0, 0, 0}, obs.view(), 5, 0.01, 0.05, mem);
  EXPECT_EQ(c.window.width, 80);
  EXPECT_EQ(c.window.height, 80);
  EXPECT_NEAR(c.window.x0 + 40, kCam.cx, 1.0);
  // Near the left edge of the image the window is cut.
  split(pose_at(-0.49, 0, 0.8, 0), r, t);
  const RasterCounts edge = raster_core<double>(kCam, verts, b.t, r, t, {0, 0, 0}, obs.view(), 5, 0.01, 0.05, mem);
  EXPECT_EQ(edge.window.x0, 0);
  EXPECT_LT(edge.window.width, 80);
  // Behind the camera: nothing.
  split(pose_at(0, 0, -0.8, 0), r, t);
  EXPECT_EQ(raster_core<double>(kCam, verts, b.t, r, t, {0, 0, 0}, obs.view(), 5, 0.01, 0.05, mem).rendered, 0u);
}

TEST(Unary, IsHighestAtTheTruePoseAndFallsAwayFromIt) {
  const Blob b(0.06, 7);
  const auto verts = b.vertices();
  const Eigen::Isometry3d truth = pose_at(0.01, -0.02, 0.8, 0.4);
  const Observation obs = observe(b, truth, false);
  const LabelIntegral seg(obs.labels.data(), kW, kH, 5);
  RasterMemory<double> mem(150);
  const UnaryParams params;
  auto phi = [&](const Eigen::Isometry3d& p) {
    double r[3][3], t[3];
    split(p, r, t);
    const RasterCounts c = raster_core<double>(kCam, verts, b.t, r, t, {0, 0, 0}, obs.view(), 5, 0.01, 0.05, mem);
    return unary_terms(c, seg.count(c.window), params);
  };
  const UnaryTerms at = phi(truth);
  EXPECT_NEAR(at.iou, 1.0, 1e-9);
  EXPECT_NEAR(at.depth_share, 1.0, 0.01);
  EXPECT_GT(at.phi, 0.9);
  double previous = at.phi;
  for (double off : {0.005, 0.01, 0.02, 0.04}) {
    Eigen::Isometry3d p = truth;
    p.translation().x() += off;
    const double now = phi(p).phi;
    EXPECT_LT(now, previous) << "offset " << off;
    previous = now;
  }
  // A particle off the image gets the floor.
  Eigen::Isometry3d away = truth;
  away.translation().x() += 3.0;
  EXPECT_DOUBLE_EQ(phi(away).phi, params.floor);
}

TEST(Unary, AnOccluderIsNotEvidenceAgainstThePose) {
  const Blob b(0.06, 2);
  const Eigen::Isometry3d truth = pose_at(0.0, 0.0, 0.8, 0.2);
  const Observation hidden = observe(b, truth, true);
  double r[3][3], t[3];
  split(truth, r, t);
  RasterMemory<double> mem(150);
  const RasterCounts c = raster_core<double>(kCam, b.vertices(), b.t, r, t, {0, 0, 0}, hidden.view(), 5, 0.01, 0.05, mem);
  EXPECT_GT(c.occluded, 100u);
  const LabelIntegral seg(hidden.labels.data(), kW, kH, 5);
  EXPECT_NEAR(unary_terms(c, seg.count(c.window), UnaryParams{}).depth_share, 1.0, 0.01);
}

TEST(LabelIntegral, CountsAnyWindow) {
  std::vector<std::uint16_t> labels(20 * 10, 0);
  for (int v = 2; v < 6; ++v)
    for (int u = 3; u < 10; ++u) labels[static_cast<std::size_t>(v * 20 + u)] = 4;
  const LabelIntegral li(labels.data(), 20, 10, 4);
  EXPECT_EQ(li.total(), 28u);
  EXPECT_EQ(li.count({0, 0, 20, 10}), 28u);
  EXPECT_EQ(li.count({5, 3, 2, 2}), 4u);
  EXPECT_EQ(li.count({0, 0, 3, 10}), 0u);
  EXPECT_EQ(li.count({9, 5, 5, 5}), 1u);
}

}  // namespace
}  // namespace mcpl::raster
