// The pose estimators on the committed scenes: the streamed graph gives the fused loop's beliefs
// bit for bit on both executors and any number of raster and pairwise cores; the graph has
// Fig. 2's processes; the unary likelihood peaks at the ground truth; bad input is refused with
// a message that names it.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "mcpl/geometry/eigen.hpp"
#include "mcpl/geometry/random.hpp"
#include "mcpl/pose/estimator.hpp"
#include "mcpl/pose/lower.hpp"
#include "mcpl/runtime/describe.hpp"
#include "mcpl/pose/report.hpp"
#include "mcpl/scene/toolparts.hpp"

namespace mcpl::pose {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = MCPL_SOURCE_DIR;
fs::path urdf_of(const std::string& tool) { return kSource / "data/objects" / tool / (tool + ".urdf"); }
fs::path frame_of(const std::string& tool, int i) {
  char id[64];
  std::snprintf(id, sizeof id, "%s_%010d_poses.yaml", tool.c_str(), i);
  return kSource / "data/scenes/annotations" / id;
}

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mcpl_estimator_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Design small_design(const std::string& tool, Algorithm a, int particles, int iterations, int raster_cores, int pairwise_cores = -1) {
  const auto m = model::load_urdf(urdf_of(tool));
  ConfigureOptions o;
  o.algorithm = a;
  o.particles = particles;
  o.iterations = iterations;
  o.raster_cores = raster_cores;
  o.pairwise_cores = pairwise_cores;
  return configure(m, urdf_of(tool), o);
}

Problem problem(const Design& d, const std::string& tool, int frame = 0) {
  return make_problem(d, urdf_of(tool).parent_path(), scene::read_toolparts(frame_of(tool, frame)));
}

EstimateResult on_graph(const Problem& p, ExecutorKind k, int threads, std::size_t burst = 1) {
  GraphOptions o;
  o.run.executor = k;
  o.run.threads = threads;
  o.burst = burst;
  return estimate_graph(p, o);
}

TEST(Problem, NbpHasTwoStreamsPerJointAndDatastream2WhereANodeHasTwoNeighbours) {
  const Problem p = problem(small_design("clamp", Algorithm::nbp, 8, 1, 1), "clamp");
  ASSERT_EQ(p.nodes.size(), 4u);
  ASSERT_EQ(p.streams.size(), 6u);
  int with_neighbours = 0;
  for (const Stream& s : p.streams) {
    EXPECT_TRUE(s.pairwise);
    EXPECT_NE(s.to, s.from);
    with_neighbours += !s.neighbours.empty();
    for (std::size_t u : s.neighbours) {
      EXPECT_EQ(p.streams[u].to, s.from);    // messages into t ...
      EXPECT_NE(p.streams[u].from, s.to);    // ... from its other neighbours
    }
  }
  // The clamp is a chain top - bar - bottom - handle: t has another neighbour for 4 of the 6.
  EXPECT_EQ(with_neighbours, 4);
  for (const Node& n : p.nodes) EXPECT_FALSE(n.mask.empty()) << n.name;
}

TEST(Problem, FiltersAreOneLoopPerNodeAndTheRigidFilterOneNode) {
  const Problem parts = problem(small_design("clamp", Algorithm::parts_pf, 8, 1, 1), "clamp");
  EXPECT_EQ(parts.nodes.size(), 4u);
  EXPECT_EQ(parts.streams.size(), 4u);
  for (const Stream& s : parts.streams) {
    EXPECT_FALSE(s.pairwise);
    EXPECT_EQ(s.to, s.from);
  }
  const Problem rigid = problem(small_design("clamp", Algorithm::rigid_pf, 8, 1, 1), "clamp");
  EXPECT_EQ(rigid.nodes.size(), 1u);
  EXPECT_EQ(rigid.streams.size(), 1u);
  EXPECT_EQ(rigid.parts.size(), 4u);  // every part reported, through the default articulation
}

TEST(Estimator, GraphMatchesTheFusedLoopOnEveryExecutorAndCoreCount) {
  for (const std::string tool : {"clamp", "screwdriver"}) {
    const Problem ref = problem(small_design(tool, Algorithm::nbp, 12, 3, 1), tool);
    const EstimateResult fused = estimate_fused(ref, 2);
    EXPECT_EQ(fused.iteration_ms.size(), 3u);
    for (int r : {1, 3}) {
      for (int pc : {1, 2}) {
        const Problem p = problem(small_design(tool, Algorithm::nbp, 12, 3, r, tool == "clamp" ? pc : 0), tool);
        for (auto [k, threads] : {std::pair{ExecutorKind::sequential, 1}, std::pair{ExecutorKind::tbb, 1}, std::pair{ExecutorKind::tbb, 2}}) {
          const EstimateResult g = on_graph(p, k, threads);
          EXPECT_EQ(g.output_hash, fused.output_hash) << tool << " R=" << r << " P=" << pc << " " << to_string(k) << " x" << threads;
          EXPECT_EQ(g.iteration_ms.size(), 3u);
          EXPECT_EQ(g.renders, fused.renders);
        }
      }
    }
  }
}

// The per-particle streams in bursts (GraphOptions::burst): the same beliefs bit for bit, for
// every burst that divides M, with replicated raster and pairwise cores, on every executor;
// fewer tokens on the particle channels by the burst's factor; a burst that does not divide M,
// or a service record in bursts, refused with a message that says why.
TEST(Estimator, GraphInBurstsMatchesTheFusedLoop) {
  const Problem p = problem(small_design("clamp", Algorithm::nbp, 12, 3, 3, 2), "clamp");
  const EstimateResult fused = estimate_fused(p, 2);
  EXPECT_EQ(auto_burst(p), 6u);
  std::uint64_t one_token = 0;
  for (std::size_t b : {1u, 2u, 3u, 4u, 6u, 0u}) {
    for (auto [k, threads] : {std::pair{ExecutorKind::sequential, 1}, std::pair{ExecutorKind::tbb, 1}, std::pair{ExecutorKind::tbb, 2}}) {
      const EstimateResult g = on_graph(p, k, threads, b);
      EXPECT_EQ(g.output_hash, fused.output_hash) << "burst " << b << " " << to_string(k) << " x" << threads;
      EXPECT_EQ(g.renders, fused.renders);
      std::uint64_t tokens = 0;  // on the channels of particles, weights and pairwise terms
      for (const ChannelProfile& c : g.run->profile.channels)
        if (c.type.find("Burst") != std::string::npos || c.type.find("PairJobs") != std::string::npos || c.type.find("PairTerms") != std::string::npos)
          tokens += c.tokens;
      if (b == 1) one_token = tokens;
      ASSERT_GT(one_token, 0u);
      const std::size_t eff = b == 0 ? 6 : b;
      EXPECT_EQ(tokens * eff, one_token) << "burst " << b;
    }
  }
  for (Algorithm a : {Algorithm::rigid_pf, Algorithm::parts_pf}) {
    const Problem f = problem(small_design("grey_pliers", a, 10, 2, 2), "grey_pliers");
    EXPECT_EQ(on_graph(f, ExecutorKind::tbb, 2, 5).output_hash, estimate_fused(f, 1).output_hash) << to_string(a);
  }
  for (std::size_t bad : {5u, 9u}) {
    try {
      (void)on_graph(p, ExecutorKind::sequential, 1, bad);
      ADD_FAILURE() << "burst " << bad << " accepted";
    } catch (const GraphError& e) {
      EXPECT_NE(std::string(e.what()).find("divide the 12 particles"), std::string::npos) << e.what();
    }
  }
  GraphOptions o;
  o.burst = 2;
  o.run.record_service = true;
  try {
    (void)estimate_graph(p, o);
    ADD_FAILURE() << "a service record in bursts accepted";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("a particle a token"), std::string::npos) << e.what();
  }
}

