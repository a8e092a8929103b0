// The two executors: how a runnable process gets a thread.
#include <tbb/flow_graph.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <deque>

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
class TbbEngine final : public detail::Engine {
 public:
  TbbEngine(Graph& g, const RunOptions& o, int threads)
      : Engine(g, o, true, "tbb", threads), graph_(g), arena_(threads) {}

 private:
  using Node = tbb::flow::function_node<tbb::flow::continue_msg, tbb::flow::continue_msg>;
  void within(const std::function<void()>& fn) override {
    arena_.execute([&] {
      flow_ = std::make_unique<tbb::flow::graph>();
      for (auto& p : graph_.processes()) {
        Process* proc = p.get();
        nodes_.push_back(std::make_unique<Node>(*flow_, tbb::flow::serial, [this, proc](const tbb::flow::continue_msg&) {
          run_slices(*proc);
          return tbb::flow::continue_msg{};
        }));
      }
      fn();
      nodes_.clear();
      flow_.reset();
    });
  }
  void enqueue(Process& p) override { nodes_[static_cast<std::size_t>(p.index())]->try_put(tbb::flow::continue_msg{}); }
  void drive() override { flow_->wait_for_all(); }

  Graph& graph_;
  tbb::task_arena arena_;
  std::unique_ptr<tbb::flow::graph> flow_;
  std::vector<std::unique_ptr<Node>> nodes_;
};

}  // namespace

std::string to_string(ExecutorKind k) { return k == ExecutorKind::tbb ? "tbb" : "sequential"; }

ExecutorKind parse_executor(const std::string& s) {
  if (s == "tbb") return ExecutorKind::tbb;
  if (s == "sequential" || s == "seq") return ExecutorKind::sequential;
  throw std::invalid_argument("unknown executor '" + s + "' (expected tbb or sequential)");
}

RunResult run(Graph& g, const RunOptions& options) {
  if (options.executor == ExecutorKind::tbb) {
    const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
    TbbEngine e(g, options, threads);
    return e.run();
  }
  SequentialEngine e(g, options);
  return e.run();
}

}  // namespace mcpl
