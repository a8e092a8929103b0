// Design-space exploration: a record rewritten for other core counts predicts what a record made
// at those counts does; the sweep runs the CPU once per algorithm, particles and window; the
// front is the non-dominated set; --pick chooses by its rules and says why when nothing meets it;
// bad sweeps are refused before anything runs. And the scatter plot it draws.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mcpl/pose/dse.hpp"
#include "mcpl/pose/hw_model.hpp"
#include "mcpl/scene/toolparts.hpp"
#include "mcpl/viz/scatter.hpp"

namespace mcpl {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = MCPL_SOURCE_DIR;
const fs::path kClamp = kSource / "data/objects/clamp/clamp.urdf";
const fs::path kScrewdriver = kSource / "data/objects/screwdriver/screwdriver.urdf";

scene::Frame frame_of(const std::string& tool) { return scene::read_toolparts(kSource / "data/scenes/annotations" / (tool + "_0000000000_poses.yaml")); }

pose::Problem problem(const fs::path& urdf, const std::string& tool, int raster_cores, int pairwise_cores, pose::Algorithm a = pose::Algorithm::nbp) {
  pose::ConfigureOptions o;
  o.algorithm = a;
  o.particles = 16;
  o.iterations = 2;
  o.raster_cores = raster_cores;
  o.pairwise_cores = pairwise_cores;
  const pose::Design d = pose::configure(model::load_urdf(urdf), urdf, o);
  return pose::make_problem(d, urdf.parent_path(), frame_of(tool));
}

// The raster cores take the particles in turn and the pairwise cores split each job: a record of
// one core of each, rewritten for 4 raster and 2 pairwise cores, predicts the time a record made
// with them does (the glue's cycles and the split latency are all that differ: within 2 %).
TEST(Dse, ARecordRewrittenForMoreCoresPredictsWhatARecordMadeWithThemDoes) {
  const pose::Problem one = problem(kClamp, "clamp", 1, 1);
  const ServiceRecord priced = pose::price_record(one, pose::record_for_hardware(one));
  const pose::Problem four = problem(kClamp, "clamp", 4, 2);
  for (pose::Architecture a : {pose::Architecture::shared, pose::Architecture::per_stream}) {
    const pose::HardwareTiming direct = pose::predict_hardware(four, {}, hw::xczu9eg(), a);
    const pose::HardwareTiming derived = pose::predict_priced(four, pose::with_design_cores(four, priced), {}, hw::xczu9eg(), a);
    ASSERT_FALSE(direct.timing.deadlocked || derived.timing.deadlocked);
    EXPECT_NEAR(derived.timing.ms_per_iteration / direct.timing.ms_per_iteration, 1.0, 0.02) << pose::to_string(a);
    EXPECT_EQ(derived.processes.size(), direct.processes.size());
    // And more cores than one are faster than one.
    EXPECT_LT(derived.timing.ms_per_iteration, pose::predict_priced(one, priced, {}, hw::xczu9eg(), a).timing.ms_per_iteration);
  }
  // A record of another design is refused, naming the stage.
  const pose::Problem pf = problem(kClamp, "clamp", 2, 0, pose::Algorithm::rigid_pf);
  EXPECT_THROW((void)pose::with_design_cores(pf, priced), std::invalid_argument);
}

pose::DseSpace small_space() {
  pose::DseSpace s;
  s.algorithms = {pose::Algorithm::nbp, pose::Algorithm::rigid_pf};
  s.raster_cores = {1, 4};
  s.pairwise_cores = {0, 1, 2};
  s.raster_memory = {80};
  s.particles = {16};
  s.iterations = 2;
  s.threads = 1;
  return s;
}

// Two CPU runs per (algorithm, particles, window) whatever the core counts; NBP without a
// pairwise core is skipped on the clamp (two neighbours) with the reason; the filter has no
// pairwise cores; one accuracy per group; more raster cores never slower; the front non-empty
// and every front point undominated; paper configurations labelled.
TEST(Dse, TheSweepRunsTheCpuOncePerGroupAndReplaysTheRest) {
  std::vector<std::string> seen;
  const pose::DseResult r = pose::explore(kClamp, frame_of("clamp"), small_space(), {}, [&](std::size_t, std::size_t, double, const std::string& w) { seen.push_back(w); });
  EXPECT_EQ(r.cpu_runs, 4u);  // nbp and pf, one particles, one window: a fixed-point run and a recorded run each
  // The fixed design's window is configure's for the sweep's pixel step, not for configure's default.
  pose::ConfigureOptions own;
  own.pixel_step = small_space().pixel_step;
  EXPECT_EQ(r.fixed_window, pose::configure(model::load_urdf(kClamp), kClamp, own).synth.raster_memory);
  // nbp: 2 raster x 3 pairwise; pf: 2 raster x 1.
  ASSERT_EQ(r.points.size(), 8u);
  std::size_t skipped = 0;
  for (const pose::DsePoint& p : r.points) {
    if (p.config.algorithm == pose::Algorithm::rigid_pf) {
      EXPECT_EQ(p.config.pairwise_cores, 0);
    }
    if (!p.skipped.empty()) {
      ++skipped;
      EXPECT_EQ(p.config.pairwise_cores, 0);
      EXPECT_NE(p.skipped.find("pairwise core"), std::string::npos);
      continue;
    }
    EXPECT_GT(p.ms_per_iteration, 0);
    EXPECT_GT(p.watts, 0);
    EXPECT_DOUBLE_EQ(p.mj_per_iteration, p.watts * p.ms_per_iteration);
    EXPECT_TRUE(p.accuracy.has_truth);
    EXPECT_TRUE(std::isfinite(p.accuracy.error_cm));
    // The same group, the same accuracy.
    for (const pose::DsePoint& q : r.points)
      if (q.skipped.empty() && q.config.algorithm == p.config.algorithm) {
        EXPECT_EQ(q.accuracy.error_cm, p.accuracy.error_cm);
      }
  }
  EXPECT_EQ(skipped, 2u);
  const auto at = [&](pose::Algorithm a, int rc, int pc) -> const pose::DsePoint& {
    for (const pose::DsePoint& p : r.points)
      if (p.config.algorithm == a && p.config.raster_cores == rc && p.config.pairwise_cores == pc) return p;
    throw std::logic_error("no such point");
  };
  EXPECT_LT(at(pose::Algorithm::nbp, 4, 1).ms_per_iteration, at(pose::Algorithm::nbp, 1, 1).ms_per_iteration);
  EXPECT_LT(at(pose::Algorithm::rigid_pf, 4, 0).ms_per_iteration, at(pose::Algorithm::rigid_pf, 1, 0).ms_per_iteration);
  EXPECT_GT(at(pose::Algorithm::nbp, 4, 1).watts, at(pose::Algorithm::nbp, 1, 1).watts);
  std::size_t front = 0;
  for (const pose::DsePoint& p : r.points) {
    if (!p.pareto) continue;
    ++front;
    for (const pose::DsePoint& q : r.points)
      if (q.usable() && &q != &p) {
        EXPECT_FALSE(q.ms_per_iteration <= p.ms_per_iteration && q.mj_per_iteration <= p.mj_per_iteration && q.accuracy.error_cm <= p.accuracy.error_cm &&
                     (q.ms_per_iteration < p.ms_per_iteration || q.mj_per_iteration < p.mj_per_iteration || q.accuracy.error_cm < p.accuracy.error_cm))
            << q.config.name() << " dominates " << p.config.name();
      }
  }
  EXPECT_GT(front, 0u);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), "done");
  // The outputs: a row per point, JSON of the same, the front as text.
  std::istringstream csv(pose::dse_csv(r));
  std::string line;
  std::size_t rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 1 + r.points.size());
  EXPECT_EQ(pose::dse_json(r)["points"].size(), r.points.size());
  EXPECT_NE(pose::pareto_text(r).find("Pareto front"), std::string::npos);
  const fs::path dir = fs::temp_directory_path() / "mcpl_dse_test";
  fs::create_directories(dir);
  pose::write_dse_plots(r, dir / "dse.svg", dir / "dse.png");
  EXPECT_GT(fs::file_size(dir / "dse.png"), 1000u);
  fs::remove_all(dir);
}