TEST(Estimator, AnIterationsTimeInSteadyStateLeavesOutTheFirstAndTheLast) {
  EXPECT_DOUBLE_EQ(steady_ms({30, 10, 20, 5}), 15.0);
  EXPECT_DOUBLE_EQ(steady_ms({44, 12, 20, 13, 19, 6}), 16.0);  // uneven intervals: the median (16) by chance
  EXPECT_DOUBLE_EQ(steady_ms({44, 5, 5, 5, 30, 30, 6}), 15.0);  // their median would say 6
  EXPECT_DOUBLE_EQ(steady_ms({3, 5}), 4.0);
  EXPECT_DOUBLE_EQ(steady_ms({}), 0.0);
  // A run's iterations are timed by when its resamplers finish them: none is empty, and they
  // add up to no more than the run.
  const Problem p = problem(small_design("clamp", Algorithm::nbp, 16, 5, 2), "clamp");
  GraphOptions o;
  o.run.executor = ExecutorKind::tbb;
  o.run.threads = 2;
  o.burst = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const EstimateResult r = estimate_graph(p, o);
  const double run_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.iteration_ms.size(), 5u);
  double sum = 0;
  for (double ms : r.iteration_ms) {
    EXPECT_GT(ms, 0.01);  // a node's next belief needs a round of renders; a sink that ran late saw 0.001
    sum += ms;
  }
  EXPECT_LE(sum, run_ms);
}

