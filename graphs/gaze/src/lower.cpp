// `mcpl lower --graph gaze` (lower.hpp): the region of the noise reduction and the proposals, its
// project, and the recording of a CPU run for its testbench.
#include "mcpl/gaze/lower.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "mcpl/hw/project.hpp"
#include "mcpl/io/atomic_file.hpp"

namespace fs = std::filesystem;

namespace mcpl::gaze {

namespace hr = hls_region;

namespace {

hw::Port in(const std::string& n, long tokens = 0) { return {n, hw::Port::Dir::in, tokens}; }
hw::Port out(const std::string& n, long tokens = 0) { return {n, hw::Port::Dir::out, tokens}; }

const char* kSizesHeader = R"(// Written by mcpl lower: the number type of the gaze region.
#ifndef MCPL_SIZES_H
#define MCPL_SIZES_H
#include <stdint.h>

#include "ap_fixed.h"

// The design's format; scripts/csim.sh builds the recording's instead when it was made in
// double or float (MCPL_NUMERIC_DOUBLE, MCPL_NUMERIC_FLOAT).
#if defined(MCPL_NUMERIC_DOUBLE)
typedef double number_t;
#elif defined(MCPL_NUMERIC_FLOAT)
typedef float number_t;
#else
typedef ap_fixed<32, 13> number_t;
#endif
#endif
)";

const char* kProcessesHeader = R"(// Written by mcpl lower: the region's processes (include/mcpl/gaze/region.hpp).
#ifndef MCPL_PROCESSES_H
#define MCPL_PROCESSES_H
#include "mcpl_dataflow.h"
#include "sizes.h"
#define MCPL_GAZE_REGION_PROCESSES
#include "mcpl/gaze/region.hpp"

using namespace mcpl::gaze::hls_region;
#endif
)";

std::string testbench(const hw::Region& r) {
  std::ostringstream os;
  os << R"(// Written by mcpl lower: replays a recorded CPU run of the gaze graph through the region, frame
// by frame (each call fed the frame's recorded points), and compares every output with the
// recording bit for bit. The recording holds every number as a double, exact for the formats.
//   tb [RECORD]   default tb/record.bin
#include <stdio.h>
#include <string.h>

#include "hls_stream.h"
#include "record.h"
#include "sizes.h"
#include "mcpl/gaze/region.hpp"

using namespace mcpl::gaze::hls_region;

)" << hw::top_declaration(r)
     << R"(
// The first field that differs, by name.
static void report(const Result<double>& got, const Result<double>& want, int call, long frame) {
  const Estimate<double>& a = got.estimate;
  const Estimate<double>& b = want.estimate;
#define MCPL_TB_FIELD(name, x, y) \
  if ((x) != (y)) { \
    fprintf(stderr, "tb: first difference: call %d (frame %ld), %s: %.17g here, %.17g recorded\n", call, frame, name, double(x), double(y)); \
    return; \
  }
  MCPL_TB_FIELD("estimate.found", a.found, b.found)
  MCPL_TB_FIELD("estimate.exact", a.exact, b.exact)
  MCPL_TB_FIELD("estimate.x", a.x, b.x)
  MCPL_TB_FIELD("estimate.y", a.y, b.y)
  MCPL_TB_FIELD("estimate.used", a.used, b.used)
  MCPL_TB_FIELD("estimate.rejected", a.rejected, b.rejected)
  MCPL_TB_FIELD("estimate.density", a.density, b.density)
  for (int i = 0; i < kMaxPoints; ++i) {
    MCPL_TB_FIELD("estimate.kept[i]", a.kept[i], b.kept[i])
    MCPL_TB_FIELD("estimate.outside[i]", a.outside[i], b.outside[i])
  }
  const Proposals& p = got.proposals;
  const Proposals& q = want.proposals;
  MCPL_TB_FIELD("proposals.found", p.found, q.found)
  for (int i = -1; i < kProposals; ++i) {
    const PixelBox& u = i < 0 ? p.crop : p.boxes[i];
    const PixelBox& v = i < 0 ? q.crop : q.boxes[i];
    MCPL_TB_FIELD(i < 0 ? "proposals.crop.x0" : "proposals.boxes[i].x0", u.x0, v.x0)
    MCPL_TB_FIELD(i < 0 ? "proposals.crop.y0" : "proposals.boxes[i].y0", u.y0, v.y0)
    MCPL_TB_FIELD(i < 0 ? "proposals.crop.x1" : "proposals.boxes[i].x1", u.x1, v.x1)
    MCPL_TB_FIELD(i < 0 ? "proposals.crop.y1" : "proposals.boxes[i].y1", u.y1, v.y1)
  }
#undef MCPL_TB_FIELD
  fprintf(stderr, "tb: call %d (frame %ld): the bytes differ outside the fields\n", call, frame);
}

