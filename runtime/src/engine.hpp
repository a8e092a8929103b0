#pragma once
// The part of execution both executors share: starting the processes, resuming one until it
// parks, parking (the flag protocol of channel.hpp), finishing, growing full channels at an
// artificial deadlock, diagnosing a real one, and collecting the profile. An executor adds
// only how a runnable process gets a thread: a ready queue, or a tbb::flow node.
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "mcpl/runtime/executor.hpp"

namespace mcpl::detail {

class Engine : public Scheduler {
 public:
  Engine(Graph& g, const RunOptions& options, bool concurrent, std::string executor_name, int threads);
  ~Engine() override;
  RunResult run();

  // Stamps the wake time and hands the process to the executor.
  void wake(Process& p) final;

 protected:
  virtual void enqueue(Process& p) = 0;
  // Re-queues a process that gave up the processor; by default like a wake.
  virtual void enqueue_yield(Process& p) { enqueue(p); }
  // Re-queues a process whose virtual clock ran past another's event (WaitKind::timed): it
  // resumes at its own time. Only the virtual-time engine sees these.
  virtual void enqueue_timed(Process& p) { enqueue(p); }
  // The engine's clock: the cycle counter, or the virtual time.
  Ticks clock() const noexcept { return ctx_.now(); }
  RunContext& context() noexcept { return ctx_; }
  // The kind of a process's last suspension, and whether it has finished (for the executor).
  static WaitKind suspended_on(const Process& p) noexcept;
  static bool finished(const Process& p) noexcept;
  // Runs runnable processes until none is left (quiescence).
  virtual void drive() = 0;
  // Runs fn in the executor's context (the TBB arena).
  virtual void within(const std::function<void()>& fn) { fn(); }
  // Resumes p until it parks or finishes. Never called for one process on two threads at once.
  void run_slices(Process& p);
  // The same, for executor callbacks that hold only the process.
  static void run_process(Process& p);
  // Called by the executor once drive() has returned: orders every slice before what follows
  // (the release in run_process pairs with the acquire here).
  void quiesced() { (void)slices_done_.load(std::memory_order_acquire); }

 private:
  bool park(Process& p, Ticks now);
  bool can_resume(Process& p) const;
  void finish(Process& p, Ticks now);
  void flush_deferred(Process& p);
  void account_wait(Process& p, Ticks woke);
  bool grow_one_full_channel();
  DeadlockReport diagnose() const;
  void record_slice(Process& p, Ticks begin, Ticks end, WaitKind kind, const ChannelBase* ch);
  void record_counters(Process& p, Ticks at);
  Profile make_profile(Ticks end) const;
  Trace make_trace() const;
  ServiceRecord make_service(bool completed) const;
  std::uint64_t ns_since_start(Ticks t) const;
  double to_ns(double ticks) const noexcept { return ticks * ns_per_tick_; }

  Graph& graph_;
  RunOptions options_;
  RunContext ctx_;
  std::string executor_name_;
  int threads_;
  double ns_per_tick_ = 1.0;  // 1 in virtual time: its ticks are nanoseconds
  Ticks start_ = 0;
  std::atomic<int> live_{0};
  std::mutex error_mutex_;
  std::exception_ptr first_error_;
  std::string first_error_process_;
  std::vector<std::vector<TraceSlice>> trace_slices_;
  std::vector<std::vector<TraceCounter>> trace_counters_;
  std::atomic<std::size_t> trace_events_{0};
  std::atomic<bool> trace_truncated_{false};
  std::vector<GrownChannel> grown_;
  std::vector<ServiceLog> service_logs_;
  std::atomic<std::size_t> service_used_{0};
  std::atomic<bool> service_truncated_{false};
  std::atomic<std::uint64_t> slices_done_{0};
};

// The virtual-time executor (virtual_engine.cpp).
RunResult run_virtual(Graph& g, const RunOptions& options);

}  // namespace mcpl::detail
