// `mcpl lower`'s project: the region (lower_region.cpp) checked and written as a Vitis HLS
// project, with the kernels it calls, a testbench that replays a recorded CPU run, and the Tcl
// script for Vitis. Written into a temporary folder beside the target and renamed into place, so
// a failed lowering never leaves a half-written project that looks complete.
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "mcpl/hw/project.hpp"
#include "mcpl/pose/lower.hpp"

namespace fs = std::filesystem;

namespace mcpl::pose {

namespace {

// The headers the project compiles against, from the source tree: (folder in the tree, folder
// in the project), then single files.
void copy_headers(hw::ProjectFolder& folder, const fs::path& src) {
  folder.copy_trees(src,
                    {{"nodes/geometry/kernels/mcpl", "include/mcpl"},
                     {"nodes/raster/kernels/mcpl", "include/mcpl"},
                     {"nodes/nbp/kernels/mcpl", "include/mcpl"},
                     {"nodes/numeric/include/mcpl", "include/mcpl"},
                     {"graphs/pose/kernels/mcpl", "include/mcpl"},
                     {"hw/include", "sim"}},
                    {{"runtime/include/mcpl/runtime/rng.hpp", "include/mcpl/runtime/rng.hpp"}, {"hw/sim/hls_sim.cpp", "sim/hls_sim.cpp"}});
}

std::string sizes_header(const Problem& p) {
  const std::map<std::string, std::string> f = design_formats(p);
  std::ostringstream os;
  os << "// Written by mcpl lower: the design's static sizes and number formats.\n#ifndef MCPL_SIZES_H\n#define MCPL_SIZES_H\n#include <stdint.h>\n\n"
     << "#include \"ap_fixed.h\"\n#include \"mcpl/pose/numbers.hpp\"\n\n"
     << "// The formats per role: synth.yaml's number_formats. scripts/csim.sh builds the recording's\n"
     << "// instead when it was made in double or float (MCPL_NUMERIC_DOUBLE, MCPL_NUMERIC_FLOAT).\n"
     << "#if defined(MCPL_NUMERIC_DOUBLE)\ntypedef mcpl::pose::UniformNumbers<double> numbers_t;\n"
     << "#elif defined(MCPL_NUMERIC_FLOAT)\ntypedef mcpl::pose::UniformNumbers<float> numbers_t;\n#else\n"
     << "typedef mcpl::pose::Numbers<" << f.at("pose") << ", " << f.at("weight") << ", " << f.at("coord") << ", " << f.at("screen") << ", " << f.at("depth")
     << " > numbers_t;  // pose, weight, coord, screen, depth\n#endif\n"
     << "typedef numbers_t::pose pose_t;\ntypedef numbers_t::weight weight_t;\ntypedef numbers_t::raster::coord coord_t;\n"
     << "typedef numbers_t::raster::screen screen_t;\ntypedef numbers_t::raster::depth depth_t;\n\n"
     << "static const int kM = " << p.particles() << ";  // particles per message\n"
     << "static const int kW = " << p.design.synth.raster_memory << ";  // the raster-core window's side\n";
  for (std::size_t n = 0; n < p.nodes.size(); ++n)
    os << "static const int kV_n" << n << " = " << p.nodes[n].unary->vertices.size() << ", kT_n" << n << " = " << p.nodes[n].unary->triangles.size()
       << ";  // " << p.nodes[n].name << ": vertices, triangles\n";
  os << "#endif\n";
  return os.str();
}

// The type a recording holds for an argument of type `t`: the same in double.
std::string record_type(std::string t) {
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"numbers_t", "D"}, {"pose_t", "double"}, {"weight_t", "double"},
                                 {"coord_t", "double"}, {"screen_t", "double"}, {"depth_t", "double"}})
    for (std::size_t i = t.find(from); i != std::string::npos; i = t.find(from, i + to.size())) t.replace(i, from.size(), to);
  return t;
}