// The estimators' numbers, pinned: each algorithm's output_hash on the first committed clamp
// frame with a small design (the default seed). Any change to what they compute (a kernel, a
// draw, a default) changes these; the commit that changes one says why it should. They hold for
// this toolchain (GCC 12, glibc 2.36 on x86-64, no -march): another compiler or libm may round
// differently and would need its own. Printed on failure, to update them.
TEST(Estimator, OutputHashesArePinned) {
  const std::map<Algorithm, std::string> golden{
      {Algorithm::nbp, "cd0233a47f1b5070"}, {Algorithm::rigid_pf, "4ff520eb7a26d9ed"}, {Algorithm::parts_pf, "3511a25abeb56935"}};
  for (const auto& [a, want] : golden) {
    const Problem p = problem(small_design("clamp", a, 16, 3, 2), "clamp");
    char got[17];
    std::snprintf(got, sizeof got, "%016llx", static_cast<unsigned long long>(estimate_fused(p, 2).output_hash));
    EXPECT_EQ(got, want) << to_string(a) << ": the estimator's output changed";
    std::snprintf(got, sizeof got, "%016llx", static_cast<unsigned long long>(on_graph(p, ExecutorKind::tbb, 2, 0).output_hash));
    EXPECT_EQ(got, want) << to_string(a) << " (graph)";
  }
}

TEST(Estimator, FiltersMatchTooAndSeedsMatter) {
  for (Algorithm a : {Algorithm::rigid_pf, Algorithm::parts_pf}) {
    const Problem p = problem(small_design("grey_pliers", a, 10, 2, 2), "grey_pliers");
    const EstimateResult f = estimate_fused(p, 1);
    EXPECT_EQ(on_graph(p, ExecutorKind::tbb, 2).output_hash, f.output_hash) << to_string(a);
  }
  Design d = small_design("screwdriver", Algorithm::nbp, 10, 2, 1);
  const std::uint64_t h1 = estimate_fused(problem(d, "screwdriver"), 1).output_hash;
  d.runtime.seed = 2;
  EXPECT_NE(estimate_fused(problem(d, "screwdriver"), 1).output_hash, h1);
}

TEST(Estimator, GraphHasTheProcessesOfFigure2) {
  const Problem p = problem(small_design("clamp", Algorithm::nbp, 4, 1, 2, 2), "clamp");
  const EstimateResult r = on_graph(p, ExecutorKind::sequential, 1);
  ASSERT_TRUE(r.run.has_value());
  std::set<std::string> kinds;
  for (const auto& proc : r.run->profile.processes) kinds.insert(proc.kind);
  for (const char* k : {"belief_sampler", "raster_core", "pairwise_sampler", "neighbour_fetch", "pairwise_core", "adder_tree", "weight_merger",
                        "message_memory", "resampler"})
    EXPECT_TRUE(kinds.count(k)) << k;
  const std::string s = p.streams[0].name;
  bool named = false;
  for (const auto& proc : r.run->profile.processes) named = named || proc.name == s + "/belief_unary/0";
  EXPECT_TRUE(named) << "expected " << s << "/belief_unary/0";
}

