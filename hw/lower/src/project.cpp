// The graph-independent half of a lowered project (project.hpp): its folder, the shared headers,
// region.json, the Vitis script and the recording's writer.
#include "mcpl/hw/project.hpp"

#include <sstream>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

namespace fs = std::filesystem;

namespace mcpl::hw {

namespace {

std::string kind_name(Argument::Kind k) {
  switch (k) {
    case Argument::Kind::scalar: return "scalar";
    case Argument::Kind::config: return "config";
    case Argument::Kind::memory_in: return "memory_in";
    case Argument::Kind::memory_out: return "memory_out";
  }
  return "";
}


}  // namespace

const char* const kDataflowHeader = R"(// Written by mcpl lower. The dataflow region's three macros: for Vitis plain calls; in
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

const char* const kRecordHeader = R"(// Written by mcpl lower: reads the recording of a CPU run (hw/lower/include/mcpl/hw/project.hpp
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
      fprintf(stderr, "tb: %s: cannot read the recording (mcpl lower writes it)\n", path);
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

std::string top_declaration(const Region& r) { return top_signature(r) + ";\n"; }


nlohmann::json region_json(const Region& r) {
  nlohmann::json j = {{"schema", "mcpl.region/1"}, {"top", r.top}};
  for (const Argument& a : r.arguments)
    j["arguments"].push_back({{"name", a.name}, {"type", a.type}, {"kind", kind_name(a.kind)}, {"elements", a.elements}, {"bundle", a.bundle}, {"record", a.record}});
  for (const Stream& s : r.streams) j["streams"].push_back({{"name", s.name}, {"type", s.type}, {"depth", s.depth}, {"lowers", s.origin}, {"unrolled", s.unrolled}, {"preload", s.preload}});
  for (const Process& p : r.processes) {
    nlohmann::json ports = nlohmann::json::array();
    for (const Port& q : p.ports) ports.push_back({{"name", q.name}, {"dir", q.dir == Port::Dir::in ? "in" : "out"}, {"tokens", q.tokens}});
    j["processes"].push_back({{"name", p.name}, {"function", p.function}, {"ports", ports}});
  }
  return j;
}


ProjectFolder::ProjectFolder(fs::path out) : out_(std::move(out)) {
  if (fs::exists(out_) && !fs::is_directory(out_)) throw std::runtime_error(out_.string() + ": exists and is not a folder; choose another --out");
  if (fs::is_directory(out_) && !fs::is_empty(out_) && !fs::exists(out_ / "region.json"))
    throw std::runtime_error(out_.string() + ": exists and is not a lowered project (no region.json); mcpl lower replaces only its own projects");
  tmp_ = out_.string() + ".partial-" + std::to_string(::getpid());
  fs::remove_all(tmp_);
  fs::create_directories(tmp_);
}

ProjectFolder::~ProjectFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

void ProjectFolder::write(const fs::path& relative, const std::string& text) {
  const fs::path f = tmp_ / relative;
  fs::create_directories(f.parent_path());
  std::ofstream o(f, std::ios::binary);
  o << text;
  o.close();
  if (!o) throw std::runtime_error(f.string() + ": cannot write");
}

void ProjectFolder::copy_trees(const fs::path& source_dir, const std::vector<std::pair<std::string, std::string>>& trees,
                               const std::vector<std::pair<std::string, std::string>>& files) {
  for (const auto& [from, to] : trees) {
    const fs::path dir = source_dir / from;
    if (!fs::is_directory(dir))
      throw std::runtime_error(dir.string() + ": not found; mcpl lower copies the kernels from the mcpl source tree (set MCPL_SOURCE_DIR to it)");
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      if (!e.is_regular_file()) continue;
      const fs::path target = tmp_ / to / fs::relative(e.path(), dir);
      fs::create_directories(target.parent_path());
      fs::copy_file(e.path(), target, fs::copy_options::overwrite_existing);
    }
  }
  for (const auto& [from, to] : files) {
    if (!fs::is_regular_file(source_dir / from))
      throw std::runtime_error((source_dir / from).string() + ": not found; mcpl lower copies it from the mcpl source tree (set MCPL_SOURCE_DIR to it)");
    fs::create_directories((tmp_ / to).parent_path());
    fs::copy_file(source_dir / from, tmp_ / to, fs::copy_options::overwrite_existing);
  }
}

