#include "mcpl/runtime/graph.hpp"

#include <sstream>

namespace mcpl {

namespace {

// Process names are paths ("raster/0"); '.' separates a process from its port.
void check_process_name(const std::string& name) {
  if (name.empty()) throw GraphError("a process needs a non-empty name");
  if (name.find('.') != std::string::npos || name.find(' ') != std::string::npos)
    throw GraphError("process name '" + name + "' may not contain '.' or spaces ('.' separates a process from its port)");
}

std::string port_list(const Process& p, bool inputs) {
  const auto& ports = inputs ? p.inputs() : p.outputs();
  if (ports.empty()) return "none";
  std::string s;
  for (const PortBase* q : ports) s += (s.empty() ? "" : ", ") + q->name();
  return s;
}

std::pair<std::string_view, std::string_view> split_port(std::string_view full) {
  const auto dot = full.rfind('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 == full.size())
    throw GraphError("'" + std::string(full) + "' is not a port name: write it as process.port");
  return {full.substr(0, dot), full.substr(dot + 1)};
}

}  // namespace

GraphBuilder::GraphBuilder(std::string name) : name_(std::move(name)) {}

void GraphBuilder::adopt(std::string name, std::unique_ptr<Process> p) {
  check_process_name(name);
  if (by_name_.count(name)) throw GraphError("a process named '" + name + "' already exists in graph '" + name_ + "'");
  p->name_ = name;
  p->index_ = static_cast<int>(processes_.size());
  by_name_.emplace(std::move(name), p.get());
  processes_.push_back(std::move(p));
}

Process& GraphBuilder::process(std::string_view name) const {
  auto it = by_name_.find(name);
  if (it == by_name_.end()) throw GraphError("graph '" + name_ + "' has no process named '" + std::string(name) + "'");
  return *it->second;
}

PortBase& GraphBuilder::port(std::string_view full, bool want_input) const {
  auto [pname, port] = split_port(full);
  auto it = by_name_.find(pname);
  if (it == by_name_.end())
    throw GraphError("no process named '" + std::string(pname) + "' (in port '" + std::string(full) + "') in graph '" + name_ + "'");
  const Process& p = *it->second;
  for (PortBase* q : want_input ? p.inputs() : p.outputs())
    if (q->name() == port) return *q;
  // The port may exist with the other direction: say so.
  for (PortBase* q : want_input ? p.outputs() : p.inputs())
    if (q->name() == port)
      throw GraphError("'" + std::string(full) + "' is an " + (want_input ? "output" : "input") + " port, used here as an " +
                       (want_input ? "input" : "output"));
  throw GraphError("process '" + std::string(pname) + "' has no " + (want_input ? "input" : "output") + " port '" +
                   std::string(port) + "' (its " + (want_input ? "inputs" : "outputs") + ": " + port_list(p, want_input) + ")");
}

ChannelBase& GraphBuilder::connect(std::string_view from, std::string_view to, std::size_t depth) {
  PortBase& out = port(from, false);
  PortBase& in = port(to, true);
  return connect_ports(out, in, depth);
}

ChannelBase& GraphBuilder::connect_ports(PortBase& from, PortBase& to, std::size_t depth) {
  const std::string a = from.full_name(), b = to.full_name();
  const std::string what = "cannot connect '" + a + "' to '" + b + "': ";
  if (by_name_.find(from.owner().name()) == by_name_.end() || &process(from.owner().name()) != &from.owner())
    throw GraphError(what + "'" + from.owner().name() + "' is not a process of graph '" + name_ + "'");
  if (by_name_.find(to.owner().name()) == by_name_.end() || &process(to.owner().name()) != &to.owner())
    throw GraphError(what + "'" + to.owner().name() + "' is not a process of graph '" + name_ + "'");
  if (from.is_input()) throw GraphError(what + "'" + a + "' is an input port");
  if (!to.is_input()) throw GraphError(what + "'" + b + "' is an output port");
  if (from.type() != to.type())
    throw GraphError(what + "type mismatch: '" + a + "' carries " + from.type_name() + " but '" + b + "' expects " + to.type_name());
  if (from.connected())
    throw GraphError(what + "'" + a + "' already feeds '" + from.channel()->in_port().full_name() +
                     "' (a channel has exactly one consumer)");
  if (to.connected())
    throw GraphError(what + "'" + b + "' is already fed by '" + to.channel()->out_port().full_name() +
                     "' (a channel has exactly one producer)");
  if (depth == 0) throw GraphError(what + "depth must be at least 1");
  auto ch = from.make_channel(a + " -> " + b, to, depth);
  ch->index_ = static_cast<int>(channels_.size());
  from.channel_ = ch.get();
  to.channel_ = ch.get();
  channels_.push_back(std::move(ch));
  return *channels_.back();
}

const std::string& Graph::cluster_of(const Process& p) const {
  static const std::string none;
  const auto it = clusters_.find(p.name());
  return it == clusters_.end() ? none : it->second;
}

Graph GraphBuilder::build() && {
  std::ostringstream problems;
  int count = 0;
  for (const auto& p : processes_) {
    if (auto* fn = dynamic_cast<const FnProcess*>(p.get()); fn && !fn->has_body()) {
      problems << "\n  process '" << p->name() << "' has no body";
      ++count;
    }
    for (const PortBase* q : p->inputs())
      if (!q->connected()) {
        problems << "\n  input port '" << q->full_name() << "' (" << q->type_name() << ") is not connected";
        ++count;
      }
    for (const PortBase* q : p->outputs())
      if (!q->connected()) {
        problems << "\n  output port '" << q->full_name() << "' (" << q->type_name() << ") is not connected";
        ++count;
      }
  }
  if (count > 0) throw GraphError("graph '" + name_ + "' is not complete:" + problems.str());
  Graph g;
  g.name_ = name_;
  g.processes_ = std::move(processes_);
  g.groups_ = std::move(groups_);
  g.clusters_ = std::move(clusters_);
  g.channels_ = std::move(channels_);
  return g;
}

Graph::~Graph() {
  // Coroutine frames refer to their processes: destroy them first.
  for (auto& p : processes_)
    if (p) p->task_.reset();
}

void Graph::reset_run_state() {
  for (auto& c : channels_) c->reset_for_run();
  for (auto& p : processes_) p->reset_for_run();
}

Process& Graph::process(std::string_view name) const {
  for (const auto& p : processes_)
    if (p->name() == name) return *p;
  throw GraphError("graph '" + name_ + "' has no process named '" + std::string(name) + "'");
}

ChannelBase& Graph::channel(std::string_view name) const {
  for (const auto& c : channels_)
    if (c->name() == name) return *c;
  throw GraphError("graph '" + name_ + "' has no channel named '" + std::string(name) + "'");
}

ChannelBase& Graph::channel_at(std::string_view port) const {
  for (const auto& c : channels_)
    if (c->out_port().full_name() == port || c->in_port().full_name() == port) return *c;
  throw GraphError("graph '" + name_ + "' has no channel at port '" + std::string(port) + "'");
}

}  // namespace mcpl
