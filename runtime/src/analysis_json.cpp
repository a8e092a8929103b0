// The profile report as JSON (schema mcpl.profile_report/2, docs/profiling.md).
#include "mcpl/runtime/analysis.hpp"

#include <nlohmann/json.hpp>

namespace mcpl {

using nlohmann::json;

std::string ProfileReport::to_json() const {
  json j;
  j["schema"] = "mcpl.profile_report/2";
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
  j["claim"] = {{"stated", claim.stated},     {"kind", claim.kind},
                {"source", claim.source},     {"applicable", claim.applicable},
                {"holds", claim.holds},       {"work_fraction", claim.work_fraction},
                {"statement", claim.statement}};
  return j.dump(2) + "\n";
}

}  // namespace mcpl