std::string testbench(const hw::Region& r) {
  std::ostringstream os;
  os << "// Written by mcpl lower: replays a recorded CPU run through the region, call by call (each fed\n"
     << "// the recorded inputs), and compares every output with the recording bit for bit. The recording\n"
     << "// holds every number as a double, exact for the design's formats; the testbench converts them.\n"
     << "//   tb [RECORD]   default tb/record.bin\n"
     << "#include <stdio.h>\n\n#include \"hls_stream.h\"\n#include \"mcpl/pose/region_types.hpp\"\n#include \"record.h\"\n#include \"sizes.h\"\n\n"
     << "using namespace mcpl;\nnamespace hls_region = mcpl::pose::hls_region;\ntypedef mcpl::pose::UniformNumbers<double> D;\n\n"
     << hw::top_declaration(r) << "\n"
     << "// A recorded array in the design's formats.\ntemplate <class T, class R>\nstatic bool load(const mcpl_tb::Record& rec, const std::string& name, "
        "std::vector<T>& out, size_t elements) {\n  std::vector<R> raw;\n  if (!rec.memory(name, raw, elements)) return false;\n  out.resize(elements);\n"
        "  for (size_t i = 0; i < elements; ++i) hls_region::assign(out[i], raw[i]);\n  return true;\n}\n"
     << "template <class R, class T>\nstatic bool same(const mcpl_tb::Record& rec, const std::string& name, const std::vector<T>& got, int call, "
        "const char* argument) {\n  std::vector<R> back(got.size());\n  for (size_t i = 0; i < got.size(); ++i) hls_region::assign(back[i], got[i]);\n"
        "  return rec.same(name, back, call, argument);\n}\n\n"
     << "int main(int argc, char** argv) {\n"
     << "  const char* path = argc > 1 ? argv[1] : \"tb/record.bin\";\n  mcpl_tb::Record rec;\n  if (!rec.load(path)) return 1;\n"
     << "  uint64_t seed = 0;\n  int calls = 0, particles = 0;\n"
     << "  if (!rec.config(\"seed\", seed) || !rec.config(\"calls\", calls) || !rec.config(\"particles\", particles)) return 1;\n"
     << "  if (particles != kM) {\n    fprintf(stderr, \"tb: %s has %d particles a message; the design was lowered for %d\\n\", path, particles, kM);\n    return 1;\n  }\n"
     << "  long compared = 0;\n"
     << "  for (int call = 1; call <= calls; ++call) {\n";
  for (const hw::Argument& a : r.arguments) {
    if (a.kind == hw::Argument::Kind::scalar) continue;
    const std::string name = "mcpl_tb::Record::at(\"" + a.record + "\", call)";
    if (a.kind == hw::Argument::Kind::config) {
      os << "    " << record_type(a.type) << " " << a.name << "_raw;\n    if (!rec.config(" << name << ", " << a.name << "_raw)) return 1;\n"
         << "    const " << a.type << " " << a.name << " = hls_region::converted<" << a.type << " >(" << a.name << "_raw);\n";
    } else if (a.kind == hw::Argument::Kind::memory_in) {
      os << "    std::vector<" << a.type << " > " << a.name << ";\n    if (!load<" << a.type << ", " << record_type(a.type) << " >(rec, " << name << ", " << a.name
         << ", " << a.elements << ")) return 1;\n";
    } else {
      os << "    std::vector<" << a.type << " > " << a.name << "(" << a.elements << ");\n";
    }
  }
  os << "    " << r.top << "(";
  for (std::size_t i = 0; i < r.arguments.size(); ++i) {
    const hw::Argument& a = r.arguments[i];
    os << (i ? ", " : "");
    if (a.name == "iteration") os << "call";
    else if (a.kind == hw::Argument::Kind::scalar || a.kind == hw::Argument::Kind::config) os << a.name;
    else os << "&" << a.name << "[0]";
  }
  os << ");\n";
  for (const hw::Argument& a : r.arguments)
    if (a.kind == hw::Argument::Kind::memory_out)
      os << "    if (!same<" << record_type(a.type) << " >(rec, mcpl_tb::Record::at(\"" << a.record << "\", call), " << a.name << ", call, \"" << a.name
         << "\")) return 1;\n    compared += " << a.elements << ";\n";
  os << "#ifdef MCPL_HLS_SIM\n    if (mcpl_hls_sim::leftover_streams() > 0) {\n      fprintf(stderr, \"tb: call %d left data in %d stream(s)\\n\", call, mcpl_hls_sim::leftover_streams());\n"
     << "      return 1;\n    }\n#endif\n"
     << "    printf(\"tb: call %d of %d: every output as recorded\\n\", call, calls);\n    fflush(stdout);\n  }\n"
     << "  printf(\"tb: PASS: %d calls, %ld output elements equal to the CPU run's bit for bit\\n\", calls, compared);\n  return 0;\n}\n";
  return os.str();
}