// The screwdriver has no part with two neighbours: NBP's pairwise cores collapse to none (Table
// 3), and the paper's configuration (8 raster cores, 0 pairwise, the 70 x 70 memory) is labelled.
TEST(Dse, AnObjectWithoutDatastreamTwoHasNoPairwiseCoresAndTheTable3DesignIsLabelled) {
  pose::DseSpace s = small_space();
  s.algorithms = {pose::Algorithm::nbp};
  s.raster_cores = {8};
  s.raster_memory = {70, 80};
  const pose::DseResult r = pose::explore(kScrewdriver, frame_of("screwdriver"), s);
  ASSERT_EQ(r.points.size(), 2u);
  for (const pose::DsePoint& p : r.points) {
    EXPECT_TRUE(p.skipped.empty()) << p.skipped;
    EXPECT_EQ(p.config.pairwise_cores, 0);
    EXPECT_EQ(p.paper, p.config.raster_memory == 70 ? "Table 3" : "");
  }
}

pose::DsePoint point(double ms, double mj, double err, bool fits = true) {
  pose::DsePoint p;
  p.ms_per_iteration = ms;
  p.mj_per_iteration = mj;
  p.watts = mj / ms;
  p.fits = fits;
  p.accuracy.has_truth = true;
  p.accuracy.error_cm = err;
  return p;
}

