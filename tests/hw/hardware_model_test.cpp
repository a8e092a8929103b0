// The hardware model on cases worked out by hand: a pipeline whose slowest stage sets the time,
// depths that must deadlock (and the report that names the stream), a raster core with one
// triangle (its cycles from the formula), the pairing of counts with operations, the device's
// limits; and on the pose graph: deterministic, the same on every executor.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "mcpl/hw/device.hpp"
#include "mcpl/hw/operators.hpp"
#include "mcpl/hw/power.hpp"
#include "mcpl/hw/timing.hpp"
#include "mcpl/pose/config.hpp"
#include "mcpl/pose/estimator.hpp"
#include "mcpl/pose/hw_model.hpp"
#include "mcpl/runtime.hpp"
#include "mcpl/scene/toolparts.hpp"

namespace mcpl {
namespace {

using Kind = ServiceRecord::OpKind;

// Names built with a stream: GCC 12's -Wrestrict misfires on chains of string + literal.
std::string proc_name(std::size_t i) {
  std::ostringstream os;
  os << 'p' << i;
  return os.str();
}

// A chain of processes 0 -> 1 -> ... -> n-1; channel i joins i and i+1. Process i's token k is a
// read of channel i-1 (none for the source) then a write of channel i (none for the sink).
ServiceRecord chain(std::size_t processes, int tokens, std::size_t depth) {
  ServiceRecord r;
  for (std::size_t i = 0; i < processes; ++i) {
    r.processes.push_back(proc_name(i));
    r.kinds.push_back("stage");
  }
  for (std::size_t i = 0; i + 1 < processes; ++i) {
    ServiceRecord::ChannelInfo c;
    c.out_port = proc_name(i) + ".out";
    c.name = c.out_port + " -> " + proc_name(i + 1) + ".in";
    c.producer = static_cast<int>(i);
    c.consumer = static_cast<int>(i + 1);
    c.depth = depth;
    r.channels.push_back(c);
  }
  r.ops.resize(processes);
  r.tail_ns.assign(processes, 0);
  r.counts.resize(processes);
  for (std::size_t i = 0; i < processes; ++i) {
    for (int k = 0; k < tokens; ++k) {
      if (i > 0) r.ops[i].push_back({0, static_cast<std::int32_t>(i - 1), Kind::read});
      if (i + 1 < processes) r.ops[i].push_back({0, static_cast<std::int32_t>(i), Kind::write});
    }
    if (i > 0) r.ops[i].push_back({0, static_cast<std::int32_t>(i - 1), Kind::read_end});
  }
  return r;
}

// Cycles per write, by process: the source 1, a stage 2, a stage 5, the sink reads for free.
hw::PriceFn per_write(std::vector<std::uint64_t> cost) {
  return [cost](std::size_t p, std::size_t, const ServiceRecord::Op& op, const std::array<std::uint32_t, 4>*) {
    return op.kind == Kind::write ? cost[p] : 0;
  };
}

TEST(HardwareModel, ThePipelinesSlowestStageSetsTheTime) {
  // Source every cycle, A every 2, B every 5: A's k-th write (k = 0..) at 3 + 2k, B's at 8 + 5k;
  // the last of N at 3 + 5N, plus one start-up per iteration.
  constexpr int N = 40;
  const ServiceRecord r = hw::priced_in_cycles(chain(4, N, 4), per_write({1, 2, 5, 0}));
  const auto t = hw::predict_timing(r, {4, 4, 4}, 2, 200, 100);
  ASSERT_FALSE(t.deadlocked) << t.deadlock;
  EXPECT_EQ(t.cycles, 3u + 5u * N + 2u * 100u);
  EXPECT_DOUBLE_EQ(t.ms_per_iteration, static_cast<double>(t.cycles) / 2 / 200e3);
  // B is the critical path's largest share; A's stream into B fills and stalls A.
  EXPECT_GT(t.critical_cycles[2], t.critical_cycles[1]);
  EXPECT_GT(t.channels[1].full_cycles, 0u);
  EXPECT_EQ(t.channels[1].high_water, 4u);
  EXPECT_EQ(t.channels[2].full_cycles, 0u);  // the sink keeps up
}

// A fork that writes K tokens down one branch before the other, joined by a process that reads
// the two in turn: the first branch needs depth K - 1 or the fork blocks while the join waits.
ServiceRecord fork_join(int K, std::size_t depth_a) {
  ServiceRecord r;
  r.processes = {"fork", "join"};
  r.kinds = {"fork", "join"};
  r.channels = {{"fork.a -> join.a", "fork.a", 0, 1, depth_a, 0}, {"fork.b -> join.b", "fork.b", 0, 1, 1, 0}};
  r.ops.resize(2);
  r.tail_ns = {0, 0};
  for (int k = 0; k < K; ++k) r.ops[0].push_back({1, 0, Kind::write});
  for (int k = 0; k < K; ++k) r.ops[0].push_back({1, 1, Kind::write});
  for (int k = 0; k < K; ++k) {
    r.ops[1].push_back({0, 0, Kind::read});
    r.ops[1].push_back({0, 1, Kind::read});
  }
  return r;
}

TEST(HardwareModel, DepthsTooSmallDeadlockAndTheReportNamesTheStreams) {
  constexpr int K = 6;
  const auto bad = hw::predict_timing(fork_join(K, K - 2), {K - 2, 1}, 1, 200, 0);
  ASSERT_TRUE(bad.deadlocked);
  EXPECT_NE(bad.deadlock.find("'fork' waits to write 'fork.a -> join.a' (FULL, depth 4)"), std::string::npos) << bad.deadlock;
  EXPECT_NE(bad.deadlock.find("'join' waits to read 'fork.b -> join.b' (EMPTY, depth 1)"), std::string::npos) << bad.deadlock;
  const auto ok = hw::predict_timing(fork_join(K, K - 1), {K - 1, 1}, 1, 200, 0);
  EXPECT_FALSE(ok.deadlocked) << ok.deadlock;
}

// One raster core, one triangle: latency + 3 vertices + 1 triangle + its fragments + two passes
// over the W x W window.
TEST(HardwareModel, ARasterCoreWithOneTriangleCostsWhatTheFormulaSays) {
  pose::CycleModel m;
  m.raster_latency = 100;
  m.per_fragment = 1.5;
  m.per_window_cell = 1;
  m.window_passes = 2;
  ServiceRecord r;
  r.processes = {"core"};
  r.kinds = {"raster_core"};
  r.channels = {{"src.out -> core.in", "src.out", -1, 0, 2, 0}, {"core.out -> dst.in", "core.out", 0, -1, 2, 0}};
  r.ops = {{{0, 0, Kind::read}, {0, 1, Kind::write}, {0, 0, Kind::read}, {0, 1, Kind::write}}};
  r.tail_ns = {0};
  // The first particle shades 40 fragments, the second none (the triangle culled); W = 10.
  r.counts = {{{1, {3, 1, 40, 100}}, {3, {3, 1, 0, 100}}}};
  const ServiceRecord c = hw::priced_in_cycles(r, pose::pose_pricer(r.kinds, {0, 0}, 2, m));
  EXPECT_EQ(c.ops[0][1].work_ns, 100u + 3u + 1u + 60u + 200u);
  EXPECT_EQ(c.ops[0][3].work_ns, 100u + 3u + 1u + 0u + 200u);
  EXPECT_EQ(c.ops[0][0].work_ns, 1u);  // a read: one token per cycle
  EXPECT_EQ(c.ops[0][2].work_ns, 1u);
  EXPECT_TRUE(c.counts.empty());
}

TEST(HardwareModel, AFanOutIsOneCyclePerParticleAndASetIsMSlots) {
  pose::CycleModel m;
  ServiceRecord r;
  r.processes = {"sampler"};
  r.kinds = {"belief_sampler"};
  r.channels = {{"res.belief -> sampler.belief", "res.belief", -1, 0, 2, 0}, {"sampler.ds0 -> x.in", "sampler.ds0", 0, -1, 2, 0},
                {"sampler.mu -> y.in", "sampler.mu", 0, -1, 2, 0}};
  r.tail_ns = {0};
  r.ops = {{{0, 0, Kind::read}, {0, 1, Kind::write}, {0, 2, Kind::write}, {0, 1, Kind::write}, {0, 2, Kind::write}}};
  const ServiceRecord c = hw::priced_in_cycles(r, pose::pose_pricer(r.kinds, {1, 0, 0}, 2, m));
  std::vector<std::uint64_t> got;
  for (const auto& o : c.ops[0]) got.push_back(o.work_ns);
  EXPECT_EQ(got, (std::vector<std::uint64_t>{2, 1, 0, 1, 0}));
}

TEST(Device, TheXczu9egAndWhatOverflowsIt) {
  const hw::Device d = hw::xczu9eg();
  EXPECT_EQ(d.capacity.dsp, 2520);
  EXPECT_EQ(d.capacity.bram18, 1824);
  EXPECT_EQ(d.capacity.lut, 274080);
  EXPECT_EQ(d.capacity.ff, 548160);
  EXPECT_EQ(d.clock_mhz, 200);
  EXPECT_TRUE(hw::overflows(hw::Resources{2520, 1824, 274080, 548160}, d).empty());
  const auto o = hw::overflows(hw::Resources{100, 2100, 1000, 1000}, d);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0].message(), "BRAM18: 2100 used, 1824 available (276 over, 115 %)");
}

