#include "mcpl/runtime/profile.hpp"

#include "format.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <map>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace mcpl {

using nlohmann::json;

const ChannelProfile& Profile::channel(const std::string& name) const {
  for (const auto& c : channels)
    if (c.name == name) return c;
  throw std::out_of_range("profile has no channel '" + name + "'");
}

const ProcessProfile& Profile::process(const std::string& name) const {
  for (const auto& p : processes)
    if (p.name == name) return p;
  throw std::out_of_range("profile has no process '" + name + "'");
}

void Profile::write_json(std::ostream& os) const {
  json j;
  j["schema"] = "mcpl.profile/1";
  j["graph"] = graph;
  j["executor"] = executor;
  j["threads"] = threads;
  j["wall_ns"] = wall_ns;
  j["channels"] = json::array();
  for (const auto& c : channels) {
    j["channels"].push_back({{"name", c.name},
                             {"producer", c.producer},
                             {"consumer", c.consumer},
                             {"type", c.type},
                             {"depth", c.depth},
                             {"initial_depth", c.initial_depth},
                             {"tokens", c.tokens},
                             {"high_water", c.high_water},
                             {"mean_occupancy", c.mean_occupancy},
                             {"full_wait_ns", c.full_wait_ns},
                             {"empty_wait_ns", c.empty_wait_ns},
                             {"full_waits", c.full_waits},
                             {"empty_waits", c.empty_waits},
                             {"full_share", c.full_share},
                             {"empty_share", c.empty_share}});
  }
  j["processes"] = json::array();
  for (const auto& p : processes) {
    j["processes"].push_back({{"name", p.name},
                              {"kind", p.kind},
                              {"work_ns", p.work_ns},
                              {"wait_in_ns", p.wait_in_ns},
                              {"wait_out_ns", p.wait_out_ns},
                              {"ready_ns", p.ready_ns},
                              {"slices", p.slices},
                              {"work_share", p.work_share},
                              {"wait_in_share", p.wait_in_share},
                              {"wait_out_share", p.wait_out_share}});
  }
  os << j.dump(2) << "\n";
}

std::string Profile::to_json() const {
  std::ostringstream os;
  write_json(os);
  return os.str();
}

namespace {
using detail::ms;
using detail::pct;
}  // namespace

std::string Profile::to_text() const {
  std::ostringstream o;
  o << "graph '" << graph << "' on " << executor << " (" << threads << (threads == 1 ? " thread" : " threads")
    << "), wall " << ms(wall_ns) << " ms\n\n";
  std::size_t w = 7;
  for (const auto& p : processes) w = std::max(w, p.name.size());
  o << std::left << std::setw(static_cast<int>(w)) << "process" << "   work  wait-in wait-out   slices\n";
  for (const auto& p : processes)
    o << std::left << std::setw(static_cast<int>(w)) << p.name << " " << pct(p.work_share) << "   " << pct(p.wait_in_share) << "   "
      << pct(p.wait_out_share) << " " << std::right << std::setw(8) << p.slices << "\n";
  std::size_t cw = 7;
  for (const auto& c : channels) cw = std::max(cw, c.name.size());
  o << "\n" << std::left << std::setw(static_cast<int>(cw)) << "channel"
    << " depth    tokens   max  mean-occ   full  empty  prod-stall-ms  cons-stall-ms\n";
  for (const auto& c : channels) {
    char line[256];
    std::snprintf(line, sizeof line, " %5zu %9llu %5zu %9.2f %s %s %14s %14s", c.depth, static_cast<unsigned long long>(c.tokens),
                  c.high_water, c.mean_occupancy, pct(c.full_share).c_str(), pct(c.empty_share).c_str(), ms(c.full_wait_ns).c_str(),
                  ms(c.empty_wait_ns).c_str());
    o << std::left << std::setw(static_cast<int>(cw)) << c.name << line << "\n";
  }
  return o.str();
}

