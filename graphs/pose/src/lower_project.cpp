// `mcpl lower`'s project: the region (lower_region.cpp) checked and written as a Vitis HLS
// project, with the kernels it calls, a testbench that replays a recorded CPU run, and the Tcl
// script for Vitis. Written into a temporary folder beside the target and renamed into place, so
// a failed lowering never leaves a half-written project that looks complete.
#include <fstream>
#include <sstream>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "mcpl/pose/lower.hpp"

namespace fs = std::filesystem;

namespace mcpl::pose {

namespace {

void write_file(const fs::path& f, const std::string& text) {
  fs::create_directories(f.parent_path());
  std::ofstream o(f, std::ios::binary);
  o << text;
  if (!o) throw std::runtime_error(f.string() + ": cannot write");
}

// The headers the project compiles against, from the source tree: (folder in the tree, folder
// in the project).
void copy_headers(const fs::path& src, const fs::path& out) {
  const std::pair<const char*, const char*> include[] = {
      {"nodes/geometry/kernels/mcpl", "include/mcpl"}, {"nodes/raster/kernels/mcpl", "include/mcpl"}, {"nodes/nbp/kernels/mcpl", "include/mcpl"},
      {"nodes/numeric/include/mcpl", "include/mcpl"},  {"graphs/pose/kernels/mcpl", "include/mcpl"}, {"hw/include", "sim"}};
  for (const auto& [from, to] : include) {
    const fs::path dir = src / from;
    if (!fs::is_directory(dir))
      throw std::runtime_error(dir.string() + ": not found; mcpl lower copies the kernels from the mcpl source tree (set MCPL_SOURCE_DIR to it)");
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      if (!e.is_regular_file()) continue;
      const fs::path target = out / to / fs::relative(e.path(), dir);
      fs::create_directories(target.parent_path());
      fs::copy_file(e.path(), target, fs::copy_options::overwrite_existing);
    }
  }
  for (const auto& [from, to] : {std::pair<const char*, const char*>{"runtime/include/mcpl/runtime/rng.hpp", "include/mcpl/runtime/rng.hpp"},
                                 {"hw/sim/hls_sim.cpp", "sim/hls_sim.cpp"}}) {
    fs::create_directories((out / to).parent_path());
    fs::copy_file(src / from, out / to, fs::copy_options::overwrite_existing);
  }
}

const char* kDataflowHeader = R"(// Written by mcpl lower. The dataflow region's three macros: for Vitis plain calls; in
// scripts/csim.sh our hls_stream.h (sim/) defines them for its two simulation modes.
#ifndef MCPL_DATAFLOW_H
#define MCPL_DATAFLOW_H
#include "hls_stream.h"
#ifndef MCPL_DATAFLOW_BEGIN
#define MCPL_DATAFLOW_BEGIN(name)
#define MCPL_DATAFLOW_CALL(fn, ...) fn(__VA_ARGS__)
#define MCPL_DATAFLOW_END
#endif
#endif
)";

const char* kRecordHeader = R"(// Written by mcpl lower: reads a recording of `mcpl run --record` (graphs/pose/src/record.cpp
// says the format) for the testbench.
#ifndef MCPL_TB_RECORD_H
#define MCPL_TB_RECORD_H
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <map>
#include <string>
#include <vector>

