// The gaze region's kernels against the searches they replace, the region against the dataflow
// rules, the fixed-point limits, and the partition on hand-worked module times.
#include <gtest/gtest.h>

#include <random>

#include "mcpl/gaze/kernels.hpp"
#include "mcpl/gaze/lower.hpp"
#include "mcpl/gaze/partition.hpp"

namespace mcpl::gaze {
namespace {

Points<double> points_of(const std::vector<std::pair<double, double>>& v) {
  Points<double> p = zeroed<Points<double>>();
  for (const auto& [x, y] : v) p.p[p.count++] = {x, y};
  return p;
}

TEST(GazeKernels, TheNoiseReductionDropsTheSaccadeAndFindsTheFullSearchsPeak) {
  // A fixation of 8 points, one saccade far away, one point carried out of the frame.
  std::vector<std::pair<double, double>> v = {{400.2, 300.1}, {401.0, 300.6}, {399.7, 299.4}, {400.5, 301.2}, {900.0, 100.0},
                                              {400.9, 299.9}, {-3.0, 50.0},   {400.1, 300.3}, {399.9, 300.8}, {400.4, 300.0}};
  const Config<double> c = kernel_config(KernelNumeric::double_, 1.0, 25.0, true, 1280, 720);
  const Estimate<double> e = run_reduce_noise(KernelNumeric::double_, c, points_of(v));
  ASSERT_TRUE(e.found);
  EXPECT_EQ(e.used, 8);
  EXPECT_EQ(e.rejected, 1);
  EXPECT_EQ(e.outside[6], 1);
  EXPECT_EQ(e.kept[4], 0);
  vision::GazePoint<double> kept[8];
  int m = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (i != 4 && i != 6) kept[m++] = {v[i].first, v[i].second};
  const auto full = vision::kde_full_search<double, 16>(kept, m, 1.0, 1280, 720);
  EXPECT_EQ(e.x, full.x);
  EXPECT_EQ(e.y, full.y);
  // Without the rejection the saccade stays in (and the box of the full search spans it).
  const Config<double> all = kernel_config(KernelNumeric::double_, 1.0, 25.0, false, 1280, 720);
  EXPECT_EQ(run_reduce_noise(KernelNumeric::double_, all, points_of(v)).used, 9);
}

TEST(GazeKernels, FixedPointGivesThePixelDoubleGivesOnFixations) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0, 2.0);
  std::uniform_real_distribution<double> u(50, 1200);
  int same = 0, cases = 200;
  for (int k = 0; k < cases; ++k) {
    const double cx = u(rng), cy = u(rng) * 0.55;
    std::vector<std::pair<double, double>> v;
    for (int i = 0; i < 10; ++i) v.emplace_back(cx + g(rng), cy + g(rng));
    const Config<double> cd = kernel_config(KernelNumeric::double_, 1.0, 25.0, true, 1280, 720);
    const Config<double> cf = kernel_config(KernelNumeric::fixed, 1.0, 25.0, true, 1280, 720);
    const Estimate<double> d = run_reduce_noise(KernelNumeric::double_, cd, points_of(v));
    const Estimate<double> f = run_reduce_noise(KernelNumeric::fixed, cf, quantised(KernelNumeric::fixed, points_of(v)));
    ASSERT_TRUE(d.found && f.found);
    EXPECT_LE(std::abs(d.x - f.x) + std::abs(d.y - f.y), 2) << "case " << k;
    same += d.x == f.x && d.y == f.y;
  }
  EXPECT_GE(same, cases * 9 / 10);  // quantising the points to 2^-19 px rarely moves the peak
}

TEST(GazeKernels, TheProposalsAreTheCropAndTheNineBoxesAroundTheEstimate) {
  const Config<double> c = kernel_config(KernelNumeric::fixed, 1.0, 25.0, true, 1280, 720);
  Estimate<double> e = zeroed<Estimate<double>>();
  e.found = 1;
  e.x = 20;  // near the left edge: the crop moves inside the frame
  e.y = 700;
  const Proposals p = run_propose(KernelNumeric::fixed, c, e);
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.crop.x0, 0);
  EXPECT_EQ(p.crop.y1, 720);
  EXPECT_EQ(p.crop.x1 - p.crop.x0, 300);
  for (const vision::PixelBox& b : p.boxes) {
    EXPECT_GE(b.x0, 0);
    EXPECT_LE(b.x1, 300);
  }
  e.found = 0;
  EXPECT_FALSE(run_propose(KernelNumeric::fixed, c, e).found);
}

