// The two executors: how a runnable process gets a thread.
#include <tbb/flow_graph.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <deque>
#include <mutex>
#include <tuple>

#include "engine.hpp"

namespace mcpl {

namespace {

// One thread, a FIFO ready queue; a process runs until it parks. Fully deterministic.
class SequentialEngine final : public detail::Engine {
 public:
  SequentialEngine(Graph& g, const RunOptions& o) : Engine(g, o, false, "sequential", 1) {}

 private:
  void enqueue(Process& p) override { ready_.push_back(&p); }
  void drive() override {
    while (!ready_.empty()) {
      Process* p = ready_.front();
      ready_.pop_front();
      run_slices(*p);
    }
  }
  std::deque<Process*> ready_;
};

// Every process is a serial function_node of one tbb::flow::graph; waking a process puts a
// message to its node. The flag protocol guarantees at most one message per parked process,
// and the serial node never runs one process on two threads. The graph's wait_for_all()
// returning is exactly quiescence: no process runs and none is runnable.
//
// The message carries the process through an atomic with release/acquire copies, and the node
// bodies capture nothing: every hand-over from the waking thread to the running one is then an
// edge the C++ memory model (and ThreadSanitizer) can see, not only one inside libtbb.
struct WakeMsg {
  std::atomic<Process*> process{nullptr};
  WakeMsg() = default;
  explicit WakeMsg(Process* p) { process.store(p, std::memory_order_release); }
  WakeMsg(const WakeMsg& o) { process.store(o.process.load(std::memory_order_acquire), std::memory_order_release); }
  WakeMsg& operator=(const WakeMsg& o) {
    process.store(o.process.load(std::memory_order_acquire), std::memory_order_release);
    return *this;
  }
};

class TbbEngine final : public detail::Engine {
 public:
  TbbEngine(Graph& g, const RunOptions& o, int threads)
      // With one thread in the arena nothing runs concurrently: plain stores, immediate wakes.
      : Engine(g, o, /*concurrent=*/threads > 1, "tbb", threads), graph_(g), arena_(threads), priorities_(o.priorities) {}

 private:
  using Node = tbb::flow::function_node<WakeMsg, tbb::flow::continue_msg>;
  void within(const std::function<void()>& fn) override {
    arena_.execute([&] {
      flow_ = std::make_unique<tbb::flow::graph>();
      for (std::size_t i = 0; i < graph_.processes().size(); ++i) {
        // GraphBuilder::set_priority: a prioritised node's tasks go through the flow graph's
        // priority queue, served highest first; the others take TBB's ordinary path.
        const tbb::flow::node_priority_t priority = priorities_ ? graph_.processes()[i]->priority() : tbb::flow::no_priority;
        nodes_.push_back(std::make_unique<Node>(
            *flow_, tbb::flow::serial,
            [](const WakeMsg& m) {
              Process* p = m.process.load(std::memory_order_acquire);
              run_process(*p);
              return tbb::flow::continue_msg{};
            },
            priority));
      }
      fn();
      nodes_.clear();
      flow_.reset();
    });
  }
  void enqueue(Process& p) override { nodes_[static_cast<std::size_t>(p.index())]->try_put(WakeMsg(&p)); }
  // A yielding process goes behind everything runnable: through the arena's FIFO queue, which
  // TBB serves after the spawned tasks (a put to its own node would run it again at once).
  // The task captures nothing; the hand-over is a mutex-guarded queue, visible to TSan.
  void enqueue_yield(Process& p) override {
    {
      std::lock_guard lock(yield_mutex());
      yield_queue().emplace_back(this, &p);
    }
    flow_->reserve_wait();
    arena_.enqueue([] {
      TbbEngine* e;
      Process* q;
      {
        std::lock_guard lock(yield_mutex());
        std::tie(e, q) = yield_queue().front();
        yield_queue().pop_front();
      }
      e->enqueue(*q);
      e->flow_->release_wait();
    });
  }
  static std::mutex& yield_mutex() {
    static std::mutex m;
    return m;
  }
  static std::deque<std::pair<TbbEngine*, Process*>>& yield_queue() {
    static std::deque<std::pair<TbbEngine*, Process*>> q;
    return q;
  }
  void drive() override {
    flow_->wait_for_all();
    quiesced();
  }

  Graph& graph_;
  tbb::task_arena arena_;
  std::unique_ptr<tbb::flow::graph> flow_;
  std::vector<std::unique_ptr<Node>> nodes_;
  bool priorities_;
};

}  // namespace

std::string to_string(ExecutorKind k) { return k == ExecutorKind::tbb ? "tbb" : "sequential"; }

ExecutorKind parse_executor(const std::string& s) {
  if (s == "tbb") return ExecutorKind::tbb;
  if (s == "sequential" || s == "seq") return ExecutorKind::sequential;
  throw std::invalid_argument("unknown executor '" + s + "' (expected tbb or sequential)");
}

std::string to_string(ClockKind k) { return k == ClockKind::virtual_time ? "virtual" : "wall"; }

ClockKind parse_clock(const std::string& s) {
  if (s == "wall") return ClockKind::wall;
  if (s == "virtual") return ClockKind::virtual_time;
  throw std::invalid_argument("unknown clock '" + s + "' (expected wall or virtual)");
}

RunResult run(Graph& g, const RunOptions& options) {
  if (options.clock == ClockKind::virtual_time) return detail::run_virtual(g, options);
  if (options.executor == ExecutorKind::tbb) {
    const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
    TbbEngine e(g, options, threads);
    return e.run();
  }
  SequentialEngine e(g, options);
  return e.run();
}

}  // namespace mcpl
