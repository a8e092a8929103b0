// The profile analysis: from a run's profile (and its trace, when there is one) to the report's
// findings: per-unit load, the bottleneck and its evidence, the channels that were full or empty.
// The report's text and JSON forms are analysis_text.cpp and analysis_json.cpp; the occupancy
// picture occupancy_svg.cpp.
#include "mcpl/runtime/analysis.hpp"

#include "format.hpp"
#include "occupancy_steps.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

namespace mcpl {

namespace {

// "base/<digits>" -> base; else empty.
std::string replica_base(const std::string& name) {
  const auto slash = name.rfind('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == name.size()) return {};
  for (std::size_t i = slash + 1; i < name.size(); ++i)
    if (name[i] < '0' || name[i] > '9') return {};
  return name.substr(0, slash);
}

using detail::channel_steps;
using detail::ms;
using detail::pct;
using detail::Step;
using detail::trace_end_ns;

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

  // --- the graph author's claim about the critical path, if any ---------------------------------
  ClaimReport& cr = r.claim;
  if (opt.claim) {
    cr.stated = true;
    cr.kind = opt.claim->kind;
    cr.source = opt.claim->source;
    for (const auto& k : r.kinds)
      if (k.kind == cr.kind) {
        cr.applicable = true;
        cr.work_fraction = k.work_fraction;
      }
  }
  {
    std::ostringstream s;
    if (!cr.stated) {
      s << "claim: none stated for this graph";
    } else {
      s << "claim (" << cr.source << "): ";
      if (!cr.applicable) {
        s << "not applicable, the graph has no " << cr.kind << " processes";
      } else if (!bn.found) {
        s << "cannot be judged, the profile has no processes";
      } else {
        cr.holds = bn.kind == cr.kind;
        const UnitReport* busiest = nullptr;
        for (const auto& u : r.units)
          if (u.kind == cr.kind) {
            busiest = &u;
            break;
          }
        s << (cr.holds ? "HOLDS here: the bottleneck is the " : "does NOT hold here: the bottleneck is the ") << (bn.replicas > 1 ? "stage '" : "process '")
          << bn.unit << "' (kind " << bn.kind << (bn.replicas > 1 ? ", " + std::to_string(bn.replicas) + " replicas" : std::string())
          << ", load " << std::fixed << std::setprecision(1) << 100 * bn.load << "%)";
        if (!cr.holds && busiest)
          s << ", not " << cr.kind << "; the busiest " << cr.kind << " unit is '" << busiest->name << "' (load " << 100 * busiest->load << "%)";
        s << "; " << cr.kind << " processes did " << 100 * cr.work_fraction << "% of all the work";
      }
    }
    cr.statement = s.str();
  }
  return r;
}

}  // namespace mcpl