TEST(Dse, TheFrontIsTheUndominatedUsablePoints) {
  std::vector<pose::DsePoint> v{point(10, 40, 1), point(5, 50, 1), point(12, 50, 2), point(4, 30, 3, /*fits=*/false), point(20, 60, 0.5)};
  pose::mark_pareto(v);
  EXPECT_TRUE(v[0].pareto);
  EXPECT_TRUE(v[1].pareto);
  EXPECT_FALSE(v[2].pareto);  // worse than v[0] in everything
  EXPECT_FALSE(v[3].pareto);  // does not fit
  EXPECT_TRUE(v[4].pareto);   // the most accurate
}

TEST(Dse, PickMeetsEveryBoundAndMinimisesInOrder) {
  std::vector<pose::DsePoint> v{point(10, 40, 1), point(5, 50, 1), point(12, 35, 2), point(20, 60, 0.5), point(3, 10, 0.1, /*fits=*/false)};
  std::string why;
  EXPECT_EQ(pose::pick(v, pose::parse_pick("time=10ms"), why), std::optional<std::size_t>(0));  // of 0 and 1, the less energy
  EXPECT_EQ(pose::pick(v, pose::parse_pick("time=min"), why), std::optional<std::size_t>(1));     // the point that does not fit never counts
  EXPECT_EQ(pose::pick(v, pose::parse_pick("energy=min,accuracy=1cm"), why), std::optional<std::size_t>(0));
  EXPECT_EQ(pose::pick(v, pose::parse_pick("accuracy=5mm"), why), std::optional<std::size_t>(3));
  EXPECT_EQ(pose::pick(v, pose::parse_pick("energy=0.04J"), why), std::optional<std::size_t>(2));
  EXPECT_EQ(pose::pick(v, pose::parse_pick("power=3.5W,time=min"), why), std::optional<std::size_t>(2));  // 2.9 W and 3 W; the faster
  EXPECT_FALSE(pose::pick(v, pose::parse_pick("time=1ms"), why));
  EXPECT_NE(why.find("the best time is 5 ms"), std::string::npos) << why;
  EXPECT_FALSE(pose::pick(v, pose::parse_pick("time=6ms,accuracy=0.5cm"), why));
  EXPECT_NE(why.find("misses another bound"), std::string::npos) << why;
  for (const char* bad : {"time", "speed=1ms", "time=fast", "time=10km", "time=-1ms", "time=0", "time=1ms,time=2ms", ""})
    EXPECT_THROW((void)pose::parse_pick(bad), std::invalid_argument) << bad;
  // No ground truth: an accuracy bound cannot be judged.
  for (auto& p : v) p.accuracy.has_truth = false;
  EXPECT_FALSE(pose::pick(v, pose::parse_pick("accuracy=1cm"), why));
  EXPECT_NE(why.find("ground truth"), std::string::npos);
}

