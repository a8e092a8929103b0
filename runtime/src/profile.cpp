#include "mcpl/runtime/profile.hpp"

#include "format.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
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

std::string Profile::to_dot() const {
  std::ostringstream o;
  o << "digraph \"" << dot_escape(graph) << "\" {\n"
    << "  rankdir=LR;\n  node [shape=box, style=\"rounded,filled\", fontname=\"Helvetica\", fontsize=10];\n"
    << "  edge [fontname=\"Helvetica\", fontsize=9];\n"
    << "  label=\"" << dot_escape(graph) << " on " << executor << ", wall " << ms(wall_ns)
    << " ms; edge colour: red = producer stalled on FULL, blue = consumer starved on EMPTY\";\n";
  for (const auto& p : processes) {
    char lab[320];
    const std::string title = p.kind == p.name ? dot_escape(p.name) : dot_escape(p.name) + "\\n(" + dot_escape(p.kind) + ")";
    std::snprintf(lab, sizeof lab, "%s\\nwork %.0f%%  in %.0f%%  out %.0f%%", title.c_str(), 100 * p.work_share,
                  100 * p.wait_in_share, 100 * p.wait_out_share);
    o << "  \"" << dot_escape(p.name) << "\" [label=\"" << lab << "\", fillcolor=\"" << shade(p.work_share, 255, 200, 80)
      << "\"];\n";
  }
  for (const auto& c : channels) {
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
