#pragma once
// GraphBuilder names and wires processes; build() validates the whole network and freezes it
// into a Graph. Wiring is checked twice: connect(Out<T>&, In<T>&) does not compile when the
// token types differ; connect("a.out", "b.in") checks names and types at run time and names
// both ends in its message.
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mcpl/runtime/group.hpp"
#include "mcpl/runtime/process.hpp"

namespace mcpl {

inline constexpr std::size_t kDefaultDepth = 2;  // hls::stream's default inside a dataflow region


class Graph {
 public:
  Graph(Graph&&) noexcept = default;
  Graph& operator=(Graph&&) noexcept = default;
  ~Graph();

  const std::string& name() const noexcept { return name_; }
  const std::vector<std::unique_ptr<Process>>& processes() const noexcept { return processes_; }
  const std::vector<std::unique_ptr<ChannelBase>>& channels() const noexcept { return channels_; }
  Process& process(std::string_view name) const;
  ChannelBase& channel(std::string_view name) const;
  // Channel by either end, "proc.port".
  ChannelBase& channel_at(std::string_view port) const;
  // The replicated stages, and each process's cluster (a label the graph's builder gives
  // processes that belong together, such as a message stream; empty for none).
  const std::vector<ProcessGroup>& groups() const noexcept { return groups_; }
  const std::string& cluster_of(const Process& p) const;
  // Whether it has run; a graph runs any number of times, each run from the state it was built
  // in (channels empty at their built depth, processes' counters zero, bodies started afresh).
  bool has_run() const noexcept { return has_run_; }

 private:
  Graph() = default;
  void reset_run_state();
  std::string name_;
  std::vector<std::unique_ptr<Process>> processes_;
  std::vector<std::unique_ptr<ChannelBase>> channels_;
  std::vector<ProcessGroup> groups_;
  std::map<std::string, std::string, std::less<>> clusters_;
  bool has_run_ = false;
  friend class GraphBuilder;
  friend class detail::Engine;
};

class GraphBuilder {
 public:
  explicit GraphBuilder(std::string name = "graph");

  // Adds a process of class P constructed from args, under a unique name.
  template <class P, class... Args>
  P& add(std::string name, Args&&... args) {
    auto p = std::make_unique<P>(std::forward<Args>(args)...);
    P& ref = *p;
    adopt(std::move(name), std::move(p));
    return ref;
  }

  // Typed connection: a token-type mismatch does not compile.
  template <class T>
  ChannelBase& connect(Out<T>& from, In<T>& to, std::size_t depth = kDefaultDepth) {
    return connect_ports(from, to, depth);
  }
  // Connection by names "process.port"; types are checked here.
  ChannelBase& connect(std::string_view from, std::string_view to, std::size_t depth = kDefaultDepth);

  Process& process(std::string_view name) const;
  PortBase& port(std::string_view full_name, bool want_input) const;
  // Marks a process as a replica of a stage: it draws from the stage's random streams.
  void set_stream_name(Process& p, std::string stream_name) { p.stream_name_ = std::move(stream_name); }
  // Declares a replicated stage (replicate() does) and puts processes in a cluster.
  void add_group(ProcessGroup g) { groups_.push_back(std::move(g)); }
  void set_cluster(const Process& p, std::string cluster) { clusters_[p.name()] = std::move(cluster); }
  // A scheduling hint for the concurrent (TBB) executor: of the processes that are runnable at
  // once, one of higher priority is started first (0, the default, is the lowest). It changes
  // no result (a Kahn network's output does not depend on the schedule), only which process a
  // free thread takes: give the processes on a graph's critical path, the long serial chains of
  // work, a priority by their expected work, so that they do not end an iteration alone while
  // the other threads idle. The sequential and virtual-time executors keep their FIFO order.
  void set_priority(Process& p, unsigned priority) { p.priority_ = priority; }

  // Validates (every port connected, a body for every FnProcess) and freezes the graph.
  Graph build() &&;

 private:
  void adopt(std::string name, std::unique_ptr<Process> p);
  ChannelBase& connect_ports(PortBase& from, PortBase& to, std::size_t depth);

  std::string name_;
  std::vector<std::unique_ptr<Process>> processes_;
  std::vector<std::unique_ptr<ChannelBase>> channels_;
  std::vector<ProcessGroup> groups_;
  std::map<std::string, std::string, std::less<>> clusters_;
  std::map<std::string, Process*, std::less<>> by_name_;
};

}  // namespace mcpl