TEST(Dse, ABadSweepIsRefusedNamingTheOption) {
  const scene::Frame f = frame_of("clamp");
  const auto refused = [&](pose::DseSpace s, const std::string& option) {
    try {
      pose::check_space(s, f);
      ADD_FAILURE() << "accepted a sweep with a bad " << option;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(option), std::string::npos) << e.what();
    }
  };
  pose::DseSpace s = small_space();
  EXPECT_NO_THROW(pose::check_space(s, f));
  s.raster_cores = {4, 0};
  refused(s, "--raster-cores");
  s = small_space();
  s.raster_cores = {-1};
  refused(s, "--raster-cores");
  s = small_space();
  s.pairwise_cores = {-1};
  refused(s, "--pairwise-cores");
  s = small_space();
  s.raster_memory = {700};  // the frame is 640 x 480
  refused(s, "--raster-mem");
  s = small_space();
  s.pixel_step = 0;
  refused(s, "--pixel-step");
  s = small_space();
  s.pixel_step = 3;
  s.raster_memory = {200};  // fits the camera's 480 rows, not the 160 of every third
  refused(s, "--raster-mem");
  s = small_space();
  s.particles = {};
  refused(s, "--particles");
  s = small_space();
  s.algorithms = {};
  refused(s, "--algorithms");
}

TEST(Scatter, TheSvgHasEveryPointTheFrontAndTheLabels) {
  viz::ScatterPlot p;
  p.title = "t";
  p.groups = {"a", "b"};
  p.points = {{1, 2, 0, true, "here"}, {3, 1, 1, true, ""}, {2, 3, 1, false, ""}};
  const std::string svg = viz::scatter_svg(p);
  std::size_t circles = 0;
  for (std::size_t at = svg.find("<circle"); at != std::string::npos; at = svg.find("<circle", at + 1)) ++circles;
  EXPECT_EQ(circles, 3u + 2u + 3u);  // points, rings of the marked, the legend's three
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find(">here<"), std::string::npos);
  p.points.push_back({std::nan(""), 1, 0, false, ""});
  EXPECT_THROW((void)viz::scatter_svg(p), std::invalid_argument);
  p.points.back() = {1, 1, 7, false, ""};
  EXPECT_THROW((void)viz::scatter_svg(p), std::invalid_argument);
}

// The text elements' baselines, in order: "<text x=.. y=..".
std::vector<std::pair<double, double>> label_positions(const std::string& svg, const std::string& size) {
  std::vector<std::pair<double, double>> out;
  const std::string key = "<text x=\"";
  for (std::size_t at = svg.find(key); at != std::string::npos; at = svg.find(key, at + 1)) {
    const std::size_t end = svg.find('>', at);
    if (svg.substr(at, end - at).find("font-size=\"" + size + "\"") == std::string::npos) continue;
    const double x = std::stod(svg.substr(at + key.size()));
    const std::size_t y = svg.find("y=\"", at);
    out.push_back({x, std::stod(svg.substr(y + 3))});
  }
  return out;
}

TEST(Scatter, LabelsOfNearbyPointsDoNotOverlapAndALogAxisTakesDecades) {
  viz::ScatterPlot p;
  p.title = "t";
  p.groups = {"a"};
  // Three labelled points almost on top of each other, and one far away.
  p.points = {{1.0, 3.50, 0, false, "Table 4: pf rc16"}, {1.1, 3.52, 0, false, "Table 4: parts-pf rc16"}, {1.2, 3.49, 0, false, "Table 3: nbp rc8"}, {100, 1, 0, false, ""}};
  const auto at = label_positions(viz::scatter_svg(p), "11");
  ASSERT_EQ(at.size(), 3u);
  for (std::size_t i = 0; i < at.size(); ++i)
    for (std::size_t j = i + 1; j < at.size(); ++j) {
      const bool apart_y = std::abs(at[i].second - at[j].second) >= 13;
      const bool apart_x = std::abs(at[i].first - at[j].first) >= 6.4 * 22;
      EXPECT_TRUE(apart_x || apart_y) << "labels " << i << " and " << j << " overlap";
    }
  p.log_x = true;
  const std::string svg = viz::scatter_svg(p);
  EXPECT_NE(svg.find(">1<"), std::string::npos);    // decade ticks
  EXPECT_NE(svg.find(">100<"), std::string::npos);
  p.points.push_back({0, 1, 0, false, ""});
  EXPECT_THROW((void)viz::scatter_svg(p), std::invalid_argument);  // 0 has no place on a log axis
}

}  // namespace
}  // namespace mcpl