// The graph's declared rates solve to what a run moves on every channel (tokens per iteration
// x iterations; a replica's share of a stream rounds either way), for every algorithm and with
// core counts that do not divide the particles; the same graph runs again to the same bits.
TEST(Graph, DeclaredRatesPredictTheRunAndTheGraphRunsAgain) {
  for (Algorithm a : {Algorithm::nbp, Algorithm::rigid_pf, Algorithm::parts_pf}) {
    const Problem p = problem(small_design("clamp", a, 10, 3, 3, a == Algorithm::nbp ? 2 : 0), "clamp");
    EstimateResult r;
    Graph g = build_graph(p, r, {});
    const GraphRates rates = rates_of(g);
    ASSERT_TRUE(rates.consistent) << to_string(a) << ": " << rates.problem;
    const RunResult first = run(g, {});
    ASSERT_TRUE(first.ok());
    const std::uint64_t hash = belief_hash(r.beliefs);
    for (std::size_t c = 0; c < g.channels().size(); ++c) {
      const ChannelBase& ch = *g.channels()[c];
      ASSERT_TRUE(rates.tokens[c].declared()) << to_string(a) << ": " << ch.name();
      const double want = rates.tokens[c].value() * p.iterations();
      EXPECT_LT(std::abs(static_cast<double>(first.profile.channel(ch.name()).tokens) - want), 1.0) << to_string(a) << ": " << ch.name() << " declared "
                                                                                                  << rates.tokens[c].str() << " per iteration";
    }
    RunOptions o;
    o.executor = ExecutorKind::sequential;
    ASSERT_TRUE(run(g, o).ok());
    EXPECT_EQ(belief_hash(r.beliefs), hash) << to_string(a) << ": the second run of one graph";
    EXPECT_EQ(r.iteration_ms.size(), static_cast<std::size_t>(p.iterations()));
  }
}

// The lowered region is the graph's, stream for channel, and the check that says so fails when
// they part: a depth changed, a stream dropped.
TEST(Lower, TheRegionMatchesTheGraphItLowers) {
  for (Algorithm a : {Algorithm::nbp, Algorithm::rigid_pf, Algorithm::parts_pf}) {
    // 10 particles on 3 raster cores: shares of 4, 3 and 3 per call, 10/3 per iteration.
    const Problem p = problem(small_design("clamp", a, 10, 1, 3, a == Algorithm::nbp ? 2 : 0), "clamp");
    EstimateResult r;
    const Graph g = build_graph(p, r, {});
    hw::Region region = lower_region(p);
    const auto none = lowering_mismatches(region, g);
    EXPECT_TRUE(none.empty()) << to_string(a) << ": " << (none.empty() ? "" : none.front());
    region.streams[0].depth += 1;
    auto bad = lowering_mismatches(region, g);
    ASSERT_EQ(bad.size(), 1u) << to_string(a);
    EXPECT_NE(bad[0].find("'" + region.streams[0].name + "' has depth"), std::string::npos) << bad[0];
    const std::string dropped = region.streams.back().origin;
    region.streams.pop_back();
    bad = lowering_mismatches(region, g);
    bool named = false;
    for (const auto& b : bad) named = named || (b.find(dropped) != std::string::npos && b.find("not in the region") != std::string::npos);
    EXPECT_TRUE(named) << to_string(a) << ": expected '" << dropped << "' reported";
  }
}