std::string tcl(const Problem& p, const LowerOptions& o) {
  // The recording's formats, as scripts/csim.sh builds them (sizes.h: fixed is the default).
  hw::VitisScript v;
  v.project = "mcpl_" + hw::c_identifier(p.model.name());
  v.part = o.part;
  v.clock_mhz = o.clock_mhz;
  v.numeric = to_string(o.numeric);
  v.define = o.numeric == Numeric::double_ ? "-DMCPL_NUMERIC_DOUBLE" : o.numeric == Numeric::float_ ? "-DMCPL_NUMERIC_FLOAT" : "";
  return hw::vitis_tcl(v);
}

std::string readme(const Problem& p, const hw::Region& r, const LowerOptions& o) {
  std::ostringstream os;
  os << "# " << p.model.name() << ": " << to_string(p.design.synth.algorithm) << " lowered to Vitis HLS\n\n"
     << "Written by `mcpl lower` from `" << p.synth_file.string() << "` and `" << p.runtime_file.string() << "`. Do not edit: lower again.\n\n"
     << "- `src/region.cpp`: the top function `mcpl_region`, one call of the region = one iteration: " << r.processes.size() << " processes, "
     << r.streams.size() << " streams (`#pragma HLS STREAM depth=` from synth.yaml), " << r.arguments.size() << " ports (m_axi memories, s_axilite configuration).\n"
     << "- `src/processes.h`: one function per process instance, calling the kernels in `include/mcpl/`.\n"
     << "- `src/sizes.h`: the static sizes (particles, window, meshes) and the number type.\n"
     << "- `tb/tb.cpp`, `tb/record.h`: the testbench. It replays `tb/record.bin` (a CPU run, `mcpl run ... --record tb/record.bin`) call by call and compares every output bit for bit.\n"
     << "- `region.json`: the region as data (processes, streams, ports), as checked against the dataflow rules.\n"
     << "- `sim/`: mcpl's own `hls_stream.h` and `ap_fixed.h` for simulating without Vitis; Vitis uses its own.\n\n"
     << "The iteration memory (beliefs, previous messages, estimates) lives outside the region: the host passes the arrays of\n"
     << "iteration n - 1 and receives those of iteration n (ping-pong); `seed` and `iteration` are scalars.\n\n"
     << "## Without Vitis\n\n    scripts/csim.sh " << o.out.string() << "                # C simulation (sequential, unbounded streams)\n"
     << "    scripts/csim.sh " << o.out.string() << " --concurrent   # every process a thread, streams at their depth, deadlock check\n\n"
     << "## With Vitis HLS (not run on the machines that wrote this)\n\n    cd " << o.out.string() << " && vitis_hls -f run_hls.tcl\n\n"
     << "runs C simulation, synthesis for " << o.part << " at " << o.clock_mhz << " MHz, co-simulation and the IP export.\n";
  return os.str();
}

}  // namespace

void write_project(const Problem& p, const LowerOptions& o) {
  std::string processes;
  const hw::Region r = lower_region(p, &processes);
  hw::require_dataflow(r);
  {  // the region is the CPU graph's, stream for channel
    EstimateResult unused;
    const Graph g = build_graph(p, unused, {});
    hw::require_matching_graph(lowering_mismatches(r, g));
  }
  hw::ProjectFolder folder(o.out);
  folder.write("src/sizes.h", sizes_header(p));
  folder.write("src/mcpl_dataflow.h", hw::kDataflowHeader);
  folder.write("src/processes.h", "// Written by mcpl lower: one function per process instance of the region.\n#ifndef MCPL_PROCESSES_H\n#define MCPL_PROCESSES_H\n"
                                  "#include \"mcpl_dataflow.h\"\n#include \"sizes.h\"\n#include \"mcpl/pose/region.hpp\"\n\n"
                                  "using namespace mcpl;\nnamespace hls_region = mcpl::pose::hls_region;\n\n" +
                                      processes + "#endif\n");
  std::ostringstream top;
  hw::write_top(r, "processes.h", top);
  folder.write("src/region.cpp", top.str());
  folder.write("tb/record.h", hw::kRecordHeader);
  folder.write("tb/tb.cpp", testbench(r));
  folder.write("run_hls.tcl", tcl(p, o));
  folder.write("README.md", readme(p, r, o));
  folder.write("region.json", hw::region_json(r).dump(1) + "\n");
  copy_headers(folder, o.source_dir);
  folder.commit();  // the old project stays until the new one is in place
}

}  // namespace mcpl::pose
