// The graph as data: mcpl/runtime/describe.hpp.
#include "mcpl/runtime/describe.hpp"

#include <nlohmann/json.hpp>

namespace mcpl {

std::string describe_json(const Graph& g) {
  nlohmann::json j = {{"schema", "mcpl.graph/1"}, {"graph", g.name()}};
  j["processes"] = nlohmann::json::array();
  for (const auto& p : g.processes()) {
    nlohmann::json in = nlohmann::json::array(), out = nlohmann::json::array();
    for (const PortBase* q : p->inputs()) in.push_back({{"port", q->name()}, {"type", q->type_name()}});
    for (const PortBase* q : p->outputs()) out.push_back({{"port", q->name()}, {"type", q->type_name()}});
    j["processes"].push_back({{"name", p->name()}, {"kind", p->kind()}, {"cluster", g.cluster_of(*p)}, {"inputs", in}, {"outputs", out}});
  }
  j["channels"] = nlohmann::json::array();
  for (const auto& c : g.channels())
    j["channels"].push_back({{"name", c->name()},
                             {"from", c->out_port().full_name()},
                             {"to", c->in_port().full_name()},
                             {"type", c->type_name()},
                             {"depth", c->depth()}});
  j["groups"] = nlohmann::json::array();
  for (const ProcessGroup& grp : g.groups())
    j["groups"].push_back({{"name", grp.name}, {"replicas", grp.replicas}, {"distribute", grp.distribute}, {"collect", grp.collect}});
  return j.dump(1) + "\n";
}

Profile structure_of(const Graph& g) {
  Profile p;
  p.graph = g.name();
  p.executor = "(not run)";
  for (const auto& c : g.channels()) {
    ChannelProfile cp;
    cp.name = c->name();
    cp.producer = c->producer().name();
    cp.consumer = c->consumer().name();
    cp.type = c->type_name();
    cp.depth = c->depth();
    cp.initial_depth = c->initial_depth();
    p.channels.push_back(std::move(cp));
  }
  for (const auto& q : g.processes()) {
    ProcessProfile pp;
    pp.name = q->name();
    pp.kind = q->kind();
    pp.cluster = g.cluster_of(*q);
    p.processes.push_back(std::move(pp));
  }
  p.groups = g.groups();
  return p;
}

}  // namespace mcpl