TEST(GazeKernels, FixedPointRefusesWhatWouldOverflow) {
  EXPECT_EQ(kernel_problem(KernelNumeric::fixed, 1.0, 25.0, 1280, 720), "");
  EXPECT_EQ(kernel_problem(KernelNumeric::double_, 0.01, 500, 9000, 9000), "");
  EXPECT_NE(kernel_problem(KernelNumeric::fixed, 0.1, 25.0, 1280, 720).find("too small"), std::string::npos);
  EXPECT_NE(kernel_problem(KernelNumeric::fixed, 1.0, 64.0, 1280, 720).find("cluster radius"), std::string::npos);
  EXPECT_NE(kernel_problem(KernelNumeric::fixed, 1.0, 25.0, 4096, 720).find("4095"), std::string::npos);
  EXPECT_THROW(parse_kernel_numeric("half"), std::invalid_argument);
}

TEST(GazeLowering, TheRegionKeepsTheDataflowRules) {
  const hw::Region r = lower_region(3);
  EXPECT_TRUE(hw::check_dataflow(r).empty());
  bool found = false;
  for (const hw::Stream& s : r.streams)
    if (s.name == "estimate") {
      EXPECT_EQ(s.depth, 3);
      found = true;
    }
  EXPECT_TRUE(found);
  EXPECT_EQ(r.processes.front().name, "read_points");
  EXPECT_EQ(r.processes.back().name, "write_result");
}

TEST(GazeLowering, TheBandwidthMustLetTheSearchRadiusProveThePeak) {
  EXPECT_EQ(bandwidth_problem(1.0), "");
  EXPECT_EQ(bandwidth_problem(4.0), "");
  EXPECT_NE(bandwidth_problem(30.0).find("too wide"), std::string::npos);
}

// Three modules: A (PS 30 ms, PL 2 ms), B (PS 25 ms, no PL), C (PS 50 ms, PL 10 ms).
ModuleTime module(std::string name, double ps, std::optional<double> pl, double in_bytes, double out_bytes, bool paper_pl) {
  ModuleTime m;
  m.name = std::move(name);
  m.ps_mean_ms = m.ps_p95_ms = ps;
  m.pl_ms = pl;
  m.in_bytes = in_bytes;
  m.out_bytes = out_bytes;
  m.paper_pl = paper_pl;
  return m;
}
std::vector<ModuleTime> three() {
  return {module("A", 30, 2.0, 0, 1e6, true),  // 1 MB out: 1 ms at 1 GB/s
          module("B", 25, std::nullopt, 0, 0, false), module("C", 50, 10.0, 2e6, 0, false)};  // C reads 2 MB
}

TEST(GazePartition, HandWorkedAssignments) {
  PartitionOptions p;
  p.frame_ms = 40;
  p.latency_ms = 100;
  p.ps_cores = 2;
  p.axi_gb_per_s = 1;
  p.axi_setup_us = 0;
  const PartitionResult r = partition(three(), p);
  ASSERT_EQ(r.assignments.size(), 4u);  // A and C can each go either way
  // All on the PS: work 105 / 2 cores = 52.5 ms a frame (over 40), latency 105 (over 100).
  // C on the PL: PS max(55 / 2, 30) = 30; PL 10; AXI in 2 ms (B's 2 MB) and out 0: latency 30 + 25 + 2 + 10 = 67.
  // A on the PL: PS max(75 / 2, 50) = 50: misses. Both: PS 25, latency 0 + 2 + 1 + 25 + 2 + 10 = 40, but two PL modules.
  ASSERT_TRUE(r.chosen.has_value());
  const Assignment& c = r.assignments[*r.chosen];
  EXPECT_FALSE(c.on_pl[0]);
  EXPECT_TRUE(c.on_pl[2]);
  EXPECT_DOUBLE_EQ(c.frame_ms, 30);
  EXPECT_DOUBLE_EQ(c.latency_ms, 67);
  EXPECT_DOUBLE_EQ(c.transfer_ms, 2);
  EXPECT_EQ(c.bound, "PS");
  // The paper's (A on the PL, C not) is evaluated in the same model: it misses the frame time.
  const Assignment& paper = r.assignments[r.paper];
  EXPECT_TRUE(paper.on_pl[0]);
  EXPECT_FALSE(paper.on_pl[2]);
  EXPECT_DOUBLE_EQ(paper.frame_ms, 50);
  EXPECT_FALSE(paper.meets);
  // With a looser frame target nothing needs the PL... but the latency still does.
  p.frame_ms = 60;
  const PartitionResult loose = partition(three(), p);
  EXPECT_TRUE(loose.assignments[*loose.chosen].on_pl[2]);
  p.latency_ms = 200;
  const PartitionResult looser = partition(three(), p);
  EXPECT_EQ(looser.assignments[*looser.chosen].label(looser.modules), "all on the PS");
  // Impossible targets: no choice, the nearest first.
  p.frame_ms = 1;
  EXPECT_FALSE(partition(three(), p).chosen.has_value());
}

}  // namespace
}  // namespace mcpl::gaze