// The likelihood the estimators climb: at the true pose each part scores higher than at poses
// a few centimetres or a few tens of degrees away, on every committed frame.
TEST(Unary, PeaksAtTheGroundTruthOnEveryCommittedFrame) {
  for (const auto& path : scene::list_toolparts(kSource / "data/scenes")) {
    const scene::Frame f = scene::read_toolparts(path);
    const std::string tool = f.target()->name;
    const Problem p = make_problem(small_design(tool, Algorithm::nbp, 4, 1, 1), urdf_of(tool).parent_path(), f);
    raster::RasterMemory<double> mem(p.design.synth.raster_memory);
    Rng g(7);
    for (std::size_t n = 0; n < p.nodes.size(); ++n) {
      const scene::PartAnnotation* a = f.part(p.nodes[n].name);
      ASSERT_NE(a, nullptr);
      const Particle truth = geometry::dual_quat_from_isometry(a->camera_T_part);
      const double at_truth = raster::evaluate_unary(*p.nodes[n].unary, {0, truth}, mem).phi;
      int worse = 0, tries = 20;
      for (int k = 0; k < tries; ++k) {
        const Particle off = geometry::perturb(truth, g, 0.03, 0.5);
        worse += raster::evaluate_unary(*p.nodes[n].unary, {0, off}, mem).phi < at_truth;
      }
      EXPECT_GE(worse, tries - 1) << f.id << " part " << p.nodes[n].name << " phi at truth " << at_truth;
    }
  }
}

// The joints as the MRF models them agree with the scenes: psi is 1 between the true poses of
// the two parts of every edge (both directions of every message stream), on every committed frame.
TEST(Pairwise, IsOneAtTheGroundTruthOnEveryCommittedFrame) {
  for (const auto& path : scene::list_toolparts(kSource / "data/scenes")) {
    const scene::Frame f = scene::read_toolparts(path);
    const std::string tool = f.target()->name;
    const Problem p = make_problem(small_design(tool, Algorithm::nbp, 4, 1, 1), urdf_of(tool).parent_path(), f);
    for (const Stream& s : p.streams) {
      if (!s.pairwise) continue;
      const Particle xs = geometry::dual_quat_from_isometry(f.part(p.nodes[s.to].name)->camera_T_part);
      const Particle xt = geometry::dual_quat_from_isometry(f.part(p.nodes[s.from].name)->camera_T_part);
      const auto& pw = p.design.runtime.pairwise;
      const double psi = s.s_is_parent ? nbp::pairwise_potential(s.joint, xs, xt, pw.rotation_weight, pw.beta)
                                       : nbp::pairwise_potential(s.joint, xt, xs, pw.rotation_weight, pw.beta);
      EXPECT_GT(psi, 0.99) << f.id << " " << s.name;
      // The pairwise sampler's X_t from the true X_s lies on the joint's range (psi 1 back).
      const Particle xt_hat = sample_compatible(p, static_cast<std::size_t>(&s - p.streams.data()), 1, 0, xs);
      const double back = s.s_is_parent ? nbp::pairwise_potential(s.joint, xs, xt_hat, pw.rotation_weight, pw.beta)
                                        : nbp::pairwise_potential(s.joint, xt_hat, xs, pw.rotation_weight, pw.beta);
      EXPECT_GT(back, 0.99) << f.id << " " << s.name;
    }
  }
}

// ---- bad input ----------------------------------------------------------------------------

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(BadInput, SceneOfTheWrongSizeOrTypeOrObject) {
  const Design d = small_design("clamp", Algorithm::nbp, 4, 1, 1);
  scene::Frame f = scene::read_toolparts(frame_of("clamp", 0));
  scene::Frame small = f;
  cv::resize(f.depth, small.depth, cv::Size(320, 240), 0, 0, cv::INTER_NEAREST);
  std::string e = error_of([&] { (void)make_problem(d, urdf_of("clamp").parent_path(), small); });
  EXPECT_NE(e.find("320 x 240"), std::string::npos) << e;
  EXPECT_NE(e.find("640 x 480"), std::string::npos) << e;
  scene::Frame wrong_type = f;
  f.depth.convertTo(wrong_type.depth, CV_32F);
  e = error_of([&] { (void)make_problem(d, urdf_of("clamp").parent_path(), wrong_type); });
  EXPECT_NE(e.find("depth image"), std::string::npos) << e;
  EXPECT_NE(e.find("16-bit"), std::string::npos) << e;
  const scene::Frame other = scene::read_toolparts(frame_of("screwdriver", 0));
  e = error_of([&] { (void)make_problem(d, urdf_of("clamp").parent_path(), other); });
  EXPECT_NE(e.find("shows 'screwdriver'"), std::string::npos) << e;
  scene::Frame unlabelled = f;
  unlabelled.labels = cv::Mat::zeros(f.labels.size(), f.labels.type());
  e = error_of([&] { (void)make_problem(d, urdf_of("clamp").parent_path(), unlabelled); });
  EXPECT_NE(e.find("no pixel of the segmentation"), std::string::npos) << e;
}

