#pragma once
// Lowering a pose-estimation design to a Vitis HLS project (docs/lowering.md): one NBP iteration
// (or particle-filter step) as a dataflow region, one function per process instance calling the
// kernels, one hls::stream per channel with the design's depth, the iteration memory as arrays
// the host swaps between calls; a testbench that replays a recorded CPU run and compares every
// output bit for bit.
#include <filesystem>
#include <string>
#include <vector>

#include "mcpl/hw/dataflow.hpp"
#include "mcpl/pose/estimator.hpp"
#include "mcpl/pose/numeric.hpp"
#include "mcpl/pose/problem.hpp"

namespace mcpl::pose {

// The region of the design, checked or not; `processes` receives the process functions' code.
hw::Region lower_region(const Problem& p, std::string* processes = nullptr);

// Where the region and the CPU graph of the same design disagree (lower_check.cpp): a stream
// that lowers no channel, or at another depth or rate; a channel of the graph that is neither a
// stream nor iteration memory. Empty when they agree; write_project refuses a region that does not.
std::vector<std::string> lowering_mismatches(const hw::Region& r, const Graph& g);

struct LowerOptions {
  std::filesystem::path out;         // the project's folder (created; an existing project is replaced)
  std::filesystem::path source_dir;  // the mcpl source tree whose headers the project copies
  std::string part = "xczu9eg-ffvb1156-2-e";  // the ZCU102's
  double clock_mhz = 200;
  Numeric numeric = Numeric::fixed;  // the formats of the testbench's recording (run_hls.tcl builds in them)
};

// Checks the region against the dataflow rules (hw::DataflowError naming each break) and writes
// the project: src/ (top function, processes, sizes), include/ (the kernels), sim/ (our
// hls_stream.h and ap_fixed.h, for scripts/csim.sh only), tb/ (the testbench), run_hls.tcl,
// README.md, region.json. Errors: std::runtime_error naming the path.
void write_project(const Problem& p, const LowerOptions& o);

// Runs the design on the CPU in `numeric` (double: the fused loop, the graph's bits; float or
// fixed: estimate_numeric) and writes what every call of the region reads and writes to `file`
// (the testbench's input), every number as a double (exact for these formats), with a manifest
// beside it (`file` + ".json"). Returns the run.
EstimateResult record_run(const Problem& p, const std::filesystem::path& file, int threads = 0, Numeric numeric = Numeric::double_);

}  // namespace mcpl::pose