namespace {
// Interpolates white -> colour by share (clamped), as a Graphviz "#rrggbb".
std::string shade(double share, int r, int g, int b) {
  const double s = std::clamp(share, 0.0, 1.0);
  auto mixc = [&](int c) { return static_cast<int>(std::lround(200.0 * (1 - s) + c * s)); };
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", mixc(r), mixc(g), mixc(b));
  return buf;
}
std::string dot_escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '"' || ch == '\\') o += '\\';
    o += ch;
  }
  return o;
}
}  // namespace

namespace {
std::string flat_dot(const Profile& prof) {
  std::ostringstream o;
  o << "digraph \"" << dot_escape(prof.graph) << "\" {\n"
    << "  rankdir=LR;\n  node [shape=box, style=\"rounded,filled\", fontname=\"Helvetica\", fontsize=10];\n"
    << "  edge [fontname=\"Helvetica\", fontsize=9];\n"
    << "  label=\"" << dot_escape(prof.graph) << " on " << prof.executor << ", wall " << ms(prof.wall_ns)
    << " ms; edge colour: red = producer stalled on FULL, blue = consumer starved on EMPTY\";\n";
  for (const auto& p : prof.processes) {
    char lab[320];
    const std::string title = p.kind == p.name ? dot_escape(p.name) : dot_escape(p.name) + "\\n(" + dot_escape(p.kind) + ")";
    std::snprintf(lab, sizeof lab, "%s\\nwork %.0f%%  in %.0f%%  out %.0f%%", title.c_str(), 100 * p.work_share,
                  100 * p.wait_in_share, 100 * p.wait_out_share);
    o << "  \"" << dot_escape(p.name) << "\" [label=\"" << lab << "\", fillcolor=\"" << shade(p.work_share, 255, 200, 80)
      << "\"];\n";
  }
  for (const auto& c : prof.channels) {
    const bool full = c.full_share >= c.empty_share;
    const double s = full ? c.full_share : c.empty_share;
    const std::string colour = full ? shade(s, 220, 30, 30) : shade(s, 30, 60, 220);
    char lab[256];
    std::snprintf(lab, sizeof lab, "d=%zu  n=%llu\\nmax %zu  mean %.2f\\nfull %.0f%%  empty %.0f%%", c.depth,
                  static_cast<unsigned long long>(c.tokens), c.high_water, c.mean_occupancy, 100 * c.full_share, 100 * c.empty_share);
    o << "  \"" << dot_escape(c.producer) << "\" -> \"" << dot_escape(c.consumer) << "\" [label=\"" << lab << "\", color=\""
      << colour << "\", penwidth=" << 1.0 + 4.0 * std::clamp(s, 0.0, 1.0) << ", tooltip=\"" << dot_escape(c.name) << "\"];\n";
  }
  o << "}\n";
  return o.str();
}

std::string clustered_dot(const Profile& prof) {
  // Each process drawn as its group (a replicated stage of more than one replica) or itself.
  std::map<std::string, const ProcessGroup*> group_of;
  for (const ProcessGroup& g : prof.groups) {
    if (g.replicas.size() < 2) continue;
    for (const std::string& r : g.replicas) group_of[r] = &g;
    if (!g.distribute.empty()) group_of[g.distribute] = &g;
    if (!g.collect.empty()) group_of[g.collect] = &g;
  }
  const auto node_of = [&](const std::string& p) { return group_of.count(p) ? group_of.at(p)->name : p; };
  struct Node {
    std::string label, cluster, kind;  // label: a single process's
    const ProcessGroup* group = nullptr;
    double work = 0;                    // a group's: the mean over its replicas
  };
  std::map<std::string, Node> nodes;
  std::vector<std::string> order;
  for (const auto& p : prof.processes) {
    const std::string n = node_of(p.name);
    if (!nodes.count(n)) order.push_back(n);
    Node& node = nodes[n];
    if (node.cluster.empty()) node.cluster = p.cluster;
    if (group_of.count(p.name)) {
      const ProcessGroup& g = *group_of.at(p.name);
      node.group = &g;
      if (std::find(g.replicas.begin(), g.replicas.end(), p.name) != g.replicas.end()) {
        node.work += p.work_share / static_cast<double>(g.replicas.size());
        node.kind = p.kind;
      }
    } else {
      node.work = p.work_share;
      char lab[320];
      const std::string title = p.kind == p.name ? dot_escape(p.name) : dot_escape(p.name) + "\\n(" + dot_escape(p.kind) + ")";
      std::snprintf(lab, sizeof lab, "%s\\nwork %.0f%%  in %.0f%%  out %.0f%%", title.c_str(), 100 * p.work_share, 100 * p.wait_in_share,
                    100 * p.wait_out_share);
      node.label = lab;
    }
  }
  struct Edge {
    std::uint64_t tokens = 0;
    std::size_t channels = 0, depth_lo = SIZE_MAX, depth_hi = 0;
    double full = 0, empty = 0;
  };
  std::map<std::pair<std::string, std::string>, Edge> edges;
  for (const auto& c : prof.channels) {
    const std::string a = node_of(c.producer), b = node_of(c.consumer);
    if (a == b) continue;  // inside a replicated stage
    Edge& e = edges[{a, b}];
    e.tokens += c.tokens;
    ++e.channels;
    e.depth_lo = std::min(e.depth_lo, c.depth);
    e.depth_hi = std::max(e.depth_hi, c.depth);
    e.full = std::max(e.full, c.full_share);
    e.empty = std::max(e.empty, c.empty_share);
  }
  std::ostringstream o;
  o << "digraph \"" << dot_escape(prof.graph) << "\" {\n"
    << "  rankdir=LR;\n  compound=true;\n  node [shape=box, style=\"rounded,filled\", fontname=\"Helvetica\", fontsize=10];\n"
    << "  edge [fontname=\"Helvetica\", fontsize=9];\n"
    << "  label=\"" << dot_escape(prof.graph) << " on " << prof.executor << ", wall " << ms(prof.wall_ns)
    << " ms; a box per message stream, a node per replicated stage (x replicas); edge colour: red = producer stalled on FULL, "
       "blue = consumer starved on EMPTY (the worst channel of the edge)\";\n";
  std::map<std::string, std::vector<std::string>> by_cluster;
  for (const std::string& n : order) by_cluster[nodes[n].cluster].push_back(n);
  int k = 0;
  for (const auto& [cluster, members] : by_cluster) {
    const bool boxed = !cluster.empty();
    if (boxed)
      o << "  subgraph \"cluster_" << k++ << "\" {\n    label=\"" << dot_escape(cluster) << "\";\n    style=\"rounded\";\n    color=\"#888888\";\n";
    for (const std::string& n : members) {
      const Node& node = nodes[n];
      std::string label = node.label;
      // Inside its cluster's box a name needs no repeat of the cluster's.
      const std::string prefix = dot_escape(cluster) + "/";
      if (boxed && label.rfind(prefix, 0) == 0) label.erase(0, prefix.size());
      if (node.group) {
        char lab[320];
        std::string name = dot_escape(node.group->name);
        if (boxed && name.rfind(prefix, 0) == 0) name.erase(0, prefix.size());
        std::snprintf(lab, sizeof lab, "%s\\nx %zu (%s)\\nwork %.0f%% each", name.c_str(), node.group->replicas.size(),
                      dot_escape(node.kind).c_str(), 100 * node.work);
        label = lab;
      }
      o << (boxed ? "    " : "  ") << "\"" << dot_escape(n) << "\" [label=\"" << label << "\", fillcolor=\"" << shade(node.work, 255, 200, 80) << "\"];\n";
    }
    if (boxed) o << "  }\n";
  }
  for (const auto& [ends, e] : edges) {
    const bool full = e.full >= e.empty;
    const double s = full ? e.full : e.empty;
    const std::string colour = full ? shade(s, 220, 30, 30) : shade(s, 30, 60, 220);
    char lab[200];
    if (e.channels == 1)
      std::snprintf(lab, sizeof lab, "d=%zu  n=%llu\\nfull %.0f%%  empty %.0f%%", e.depth_lo, static_cast<unsigned long long>(e.tokens), 100 * e.full,
                    100 * e.empty);
    else
      std::snprintf(lab, sizeof lab, "%zu channels, d=%zu-%zu  n=%llu\\nfull %.0f%%  empty %.0f%%", e.channels, e.depth_lo, e.depth_hi,
                    static_cast<unsigned long long>(e.tokens), 100 * e.full, 100 * e.empty);
    o << "  \"" << dot_escape(ends.first) << "\" -> \"" << dot_escape(ends.second) << "\" [label=\"" << lab << "\", color=\"" << colour
      << "\", penwidth=" << 1.0 + 4.0 * std::clamp(s, 0.0, 1.0) << "];\n";
  }
  o << "}\n";
  return o.str();
}

}  // namespace

