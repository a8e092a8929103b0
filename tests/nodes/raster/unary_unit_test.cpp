// The unary unit as a graph: R replicated raster cores give the same likelihoods, in the same
// order, as the kernel called in a plain loop — for every R and on both executors.
#include <gtest/gtest.h>

#include <vector>

#include "mcpl/geometry/eigen.hpp"
#include "mcpl/geometry/random.hpp"
#include "mcpl/raster/depth_renderer.hpp"
#include "mcpl/raster/unary_unit.hpp"
#include "mcpl/runtime.hpp"

namespace mcpl::raster {
namespace {

// A box 8 x 5 x 3 cm as 12 triangles.
void box(std::vector<Eigen::Vector3f>& v, std::vector<Triangle>& t) {
  const float a = 0.04f, b = 0.025f, c = 0.015f;
  v = {{-a, -b, -c}, {a, -b, -c}, {a, b, -c}, {-a, b, -c}, {-a, -b, c}, {a, -b, c}, {a, b, c}, {-a, b, c}};
  t = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4}, {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};
}

struct Fixture {
  std::vector<double> depth;
  std::vector<std::uint16_t> labels;
  std::shared_ptr<UnarySetup> setup = std::make_shared<UnarySetup>();
  std::vector<ParticleToken> particles;
  Fixture() {
    std::vector<Eigen::Vector3f> v;
    std::vector<Triangle> t;
    box(v, t);
    const Intrinsics<double> k{536.544, 537.666, 324.150, 224.299};
    DepthRenderer r(640, 480, k);
    Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
    truth.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
    truth.translation() = Eigen::Vector3d(0.02, -0.01, 0.7);
    r.draw(v, t, truth, 4);
    depth.assign(r.depth().begin(), r.depth().end());
    labels = r.labels();
    setup->camera = k;
    for (const auto& p : v) setup->vertices.push_back({p.x(), p.y(), p.z()});
    setup->triangles.assign(t.begin(), t.end());
    setup->observation = {640, 480, depth.data(), labels.data()};
    setup->segmentation = std::make_shared<LabelIntegral>(labels.data(), 640, 480, 4);
    setup->label = 4;
    setup->window = 120;
    Rng rng(3);
    const auto dq = geometry::dual_quat_from_isometry(truth);
    for (std::uint32_t i = 0; i < 96; ++i) particles.push_back({i, geometry::perturb(dq, rng, 0.01, 0.1)});
  }
};

std::vector<UnaryToken> run_unit(const Fixture& f, std::size_t cores, ExecutorKind exec, int threads) {
  GraphBuilder b("unary_unit");
  std::vector<UnaryToken> got;
  auto& src = b.add<FnProcess>("particles");
  auto& out = src.output<ParticleToken>("out");
  src.body([&]() -> Task {
    for (const auto& p : f.particles) co_await out.write(p);
  });
  auto cores_stage = replicate<RasterCoreProcess>(b, "raster_core", cores, 4, "raster_core", RasterCoreKernel(f.setup));
  auto& snk = b.add<FnProcess>("weights");
  auto& in = snk.input<UnaryToken>("in");
  snk.body([&]() -> Task {
    while (auto u = co_await in.read()) got.push_back(*u);
  });
  b.connect(out, cores_stage.in, 8);
  b.connect(cores_stage.out, in, 8);
  Graph g = std::move(b).build();
  RunOptions o;
  o.executor = exec;
  o.threads = threads;
  EXPECT_TRUE(run(g, o).ok());
  return got;
}

TEST(UnaryUnit, ReplicatedRasterCoresGiveThePlainLoopsLikelihoodsInOrder) {
  const Fixture f;
  RasterMemory<double> mem(f.setup->window);
  std::vector<UnaryToken> plain;
  for (const auto& p : f.particles) plain.push_back(evaluate_unary(*f.setup, p, mem));
  double best = 0;
  for (const auto& u : plain) best = std::max(best, u.phi);
  EXPECT_GT(best, 0.1);  // some particles are near the truth
  for (std::size_t cores : {1u, 2u, 3u, 8u})
    for (auto [exec, threads] : {std::pair{ExecutorKind::sequential, 1}, std::pair{ExecutorKind::tbb, 2}}) {
      const auto got = run_unit(f, cores, exec, threads);
      ASSERT_EQ(got.size(), plain.size());
      for (std::size_t i = 0; i < plain.size(); ++i) {
        EXPECT_EQ(got[i].index, plain[i].index);
        EXPECT_EQ(got[i].phi, plain[i].phi) << "particle " << i << " with " << cores << " cores";
        EXPECT_EQ(got[i].counts.rendered, plain[i].counts.rendered);
      }
    }
}

}  // namespace
}  // namespace mcpl::raster