TEST(Operators, MultipliersMemoriesAndFifosByHand) {
  EXPECT_EQ(hw::multiply(16, 16).dsp, 1);  // fits 27 x 18
  EXPECT_EQ(hw::multiply(27, 18).dsp, 1);
  EXPECT_EQ(hw::multiply(18, 27).dsp, 1);  // the wider operand goes on the 27-bit port
  EXPECT_EQ(hw::multiply(28, 16).dsp, 2);
  EXPECT_EQ(hw::multiply(48, 48).dsp, 6);  // ceil(48/27) x ceil(48/18)
  EXPECT_EQ(hw::bram18(1024, 18), 1);
  EXPECT_EQ(hw::bram18(1025, 18), 2);
  EXPECT_EQ(hw::bram18(512, 36), 1);
  EXPECT_EQ(hw::bram18(150 * 150, 12), 18);  // the paper's 150 x 150 window at 12-bit depth: 4K x 4, three wide, six deep
  EXPECT_EQ(hw::bram18(0, 12), 0);
  EXPECT_EQ(hw::fifo(2, 160).bram18, 0);  // shallow: shift registers
  EXPECT_EQ(hw::fifo(1024, 160).bram18, hw::bram18(1024, 160));
}

TEST(Power, StaticPlusWeightedResourcesScaledByTheClock) {
  hw::PowerModel m;
  m.static_w = 2;
  m.dynamic_w_per_unit = 1e-4;
  const hw::Resources r{10, 10, 100, 300};
  EXPECT_DOUBLE_EQ(m.units(r), 10 * 100 + 10 * 100 + 100 + 0.33 * 300);
  EXPECT_DOUBLE_EQ(m.watts(r, 200), 2 + 1e-4 * m.units(r));
  EXPECT_DOUBLE_EQ(m.dynamic_w(r, 400), 2 * m.dynamic_w(r, 200));  // twice the clock, twice the switching
  EXPECT_DOUBLE_EQ(m.watts(hw::Resources{}, 200), 2);
}