TEST(BadInput, PartWithoutAMeshAndBadConfigurations) {
  const fs::path dir = fresh("nomesh");
  Design d = small_design("clamp", Algorithm::nbp, 4, 1, 1);
  {
    std::ofstream u(dir / "empty.urdf");
    u << "<robot name='clamp'><link name='clamp_bar'><visual><geometry><mesh filename='missing.stl'/></geometry></visual></link></robot>";
  }
  d.runtime.urdf = (dir / "empty.urdf").string();
  const scene::Frame f = scene::read_toolparts(frame_of("clamp", 0));
  std::string e = error_of([&] { (void)make_problem(d, dir, f); });
  EXPECT_NE(e.find("missing.stl"), std::string::npos) << e;

  // Through the files: zero particles, an unknown algorithm, a NaN.
  const Design good = small_design("clamp", Algorithm::nbp, 4, 1, 1);
  write_synth(good.synth, dir / "synth.yaml");
  write_runtime(good.runtime, dir / "runtime.yaml");
  auto edit = [&](const std::string& file, const std::string& from, const std::string& to) {
    std::ifstream in(dir / file);
    std::string text, line;
    while (std::getline(in, line)) text += line + "\n";
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    std::ofstream(dir / ("bad_" + file)) << text;
  };
  edit("runtime.yaml", "particles: 4", "particles: 0");
  e = error_of([&] { (void)make_problem(dir / "synth.yaml", dir / "bad_runtime.yaml", frame_of("clamp", 0)); });
  EXPECT_NE(e.find("particles"), std::string::npos) << e;
  EXPECT_NE(e.find("bad_runtime.yaml"), std::string::npos) << e;
  edit("synth.yaml", "algorithm: nbp", "algorithm: icp");
  e = error_of([&] { (void)make_problem(dir / "bad_synth.yaml", dir / "runtime.yaml", frame_of("clamp", 0)); });
  EXPECT_NE(e.find("icp"), std::string::npos) << e;
  edit("runtime.yaml", "depth_threshold: 0.01", "depth_threshold: .nan");
  e = error_of([&] { (void)make_problem(dir / "synth.yaml", dir / "bad_runtime.yaml", frame_of("clamp", 0)); });
  EXPECT_NE(e.find("depth_threshold"), std::string::npos) << e;
  fs::remove_all(dir);
}

TEST(Report, ErrorsAreZeroAtTheTruthAndSuccessFollowsAddS) {
  const Problem p = problem(small_design("clamp", Algorithm::nbp, 4, 1, 1), "clamp");
  EstimateResult r;
  for (const Node& n : p.nodes) r.estimates.push_back(geometry::dual_quat_from_isometry(p.frame.part(n.name)->camera_T_part));
  Report rep = make_report(p, r);
  ASSERT_TRUE(rep.has_truth);
  EXPECT_TRUE(rep.success);
  for (const PartResult& pr : rep.parts) {
    EXPECT_LT(pr.errors.trans_err_cm, 1e-6);
    EXPECT_LT(pr.errors.add_s_cm, 1e-6);
  }
  r.estimates[1] = geometry::from_translation(geometry::Vec3<double>{0.05, 0, 0}) * r.estimates[1];
  rep = make_report(p, r);
  EXPECT_FALSE(rep.success);
  EXPECT_NEAR(rep.parts[1].errors.trans_err_cm, 5.0, 1e-6);
  const auto j = report_json(p, r, rep);
  for (const char* k : {"algorithm", "iterations", "particles", "per_iteration_ms", "parts", "output_hash"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(j["parts"][0].contains("add_s_cm"));
}

}  // namespace
}  // namespace mcpl::pose
