#pragma once
// replicate(): one stage becomes k copies behind an order-preserving distribute/collect pair,
// as an HLS designer replicates a core. Token i goes to replica i mod k and is collected back
// in the same order, and each replica's In::index() and rng_at() see the token's index in the
// stage's stream, so replicating a stage changes its speed, never its results.
//
// The stage class P must have exactly one input port `in` and one output port `out` and must
// write exactly one output per input (a per-token map, as a raster core is).
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "mcpl/runtime/graph.hpp"

namespace mcpl {

template <class T>
class Distribute final : public Process {
 public:
  In<T> in{this, "in"};
  std::vector<std::unique_ptr<Out<T>>> outs;
  explicit Distribute(std::size_t k) {
    // A firing moves one token: in at 1, each output at 1/k.
    in.set_rate(Rate(1));
    for (std::size_t j = 0; j < k; ++j) {
      outs.push_back(std::make_unique<Out<T>>(this, "out" + std::to_string(j)));
      outs.back()->set_rate(Rate(1, static_cast<std::int64_t>(k)));
    }
  }
  std::string kind() const override { return "distribute"; }
  Task run() override {
    std::size_t j = 0;
    const std::size_t k = outs.size();
    while (auto v = co_await in.read()) {
      co_await outs[j]->write(std::move(*v));
      j = (j + 1 == k) ? 0 : j + 1;
    }
  }
};

template <class T>
class Collect final : public Process {
 public:
  std::vector<std::unique_ptr<In<T>>> ins;
  Out<T> out{this, "out"};
  explicit Collect(std::size_t k) {
    out.set_rate(Rate(1));
    for (std::size_t j = 0; j < k; ++j) {
      ins.push_back(std::make_unique<In<T>>(this, "in" + std::to_string(j)));
      ins.back()->set_rate(Rate(1, static_cast<std::int64_t>(k)));
    }
  }
  std::string kind() const override { return "collect"; }
  Task run() override {
    std::size_t j = 0;
    const std::size_t k = ins.size();
    for (;;) {
      auto v = co_await ins[j]->read();
      if (!v) break;
      co_await out.write(std::move(*v));
      j = (j + 1 == k) ? 0 : j + 1;
    }
    // Every other replica must have ended too; a replica that wrote more outputs than it read
    // inputs would silently reorder the stream.
    for (std::size_t i = 0; i < k; ++i) {
      if (auto extra = co_await ins[i]->read()) {
        throw ChannelError("replica feeding '" + ins[i]->full_name() +
                           "' wrote more outputs than it read inputs; replicate() needs one output per input");
      }
    }
  }
};

namespace detail {
template <class Port>
struct port_value;
template <class T>
struct port_value<In<T>> {
  using type = T;
};
template <class T>
struct port_value<Out<T>> {
  using type = T;
};
}  // namespace detail

template <class P>
struct Replicated {
  using InT = typename detail::port_value<std::remove_cvref_t<decltype(std::declval<P&>().in)>>::type;
  using OutT = typename detail::port_value<std::remove_cvref_t<decltype(std::declval<P&>().out)>>::type;
  In<InT>& in;     // connect the stage's input here
  Out<OutT>& out;  // and its output from here
  std::vector<P*> replicas;
  Process* distribute = nullptr;  // with more than one replica
  Process* collect = nullptr;
  // Every process of the stage, to put them in a cluster.
  std::vector<const Process*> members() const {
    std::vector<const Process*> m(replicas.begin(), replicas.end());
    if (distribute) m.push_back(distribute);
    if (collect) m.push_back(collect);
    return m;
  }
};

// The depth of each internal channel, by the port it leaves (e.g. "stage/distribute.out2",
// "stage/1.out"): what lets a FIFO sizing set every channel of a replicated stage on its own.
using DepthOf = std::function<std::size_t(const PortBase& from)>;

// Adds stage `name` replicated k times. Processes: name/distribute, name/0 .. name/(k-1),
// name/collect; with k == 1 the stage alone, under `name`. `depth` is the depth of the
// internal channels (a number, or a DepthOf); `args` are passed to every replica's constructor.
template <class P, class... Args>
Replicated<P> replicate(GraphBuilder& b, const std::string& name, std::size_t k, const DepthOf& depth, Args&&... args) {
  using R = Replicated<P>;
  using InT = typename R::InT;
  using OutT = typename R::OutT;
  if (k == 0) throw GraphError("replicate '" + name + "': the number of replicas must be at least 1");
  if (k == 1) {
    P& only = b.add<P>(name, args...);
    b.add_group({name, {name}, "", ""});
    return R{only.in, only.out, {&only}};
  }
  auto& dist = b.add<Distribute<InT>>(name + "/distribute", k);
  auto& coll = b.add<Collect<OutT>>(name + "/collect", k);
  std::vector<P*> reps;
  for (std::size_t j = 0; j < k; ++j) {
    P& r = b.add<P>(name + "/" + std::to_string(j), args...);
    b.set_stream_name(r, name);
    r.in.set_stream_position(j, k);
    b.connect(*dist.outs[j], r.in, depth(*dist.outs[j]));
    b.connect(r.out, *coll.ins[j], depth(r.out));
    reps.push_back(&r);
  }
  ProcessGroup group{name, {}, dist.name(), coll.name()};
  for (const P* r : reps) group.replicas.push_back(r->name());
  b.add_group(std::move(group));
  return R{dist.in, coll.out, std::move(reps), &dist, &coll};
}

template <class P, class... Args>
Replicated<P> replicate(GraphBuilder& b, const std::string& name, std::size_t k, std::size_t depth, Args&&... args) {
  return replicate<P>(b, name, k, DepthOf([depth](const PortBase&) { return depth; }), std::forward<Args>(args)...);
}

}  // namespace mcpl
