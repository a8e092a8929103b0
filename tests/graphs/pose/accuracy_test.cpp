// An accuracy bound: NBP with a fixed seed on the first committed frame of each of the six tools
// must find every part, each within 1 cm ADD-S. The run is deterministic (the same bits on any
// executor and thread count), so the bound cannot be met or missed by chance: a broken kernel
// (the unary likelihood, the pairwise potential, the belief update, a sampler) fails it.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "mcpl/pose/estimator.hpp"
#include "mcpl/pose/report.hpp"
#include "mcpl/scene/toolparts.hpp"

namespace mcpl::pose {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = MCPL_SOURCE_DIR;

// The bound of this test, and the run it holds for: small, so the suite stays quick (about a
// second per tool in the Release tree).
constexpr double kAddSBoundCm = 1.0;
constexpr int kParticles = 64, kIterations = 12;
constexpr std::uint64_t kSeed = 1;

class Accuracy : public ::testing::TestWithParam<std::string> {};

TEST_P(Accuracy, NbpFindsEveryPartOfTheFirstCommittedFrameWithinTheBound) {
  const std::string tool = GetParam();
  const fs::path urdf = kSource / "data/objects" / tool / (tool + ".urdf");
  ConfigureOptions o;
  o.algorithm = Algorithm::nbp;
  o.particles = kParticles;
  o.iterations = kIterations;
  o.raster_cores = 1;  // cores change the speed, never the result
  Design d = configure(model::load_urdf(urdf), urdf, o);
  d.runtime.seed = kSeed;
  const fs::path frame = kSource / "data/scenes/annotations" / (tool + "_0000000000_poses.yaml");
  const Problem p = make_problem(d, urdf.parent_path(), scene::read_toolparts(frame));
  const EstimateResult r = estimate_fused(p, 2);
  const Report rep = make_report(p, r);
  ASSERT_TRUE(rep.has_truth);
  EXPECT_TRUE(rep.success) << tool;
  for (const PartResult& pr : rep.parts) EXPECT_LT(pr.errors.add_s_cm, kAddSBoundCm) << tool << " part " << pr.name;
}

INSTANTIATE_TEST_SUITE_P(SixTools, Accuracy,
                         ::testing::Values("clamp", "grey_pliers", "red_pliers", "longnose_pliers", "screwdriver", "flashlight"));

}  // namespace
}  // namespace mcpl::pose