std::string Profile::to_dot(bool full) const { return full ? flat_dot(*this) : clustered_dot(*this); }

void Trace::write_chrome(std::ostream& os) const {
  // Written by hand, not through a JSON DOM: traces reach hundreds of thousands of events.
  auto str = [](const std::string& s) {
    std::string o = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') o += '\\';
      if (static_cast<unsigned char>(c) < 0x20) continue;
      o += c;
    }
    return o + "\"";
  };
  os << "{\"displayTimeUnit\":\"ns\",\"otherData\":{\"generator\":\"mcpl\",\"truncated\":" << (truncated ? "true" : "false")
     << ",\"event_cap\":" << cap << "},\n\"traceEvents\":[\n";
  os << "{\"name\":\"process_name\",\"ph\":\"M\",\"pid\":1,\"args\":{\"name\":\"mcpl graph\"}}";
  for (std::size_t i = 0; i < process_names.size(); ++i) {
    os << ",\n{\"name\":\"thread_name\",\"ph\":\"M\",\"pid\":1,\"tid\":" << i + 1 << ",\"args\":{\"name\":" << str(process_names[i])
       << "}}";
    os << ",\n{\"name\":\"thread_sort_index\",\"ph\":\"M\",\"pid\":1,\"tid\":" << i + 1 << ",\"args\":{\"sort_index\":" << i << "}}";
  }
  // Microseconds with exactly three decimals, from integer nanoseconds: slices that touch
  // stay touching (Perfetto rejects overlapping slices on one track).
  auto us = [](std::uint64_t ns) {
    char b[32];
    std::snprintf(b, sizeof b, "%llu.%03llu", static_cast<unsigned long long>(ns / 1000), static_cast<unsigned long long>(ns % 1000));
    return std::string(b);
  };
  static const char* const kinds[] = {"work", "wait in", "wait out"};
  for (const auto& s : slices) {
    const std::uint64_t end = std::max(s.end_ns, s.begin_ns);
    os << ",\n{\"name\":\"" << kinds[s.kind] << "\",\"cat\":\"" << (s.kind == 0 ? "work" : "stall") << "\",\"ph\":\"X\",\"pid\":1,\"tid\":"
       << s.process + 1 << ",\"ts\":" << us(s.begin_ns) << ",\"dur\":" << us(end - s.begin_ns);
    if (s.channel >= 0) os << ",\"args\":{\"channel\":" << str(channel_names[static_cast<std::size_t>(s.channel)]) << "}";
    os << "}";
  }
  for (const auto& c : counters)
    os << ",\n{\"name\":" << str(channel_names[static_cast<std::size_t>(c.channel)]) << ",\"ph\":\"C\",\"pid\":1,\"ts\":" << us(c.at_ns)
       << ",\"args\":{\"occupancy\":" << c.occupancy << "}}";
  if (truncated) {
    std::uint64_t last = 0;
    for (const auto& s : slices) last = std::max(last, s.end_ns);
    os << ",\n{\"name\":\"trace truncated: event cap of " << cap << " reached\",\"ph\":\"i\",\"s\":\"g\",\"pid\":1,\"tid\":0,\"ts\":"
       << us(last) << "}";
  }
  os << "\n]}\n";
}

}  // namespace mcpl
