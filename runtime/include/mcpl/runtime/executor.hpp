#pragma once
// Running a graph. Two executors, one semantics (Kahn's): a deterministic single-thread
// executor and a oneTBB executor that schedules every process as a node of a tbb::flow::graph.
// For any graph both give the same outputs, bit for bit, at any thread count.
//
// Two clocks. The wall clock (the cycle counter) measures the run as this machine ran it. The
// virtual clock (sequential executor only) is a discrete-event simulation: a process's work
// is what it declares with `co_await work_for(d)` (Process), time is advanced by the engine,
// and every channel operation happens in time order, so the profile, the trace and the service
// record are exact and the same on any machine, however busy: the slow side of a rate mismatch
// shows exactly the waits the arithmetic gives. By default every process has its own processor
// (the FPGA's view); `virtual_cores` models a desktop of that many cores (a woken process
// waits, "ready", until one is free).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mcpl/runtime/graph.hpp"
#include "mcpl/runtime/profile.hpp"

namespace mcpl {

enum class ExecutorKind { sequential, tbb };
std::string to_string(ExecutorKind k);
ExecutorKind parse_executor(const std::string& s);  // "sequential" | "tbb"; throws otherwise

enum class ClockKind { wall, virtual_time };
std::string to_string(ClockKind k);
ClockKind parse_clock(const std::string& s);  // "wall" | "virtual"; throws otherwise

struct RunOptions {
  ExecutorKind executor = ExecutorKind::sequential;
  int threads = 0;  // TBB worker threads; 0 = one per core
  std::uint64_t seed = 0;
  // What time is (see above). virtual_time needs the sequential executor (run() refuses the
  // TBB one). virtual_cores: 0 = every process its own processor; N = N cores shared by all.
  ClockKind clock = ClockKind::wall;
  int virtual_cores = 0;
  // Parks' bounded scheduling: on an artificial deadlock (some write blocked on a full channel)
  // grow the smallest such channel by one and go on; report the depth each channel needed.
  bool grow_full_channels = false;
  std::size_t max_grown_depth = std::size_t{1} << 20;
  bool trace = false;
  std::size_t trace_event_cap = 400'000;  // about 40 MB of JSON
  double max_defer_us = 20;  // longest a wake may wait to batch hand-offs (TBB only)
  // Whether the TBB executor follows the processes' priorities (GraphBuilder::set_priority);
  // off, every process is served in TBB's own order (to measure what the priorities do).
  bool priorities = true;
  // Record, per process, the sequence of its channel operations (read, write, read of
  // end-of-stream; blocking or not) with the work time before each: RunResult::service, the
  // input of FIFO sizing (fifo_sizing.hpp). Off by default; when off it costs one null test
  // per operation. Capped at service_op_cap operations in all (16 bytes each).
  bool record_service = false;
  std::size_t service_op_cap = 4'000'000;
  // What the recorded work is measured with. thread_cpu: the CPU time of the thread running
  // the process (CLOCK_THREAD_CPUTIME_ID, ~0.2 us a read, its own cost subtracted): time the
  // operating system gave another program is not the process's work, which is what a replay
  // needs on a shared machine. wall: the cycle counter, cheaper, but preemption counts as work.
  // declared: only the work processes declare (Process::declare_work: a kernel's count of what
  // it did, priced by its cost model), the same on every machine and under any load; a process
  // without a cost model is free, as a streaming unit at a token a cycle is next to the kernels.
  // (In virtual time the record is the virtual clock's, whatever this says.)
  enum class ServiceClock { thread_cpu, wall, declared };
  ServiceClock service_clock = ServiceClock::thread_cpu;
};

struct WaitingProcess {
  std::string process;
  std::string channel;
  bool reading = false;  // waits on an EMPTY input; else on a FULL output
  std::size_t depth = 0;
  std::string other_end;  // the process that would have to act
  bool other_end_done = false;
};

struct DeadlockReport {
  std::vector<WaitingProcess> waiting;
  // Each cycle of the wait-for graph, as the sequence of waits around it.
  std::vector<std::vector<WaitingProcess>> cycles;
  bool artificial = false;  // some process waits on a FULL channel: more depth would help
  std::string message;
};

struct GrownChannel {
  std::string channel;
  std::size_t initial_depth = 0;
  std::size_t needed_depth = 0;
};

enum class RunStatus { completed, deadlocked, failed };  // failed: only in ProcessFailure::partial()

struct [[nodiscard]] RunResult {
  RunStatus status = RunStatus::completed;
  std::optional<DeadlockReport> deadlock;
  std::vector<GrownChannel> grown;  // with grow_full_channels: the channels that had to grow
  Profile profile;
  std::optional<Trace> trace;
  std::optional<ServiceRecord> service;  // with record_service
  bool ok() const noexcept { return status == RunStatus::completed; }
};

// Runs the graph to completion (every process returned) or to a deadlock, which is reported
// as soon as no process can run (at quiescence: no timeout). A process that throws stops the whole graph: every other process is unwound
// and run() throws ProcessFailure naming it. A graph runs once.
RunResult run(Graph& g, const RunOptions& options = {});

// Thrown by the command-line tools for a deadlocked run.
class DeadlockError : public std::runtime_error {
 public:
  explicit DeadlockError(DeadlockReport r) : std::runtime_error(r.message), report_(std::move(r)) {}
  const DeadlockReport& report() const noexcept { return report_; }

 private:
  DeadlockReport report_;
};

}  // namespace mcpl
