// The raster core's fast paths against plain references: the span rasteriser against the plain
// bounding-box loop (the same pixels, the same depth bits), is_closed_mesh, and back-face culling
// on the six shipped tools (the same counts, bit for bit, at many poses).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "mcpl/geometry/eigen.hpp"
#include "mcpl/geometry/random.hpp"
#include "mcpl/model/model.hpp"
#include "mcpl/raster/unary_unit.hpp"
#include "mcpl/runtime/rng.hpp"
#include "mcpl/scene/toolparts.hpp"

namespace mcpl::raster {
namespace {

using detail::ScreenVertex;

struct Frag {
  int u, v;
  double z;
};

// The rasteriser as it was first written: every pixel of the bounding box tested.
std::vector<Frag> plain(ScreenVertex<double> a, ScreenVertex<double> b, ScreenVertex<double> c, const Window& w) {
  std::vector<Frag> out;
  double area = detail::edge(a, b, c.u, c.v);
  if (area == 0 || !std::isfinite(area)) return out;
  if (area < 0) {
    std::swap(b, c);
    area = -area;
  }
  const double inv_area = 1 / area;
  const int umin = std::max(w.x0, static_cast<int>(std::ceil(std::min({a.u, b.u, c.u}))));
  const int umax = std::min(w.x0 + w.width - 1, static_cast<int>(std::floor(std::max({a.u, b.u, c.u}))));
  const int vmin = std::max(w.y0, static_cast<int>(std::ceil(std::min({a.v, b.v, c.v}))));
  const int vmax = std::min(w.y0 + w.height - 1, static_cast<int>(std::floor(std::max({a.v, b.v, c.v}))));
  const bool tl0 = detail::top_left(b, c), tl1 = detail::top_left(c, a), tl2 = detail::top_left(a, b);
  for (int v = vmin; v <= vmax; ++v)
    for (int u = umin; u <= umax; ++u) {
      const double pu = u, pv = v;
      const double e0 = detail::edge(b, c, pu, pv), e1 = detail::edge(c, a, pu, pv), e2 = detail::edge(a, b, pu, pv);
      if (e0 < 0 || e1 < 0 || e2 < 0) continue;
      if ((e0 == 0 && !tl0) || (e1 == 0 && !tl1) || (e2 == 0 && !tl2)) continue;
      out.push_back({u, v, 1 / ((e0 * a.inv_z + e1 * b.inv_z + e2 * c.inv_z) * inv_area)});
    }
  return out;
}

TEST(SpanRasterizer, VisitsThePlainLoopsPixelsWithTheSameDepthBits) {
  Rng rng(11);
  const Window w{100, 80, 230, 170};
  std::size_t pixels = 0;
  for (int i = 0; i < 20000; ++i) {
    // Small, large, thin and off-window triangles; some on pixel centres and half-pixels (ties
    // for the top-left rule).
    const double scale = i % 4 == 0 ? 300 : i % 4 == 1 ? 40 : i % 4 == 2 ? 6 : 1.5;
    const double cu = rng.uniform(60, 370), cv = rng.uniform(40, 290);
    ScreenVertex<double> s[3];
    for (auto& p : s) {
      p = {cu + scale * rng.uniform(-1, 1), cv + scale * rng.uniform(-1, 1), 1 / rng.uniform(0.3, 2.0)};
      if (i % 7 == 0) p.u = std::round(p.u * 2) / 2, p.v = std::round(p.v * 2) / 2;
    }
    if (i % 5 == 0) s[2].u = s[0].u + 0.01 * (s[1].u - s[0].u);  // a sliver
    std::vector<Frag> got;
    auto frag = [&](int u, int v, double z) { got.push_back({u, v, z}); };
    const auto n = detail::raster_screen_triangle<kImageSpan>(s[0], s[1], s[2], w, frag);
    const auto want = plain(s[0], s[1], s[2], w);
    ASSERT_EQ(n, want.size()) << "triangle " << i;
    ASSERT_EQ(got.size(), want.size()) << "triangle " << i;
    for (std::size_t j = 0; j < want.size(); ++j) {
      ASSERT_EQ(got[j].u, want[j].u) << "triangle " << i;
      ASSERT_EQ(got[j].v, want[j].v) << "triangle " << i;
      ASSERT_EQ(std::memcmp(&got[j].z, &want[j].z, sizeof(double)), 0) << "triangle " << i;
    }
    pixels += want.size();
  }
  EXPECT_GT(pixels, 100000u);
}

TEST(SpanRasterizer, PixelBoundsAreCeilAndFloorClampedToTheWindow) {
  for (double x : {-1e300, -7.5, -1.0, -0.5, 0.0, 0.25, 3.0, 3.5, 9.0, 9.5, 10.0, 10.5, 1e300, HUGE_VAL, -HUGE_VAL}) {
    int first = 0, last = 0;
    detail::pixel_bounds(x, 3, 9, first, last);
    EXPECT_EQ(first, detail::first_pixel(x, 3, 9)) << x;
    EXPECT_EQ(last, detail::last_pixel(x, 3, 9)) << x;
    if (x > -1e9 && x < 1e9) {
      EXPECT_EQ(first, std::clamp(static_cast<int>(std::ceil(x)), 3, 10)) << x;
      EXPECT_EQ(last, std::clamp(static_cast<int>(std::floor(x)), 2, 9)) << x;
    }
  }
}

using Tri = std::array<std::uint32_t, 3>;

TEST(ClosedMesh, EveryEdgeSharedByTwoTrianglesInOppositeDirections) {
  std::vector<Tri> box{{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4}, {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};
  EXPECT_TRUE(is_closed_mesh(box));
  const std::vector<Vertex3<double>> v{{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}};
  EXPECT_NEAR(signed_volume<double>(v, box), 8.0, 1e-12);
  EXPECT_TRUE(is_closed_outward_mesh<double>(v, box));
  auto open = box;
  open.pop_back();
  EXPECT_FALSE(is_closed_mesh(open));  // a hole
  auto flipped = box;
  std::swap(flipped[3][1], flipped[3][2]);
  EXPECT_FALSE(is_closed_mesh(flipped));  // one triangle the wrong way round
  auto inward = box;
  for (auto& t : inward) std::swap(t[1], t[2]);
  EXPECT_TRUE(is_closed_mesh(inward));
  EXPECT_FALSE(is_closed_outward_mesh<double>(v, inward));  // closed, but inside out
  auto doubled = box;
  doubled.insert(doubled.end(), box.begin(), box.end());
  EXPECT_FALSE(is_closed_mesh(doubled));  // four triangles on each edge
  EXPECT_FALSE(is_closed_mesh(std::vector<Tri>{}));
  EXPECT_FALSE(is_closed_mesh(std::vector<Tri>{{0, 0, 1}}));
}

bool same(const RasterCounts& a, const RasterCounts& b) {
  return a.rendered == b.rendered && a.inliers == b.inliers && a.occluded == b.occluded && a.missing == b.missing && a.overlap == b.overlap && a.overlap_inliers == b.overlap_inliers && a.overlap_missing == b.overlap_missing &&
         a.window.x0 == b.window.x0 && a.window.y0 == b.window.y0 && a.window.width == b.window.width && a.window.height == b.window.height;
}

// Every part of the six tools in the first default scene of each: closed and outward, and
// culling changes no count at poses scattered around the truth (some far off, some nearer the
// camera) and at random orientations.
TEST(BackFaceCulling, ChangesNoCountOnTheShippedMeshes) {
  const std::filesystem::path scenes = std::filesystem::path(MCPL_SOURCE_DIR) / "data/scenes";
  std::size_t renders = 0, nonempty = 0;
  for (const char* tool : {"clamp", "grey_pliers", "red_pliers", "longnose_pliers", "screwdriver", "flashlight"}) {
    SCOPED_TRACE(tool);
    const scene::Frame f = scene::read_toolparts(scenes / "images/test" / (std::string(tool) + "_0000000000"));
    const auto* target = f.target();
    ASSERT_NE(target, nullptr);
    const model::ArticulatedModel m = model::load_urdf(f.annotation_dir / target->urdf);
    std::vector<double> depth(static_cast<std::size_t>(f.camera.width * f.camera.height));
    std::vector<std::uint16_t> labels(depth.size());
    for (int v = 0; v < f.camera.height; ++v)
      for (int u = 0; u < f.camera.width; ++u) {
        depth[static_cast<std::size_t>(v * f.camera.width + u)] = f.depth_m(u, v);
        labels[static_cast<std::size_t>(v * f.camera.width + u)] = f.labels.at<std::uint16_t>(v, u);
      }
    Rng rng(5);
    for (const auto& part : m.parts()) {
      const scene::PartAnnotation* a = f.part(part.name);
      if (!a) continue;
      SCOPED_TRACE(part.name);
      UnarySetup s;
      s.camera = {f.camera.fx, f.camera.fy, f.camera.cx, f.camera.cy};
      for (const auto& v : part.mesh.vertices) s.vertices.push_back({v.x(), v.y(), v.z()});
      s.triangles.assign(part.mesh.triangles.begin(), part.mesh.triangles.end());
      const Eigen::Vector3f c = part.mesh.bounds().center();
      s.centre = {c.x(), c.y(), c.z()};
      s.observation = {f.camera.width, f.camera.height, depth.data(), labels.data()};
      s.segmentation = std::make_shared<LabelIntegral>(labels.data(), f.camera.width, f.camera.height, a->label);
      s.label = static_cast<std::uint16_t>(a->label);
      s.window = 230;
      ASSERT_TRUE(is_closed_outward_mesh<double>(s.vertices, s.triangles));
      UnarySetup culled = s;
      culled.cull_back_faces = true;
      RasterMemory<double> mem(s.window), mem2(s.window);
      const auto truth = geometry::dual_quat_from_isometry(a->camera_T_part);
      for (int i = 0; i < 150; ++i) {
        geometry::DualQuat<double> pose = i % 3 == 0 ? geometry::perturb(truth, rng, 0.01, 0.1) : geometry::perturb(truth, rng, 0.05, 3.0);
        if (i % 10 == 9) {  // nearer the camera: larger triangles
          Eigen::Isometry3d near_pose = geometry::to_isometry(pose);
          near_pose.translation() *= 0.5;
          pose = geometry::dual_quat_from_isometry(near_pose);
        }
        const ParticleToken p{static_cast<std::uint32_t>(i), pose};
        const UnaryToken both = evaluate_unary(s, p, mem), front = evaluate_unary(culled, p, mem2);
        ASSERT_TRUE(same(both.counts, front.counts)) << "pose " << i << ": rendered " << both.counts.rendered << " vs " << front.counts.rendered;
        ASSERT_EQ(both.phi, front.phi);
        ++renders;
        nonempty += both.counts.rendered > 0;
      }
    }
  }
  EXPECT_GT(renders, 2000u);
  EXPECT_GT(nonempty, renders * 9 / 10);
}

}  // namespace
}  // namespace mcpl::raster
