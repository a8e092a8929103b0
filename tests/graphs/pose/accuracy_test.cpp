// An accuracy bound: NBP with a fixed seed on the first committed frame of each of the six tools
// must find every part, each within 1 cm ADD-S. The run is deterministic (the same bits on any
// executor and thread count), so the bound cannot be met or missed by chance: a broken kernel
// (the unary likelihood, the pairwise potential, the belief update, a sampler) fails it. The
// same bound holds in float and in the paper's fixed point (estimate_numeric): a format too
// coarse for a role fails it too.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "mcpl/pose/estimator.hpp"
#include "mcpl/pose/numeric.hpp"
#include "mcpl/pose/report.hpp"
#include "mcpl/scene/toolparts.hpp"

namespace mcpl::pose {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = MCPL_SOURCE_DIR;

// The bound of this test, and the run it holds for: small, so the suite stays quick (about a
// second per tool in the Release tree). One seed: a smoke test of the estimator in each number
// format, not its success rate (mcpl eval measures that over a scene set, docs/pose.md). At 64
// particles the clamp's bar needs about 20 iterations; at 12 it ended within 1 cm on some seeds
// and not on others, at the camera's resolution as at pixel step 2, and at 20 in fixed point at
// pixel step 3 it ended at 1.003 cm.
constexpr double kAddSBoundCm = 1.0;
constexpr int kParticles = 64, kIterations = 24;
constexpr std::uint64_t kSeed = 1;

class Accuracy : public ::testing::TestWithParam<std::tuple<std::string, Numeric>> {};

TEST_P(Accuracy, NbpFindsEveryPartOfTheFirstCommittedFrameWithinTheBound) {
  const std::string tool = std::get<0>(GetParam());
  const Numeric numeric = std::get<1>(GetParam());
#ifdef MCPL_FIXED_ON_ONE_TOOL
  if (numeric == Numeric::fixed && tool != "screwdriver") GTEST_SKIP() << "fixed point on the screwdriver only in the sanitizer trees";
#endif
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
  const EstimateResult r = numeric == Numeric::double_ ? estimate_fused(p, 2) : estimate_numeric(p, numeric, 2);
  const Report rep = make_report(p, r);
  ASSERT_TRUE(rep.has_truth);
  EXPECT_TRUE(rep.success) << tool << " in " << to_string(numeric);
  for (const PartResult& pr : rep.parts) EXPECT_LT(pr.errors.add_s_cm, kAddSBoundCm) << tool << " in " << to_string(numeric) << " part " << pr.name;
}

INSTANTIATE_TEST_SUITE_P(SixTools, Accuracy,
                         ::testing::Combine(::testing::Values("clamp", "grey_pliers", "red_pliers", "longnose_pliers", "screwdriver", "flashlight"),
                                            ::testing::Values(Numeric::double_, Numeric::float_, Numeric::fixed)),
                         [](const ::testing::TestParamInfo<std::tuple<std::string, Numeric>>& i) {
                           return std::get<0>(i.param) + "_" + to_string(std::get<1>(i.param));
                         });

// The formats' loop in double (the fused loop) is the graph, bit for bit, for every algorithm:
// the formats are the only difference a float or fixed run has.
TEST(Numeric, TheLoopInDoubleIsTheGraphBitForBit) {
  for (const Algorithm a : {Algorithm::nbp, Algorithm::rigid_pf, Algorithm::parts_pf}) {
    const fs::path urdf = kSource / "data/objects/grey_pliers/grey_pliers.urdf";
    ConfigureOptions o;
    o.algorithm = a;
    o.particles = 24;
    o.iterations = 3;
    o.pairwise_cores = 2;
    Design d = configure(model::load_urdf(urdf), urdf, o);
    const Problem p = make_problem(d, urdf.parent_path(), scene::read_toolparts(kSource / "data/scenes/annotations/grey_pliers_0000000000_poses.yaml"));
    const std::uint64_t graph = estimate_graph(p, GraphOptions{}).output_hash;
    EXPECT_EQ(estimate_numeric(p, Numeric::double_, 2).output_hash, graph) << to_string(a);
    EXPECT_NE(estimate_numeric(p, Numeric::float_, 2).output_hash, graph) << to_string(a);
  }
}

TEST(Numeric, FormatsTheBuildDoesNotRunAreNamed) {
  const fs::path urdf = kSource / "data/objects/clamp/clamp.urdf";
  Design d = configure(model::load_urdf(urdf), urdf, ConfigureOptions{});
  d.synth.number_formats["pose"] = "ap_fixed<18,6>";
  const Problem p = make_problem(d, urdf.parent_path(), scene::read_toolparts(kSource / "data/scenes/annotations/clamp_0000000000_poses.yaml"));
  try {
    estimate_numeric(p, Numeric::fixed, 1);
    FAIL() << "ran in formats it does not have";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'number_formats.pose' = 'ap_fixed<18,6>'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mcpl::pose
