// Initial particles come from the part's mask: on the rays of its pixels, at their depth.
#include <gtest/gtest.h>

#include <vector>

#include "mcpl/nbp/init.hpp"
#include "mcpl/runtime/rng.hpp"

namespace mcpl::nbp {
namespace {

TEST(InitFromMask, ParticlesLieOnTheMasksRaysAtItsDepth) {
  const int w = 64, h = 48;
  std::vector<std::uint16_t> labels(static_cast<std::size_t>(w * h), 0);
  std::vector<double> depth(labels.size(), 1.2);
  for (int v = 10; v < 20; ++v)
    for (int u = 30; u < 40; ++u) {
      labels[static_cast<std::size_t>(v * w + u)] = 3;
      depth[static_cast<std::size_t>(v * w + u)] = 0.8;
    }
  depth[static_cast<std::size_t>(15 * w + 35)] = 0;  // a missing reading is skipped
  const auto px = mask_pixels(labels.data(), depth.data(), w, h, 3);
  EXPECT_EQ(px.size(), 99u);
  const raster::Intrinsics<double> k{100, 100, 32, 24};
  Rng rng(1);
  std::vector<DualQuat<double>> particles(200);
  ASSERT_TRUE(init_from_mask(px, k, 0.01, rng, particles));
  double spread = 0;
  for (const auto& x : particles) {
    const Vec3<double> t = geometry::translation(x);
    EXPECT_NEAR(t.z, 0.81, 1e-12);
    const double u = k.fx * t.x / t.z + k.cx, v = k.fy * t.y / t.z + k.cy;
    EXPECT_GE(u, 30 - 1e-9);
    EXPECT_LT(u, 40);
    EXPECT_GE(v, 10 - 1e-9);
    EXPECT_LT(v, 20);
    EXPECT_NEAR(geometry::norm(x.real), 1.0, 1e-12);
    spread += std::abs(x.real.w) / 200;
  }
  EXPECT_LT(spread, 0.8);  // orientations are spread, not all identity
  std::vector<DualQuat<double>> none(4);
  EXPECT_FALSE(init_from_mask(std::span<const MaskPixel>{}, k, 0.0, rng, none));
}

}  // namespace
}  // namespace mcpl::nbp