namespace fs = std::filesystem;
const fs::path kSource = MCPL_SOURCE_DIR;

pose::Problem clamp(int raster_cores, int pairwise_cores, int raster_memory = 0, pose::Algorithm a = pose::Algorithm::nbp) {
  const fs::path urdf = kSource / "data/objects/clamp/clamp.urdf";
  pose::ConfigureOptions o;
  o.algorithm = a;
  o.raster_memory = raster_memory;
  o.particles = 16;
  o.iterations = 2;
  o.raster_cores = raster_cores;
  o.pairwise_cores = pairwise_cores;
  const pose::Design d = pose::configure(model::load_urdf(urdf), urdf, o);
  return pose::make_problem(d, urdf.parent_path(), scene::read_toolparts(kSource / "data/scenes/annotations/clamp_0000000000_poses.yaml"));
}

// The prediction is a function of the record, and the record of the design: the same bits on
// every run and every executor; more raster cores make it faster, rasterisation its critical path.
TEST(HardwareModel, ThePoseGraphsPredictionIsDeterministicAndRasterBound) {
  const pose::Problem p = clamp(2, 1);
  const pose::HardwareTiming a = pose::predict_hardware(p), b = pose::predict_hardware(p);
  ASSERT_FALSE(a.timing.deadlocked) << a.timing.deadlock;
  EXPECT_EQ(a.timing.cycles, b.timing.cycles);
  EXPECT_EQ(a.timing.critical_cycles, b.timing.critical_cycles);
  // A record made on two threads of the TBB executor: the same operations, the same counts.
  pose::EstimateResult unused;
  Graph g = pose::build_graph(p, unused, {});
  RunOptions o;
  o.executor = ExecutorKind::tbb;
  o.threads = 2;
  o.record_service = true;
  o.service_clock = RunOptions::ServiceClock::declared;
  o.seed = p.seed();
  const RunResult r = run(g, o);
  ASSERT_TRUE(r.ok() && r.service);
  EXPECT_EQ(pose::predict_hardware(p, *r.service).timing.cycles, a.timing.cycles);
  const auto stages = a.critical_stages();
  ASSERT_FALSE(stages.empty());
  EXPECT_TRUE(stages.front().first.find("_unary") != std::string::npos) << stages.front().first;
  const pose::HardwareTiming more = pose::predict_hardware(clamp(4, 1));
  EXPECT_LT(more.timing.cycles, a.timing.cycles);
}

// The window memory sets the raster cores' BRAM: a rigid filter of the clamp with 16 cores fits
// with a 100 x 100 window and overflows BRAM18 with a 400 x 400 one, by what the cores add.
TEST(HardwareModel, ALargeWindowOverflowsBramAndTheReportNamesIt) {
  const pose::DesignResources small = pose::predict_resources(clamp(16, 0, 100, pose::Algorithm::rigid_pf));
  EXPECT_TRUE(small.overflows.empty()) << small.to_text();
  const pose::DesignResources big = pose::predict_resources(clamp(16, 0, 400, pose::Algorithm::rigid_pf));
  ASSERT_FALSE(big.overflows.empty()) << big.to_text();
  EXPECT_EQ(big.overflows[0].resource, "BRAM18");
  // Each core's window grows from bram18(100^2, 12) to bram18(400^2, 12) BRAM18.
  EXPECT_DOUBLE_EQ(big.by_kind.at("raster_core").bram18 - small.by_kind.at("raster_core").bram18, 16 * (hw::bram18(160000, 12) - hw::bram18(10000, 12)));
  EXPECT_NE(big.to_text().find("DOES NOT FIT"), std::string::npos);
  EXPECT_NE(big.to_text().find("BRAM18: "), std::string::npos);
}

}  // namespace
}  // namespace mcpl
