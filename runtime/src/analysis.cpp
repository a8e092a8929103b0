#include "mcpl/runtime/analysis.hpp"

#include "format.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

namespace mcpl {

using nlohmann::json;

namespace {

// "base/<digits>" -> base; else empty.
std::string replica_base(const std::string& name) {
  const auto slash = name.rfind('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == name.size()) return {};
  for (std::size_t i = slash + 1; i < name.size(); ++i)
    if (name[i] < '0' || name[i] > '9') return {};
  return name.substr(0, slash);
}

// The occupancy of each channel as a step function, from the trace's samples.
struct Step {
  std::uint64_t at;
  std::uint32_t v;
};
std::vector<std::vector<Step>> channel_steps(const Profile& prof, const Trace& t) {
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < prof.channels.size(); ++i) index[prof.channels[i].name] = i;
  std::vector<int> to_profile(t.channel_names.size(), -1);
  for (std::size_t i = 0; i < t.channel_names.size(); ++i) {
    auto it = index.find(t.channel_names[i]);
    if (it != index.end()) to_profile[i] = static_cast<int>(it->second);
  }
  std::vector<std::vector<Step>> s(prof.channels.size());
  for (const auto& c : t.counters) {
    if (c.channel < 0 || static_cast<std::size_t>(c.channel) >= to_profile.size()) continue;
    const int p = to_profile[static_cast<std::size_t>(c.channel)];
    if (p < 0) continue;
    auto& v = s[static_cast<std::size_t>(p)];
    if (!v.empty() && v.back().at > c.at_ns) continue;  // counters are sorted; be safe
    v.push_back({c.at_ns, c.occupancy});
  }
  return s;
}
// The span the step functions cover: the run, or up to the last sample of a truncated trace.
double trace_end_ns(const Profile& prof, const Trace& t) {
  if (!t.truncated) return prof.wall_ns;
  std::uint64_t last = 0;
  for (const auto& c : t.counters) last = std::max(last, c.at_ns);
  for (const auto& s : t.slices) last = std::max(last, s.end_ns);
  return static_cast<double>(last);
}

using detail::ms;
using detail::pct;

}  // namespace

ProfileReport analyse(const Profile& prof, const Trace* trace, const AnalysisOptions& opt) {
  ProfileReport r;
  r.graph = prof.graph;
  r.executor = prof.executor;
  r.threads = std::max(1, prof.threads);
  r.wall_ns = prof.wall_ns;
  r.options = opt;
  const double wall = prof.wall_ns > 0 ? prof.wall_ns : 1.0;

  // --- units: replicas grouped into their stage --------------------------------------------
  std::map<std::string, std::vector<std::size_t>> numbered;  // base -> replica process indices
  std::set<std::string> names;
  for (const auto& p : prof.processes) names.insert(p.name);
  for (std::size_t i = 0; i < prof.processes.size(); ++i) {
    const std::string base = replica_base(prof.processes[i].name);
    if (!base.empty()) numbered[base].push_back(i);
  }
  std::vector<int> unit_of(prof.processes.size(), -1);
  auto find_process = [&](const std::string& n) -> int {
    for (std::size_t i = 0; i < prof.processes.size(); ++i)
      if (prof.processes[i].name == n) return static_cast<int>(i);
    return -1;
  };
  struct Build {
    std::vector<std::size_t> replicas, glue;
  };
  std::vector<std::pair<std::string, Build>> builds;
  for (auto& [base, reps] : numbered) {
    const int dist = find_process(base + "/distribute"), coll = find_process(base + "/collect");
    bool same_kind = true;
    for (std::size_t i : reps) same_kind = same_kind && prof.processes[i].kind == prof.processes[reps.front()].kind;
    const bool replicated = dist >= 0 || coll >= 0 || (reps.size() >= 2 && same_kind);
    if (!replicated || names.count(base)) continue;  // a process of that very name: not a stage
    Build bld;
    bld.replicas = reps;
    for (int g : {dist, coll})
      if (g >= 0) bld.glue.push_back(static_cast<std::size_t>(g));
    const int u = static_cast<int>(builds.size());
    for (std::size_t i : bld.replicas) unit_of[i] = u;
    for (std::size_t i : bld.glue) unit_of[i] = u;
    builds.emplace_back(base, std::move(bld));
  }
  for (std::size_t i = 0; i < prof.processes.size(); ++i) {
    if (unit_of[i] >= 0) continue;
    unit_of[i] = static_cast<int>(builds.size());
    builds.push_back({prof.processes[i].name, Build{{i}, {}}});
  }

  r.work_ns = 0;
  for (const auto& p : prof.processes) r.work_ns += p.work_ns;
  r.cpu_utilisation = r.work_ns / (wall * r.threads);

  std::vector<UnitReport> units;
  for (const auto& [name, bld] : builds) {
    UnitReport u;
    u.name = name;
    u.kind = prof.processes[bld.replicas.front()].kind;
    u.replicas = bld.replicas.size();
    double rep_work = 0;
    for (std::size_t i : bld.replicas) {
      const auto& p = prof.processes[i];
      u.members.push_back(p.name);
      u.work_share += p.work_share;
      u.wait_in_share += p.wait_in_share;
      u.wait_out_share += p.wait_out_share;
      u.ready_share += p.ready_ns / wall;
      rep_work += p.work_ns;
    }
    const double k = static_cast<double>(u.replicas);
    u.work_share /= k;
    u.wait_in_share /= k;
    u.wait_out_share /= k;
    u.ready_share /= k;
    u.parallelism = std::min<std::size_t>(u.replicas, static_cast<std::size_t>(r.threads));
    u.load = rep_work / static_cast<double>(u.parallelism) / wall;
    u.work_ns = rep_work;
    for (std::size_t i : bld.glue) {
      const auto& p = prof.processes[i];
      u.members.push_back(p.name);
      u.work_ns += p.work_ns;
      u.load = std::max(u.load, p.work_share);
    }
    u.candidate = u.wait_out_share < opt.blocked_share;
    units.push_back(std::move(u));
  }

  // --- processes and channels ------------------------------------------------------------
  for (std::size_t i = 0; i < prof.processes.size(); ++i) {
    const auto& p = prof.processes[i];
    ProcessReport pr;
    pr.name = p.name;
    pr.kind = p.kind;
    pr.unit = builds[static_cast<std::size_t>(unit_of[i])].first;
    pr.work_ns = p.work_ns;
    pr.work_share = p.work_share;
    pr.wait_in_share = p.wait_in_share;
    pr.wait_out_share = p.wait_out_share;
    pr.ready_share = p.ready_ns / wall;
    r.processes.push_back(std::move(pr));
  }
  std::map<std::string, std::string> unit_by_process;
  for (const auto& p : r.processes) unit_by_process[p.name] = p.unit;
  std::vector<std::vector<Step>> steps;
  double span = 0;
  if (trace) {
    r.trace_used = true;
    r.trace_truncated = trace->truncated;
    steps = channel_steps(prof, *trace);
    span = trace_end_ns(prof, *trace);
  }
  for (std::size_t ci = 0; ci < prof.channels.size(); ++ci) {
    const auto& c = prof.channels[ci];
    ChannelReport cr;
    cr.name = c.name;
    cr.producer = c.producer;
    cr.consumer = c.consumer;
    cr.type = c.type;
    cr.producer_unit = unit_by_process.count(c.producer) ? unit_by_process[c.producer] : c.producer;
    cr.consumer_unit = unit_by_process.count(c.consumer) ? unit_by_process[c.consumer] : c.consumer;
    cr.depth = c.depth;
    cr.initial_depth = c.initial_depth;
    cr.tokens = c.tokens;
    cr.high_water = c.high_water;
    cr.mean_occupancy = c.mean_occupancy;
    cr.mean_fill = c.depth > 0 ? c.mean_occupancy / static_cast<double>(c.depth) : 0.0;
    cr.full_share = c.full_share;
    cr.empty_share = c.empty_share;
    cr.producer_stall_ns = c.full_wait_ns;
    cr.consumer_stall_ns = c.empty_wait_ns;
    if (trace && span > 0) {
      double at_depth = 0, empty = 0;
      std::uint64_t t0 = 0;
      std::uint32_t v = 0;
      auto add = [&](double until) {
        const double d = std::max(0.0, until - static_cast<double>(t0));
        if (v >= c.depth) at_depth += d;
        if (v == 0) empty += d;
      };
      for (const auto& s : steps[ci]) {
        if (static_cast<double>(s.at) > span) break;
        add(static_cast<double>(s.at));
        t0 = s.at;
        v = s.v;
      }
      add(span);
      cr.time_at_depth_share = at_depth / span;
      cr.time_empty_share = empty / span;
    }
    if (c.full_share >= opt.evidence_share && c.full_share > c.empty_share) cr.state = "full";
    else if (c.empty_share >= opt.evidence_share && c.empty_share > c.full_share) cr.state = "empty";
    r.channels.push_back(std::move(cr));
  }

  // --- kinds ------------------------------------------------------------------------------
  std::map<std::string, KindReport> kinds;
  for (const auto& p : prof.processes) {
    auto& k = kinds[p.kind];
    k.kind = p.kind;
    ++k.processes;
    k.work_ns += p.work_ns;
  }
  for (auto& [name, k] : kinds) {
    k.work_fraction = r.work_ns > 0 ? k.work_ns / r.work_ns : 0.0;
    r.kinds.push_back(k);
  }
  std::stable_sort(r.kinds.begin(), r.kinds.end(), [](const KindReport& a, const KindReport& b) { return a.work_ns > b.work_ns; });

  // --- the bottleneck -----------------------------------------------------------------------
  std::stable_sort(units.begin(), units.end(), [](const UnitReport& a, const UnitReport& b) { return a.load > b.load; });
  r.units = units;
  Bottleneck& bn = r.bottleneck;
  bn.cpu_bound = r.cpu_utilisation >= 0.9;
  if (!r.kinds.empty()) {
    bn.dominant_kind = r.kinds.front().kind;
    bn.dominant_kind_work_fraction = r.kinds.front().work_fraction;
  }
  const UnitReport* best = nullptr;
  for (const auto& u : r.units)
    if (u.candidate) {
      best = &u;
      break;
    }
  if (!best && !r.units.empty()) best = &r.units.front();  // every unit blocked on output: the busiest
  if (best) {
    bn.found = true;
    bn.unit = best->name;
    bn.kind = best->kind;
    bn.replicas = best->replicas;
    bn.load = best->load;
    bn.work_share = best->work_share;
    bn.wait_in_share = best->wait_in_share;
    bn.wait_out_share = best->wait_out_share;
    bn.ready_share = best->ready_share;
    for (const auto& u : r.units)
      if (&u != best && u.candidate) {
        bn.runner_up = u.name;
        bn.runner_up_load = u.load;
        break;
      }
    // Walk upstream through full channels and downstream through empty ones, unit by unit.
    auto walk = [&](bool up) {
      std::vector<EvidenceLink> links;
      std::set<std::string> seen{best->name};
      std::vector<std::string> frontier{best->name};
      for (int hop = 1; !frontier.empty(); ++hop) {
        std::vector<std::string> next;
        for (const auto& at : frontier) {
          for (const auto& c : r.channels) {
            if (c.producer_unit == c.consumer_unit) continue;  // inside a stage
            if ((up ? c.consumer_unit : c.producer_unit) != at) continue;
            if (c.state != (up ? "full" : "empty")) continue;
            links.push_back({c.name, c.producer_unit, c.consumer_unit, up ? c.full_share : c.empty_share, hop});
            const std::string& other = up ? c.producer_unit : c.consumer_unit;
            if (seen.insert(other).second) next.push_back(other);
          }
        }
        frontier = std::move(next);
      }
      return links;
    };
    bn.upstream = walk(true);
    bn.downstream = walk(false);
  }

  // --- the paper's claim (first seed paper, Section 5.2) --------------------------------------
  PaperClaim& pc = r.paper_claim;
  for (const auto& k : r.kinds)
    if (k.kind == "raster_core") {
      pc.applicable = true;
      pc.raster_core_work_fraction = k.work_fraction;
    }
  {
    std::ostringstream s;
    s << "paper claim (Section 5.2: the raster cores are the critical path of NBP): ";
    if (!pc.applicable) {
      s << "not applicable, the graph has no raster_core processes";
    } else if (!bn.found) {
      s << "cannot be judged, the profile has no processes";
    } else {
      pc.holds = bn.kind == "raster_core";
      const UnitReport* busiest_raster = nullptr;
      for (const auto& u : r.units)
        if (u.kind == "raster_core") {
          busiest_raster = &u;
          break;
        }
      s << (pc.holds ? "HOLDS here: the bottleneck is the " : "does NOT hold here: the bottleneck is the ") << (bn.replicas > 1 ? "stage '" : "process '")
        << bn.unit << "' (kind " << bn.kind << (bn.replicas > 1 ? ", " + std::to_string(bn.replicas) + " replicas" : std::string())
        << ", load " << std::fixed << std::setprecision(1) << 100 * bn.load << "%)";
      if (!pc.holds && busiest_raster)
        s << ", not a raster core; the busiest raster-core stage is '" << busiest_raster->name << "' (load " << 100 * busiest_raster->load
          << "%)";
      s << "; raster cores did " << 100 * pc.raster_core_work_fraction << "% of all the work";
    }
    pc.statement = s.str();
  }
  return r;
}

std::string ProfileReport::to_text() const {
  std::ostringstream o;
  o << "profile report: graph '" << graph << "' on " << executor << " (" << threads << (threads == 1 ? " thread" : " threads")
    << "), wall " << ms(wall_ns) << " ms\n";
  o << "work " << ms(work_ns) << " ms in all: the threads were busy " << pct(cpu_utilisation) << " of the run"
    << (bottleneck.cpu_bound ? " (CPU-bound: every process's speed-up shortens the run by about its work / threads)" : "") << "\n";
  if (process_cpu_ns && *process_cpu_ns < 0.8 * work_ns)
    o << "note: the machine was busy: the run got " << ms(*process_cpu_ns) << " ms of CPU time for " << ms(work_ns)
      << " ms of work;\n      other programs took the cores, so every work share includes time its thread was preempted\n";
  if (trace_truncated) o << "note: the trace was truncated; its occupancy figures cover only its first part\n";
  o << "\n";
  const Bottleneck& b = bottleneck;
  if (!b.found) {
    o << "BOTTLENECK: none (no processes)\n";
  } else {
    o << "BOTTLENECK: " << (b.replicas > 1 ? "stage '" : "process '") << b.unit << "' (" << b.kind
      << (b.replicas > 1 ? ", " + std::to_string(b.replicas) + " replicas" : std::string()) << "): load" << pct(b.load) << "; "
      << (b.replicas > 1 ? "per replica " : "") << "work" << pct(b.work_share) << ", wait-in" << pct(b.wait_in_share) << ", wait-out"
      << pct(b.wait_out_share) << ", ready" << pct(b.ready_share) << "\n";
    o << "  before it, producers blocked on output behind it (FULL channels):";
    if (b.upstream.empty()) o << " none";
    o << "\n";
    for (const auto& l : b.upstream)
      o << "    " << std::string(static_cast<std::size_t>(2 * (l.hop - 1)), ' ') << "[" << l.hop << "] '" << l.channel << "'  full"
        << pct(l.share) << "\n";
    o << "  after it, consumers starved (EMPTY channels):";
    if (b.downstream.empty()) o << " none";
    o << "\n";
    for (const auto& l : b.downstream)
      o << "    " << std::string(static_cast<std::size_t>(2 * (l.hop - 1)), ' ') << "[" << l.hop << "] '" << l.channel << "'  empty"
        << pct(l.share) << "\n";
    if (!b.runner_up.empty()) {
      char line[160];
      std::snprintf(line, sizeof line, "%.2fx", b.runner_up_load > 0 ? b.load / b.runner_up_load : 0.0);
      o << "  next: '" << b.runner_up << "' with load" << pct(b.runner_up_load);
      if (!b.cpu_bound) o << ": a speed-up of the bottleneck beyond " << line << " makes it the limit";
      o << "\n";
    }
    if (b.cpu_bound && !b.dominant_kind.empty())
      o << "  CPU-bound: the time goes where the work is: kind '" << b.dominant_kind << "' did" << pct(b.dominant_kind_work_fraction)
        << " of it; every " << b.dominant_kind << " twice as fast would shorten the run by about"
        << pct(b.dominant_kind_work_fraction / 2) << "\n";
    if (b.load < 0.5 && b.upstream.empty() && b.downstream.empty()) {
      if (b.cpu_bound)
        o << "  (a weak verdict: no unit is busy for half the run and no channel stalls, but the threads are saturated:\n"
             "   the run is CPU-bound and shortens by about the work a speed-up saves / threads; see the work by kind)\n";
      else
        o << "  (a weak verdict: no unit is busy for half the run and no channel stalls: the run is latency-bound,\n"
             "   its processes wait on each other in turn)\n";
    }
  }
  o << "  " << paper_claim.statement << "\n\n";

  std::size_t w = 4;
  for (const auto& u : units) w = std::max(w, u.name.size());
  std::size_t kw = 4;
  for (const auto& k : kinds) kw = std::max(kw, k.kind.size());
  o << "units (replicated stages as one, per-replica means), by load:\n";
  o << std::left << std::setw(static_cast<int>(w)) << "unit" << "  " << std::setw(static_cast<int>(kw)) << "kind"
    << "    k    load    work  wait-in wait-out   ready\n";
  for (const auto& u : units)
    o << std::left << std::setw(static_cast<int>(w)) << u.name << "  " << std::setw(static_cast<int>(kw)) << u.kind << std::right
      << std::setw(5) << u.replicas << " " << pct(u.load) << "  " << pct(u.work_share) << "  " << pct(u.wait_in_share) << "  "
      << pct(u.wait_out_share) << "  " << pct(u.ready_share) << (u.candidate ? "" : "  (blocked on output)") << "\n";

  o << "\nwork by kind:\n" << std::left << std::setw(static_cast<int>(kw)) << "kind" << "  processes     work-ms  of-all-work\n";
  for (const auto& k : kinds) {
    char line[96];
    std::snprintf(line, sizeof line, "  %9zu %11s       %s", k.processes, ms(k.work_ns).c_str(), pct(k.work_fraction).c_str());
    o << std::left << std::setw(static_cast<int>(kw)) << k.kind << line << "\n";
  }

  std::size_t pw = 7;
  for (const auto& p : processes) pw = std::max(pw, p.name.size());
  o << "\nprocesses:\n" << std::left << std::setw(static_cast<int>(pw)) << "process" << "    work  wait-in wait-out   ready\n";
  for (const auto& p : processes)
    o << std::left << std::setw(static_cast<int>(pw)) << p.name << "  " << pct(p.work_share) << "  " << pct(p.wait_in_share) << "  "
      << pct(p.wait_out_share) << "  " << pct(p.ready_share) << "\n";

  std::size_t cw = 7;
  for (const auto& c : channels) cw = std::max(cw, c.name.size());
  o << "\nchannels (full/empty: share of the run its producer/consumer was parked on it; stall in ms):\n" << std::left
    << std::setw(static_cast<int>(cw)) << "channel" << " depth    tokens   max  mean-occ   fill    full   empty prod-stall cons-stall"
    << (trace_used ? "  at-depth no-token" : "") << "  state\n";
  for (const auto& c : channels) {
    char line[256];
    std::snprintf(line, sizeof line, " %5zu %9llu %5zu %9.2f %s %s %s %10s %10s", c.depth, static_cast<unsigned long long>(c.tokens),
                  c.high_water, c.mean_occupancy, pct(c.mean_fill).c_str(), pct(c.full_share).c_str(), pct(c.empty_share).c_str(),
                  ms(c.producer_stall_ns).c_str(), ms(c.consumer_stall_ns).c_str());
    o << std::left << std::setw(static_cast<int>(cw)) << c.name << line;
    if (trace_used)
      o << "    " << (c.time_at_depth_share ? pct(*c.time_at_depth_share) : std::string("     -")) << "   "
        << (c.time_empty_share ? pct(*c.time_empty_share) : std::string("     -"));
    o << "  " << (c.state.empty() ? "-" : c.state == "full" ? "FULL" : "EMPTY") << "\n";
  }
  return o.str();
}

std::string ProfileReport::to_json() const {
  json j;
  j["schema"] = "mcpl.profile_report/1";
  j["graph"] = graph;
  j["executor"] = executor;
  j["threads"] = threads;
  j["wall_ns"] = wall_ns;
  j["work_ns"] = work_ns;
  j["cpu_utilisation"] = cpu_utilisation;
  j["trace_used"] = trace_used;
  j["trace_truncated"] = trace_truncated;
  j["process_cpu_ns"] = process_cpu_ns ? json(*process_cpu_ns) : json(nullptr);
  j["options"] = {{"evidence_share", options.evidence_share}, {"blocked_share", options.blocked_share}};
  auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  j["channels"] = json::array();
  for (const auto& c : channels)
    j["channels"].push_back({{"name", c.name},
                             {"producer", c.producer},
                             {"consumer", c.consumer},
                             {"producer_unit", c.producer_unit},
                             {"consumer_unit", c.consumer_unit},
                             {"type", c.type},
                             {"depth", c.depth},
                             {"initial_depth", c.initial_depth},
                             {"tokens", c.tokens},
                             {"high_water", c.high_water},
                             {"mean_occupancy", c.mean_occupancy},
                             {"mean_fill", c.mean_fill},
                             {"full_share", c.full_share},
                             {"empty_share", c.empty_share},
                             {"producer_stall_ns", c.producer_stall_ns},
                             {"consumer_stall_ns", c.consumer_stall_ns},
                             {"time_at_depth_share", opt(c.time_at_depth_share)},
                             {"time_empty_share", opt(c.time_empty_share)},
                             {"state", c.state}});
  j["processes"] = json::array();
  for (const auto& p : processes)
    j["processes"].push_back({{"name", p.name},
                              {"kind", p.kind},
                              {"unit", p.unit},
                              {"work_ns", p.work_ns},
                              {"work_share", p.work_share},
                              {"wait_in_share", p.wait_in_share},
                              {"wait_out_share", p.wait_out_share},
                              {"ready_share", p.ready_share}});
  j["units"] = json::array();
  for (const auto& u : units)
    j["units"].push_back({{"name", u.name},
                          {"kind", u.kind},
                          {"replicas", u.replicas},
                          {"members", u.members},
                          {"work_ns", u.work_ns},
                          {"work_share", u.work_share},
                          {"wait_in_share", u.wait_in_share},
                          {"wait_out_share", u.wait_out_share},
                          {"ready_share", u.ready_share},
                          {"parallelism", u.parallelism},
                          {"load", u.load},
                          {"candidate", u.candidate}});
  j["kinds"] = json::array();
  for (const auto& k : kinds)
    j["kinds"].push_back({{"kind", k.kind}, {"processes", k.processes}, {"work_ns", k.work_ns}, {"work_fraction", k.work_fraction}});
  auto links = [](const std::vector<EvidenceLink>& v) {
    json a = json::array();
    for (const auto& l : v)
      a.push_back({{"channel", l.channel}, {"producer", l.producer}, {"consumer", l.consumer}, {"share", l.share}, {"hop", l.hop}});
    return a;
  };
  const Bottleneck& b = bottleneck;
  j["bottleneck"] = {{"found", b.found},
                     {"unit", b.unit},
                     {"kind", b.kind},
                     {"replicas", b.replicas},
                     {"load", b.load},
                     {"work_share", b.work_share},
                     {"wait_in_share", b.wait_in_share},
                     {"wait_out_share", b.wait_out_share},
                     {"ready_share", b.ready_share},
                     {"upstream", links(b.upstream)},
                     {"downstream", links(b.downstream)},
                     {"runner_up", b.runner_up.empty() ? json(nullptr) : json(b.runner_up)},
                     {"runner_up_load", b.runner_up_load},
                     {"cpu_bound", b.cpu_bound},
                     {"dominant_kind", b.dominant_kind},
                     {"dominant_kind_work_fraction", b.dominant_kind_work_fraction}};
  j["paper_claim"] = {{"applicable", paper_claim.applicable},
                      {"holds", paper_claim.holds},
                      {"raster_core_work_fraction", paper_claim.raster_core_work_fraction},
                      {"statement", paper_claim.statement}};
  return j.dump(2) + "\n";
}

// ---------------------------------------------------------------------------------------------
// Occupancy over time

namespace {
std::string xml(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20) o += c;
    }
  }
  return o;
}
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}
// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `want` ticks over `range`.
double nice_step(double range, int want) {
  if (range <= 0) return 1;
  const double raw = range / want;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}
}  // namespace