namespace mcpl_tb {

class Record {
 public:
  bool load(const char* path) {
    path_ = path;
    FILE* f = fopen(path, "rb");
    if (!f) {
      fprintf(stderr, "tb: %s: cannot read the recording (make it with: mcpl run ... --record %s)\n", path, path);
      return false;
    }
    char magic[8];
    bool ok = fread(magic, 1, 8, f) == 8 && memcmp(magic, "MCPLREC1", 8) == 0;
    while (ok) {
      uint32_t len = 0;
      if (fread(&len, sizeof len, 1, f) != 1) break;
      std::string name(len, '\0');
      uint64_t bytes = 0;
      ok = len < 4096 && fread(&name[0], 1, len, f) == len && fread(&bytes, sizeof bytes, 1, f) == 1;
      if (!ok) break;
      std::vector<char>& v = entries_[name];
      v.resize(bytes);
      ok = bytes == 0 || fread(&v[0], 1, bytes, f) == bytes;
    }
    fclose(f);
    if (!ok) fprintf(stderr, "tb: %s: not a complete mcpl recording\n", path);
    return ok;
  }
  static std::string at(const std::string& pattern, int call) {
    std::string s = pattern;
    const size_t i = s.find("{call}");
    if (i != std::string::npos) s.replace(i, 6, std::to_string(call));
    return s;
  }
  const std::vector<char>* find(const std::string& name) const {
    std::map<std::string, std::vector<char> >::const_iterator it = entries_.find(name);
    if (it == entries_.end()) {
      fprintf(stderr, "tb: %s: no entry '%s'\n", path_.c_str(), name.c_str());
      return 0;
    }
    return &it->second;
  }
  // An input memory: the entry's elements, the rest of the array zero.
  template <class T>
  bool memory(const std::string& name, std::vector<T>& out, size_t elements) const {
    const std::vector<char>* v = find(name);
    if (!v) return false;
    if (v->size() % sizeof(T) != 0 || v->size() > elements * sizeof(T)) {
      fprintf(stderr, "tb: entry '%s' has %zu bytes; the design holds %zu elements of %zu bytes\n", name.c_str(), v->size(), elements, sizeof(T));
      return false;
    }
    out.assign(elements, T());
    if (!v->empty()) memcpy(static_cast<void*>(&out[0]), &(*v)[0], v->size());
    return true;
  }
  template <class T>
  bool config(const std::string& name, T& out) const {
    const std::vector<char>* v = find(name);
    if (!v) return false;
    if (v->size() != sizeof(T)) {
      fprintf(stderr, "tb: entry '%s' has %zu bytes; the design's configuration has %zu\n", name.c_str(), v->size(), sizeof(T));
      return false;
    }
    memcpy(static_cast<void*>(&out), &(*v)[0], sizeof(T));
    return true;
  }
  // An output against its recording, bit for bit; prints the first difference.
  template <class T>
  bool same(const std::string& name, const std::vector<T>& got, int call, const char* argument) const {
    const std::vector<char>* v = find(name);
    if (!v) return false;
    if (v->size() != got.size() * sizeof(T)) {
      fprintf(stderr, "tb: call %d, %s: %zu bytes out, the recording '%s' has %zu\n", call, argument, got.size() * sizeof(T), name.c_str(), v->size());
      return false;
    }
    const char* a = reinterpret_cast<const char*>(&got[0]);
    for (size_t b = 0; b < v->size(); ++b) {
      if (a[b] == (*v)[b]) continue;
      const size_t element = b / sizeof(T), word = (b % sizeof(T)) / 8 * 8;
      double x = 0, y = 0;
      memcpy(&x, a + element * sizeof(T) + word, sizeof x);
      memcpy(&y, &(*v)[element * sizeof(T) + word], sizeof y);
      fprintf(stderr, "tb: first difference: call %d, %s[%zu], bytes %zu-%zu of %zu: %.17g here, %.17g recorded\n", call, argument, element, word,
              word + 7, sizeof(T), x, y);
      return false;
    }
    return true;
  }

 private:
  std::string path_;
  std::map<std::string, std::vector<char> > entries_;
};

}  // namespace mcpl_tb
#endif
)";

std::string kind_name(hw::Argument::Kind k) {
  switch (k) {
    case hw::Argument::Kind::scalar: return "scalar";
    case hw::Argument::Kind::config: return "config";
    case hw::Argument::Kind::memory_in: return "memory_in";
    case hw::Argument::Kind::memory_out: return "memory_out";
  }
  return "";
}

