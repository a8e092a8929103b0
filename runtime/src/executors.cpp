// The two executors: how a runnable process gets a thread.
#include <tbb/flow_graph.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <array>
#include <deque>
#include <mutex>
#include <utility>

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
      : Engine(g, o, /*concurrent=*/threads > 1, "tbb", threads), graph_(g), arena_(threads), priorities_(o.priorities), slot_(take_slot(this)) {}
  ~TbbEngine() override {
    std::lock_guard lock(yield_mutex());
    yield_slots()[slot_] = YieldSlot{};
  }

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
  // The task captures nothing (what a task captures is written and read on two threads through
  // libtbb, where ThreadSanitizer cannot see the hand-over): it is the one for this engine's
  // yield slot, and takes the process from that slot's mutex-guarded queue.
  void enqueue_yield(Process& p) override {
    {
      std::lock_guard lock(yield_mutex());
      yield_slots()[slot_].push_back(&p);
    }
    flow_->reserve_wait();
    static const std::array<void (*)(tbb::task_arena&), kYieldSlots> enqueue_for_slot = enqueuers(std::make_index_sequence<kYieldSlots>{});
    enqueue_for_slot[slot_](arena_);
  }
  void drive() override {
    flow_->wait_for_all();
    quiesced();
  }

  // Yield slots: one per TBB engine running at once, so that two graphs running at once never
  // take each other's yielded processes (each slot's owner is the engine that holds it, for its
  // whole life; its reserve_wait keeps it alive until its last yield task has run).
  static constexpr std::size_t kYieldSlots = 64;
  struct YieldSlot {
    TbbEngine* owner = nullptr;
    std::deque<Process*> queue;
    void push_back(Process* p) { queue.push_back(p); }
  };
  static std::mutex& yield_mutex() {
    static std::mutex m;
    return m;
  }
  static std::array<YieldSlot, kYieldSlots>& yield_slots() {
    static std::array<YieldSlot, kYieldSlots> s;
    return s;
  }
  static std::size_t take_slot(TbbEngine* e) {
    std::lock_guard lock(yield_mutex());
    for (std::size_t i = 0; i < kYieldSlots; ++i)
      if (!yield_slots()[i].owner) {
        yield_slots()[i].owner = e;
        return i;
      }
    throw GraphError("more than " + std::to_string(kYieldSlots) + " graphs running at once on the TBB executor");
  }
  template <std::size_t I>
  static void run_yield_task() {
    TbbEngine* e;
    Process* q;
    {
      std::lock_guard lock(yield_mutex());
      YieldSlot& s = yield_slots()[I];
      e = s.owner;
      q = s.queue.front();
      s.queue.pop_front();
    }
    e->enqueue(*q);
    e->flow_->release_wait();
  }
  template <std::size_t... I>
  static constexpr std::array<void (*)(tbb::task_arena&), sizeof...(I)> enqueuers(std::index_sequence<I...>) {
    return {{+[](tbb::task_arena& a) { a.enqueue([] { run_yield_task<I>(); }); }...}};
  }

  Graph& graph_;
  tbb::task_arena arena_;
  std::unique_ptr<tbb::flow::graph> flow_;
  std::vector<std::unique_ptr<Node>> nodes_;
  bool priorities_;
  std::size_t slot_;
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