std::string occupancy_svg(const Profile& prof, const Trace& trace, std::size_t n) {
  // The busiest channels: mean occupancy relative to depth, then time full.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < prof.channels.size(); ++i)
    if (prof.channels[i].tokens > 0) order.push_back(i);
  auto fill = [&](std::size_t i) {
    const auto& c = prof.channels[i];
    return c.depth > 0 ? c.mean_occupancy / static_cast<double>(c.depth) : 0.0;
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (fill(a) != fill(b)) return fill(a) > fill(b);
    return prof.channels[a].full_share > prof.channels[b].full_share;
  });
  if (order.size() > n) order.resize(n);

  const auto steps = channel_steps(prof, trace);
  const double span_ns = std::max(1.0, trace_end_ns(prof, trace));
  const double span_ms = span_ns / 1e6;
  const int W = 900, left = 56, right = 16, plot_w = W - left - right;
  const int chart_h = 142, plot_h = 78, top_pad = 42, header = 44;
  const int H = header + static_cast<int>(order.size()) * chart_h + (order.empty() ? 30 : 8);

  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << " " << H
    << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"11\">\n"
    << "<rect x=\"0\" y=\"0\" width=\"" << W << "\" height=\"" << H << "\" fill=\"white\"/>\n"
    << "<text x=\"" << left << "\" y=\"18\" font-size=\"14\" font-weight=\"bold\">" << xml("Channel occupancy over time: graph '" + prof.graph + "'")
    << "</text>\n"
    << "<text x=\"" << left << "\" y=\"34\" fill=\"#555\">" << xml("the " + std::to_string(order.size()) +
                                                                        " channels of largest mean occupancy / depth; shaded: range per pixel, line: "
                                                                        "time-weighted mean, dashed red: depth; sampled at scheduling events" +
                                                                        (trace.truncated ? "; TRACE TRUNCATED" : ""))
    << "</text>\n";
  if (order.empty()) o << "<text x=\"" << left << "\" y=\"" << header + 12 << "\">no channel carried tokens</text>\n";

  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t ci = order[k];
    const auto& c = prof.channels[ci];
    const int y0 = header + static_cast<int>(k) * chart_h;  // chart top
    const int py = y0 + top_pad;                            // plot top
    const double ymax = static_cast<double>(std::max<std::size_t>({c.depth, c.high_water, 1}));
    auto Y = [&](double v) { return py + plot_h - v / ymax * plot_h; };
    auto X = [&](double t_ns) { return left + t_ns / span_ns * plot_w; };
    char title[160];
    std::snprintf(title, sizeof title,
                  "depth %zu, max %zu, mean %.2f (%.0f%% of depth), %llu tokens; producer stalled on FULL %.0f%%, consumer on EMPTY "
                  "%.0f%% of the run",
                  c.depth, c.high_water, c.mean_occupancy, 100 * fill(ci), static_cast<unsigned long long>(c.tokens), 100 * c.full_share,
                  100 * c.empty_share);
    o << "<g>\n<text x=\"" << left << "\" y=\"" << py - 20 << "\" font-weight=\"bold\">" << xml(c.name) << "</text>\n<text x=\"" << left
      << "\" y=\"" << py - 6 << "\" fill=\"#444\">" << xml(title) << "</text>\n";
    o << "<rect x=\"" << left << "\" y=\"" << py << "\" width=\"" << plot_w << "\" height=\"" << plot_h
      << "\" fill=\"#f7f7f7\" stroke=\"#999\" stroke-width=\"0.5\"/>\n";
    // Per pixel column: min, max and time-weighted mean of the step function.
    std::vector<double> lo(static_cast<std::size_t>(plot_w), 1e300), hi(static_cast<std::size_t>(plot_w), -1.0),
        sum(static_cast<std::size_t>(plot_w), 0.0);
    const double bin = span_ns / plot_w;
    auto add = [&](double t0, double t1, double v) {
      if (t1 <= t0) {
        const auto b = static_cast<std::size_t>(std::clamp(t0 / bin, 0.0, plot_w - 1.0));
        lo[b] = std::min(lo[b], v);
        hi[b] = std::max(hi[b], v);
        return;
      }
      auto b0 = static_cast<std::size_t>(std::clamp(t0 / bin, 0.0, plot_w - 1.0));
      auto b1 = static_cast<std::size_t>(std::clamp(t1 / bin, 0.0, plot_w - 1.0));
      for (std::size_t b = b0; b <= b1; ++b) {
        const double s = std::max(t0, static_cast<double>(b) * bin), e = std::min(t1, static_cast<double>(b + 1) * bin);
        if (e > s) sum[b] += v * (e - s);
        lo[b] = std::min(lo[b], v);
        hi[b] = std::max(hi[b], v);
      }
    };
    double t = 0, v = 0;
    for (const auto& s : steps[ci]) {
      const double at = std::min(static_cast<double>(s.at), span_ns);
      add(t, at, v);
      t = at;
      v = s.v;
    }
    add(t, span_ns, v);
    // The range, as one polygon (max along, min back), and the mean as a line; both as steps
    // per pixel, with a point only where the value changes.
    auto edge = [&](const std::vector<double>& val, bool forward) {
      std::ostringstream e;
      const int nb = plot_w;
      if (forward) {
        e << num(left) << "," << num(Y(val[0])) << " ";
        for (int bb = 1; bb < nb; ++bb) {
          const auto i = static_cast<std::size_t>(bb);
          if (val[i] != val[i - 1]) e << num(left + bb) << "," << num(Y(val[i - 1])) << " " << num(left + bb) << "," << num(Y(val[i])) << " ";
        }
        e << num(left + nb) << "," << num(Y(val[static_cast<std::size_t>(nb - 1)])) << " ";
      } else {
        e << num(left + nb) << "," << num(Y(val[static_cast<std::size_t>(nb - 1)])) << " ";
        for (int bb = nb - 1; bb > 0; --bb) {
          const auto i = static_cast<std::size_t>(bb);
          if (val[i] != val[i - 1]) e << num(left + bb) << "," << num(Y(val[i])) << " " << num(left + bb) << "," << num(Y(val[i - 1])) << " ";
        }
        e << num(left) << "," << num(Y(val[0])) << " ";
      }
      return e.str();
    };
    std::vector<double> mean(static_cast<std::size_t>(plot_w));
    for (std::size_t i = 0; i < mean.size(); ++i) {
      mean[i] = std::round(sum[i] / bin * 100) / 100;  // to the pixel's resolution, so equal runs merge
      if (hi[i] < 0) hi[i] = lo[i] = 0;
    }
    o << "<polygon fill=\"#9ec5f0\" stroke=\"none\" points=\"" << edge(hi, true) << edge(lo, false) << "\"/>\n";
    o << "<polyline fill=\"none\" stroke=\"#1f4e9c\" stroke-width=\"1\" points=\"" << edge(mean, true) << "\"/>\n";
    // Depth line and the y axis.
    o << "<line x1=\"" << left << "\" x2=\"" << left + plot_w << "\" y1=\"" << num(Y(static_cast<double>(c.depth))) << "\" y2=\""
      << num(Y(static_cast<double>(c.depth))) << "\" stroke=\"#d62728\" stroke-width=\"1\" stroke-dasharray=\"5,3\"/>\n";
    o << "<text x=\"" << left - 4 << "\" y=\"" << num(Y(static_cast<double>(c.depth)) + 4) << "\" text-anchor=\"end\" fill=\"#d62728\">"
      << c.depth << "</text>\n<text x=\"" << left - 4 << "\" y=\"" << py + plot_h + 4 << "\" text-anchor=\"end\">0</text>\n";
    // The time axis, in ms.
    const double step = nice_step(span_ms, 10);
    for (double tm = 0; tm <= span_ms + 1e-9; tm += step) {
      const double x = X(tm * 1e6);
      o << "<line x1=\"" << num(x) << "\" x2=\"" << num(x) << "\" y1=\"" << py + plot_h << "\" y2=\"" << py + plot_h + 4
        << "\" stroke=\"#666\"/>\n<text x=\"" << num(x) << "\" y=\"" << py + plot_h + 15 << "\" text-anchor=\"middle\" fill=\"#333\">"
        << (step < 1 ? num(tm) : std::to_string(static_cast<long long>(std::llround(tm)))) << "</text>\n";
    }
    o << "<text x=\"" << left - 4 << "\" y=\"" << py + plot_h + 15 << "\" text-anchor=\"end\" fill=\"#333\">ms</text>\n</g>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace mcpl
