// The virtual-time executor: the sequential executor as a discrete-event simulation.
//
// Every runnable process is an event at a virtual time; the earliest runs first (ties in the
// order they were queued, so a run is the same on every machine). A process's clock is the
// engine's clock while it runs; only `co_await work_for(d)` advances it, and when that takes it
// past another process's event the process is queued again at its own time and the other one
// runs. Every channel operation therefore happens in time order, and the channel's state when
// a process looks at it is its state at that instant of virtual time: blocking reads and
// writes, read_nb / write_nb and end of stream all behave as on hardware where each operation
// takes no time. Waits, work and readiness are exact integers of nanoseconds.
//
// Processors: with virtual_cores = 0 every process has its own (the FPGA's view, and the model
// trace replay uses). With N, a process holds a core from the moment it resumes until it parks,
// yields or finishes (work_for keeps it); a woken process with no free core waits in FIFO order
// for one, and that wait is its "ready" time, as on a desktop with N threads.
#include <deque>
#include <limits>
#include <queue>
#include <stdexcept>
#include <tuple>

#include "engine.hpp"

namespace mcpl::detail {

namespace {

struct Event {
  Ticks at;
  std::uint64_t seq;
  Process* process;
  bool holds_core;  // resumes on the core it has (timed), else needs a free one
  bool operator>(const Event& o) const { return std::tie(at, seq) > std::tie(o.at, o.seq); }
};

class VirtualEngine final : public Engine {
 public:
  VirtualEngine(Graph& g, const RunOptions& o, int processors)
      : Engine(g, o, /*concurrent=*/false, "virtual", processors), cores_(o.virtual_cores), free_(o.virtual_cores) {}

  bool has_event_before(Ticks t) const override { return !events_.empty() && events_.top().at < t; }

 private:
  void push(Process& p, Ticks at, bool holds_core) { events_.push({at, seq_++, &p, holds_core}); }
  Ticks now() { return context().virtual_now; }

  // A wake (or the start): at the waker's time, on a free core.
  void enqueue(Process& p) override { push(p, now(), false); }
  // A yield lets everything else due at this time go first; with nothing due now it waits for
  // the next event, so a process polling with read_nb cannot stop virtual time.
  void enqueue_yield(Process& p) override {
    Ticks at = now();
    if (!events_.empty() && events_.top().at > at) at = events_.top().at;
    push(p, at, false);
  }
  void enqueue_timed(Process& p) override { push(p, now(), true); }

  void release_core() {
    if (cores_ <= 0) return;
    if (!waiting_for_core_.empty()) {  // handed straight on, at this time
      Process* q = waiting_for_core_.front();
      waiting_for_core_.pop_front();
      push(*q, now(), true);
      return;
    }
    ++free_;
  }

  void drive() override {
    while (!events_.empty()) {
      const Event e = events_.top();
      events_.pop();
      context().virtual_now = e.at;
      if (!e.holds_core && cores_ > 0) {
        if (free_ == 0) {
          waiting_for_core_.push_back(e.process);
          continue;
        }
        --free_;
      }
      run_slices(*e.process);
      if (finished(*e.process) || suspended_on(*e.process) != WaitKind::timed) release_core();
    }
  }

  int cores_;
  int free_;
  std::uint64_t seq_ = 0;
  std::priority_queue<Event, std::vector<Event>, std::greater<>> events_;
  std::deque<Process*> waiting_for_core_;
};

}  // namespace

RunResult run_virtual(Graph& g, const RunOptions& o) {
  if (o.executor != ExecutorKind::sequential)
    throw std::invalid_argument("virtual time is a mode of the sequential executor (RunOptions::clock = virtual_time needs "
                                "executor = sequential, not " + to_string(o.executor) + ")");
  if (o.virtual_cores < 0) throw std::invalid_argument("virtual_cores must be 0 (a processor per process) or a count of cores");
  // What the profile calls the threads: the cores, or one per process.
  const int processors = o.virtual_cores > 0 ? o.virtual_cores : std::max<int>(1, static_cast<int>(g.processes().size()));
  VirtualEngine e(g, o, processors);
  return e.run();
}

}  // namespace mcpl::detail
