// The graph as data: mcpl/runtime/describe.hpp.
#include "mcpl/runtime/describe.hpp"

#include <nlohmann/json.hpp>

#include <deque>
#include <map>
#include <set>

namespace mcpl {

GraphRates rates_of(const Graph& g) {
  GraphRates r;
  const auto& procs = g.processes();
  const auto& chans = g.channels();
  std::map<const Process*, std::size_t> index;
  for (std::size_t i = 0; i < procs.size(); ++i) index[procs[i].get()] = i;
  // Per process, the channels whose two ends both declare a rate.
  std::vector<std::vector<std::size_t>> adj(procs.size());
  for (std::size_t c = 0; c < chans.size(); ++c)
    if (chans[c]->out_port().rate().declared() && chans[c]->in_port().rate().declared()) {
      adj[index[&chans[c]->producer()]].push_back(c);
      adj[index[&chans[c]->consumer()]].push_back(c);
    }
  std::set<std::string> replica;
  for (const ProcessGroup& grp : g.groups())
    if (grp.replicas.size() > 1) replica.insert(grp.replicas.begin(), grp.replicas.end());
  r.firings.assign(procs.size(), Rate{});
  for (std::size_t root = 0; root < procs.size(); ++root) {
    if (r.firings[root].declared() || adj[root].empty()) continue;
    std::vector<std::size_t> part{root};
    std::deque<std::size_t> todo{root};
    r.firings[root] = Rate(1);
    while (!todo.empty()) {
      const std::size_t at = todo.front();
      todo.pop_front();
      for (std::size_t c : adj[at]) {
        const ChannelBase& ch = *chans[c];
        const std::size_t from = index[&ch.producer()], to = index[&ch.consumer()];
        // firings(to) = firings(from) * rate(out) / rate(in), and the other way round.
        const bool forward = from == at;
        const std::size_t other = forward ? to : from;
        const Rate want = forward ? r.firings[at] * ch.out_port().rate() / ch.in_port().rate()
                                  : r.firings[at] * ch.in_port().rate() / ch.out_port().rate();
        if (!r.firings[other].declared()) {
          r.firings[other] = want;
          part.push_back(other);
          todo.push_back(other);
        } else if (!(r.firings[other] == want) && r.consistent) {
          r.consistent = false;
          r.problem = "channel '" + ch.name() + "' (" + ch.out_port().full_name() + " -> " + ch.in_port().full_name() + "): the rates around it give '" +
                      procs[other]->name() + "' " + r.firings[other].str() + " and " + want.str() + " firings per iteration";
        }
      }
    }
    // The least-firing process of the part fires once per iteration; a replica does not count,
    // its firings being a share of its stage's.
    Rate least{};
    for (std::size_t q : part)
      if (!replica.count(procs[q]->name()) && (!least.declared() || r.firings[q].value() < least.value())) least = r.firings[q];
    if (!least.declared()) least = r.firings[root];
    for (std::size_t q : part) r.firings[q] = r.firings[q] / least;
  }
  r.tokens.assign(chans.size(), Rate{});
  for (std::size_t c = 0; c < chans.size(); ++c) {
    const Rate f = r.firings[index[&chans[c]->producer()]];
    if (f.declared() && chans[c]->out_port().rate().declared() && chans[c]->in_port().rate().declared())
      r.tokens[c] = f * chans[c]->out_port().rate();
  }
  return r;
}

std::string describe_json(const Graph& g) {
  const GraphRates rates = rates_of(g);
  const auto rate = [](const Rate& r) { return r.declared() ? nlohmann::json(r.str()) : nlohmann::json(nullptr); };
  nlohmann::json j = {{"schema", "mcpl.graph/1"}, {"graph", g.name()}};
  j["rates"] = {{"consistent", rates.consistent}};
  if (!rates.consistent) j["rates"]["problem"] = rates.problem;
  j["processes"] = nlohmann::json::array();
  for (std::size_t i = 0; i < g.processes().size(); ++i) {
    const Process& p = *g.processes()[i];
    nlohmann::json in = nlohmann::json::array(), out = nlohmann::json::array();
    for (const PortBase* q : p.inputs()) in.push_back({{"port", q->name()}, {"type", q->type_name()}, {"rate", rate(q->rate())}});
    for (const PortBase* q : p.outputs()) out.push_back({{"port", q->name()}, {"type", q->type_name()}, {"rate", rate(q->rate())}});
    j["processes"].push_back({{"name", p.name()},
                              {"kind", p.kind()},
                              {"cluster", g.cluster_of(p)},
                              {"firings_per_iteration", rate(rates.firings[i])},
                              {"inputs", in},
                              {"outputs", out}});
  }
  j["channels"] = nlohmann::json::array();
  for (std::size_t i = 0; i < g.channels().size(); ++i) {
    const ChannelBase& c = *g.channels()[i];
    j["channels"].push_back({{"name", c.name()},
                             {"from", c.out_port().full_name()},
                             {"to", c.in_port().full_name()},
                             {"type", c.type_name()},
                             {"depth", c.depth()},
                             {"tokens_per_iteration", rate(rates.tokens[i])}});
  }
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
