#pragma once
// Lowering the gaze pipeline's noise reduction and box generation to a Vitis HLS project
// (`mcpl lower --graph gaze`, docs/gaze.md "To the FPGA"): one call of the region = one frame,
//
//   points (m_axi) -> read_points -> noise_reduction -> proposals -> write_result -> result (m_axi)
//
// the frame's aligned gaze points in (the alignment stays on the processor, as the paper's
// Table 1 has it), the estimate, the crop and the 9 boxes out; the KDE in ap_fixed<32,13>. The
// testbench replays a CPU run of the graph in the same format and compares every output bit
// for bit. The project's frame (hw/project.hpp) is the pose lowering's.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mcpl/gaze/kernels.hpp"
#include "mcpl/gaze/pipeline.hpp"
#include "mcpl/hw/dataflow.hpp"

namespace mcpl::gaze {

// The region; `estimate_depth` is the CPU channel's between noise_reduction and proposals.
hw::Region lower_region(std::size_t estimate_depth);

// Where the region and the CPU graph disagree (a stream lowering no channel of the graph, or at
// another depth). Empty when they agree; write_project refuses a region that does not.
std::vector<std::string> lowering_mismatches(const hw::Region& r, const Graph& g);

// Whether the KDE's peak is proven within its search radius (kMaxR) for every frame at this
// bandwidth; else the reason (the region has no fallback search: mcpl lower refuses).
std::string bandwidth_problem(double bandwidth_px);

struct LowerOptions {
  std::filesystem::path out;         // the project's folder (created; an earlier project is replaced)
  std::filesystem::path source_dir;  // the mcpl source tree whose headers the project copies
  std::string part = "xczu9eg-ffvb1156-2-e";  // the ZCU102's, the paper's board
  double clock_mhz = 200;
  KernelNumeric numeric = KernelNumeric::fixed;  // the recording's formats (run_hls.tcl builds in them)
};

// Checks the region (the dataflow rules, the CPU graph of `run`) and writes the project: src/
// (top function, processes, formats), include/ (the kernels), sim/ (our hls_stream.h and
// ap_fixed.h), tb/, run_hls.tcl, README.md, region.json.
void write_project(const PipelineOptions& run, const LowerOptions& o);

struct RecordSummary {
  long calls = 0;      // frames recorded
  long estimates = 0;  // of which with a gaze estimate
  std::uint64_t hash = 0;  // FNV-1a of every recorded output, to compare runs
};
// Runs the graph on `run`'s recording (without recognition) with the kernels in `numeric` and
// writes what every call of the region reads and writes to `file`, with a manifest beside it
// (`file` + ".json").
RecordSummary record_run(PipelineOptions run, const std::filesystem::path& file, KernelNumeric numeric, const RunOptions& ro);

}  // namespace mcpl::gaze
