// The dataflow rules of Vitis HLS's canonical form on a Region, and the top function.
#include "mcpl/hw/dataflow.hpp"

#include <map>
#include <set>
#include <sstream>

namespace mcpl::hw {

namespace {

struct Access {
  std::vector<std::pair<std::size_t, const Port*>> writers, readers;  // (process index, port)
};

}  // namespace

std::vector<Violation> check_dataflow(const Region& r) {
  std::vector<Violation> v;
  std::map<std::string, const Stream*> streams;
  std::map<std::string, const Argument*> args;
  for (const Stream& s : r.streams) {
    if (!streams.emplace(s.name, &s).second || args.count(s.name)) v.push_back({"names", "stream '" + s.name + "' is declared twice"});
    if (s.depth < 1) v.push_back({"depth", "stream '" + s.name + "' has depth " + std::to_string(s.depth) + "; a stream holds at least 1 token"});
  }
  for (const Argument& a : r.arguments)
    if (!args.emplace(a.name, &a).second || streams.count(a.name)) v.push_back({"names", "argument '" + a.name + "' is declared twice"});

  std::map<std::string, Access> access;
  for (std::size_t i = 0; i < r.processes.size(); ++i) {
    const Process& p = r.processes[i];
    std::set<std::string> seen;
    for (const Port& port : p.ports) {
      if (!streams.count(port.name) && !args.count(port.name)) {
        v.push_back({"names", "process '" + p.name + "' uses '" + port.name + "', which is neither a stream nor an argument of the region"});
        continue;
      }
      if (!seen.insert(port.name).second) {
        v.push_back({"single-producer-consumer", "process '" + p.name + "' takes '" + port.name + "' twice"});
        continue;
      }
      Access& a = access[port.name];
      (port.dir == Port::Dir::out ? a.writers : a.readers).push_back({i, &port});
    }
  }

  for (const Stream& s : r.streams) {
    const Access& a = access[s.name];
    if (a.writers.size() != 1 || a.readers.size() != 1) {
      std::ostringstream m;
      m << "stream '" << s.name << "' has " << a.writers.size() << " producer(s) and " << a.readers.size() << " consumer(s); it needs one of each";
      for (const auto& [i, port] : a.writers) m << " (written by '" << r.processes[i].name << "')";
      for (const auto& [i, port] : a.readers) m << " (read by '" << r.processes[i].name << "')";
      v.push_back({"single-producer-consumer", m.str()});
      continue;
    }
    const auto& [wi, wp] = a.writers.front();
    const auto& [ri, rp] = a.readers.front();
    if (wi >= ri)
      v.push_back({"forward", "stream '" + s.name + "' runs from '" + r.processes[wi].name + "' back to '" + r.processes[ri].name +
                                  "', which is called before it: feedback inside the region (it belongs in the iteration memory, between calls)"});
    if (wp->tokens != rp->tokens)
      v.push_back({"static rates", "stream '" + s.name + "': '" + r.processes[wi].name + "' writes " + std::to_string(wp->tokens) + " token(s) a call, '" +
                                       r.processes[ri].name + "' reads " + std::to_string(rp->tokens)});
  }
  for (const Argument& arg : r.arguments) {
    const Access& a = access[arg.name];
    const std::size_t users = a.writers.size() + a.readers.size();
    switch (arg.kind) {
      case Argument::Kind::scalar:
      case Argument::Kind::config:
        if (!a.writers.empty()) v.push_back({"single-producer-consumer", "argument '" + arg.name + "' is an input; process '" + r.processes[a.writers.front().first].name + "' writes it"});
        break;
      case Argument::Kind::memory_in:
      case Argument::Kind::memory_out: {
        const bool in = arg.kind == Argument::Kind::memory_in;
        if (users != 1) {
          v.push_back({"single-producer-consumer", "memory '" + arg.name + "' is accessed by " + std::to_string(users) +
                                                       " processes; an array argument has one reading or one writing process"});
        } else if (in != a.writers.empty()) {
          v.push_back({"single-producer-consumer", "memory '" + arg.name + "' is " + (in ? "an input" : "an output") + " but process '" +
                                                       r.processes[(in ? a.writers : a.readers).front().first].name + (in ? "' writes it" : "' reads it")});
        }
        break;
      }
    }
  }
  return v;
}

void require_dataflow(const Region& r) {
  const std::vector<Violation> v = check_dataflow(r);
  if (v.empty()) return;
  std::ostringstream m;
  m << "the region '" << r.top << "' breaks the dataflow rules:";
  for (const Violation& x : v) m << "\n  " << x.rule << ": " << x.what;
  throw DataflowError(m.str());
}

std::string c_identifier(const std::string& name) {
  std::string out;
  for (char c : name) {
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_') out += c;
    else if (c == '/') out += "__";
    else if (out.empty() || out.back() != '_') out += '_';
  }
  if (out.empty() || (out[0] >= '0' && out[0] <= '9')) out = "p_" + out;
  return out;
}

std::string top_signature(const Region& r) {
  std::ostringstream os;
  os << "void " << r.top << "(";
  for (std::size_t i = 0; i < r.arguments.size(); ++i) {
    const Argument& a = r.arguments[i];
    os << (i ? ",\n    " : "\n    ");
    switch (a.kind) {
      case Argument::Kind::scalar: os << a.type << " " << a.name; break;
      case Argument::Kind::config: os << "const " << a.type << " " << a.name; break;
      case Argument::Kind::memory_in: os << "const " << a.type << " " << a.name << "[" << a.elements << "]"; break;
      case Argument::Kind::memory_out: os << a.type << " " << a.name << "[" << a.elements << "]"; break;
    }
  }
  os << ")";
  return os.str();
}

void require_matching_graph(const std::vector<std::string>& mismatches) {
  if (mismatches.empty()) return;
  std::string m = "lower: the region does not match the graph it lowers (a bug in the lowering; please report it):";
  for (const std::string& b : mismatches) m += "\n  " + b;
  throw std::logic_error(m);
}

void write_top(const Region& r, const std::string& processes_header, std::ostream& os) {
  os << "// Written by mcpl lower: the dataflow region (one call per iteration or frame). Do not edit; lower again.\n"
     << "#include \"" << processes_header << "\"\n\n";
  os << top_signature(r) << " {\n";
  for (const Argument& a : r.arguments) {
    if (a.kind == Argument::Kind::memory_in || a.kind == Argument::Kind::memory_out)
      os << "#pragma HLS INTERFACE m_axi port=" << a.name << " bundle=" << (a.bundle.empty() ? "gmem" : a.bundle) << " depth=" << a.elements
         << " offset=slave\n";
    os << "#pragma HLS INTERFACE s_axilite port=" << a.name << " bundle=control\n";
  }
  os << "#pragma HLS INTERFACE s_axilite port=return bundle=control\n"
     << "#pragma HLS DATAFLOW\n"
     << "  MCPL_DATAFLOW_BEGIN(" << r.top << ");\n";
  for (const Stream& s : r.streams) {
    os << "  hls::stream<" << s.type << ", " << s.depth << "> " << s.name << "(\"" << s.name << "\");";
    if (!s.origin.empty()) os << "  // " << s.origin;
    os << "\n#pragma HLS STREAM variable=" << s.name << " depth=" << s.depth << "\n";
  }
  for (const Process& p : r.processes) {
    os << "  MCPL_DATAFLOW_CALL(" << p.function;
    for (const Port& port : p.ports) os << ", " << port.name;
    os << ");\n";
  }
  os << "  MCPL_DATAFLOW_END;\n}\n";
}

}  // namespace mcpl::hw