int main(int argc, char** argv) {
  const char* path = argc > 1 ? argv[1] : "tb/record.bin";
  mcpl_tb::Record rec;
  if (!rec.load(path)) return 1;
  int calls = 0, max_points = 0;
  if (!rec.config("calls", calls) || !rec.config("max_points", max_points)) return 1;
  if (max_points != kMaxPoints) {
    fprintf(stderr, "tb: %s has %d points a frame; the design was lowered for %d\n", path, max_points, (int)kMaxPoints);
    return 1;
  }
  Config<double> config_raw;
  if (!rec.config("config", config_raw)) return 1;
  const Config<number_t> config = converted<number_t>(config_raw);
  long estimates = 0;
  for (int call = 1; call <= calls; ++call) {
    Points<double> points_raw;
    Result<double> want;
    long frame = 0;
    if (!rec.config(mcpl_tb::Record::at("points/{call}", call), points_raw) || !rec.config(mcpl_tb::Record::at("result/{call}", call), want) ||
        !rec.config(mcpl_tb::Record::at("frame/{call}", call), frame))
      return 1;
    static Points<number_t> points[1];
    static Result<number_t> result[1];
    points[0] = converted<number_t>(points_raw);
    mcpl_region(config, points, result);
    const Result<double> got = converted<double>(result[0]);
    if (memcmp(&got, &want, sizeof got) != 0) {
      report(got, want, call, frame);
      return 1;
    }
#ifdef MCPL_HLS_SIM
    if (mcpl_hls_sim::leftover_streams() > 0) {
      fprintf(stderr, "tb: call %d left data in %d stream(s)\n", call, mcpl_hls_sim::leftover_streams());
      return 1;
    }
#endif
    estimates += got.estimate.found;
  }
  printf("tb: PASS: %d frames (%ld with an estimate), every estimate, kept point, crop and box equal to the CPU run's bit for bit\n", calls, estimates);
  return 0;
}
)";
  return os.str();
}