void ProjectFolder::commit() {
  const fs::path old = out_.string() + ".old-" + std::to_string(::getpid());
  if (fs::exists(out_)) fs::rename(out_, old);
  fs::rename(tmp_, out_);
  committed_ = true;
  std::error_code ec;
  fs::remove_all(old, ec);
}

std::string vitis_tcl(const VitisScript& s) {
  std::ostringstream os;
  os << "# Written by mcpl lower. With Vitis HLS: vitis_hls -f run_hls.tcl (from this folder).\n"
     << "# The testbench's recording is in " << s.numeric << (s.define.empty() ? "" : "; the region is built in it too (" + s.define + ")")
     << ". Paths are made absolute: Vitis runs the testbench in the solution's folder.\n"
     << "set here [file normalize [file dirname [info script]]]\n"
     << "set cflags \"-std=c++14 -I$here/include -I$here/src" << (s.define.empty() ? "" : " " + s.define) << "\"\n"
     << "open_project -reset " << s.project << "\n"
     << "set_top mcpl_region\n"
     << "add_files $here/src/region.cpp -cflags $cflags\n"
     << "add_files -tb $here/tb/tb.cpp -cflags $cflags\n"
     << "open_solution -reset solution1 -flow_target vivado\n"
     << "set_part {" << s.part << "}\n"
     << "create_clock -period " << 1000.0 / s.clock_mhz << " -name default\n"
     << "csim_design -argv $here/tb/record.bin\n"
     << "csynth_design\n"
     << "cosim_design -argv $here/tb/record.bin\n"
     << "export_design -format ip_catalog\n"
     << "exit\n";
  return os.str();
}

namespace {
// ".<name>.part-<pid>" beside the file (appended piece by piece: GCC 12 warns falsely,
// -Wrestrict, on a chain of operator+ here).
fs::path temporary_beside(const fs::path& file) {
  std::string name = ".";
  name += file.filename().string();
  name += ".part-";
  name += std::to_string(::getpid());
  return file.parent_path() / name;
}
}  // namespace

// Written under a temporary beside the file and renamed by close(): an interrupted or failed
// recording never leaves a truncated one that looks whole.
RecordWriter::RecordWriter(const fs::path& file) : file_(file), tmp_(temporary_beside(file)), out_(tmp_, std::ios::binary) {
  if (!out_) throw std::runtime_error(file.string() + ": cannot write the recording");
  out_.write("MCPLREC1", 8);
}

RecordWriter::~RecordWriter() {
  if (closed_) return;
  out_.close();
  std::error_code ec;
  fs::remove(tmp_, ec);
}

void RecordWriter::put_bytes(const std::string& name, const char* data, std::uint64_t bytes) {
  const auto len = static_cast<std::uint32_t>(name.size());
  out_.write(reinterpret_cast<const char*>(&len), sizeof len);
  out_.write(name.data(), static_cast<std::streamsize>(name.size()));
  out_.write(reinterpret_cast<const char*>(&bytes), sizeof bytes);
  if (bytes) out_.write(data, static_cast<std::streamsize>(bytes));
  entries_.push_back({{"name", name}, {"bytes", bytes}});
}

void RecordWriter::close() {
  out_.close();
  if (!out_) throw std::runtime_error(file_.string() + ": writing the recording failed");
  std::error_code ec;
  fs::rename(tmp_, file_, ec);
  if (ec) throw std::runtime_error(file_.string() + ": cannot write the recording: " + ec.message());
  closed_ = true;
}

}  // namespace mcpl::hw
