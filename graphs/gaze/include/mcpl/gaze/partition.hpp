#pragma once
// Which modules of the gaze pipeline go to the programmable logic (PL) and which stay on the
// processors (PS), to meet a frame time and a latency (`mcpl gaze partition`, docs/gaze.md).
//
// Per module of the paper's Table 9: its time on the PS (measured here from a run of the graph,
// or the paper's ARM A53 column), its time on the PL where the module has a PL implementation
// (the noise reduction and the proposals: our model of the region `mcpl lower --graph gaze`
// writes; SIFT and the backbone: the paper's Table 9 FPGA column, cited as such; the others have
// none), and the bytes it reads and writes when it is on the PL beside a PS module (over AXI).
//
// An assignment's figures, frames pipelined as the graph runs them:
//   frame time  max(PS work / PS cores, the largest PS module, the largest PL module, the AXI
//               transfers' total): the rate a frame leaves at, each side busy in parallel
//   latency     the sum of every module's time and every crossing's transfer: one frame's
//               way through (the p95 times, so most frames are within it)
// Every assignment of the PL-capable modules is evaluated; the one chosen meets both targets
// with the fewest modules on the PL (area and power), then the least latency.
#include <optional>
#include <string>
#include <vector>

#include "mcpl/gaze/pipeline.hpp"

namespace mcpl::gaze {

struct ModuleTime {
  std::string name;         // the paper's Table 9 row, in pipeline order
  std::string stage;        // the graph's process that runs it
  double ps_mean_ms = 0, ps_p95_ms = 0;  // on the PS
  std::string ps_source;    // "measured here" or the paper's column
  std::optional<double> pl_ms;  // on the PL, when it has an implementation
  std::string pl_source;    // "model: ..." or "paper Table 9 FPGA column ..." or "no PL implementation"
  // Per frame, what the module reads from memory and writes back when it is on the PL with a
  // PS module before or after it (between two PL modules the data streams).
  double in_bytes = 0, out_bytes = 0;
  bool paper_pl = false;    // the paper's Tables 1-2 put it on the FPGA
  // The paper's Table 9 (ms): i5 7300HQ, ARM A53, FPGA + ARM A53.
  double paper_i5 = 0, paper_a53 = 0, paper_hybrid = 0;
};

struct PartitionOptions {
  double frame_ms = 40;     // the target frame time (25 fps)
  double latency_ms = 100;  // the target latency
  int ps_cores = 2;         // the PS's cores (this machine's 2; the ZCU102's A53 has 4)
  bool ps_a53 = false;      // PS times from the paper's ARM A53 column instead of measured here
  double axi_gb_per_s = 1.0;  // PS <-> PL bandwidth (an HP port's sustained, conservatively)
  double axi_setup_us = 10;   // per transfer (the driver's call and the DMA's start)
  double pl_clock_mhz = 200;  // the region's clock in the model
};

struct Assignment {
  std::vector<bool> on_pl;  // per module
  double frame_ms = 0, latency_ms = 0, transfer_ms = 0;
  std::string bound;        // what sets the frame time: "PS", "PL: <module>", "AXI"
  bool meets = false;
  std::string label(const std::vector<ModuleTime>& m) const;  // the PL modules, or "all on the PS"
};

struct PartitionResult {
  std::vector<ModuleTime> modules;
  std::vector<Assignment> assignments;  // every one evaluated, best first
  std::optional<std::size_t> chosen;    // into assignments: the best that meets both targets
  std::size_t paper = 0;                // into assignments: the paper's Tables 1-2
  long frames = 0;
  double kde_cycles_p95 = 0;            // the model's cycles of the noise reduction per frame
  PartitionOptions options;
};

// The modules' times from a run's frames (FrameResult's ms per module) and the model of the
// lowered region (the KDE's work, from each frame's kept points, at the options' clock).
std::vector<ModuleTime> module_times(const PipelineResult& run, const PipelineOptions& o, const PartitionOptions& p, double* kde_cycles_p95 = nullptr);

// Every assignment of the modules with a PL time, evaluated and sorted.
PartitionResult partition(std::vector<ModuleTime> modules, const PartitionOptions& p);

std::string partition_text(const PartitionResult& r);
std::string partition_json(const PartitionResult& r);
// Two timelines of one frame (the chosen and the paper's assignment): a bar per module on a PS
// and a PL lane, transfers between, the targets as lines.
void write_partition_picture(const PartitionResult& r, const std::filesystem::path& png);

}  // namespace mcpl::gaze
