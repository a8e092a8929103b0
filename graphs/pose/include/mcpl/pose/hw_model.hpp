#pragma once
// The pose graph on the FPGA before synthesis (docs/hardware-model.md): a CPU run of the graph
// records every process's channel operations and what its firings did; each operation is priced
// in the lowered design's cycles (a raster core poses a vertex and sets up a triangle per cycle,
// its prices per fragment, per window cell and per particle fitted to the first paper's times; a
// pairwise core takes a pair per cycle; every other stream operation is one token per cycle);
// the priced record is replayed through synth.yaml's FIFO depths, every process its own circuit.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mcpl/hw/device.hpp"
#include "mcpl/hw/timing.hpp"
#include "mcpl/pose/problem.hpp"

namespace mcpl::pose {

// The cycle prices. Initiation intervals of one are what `#pragma HLS PIPELINE II=1` gives each
// loop of the kernels (region.hpp); the per-firing latencies are the pipelines' depths. Where a
// price is fitted to the paper's measured times, docs/hardware-model.md says so and how.
struct CycleModel {
  // Raster core, per particle: latency + vertices + triangles + fragments + window cells. The
  // latency, the price of a fragment and of a window cell are fitted to the first paper's times
  // (bench/hw_calibration, 2026-12-18: docs/hardware-model.md); the rest are the II=1 of the
  // kernels' pipelined loops.
  double raster_latency = 956;       // fitted: per particle, beyond its loops
  double per_vertex = 1;             // II=1: one vertex posed per cycle
  double per_triangle = 1;           // II=1: one triangle set up (or culled) per cycle
  double per_fragment = 6.47;        // fitted: a fragment's depth test is a read-modify-write of the window memory
  double per_window_cell = 0.080;    // fitted: the window's clear and count, banked (about 12 cells a cycle)
  double window_passes = 1;          // the fit prices both passes as one
  // Pairwise core, per job: latency + pairs.
  double pairwise_latency = 60;      // the dual-quaternion product and the distance's depth
  double per_pair = 1;               // II=1: one psi per cycle
  // Every other stream operation (samplers, fetch, merger, adder tree, distribute, collect): II=1.
  double per_token = 1;
  // A whole particle set or message moved between a process and the iteration memory: M slots,
  // one per cycle; the resampler adds its cumulative sum and its draws (2 M) per node.
  double per_set_slot = 1;
  double resample_passes = 2;
  // Per call of the region (one iteration): its start and the host's swap of the memories.
  double startup = 2000;
};

// How the design's message streams map to hardware:
//   per_stream  every message stream its own datapath (unary units, samplers, pairwise cores),
//               all streams at once: the design `mcpl lower` writes;
//   shared      one datapath that takes the streams one after another each iteration, its units
//               sized as synth.yaml says (the first paper's accelerator: "8 raster cores per
//               unary unit + 1 pairwise potential core" in all), the message memories and the
//               resamplers of every node beside it.
enum class Architecture { per_stream, shared };
std::string to_string(Architecture a);

struct HardwareTiming {
  Architecture architecture = Architecture::per_stream;
  hw::TimingPrediction timing;
  std::vector<std::string> processes;  // per entry of timing.critical_cycles
  std::vector<std::string> kinds;
  double clock_mhz = 200;
  int iterations = 0;
  // The stages on the critical path, largest first: (stage, cycles), replicas summed as their
  // stage (".../belief_unary/3" counts for ".../belief_unary").
  std::vector<std::pair<std::string, std::uint64_t>> critical_stages() const;
  std::string to_text(std::size_t top = 6) const;
};

// The pricing rules (hw_pricing.cpp) for a record whose processes have `kinds` and whose
// channels carry whole sets where `set_channel` says so, at M particles.
hw::PriceFn pose_pricer(const std::vector<std::string>& kinds, const std::vector<char>& set_channel, double particles, const CycleModel& m);

// Prices the service record of a run of build_graph(p) (RunOptions::record_service) and replays
// it at synth.yaml's depths (the record's, as built) on `device`'s clock.
ServiceRecord price_record(const Problem& p, const ServiceRecord& cpu, const CycleModel& m = {});
HardwareTiming predict_hardware(const Problem& p, const ServiceRecord& cpu, const CycleModel& m = {}, const hw::Device& device = hw::xczu9eg(),
                                Architecture a = Architecture::per_stream);

// The same from a record already priced (price_record): what design-space exploration replays
// for each configuration.
HardwareTiming predict_priced(const Problem& p, const ServiceRecord& priced, const CycleModel& m = {}, const hw::Device& device = hw::xczu9eg(),
                              Architecture a = Architecture::per_stream);
// A priced record of a run of one design rewritten for `target`'s raster and pairwise cores
// (with_replicas, stage by stage): a design that differs only in its core counts, predicted
// without running the graph again. std::invalid_argument when a stage of `target` is not in the
// record (a record of another design).
ServiceRecord with_design_cores(const Problem& target, const ServiceRecord& priced);

// Runs the graph once on the sequential executor recording its service (the declared clock: the
// run's own speed does not matter) and predicts it. Throws DeadlockError if the CPU graph itself
// deadlocks at synth.yaml's depths.
HardwareTiming predict_hardware(const Problem& p, const CycleModel& m = {}, const hw::Device& device = hw::xczu9eg(),
                                Architecture a = Architecture::per_stream);
// The recorded run itself, for predicting several architectures or prices from one run.
ServiceRecord record_for_hardware(const Problem& p);

// The lowered design's resources (hw_resources.cpp): per process kind and in all, and what
// overflows the device.
struct DesignResources {
  hw::Device device;
  Architecture architecture = Architecture::per_stream;
  hw::Resources total;
  std::map<std::string, hw::Resources> by_kind;  // and "streams", the FIFOs
  std::vector<hw::Overflow> overflows;          // empty: it fits
  std::string to_text() const;
};
DesignResources predict_resources(const Problem& p, const hw::Device& device = hw::xczu9eg(), Architecture a = Architecture::per_stream);

}  // namespace mcpl::pose