std::string readme(const hw::Region& r, const LowerOptions& o, const PipelineOptions& run) {
  std::ostringstream os;
  os << "# The gaze pipeline's noise reduction and box generation, lowered to Vitis HLS\n\n"
     << "Written by `mcpl lower --graph gaze` from a run on `" << run.video.string() << "` with `" << run.gaze.string() << "`. Do not edit: lower again.\n\n"
     << "- `src/region.cpp`: the top function `mcpl_region`, one call = one frame: " << r.processes.size() << " processes, " << r.streams.size()
     << " streams, " << r.arguments.size() << " ports. In: the frame's aligned gaze points (`points`, m_axi; the alignment stays on the processor, "
     << "as the paper's Table 1). Out: the estimate, the points it used, the 300 x 300 crop and the 9 boxes (`result`, m_axi).\n"
     << "- `src/processes.h`, `include/mcpl/gaze/region.hpp`: the processes and the two kernels, the CPU graph's own source.\n"
     << "- `src/sizes.h`: the number type, " << kde_fixed_format() << ".\n"
     << "- `tb/tb.cpp`, `tb/record.h`: the testbench. It replays `tb/record.bin` (the CPU graph's run, " << to_string(o.numeric)
     << ") frame by frame and compares every output bit for bit.\n"
     << "- `region.json`: the region as data, as checked against the dataflow rules.\n"
     << "- `sim/`: mcpl's own `hls_stream.h` and `ap_fixed.h` for simulating without Vitis; Vitis uses its own.\n\n"
     << "The KDE is bandwidth h = " << run.bandwidth_px << " px, the outlier rejection " << (run.reject_outliers ? "on" : "off") << " (radius "
     << run.cluster_radius_px << " px): the host's configuration (`config`, s_axilite).\n\n"
     << "## Without Vitis\n\n    scripts/csim.sh " << o.out.string() << "                # C simulation (sequential, unbounded streams)\n"
     << "    scripts/csim.sh " << o.out.string() << " --concurrent   # every process a thread, streams at their depth, deadlock check\n\n"
     << "## With Vitis HLS (not run on the machines that wrote this)\n\n    cd " << o.out.string() << " && vitis_hls -f run_hls.tcl\n\n"
     << "runs C simulation, synthesis for " << o.part << " at " << o.clock_mhz << " MHz, co-simulation and the IP export.\n";
  return os.str();
}

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h) {
  const auto* b = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= b[i];
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

hw::Region lower_region(std::size_t estimate_depth) {
  hw::Region r;
  r.top = "mcpl_region";
  r.arguments.push_back({"config", "Config<number_t>", hw::Argument::Kind::config, 1, "", "config"});
  r.arguments.push_back({"points", "Points<number_t>", hw::Argument::Kind::memory_in, 1, "gmem_in", "points/{call}"});
  r.arguments.push_back({"result", "Result<number_t>", hw::Argument::Kind::memory_out, 1, "gmem_out", "result/{call}"});
  // The points come one a cycle; the stream holds a frame's, so read_points never waits on the KDE.
  r.streams.push_back({"count", "int32_t", 2, "gaze_alignment.out", 1, 0});
  r.streams.push_back({"pts", "GazePoint<number_t>", hr::kMaxPoints, "gaze_alignment.out", hr::kMaxPoints, 0});
  r.streams.push_back({"estimate", "Estimate<number_t>", static_cast<int>(estimate_depth), "noise_reduction.out", 1, 0});
  r.streams.push_back({"estimate_out", "Estimate<number_t>", 2, "proposals.out", 1, 0});
  r.streams.push_back({"boxes", "Proposals", 2, "proposals.out", 1, 0});
  r.processes.push_back({"read_points", "read_points<number_t>", {in("points"), out("count", 1), out("pts", hr::kMaxPoints)}});
  r.processes.push_back({"noise_reduction", "noise_reduction<number_t>", {in("config"), in("count", 1), in("pts", hr::kMaxPoints), out("estimate", 1)}});
  r.processes.push_back({"proposals", "proposals<number_t>", {in("config"), in("estimate", 1), out("estimate_out", 1), out("boxes", 1)}});
  r.processes.push_back({"write_result", "write_result<number_t>", {in("estimate_out", 1), in("boxes", 1), out("result")}});
  return r;
}

std::vector<std::string> lowering_mismatches(const hw::Region& r, const Graph& g) {
  std::vector<std::string> bad;
  const auto channel = [&](const std::string& port) -> const ChannelBase* {
    for (const auto& ch : g.channels())
      if (ch->out_port().full_name() == port) return ch.get();
    return nullptr;
  };
  const auto kind_of = [&](const std::string& name) -> std::string {
    for (const auto& p : g.processes())
      if (p->name() == name) return p->kind();
    return "";
  };
  for (const char* p : {"noise_reduction", "proposals"})
    if (kind_of(p) != p) bad.push_back(std::string("the graph has no process '") + p + "' of that kind");
  for (const hw::Stream& s : r.streams) {
    const ChannelBase* c = channel(s.origin);
    if (!c) {
      bad.push_back("stream '" + s.name + "' lowers '" + s.origin + "', which is no channel of the graph");
      continue;
    }
    // The stream between the two lowered processes is the CPU channel itself: the same depth.
    if (s.name == "estimate") {
      if (c->consumer().name() != "proposals") bad.push_back("stream 'estimate' lowers '" + s.origin + "', whose reader is '" + c->consumer().name() + "', not proposals");
      if (static_cast<std::size_t>(s.depth) != c->depth())
        bad.push_back("stream 'estimate' has depth " + std::to_string(s.depth) + ", the graph's channel '" + c->name() + "' " + std::to_string(c->depth()));
    }
  }
  return bad;
}

std::string bandwidth_problem(double h) {
  // kde_peak proves its radius R when n (k(R) + 2 e) is under the density at a point's own
  // pixel, at least exp(-0.25 / h^2) (the pixel is within half a pixel of the point on each
  // axis); n = kMaxPoints is the worst case, e the fixed format's tiny() (2^-17) with room.
  const double e = std::ldexp(1.0, -17);
  const double bound = std::exp(-0.25 / (h * h)) - 4 * e;
  const double r = hr::kMaxR, points = hr::kMaxPoints;
  const double kr = std::exp(-r * r / (2 * h * h));
  if (points * (kr + 4 * e) < bound) return "";
  std::ostringstream os;
  if (h < 1)
    os << "a bandwidth of " << h << " px is too narrow for the region: a point's own pixel may have a density of " << std::exp(-0.25 / (h * h))
       << ", within the fixed point's rounding, so no search radius proves the peak (the region has no full search to fall back on)";
  else
    os << "a bandwidth of " << h << " px is too wide for the region's search radius (" << hr::kMaxR << " px): the peak of " << hr::kMaxPoints
       << " points would not be proven, and the region has no full search to fall back on";
  return os.str();
}

void write_project(const PipelineOptions& run, const LowerOptions& o) {
  if (const std::string why = bandwidth_problem(run.bandwidth_px); !why.empty()) throw std::invalid_argument("lower: " + why);
  const hw::Region r = lower_region(run.depth);
  hw::require_dataflow(r);
  {  // the region is the CPU graph's, stream for channel
    PipelineOptions plain = run;
    plain.replicas.clear();
    PipelineResult unused;
    const Graph g = build_gaze_graph(plain, unused);
    if (const std::string why = kernel_problem(o.numeric, run.bandwidth_px, run.cluster_radius_px, unused.width, unused.height); !why.empty())
      throw std::invalid_argument("lower: " + why);
    hw::require_matching_graph(lowering_mismatches(r, g));
  }
  hw::ProjectFolder folder(o.out);
  folder.write("src/sizes.h", kSizesHeader);
  folder.write("src/mcpl_dataflow.h", hw::kDataflowHeader);
  folder.write("src/processes.h", kProcessesHeader);
  std::ostringstream top;
  hw::write_top(r, "processes.h", top);
  folder.write("src/region.cpp", top.str());
  folder.write("tb/record.h", hw::kRecordHeader);
  folder.write("tb/tb.cpp", testbench(r));
  hw::VitisScript v;
  v.project = "mcpl_gaze";
  v.part = o.part;
  v.clock_mhz = o.clock_mhz;
  v.numeric = to_string(o.numeric);
  v.define = o.numeric == KernelNumeric::double_ ? "-DMCPL_NUMERIC_DOUBLE" : o.numeric == KernelNumeric::float_ ? "-DMCPL_NUMERIC_FLOAT" : "";
  folder.write("run_hls.tcl", hw::vitis_tcl(v));
  folder.write("README.md", readme(r, o, run));
  folder.write("region.json", hw::region_json(r).dump(1) + "\n");
  folder.copy_trees(o.source_dir,
                    {{"nodes/vision/kernels/mcpl", "include/mcpl"},
                     {"nodes/numeric/include/mcpl", "include/mcpl"},
                     {"graphs/gaze/kernels/mcpl", "include/mcpl"},
                     {"hw/include", "sim"}},
                    {{"hw/sim/hls_sim.cpp", "sim/hls_sim.cpp"}});
  folder.commit();  // the old project stays until the new one is in place
}

RecordSummary record_run(PipelineOptions run, const fs::path& file, KernelNumeric numeric, const RunOptions& ro) {
  run.numeric = numeric;
  run.backbone.clear();  // the region's outputs come before the recognition
  run.weights.clear();
  std::mutex m;
  std::map<long, std::pair<Points<double>, Result<double>>> calls;
  run.record_kernels = [&](long frame, const Points<double>& in, const Result<double>& out) {
    std::lock_guard<std::mutex> lock(m);
    calls[frame] = {in, out};
  };
  PipelineResult res;
  Graph g = build_gaze_graph(run, res);
  const RunResult rr = mcpl::run(g, ro);
  if (!rr.ok()) throw DeadlockError(*rr.deadlock);
  hw::RecordWriter w(file);
  const int n = static_cast<int>(calls.size()), max_points = hr::kMaxPoints;
  w.put("calls", n);
  w.put("max_points", max_points);
  w.put("config", kernel_config(numeric, run.bandwidth_px, run.cluster_radius_px, run.reject_outliers, res.width, res.height));
  RecordSummary s;
  s.hash = 1469598103934665603ull;
  int call = 0;
  for (const auto& [frame, io] : calls) {
    ++call;
    const std::string k = std::to_string(call);
    w.put("frame/" + k, frame);
    w.put("points/" + k, io.first);
    w.put("result/" + k, io.second);
    s.hash = fnv1a(&io.second, sizeof io.second, s.hash);
    s.estimates += io.second.estimate.found;
  }
  w.close();
  s.calls = n;
  nlohmann::json manifest = {{"schema", "mcpl.record/1"}, {"graph", "gaze"}, {"numeric", to_string(numeric)}, {"format", numeric == KernelNumeric::fixed ? kde_fixed_format() : to_string(numeric)},
                             {"video", run.video.string()}, {"gaze", run.gaze.string()}, {"calls", n}, {"estimates", s.estimates},
                             {"entries", w.entries()}};
  io::write_file(file.string() + ".json", manifest.dump(1) + "\n");
  return s;
}

}  // namespace mcpl::gaze