std::string top_declaration(const hw::Region& r) {
  std::ostringstream os;
  os << "void " << r.top << "(";
  for (std::size_t i = 0; i < r.arguments.size(); ++i) {
    const hw::Argument& a = r.arguments[i];
    os << (i ? ",\n    " : "\n    ");
    switch (a.kind) {
      case hw::Argument::Kind::scalar: os << a.type << " " << a.name; break;
      case hw::Argument::Kind::config: os << "const " << a.type << " " << a.name; break;
      case hw::Argument::Kind::memory_in: os << "const " << a.type << " " << a.name << "[" << a.elements << "]"; break;
      case hw::Argument::Kind::memory_out: os << a.type << " " << a.name << "[" << a.elements << "]"; break;
    }
  }
  os << ");\n";
  return os.str();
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
     << top_declaration(r) << "\n"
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
  const std::string define = o.numeric == Numeric::double_ ? " -DMCPL_NUMERIC_DOUBLE" : o.numeric == Numeric::float_ ? " -DMCPL_NUMERIC_FLOAT" : "";
  std::ostringstream os;
  os << "# Written by mcpl lower. With Vitis HLS: vitis_hls -f run_hls.tcl (from this folder).\n"
     << "# The testbench's recording is in " << to_string(o.numeric) << (define.empty() ? "" : "; the region is built in it too (" + define.substr(1) + ")")
     << ". Paths are made absolute: Vitis runs the testbench in the solution's folder.\n"
     << "set here [file normalize [file dirname [info script]]]\n"
     << "set cflags \"-std=c++14 -I$here/include -I$here/src" << define << "\"\n"
     << "open_project -reset mcpl_" << hw::c_identifier(p.model.name()) << "\n"
     << "set_top mcpl_region\n"
     << "add_files $here/src/region.cpp -cflags $cflags\n"
     << "add_files -tb $here/tb/tb.cpp -cflags $cflags\n"
     << "open_solution -reset solution1 -flow_target vivado\n"
     << "set_part {" << o.part << "}\n"
     << "create_clock -period " << 1000.0 / o.clock_mhz << " -name default\n"
     << "csim_design -argv $here/tb/record.bin\n"
     << "csynth_design\n"
     << "cosim_design -argv $here/tb/record.bin\n"
     << "export_design -format ip_catalog\n"
     << "exit\n";
  return os.str();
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

nlohmann::json region_json(const hw::Region& r) {
  nlohmann::json j = {{"schema", "mcpl.region/1"}, {"top", r.top}};
  for (const hw::Argument& a : r.arguments)
    j["arguments"].push_back({{"name", a.name}, {"type", a.type}, {"kind", kind_name(a.kind)}, {"elements", a.elements}, {"bundle", a.bundle}, {"record", a.record}});
  for (const hw::Stream& s : r.streams) j["streams"].push_back({{"name", s.name}, {"type", s.type}, {"depth", s.depth}, {"lowers", s.origin}, {"unrolled", s.unrolled}, {"preload", s.preload}});
  for (const hw::Process& p : r.processes) {
    nlohmann::json ports = nlohmann::json::array();
    for (const hw::Port& q : p.ports) ports.push_back({{"name", q.name}, {"dir", q.dir == hw::Port::Dir::in ? "in" : "out"}, {"tokens", q.tokens}});
    j["processes"].push_back({{"name", p.name}, {"function", p.function}, {"ports", ports}});
  }
  return j;
}

}  // namespace

void write_project(const Problem& p, const LowerOptions& o) {
  std::string processes;
  const hw::Region r = lower_region(p, &processes);
  hw::require_dataflow(r);
  {  // the region is the CPU graph's, stream for channel
    EstimateResult unused;
    const Graph g = build_graph(p, unused, {});
    const std::vector<std::string> bad = lowering_mismatches(r, g);
    if (!bad.empty()) {
      std::string m = "lower: the region does not match the graph it lowers (a bug in the lowering; please report it):";
      for (const std::string& b : bad) m += "\n  " + b;
      throw std::logic_error(m);
    }
  }
  const fs::path out = o.out;
  if (fs::exists(out) && !fs::is_directory(out)) throw std::runtime_error(out.string() + ": exists and is not a folder; choose another --out");
  if (fs::is_directory(out) && !fs::is_empty(out) && !fs::exists(out / "region.json"))
    throw std::runtime_error(out.string() + ": exists and is not a lowered project (no region.json); mcpl lower replaces only its own projects");
  const fs::path tmp = out.string() + ".partial-" + std::to_string(::getpid());
  fs::remove_all(tmp);
  try {
    write_file(tmp / "src/sizes.h", sizes_header(p));
    write_file(tmp / "src/mcpl_dataflow.h", kDataflowHeader);
    write_file(tmp / "src/processes.h", "// Written by mcpl lower: one function per process instance of the region.\n#ifndef MCPL_PROCESSES_H\n#define MCPL_PROCESSES_H\n"
                                        "#include \"mcpl_dataflow.h\"\n#include \"sizes.h\"\n#include \"mcpl/pose/region.hpp\"\n\n"
                                        "using namespace mcpl;\nnamespace hls_region = mcpl::pose::hls_region;\n\n" +
                                            processes + "#endif\n");
    std::ostringstream top;
    hw::write_top(r, "processes.h", top);
    write_file(tmp / "src/region.cpp", top.str());
    write_file(tmp / "tb/record.h", kRecordHeader);
    write_file(tmp / "tb/tb.cpp", testbench(r));
    write_file(tmp / "run_hls.tcl", tcl(p, o));
    write_file(tmp / "README.md", readme(p, r, o));
    write_file(tmp / "region.json", region_json(r).dump(1) + "\n");
    copy_headers(o.source_dir, tmp);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  // The old project stays until the new one is in place.
  const fs::path old = out.string() + ".old-" + std::to_string(::getpid());
  if (fs::exists(out)) fs::rename(out, old);
  fs::rename(tmp, out);
  std::error_code ec;
  fs::remove_all(old, ec);
}

}  // namespace mcpl::pose
