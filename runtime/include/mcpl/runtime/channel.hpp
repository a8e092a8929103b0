#pragma once
// Channel<T>: a bounded single-producer single-consumer FIFO of depth D >= 1, the software twin
// of an hls::stream with `#pragma HLS STREAM depth=D`.
//
// Positions are monotonic counters (tail = tokens pushed, head = tokens popped); the buffer is a
// power-of-two ring at least D long, the bound D is checked against tail - head. Each side owns
// its cache line: the producer writes tail and its statistics, the consumer head and its own.
// Profiling is always on: one clock read per operation feeds the time-weighted occupancy
// (integral of pushed(t) minus integral of popped(t), each kept by its own side, so no side
// writes the other's line).
//
// Waking: a process that must wait parks itself by raising reader_waiting / writer_waiting and
// re-checking the condition; the other side, after changing the state, clears the flag with an
// exchange and, if it won it, wakes the process through the scheduler. Exactly one party wins,
// so every suspension is resumed exactly once. In the concurrent (TBB) executor a wake may be
// deferred until the channel is half full (or half free), until a short time has passed, or
// until the waking process parks itself, so that producer and consumer hand over in batches
// instead of spawning a task per token.
//
// Recording (RunOptions::record_service): the flag bytes carry a second bit, constant during a
// run, that says the side testing the byte records its operations. A push or a pop thus tests
// one byte whether or not anything is recorded, and a recorded operation takes the out-of-line
// path of the wake: off, the recording adds no instruction to the hot path and no field to the
// channel or the process (the logs hang off the run's context).
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <typeindex>
#include <vector>

#include "mcpl/runtime/clock.hpp"
#include "mcpl/runtime/errors.hpp"
#include "mcpl/runtime/interrupt.hpp"

namespace mcpl {

class Process;
class PortBase;
class ChannelBase;

namespace detail {

class Engine;

class Scheduler {
 public:
  virtual ~Scheduler() = default;
  // Makes a parked process runnable. Called by the party that won the waiting flag.
  virtual void wake(Process& p) = 0;
  // Virtual time: whether another process has something to do before time t (then the running
  // process, whose clock has reached t, must let it go first).
  virtual bool has_event_before(Ticks) const { return false; }
};

struct ServiceLog;

// What one run shares with every channel of the graph.
struct RunContext {
  Scheduler* scheduler = nullptr;
  bool concurrent = false;  // channels are used from several threads: fences and deferred wakes
  std::atomic<bool> cancelled{false};
  Ticks max_defer_ticks = 0;  // longest a wake may be deferred
  ServiceLog* service = nullptr;  // RunOptions::record_service: one log per process, by index
  // The injected clock: the cycle counter, or (ClockKind::virtual_time) the engine's virtual
  // time in nanoseconds, the running process's own time.
  bool virtual_time = false;
  Ticks virtual_now = 0;
  Ticks now() const noexcept { return virtual_time ? virtual_now : now_ticks(); }
};

// Adds a pending wake of `ch` to the process that is running (the one changing the channel).
void defer_wake(Process& waker, ChannelBase& ch);

// RunOptions::record_service: one process's channel operations in order, each with the work
// (ticks running the body) since the previous one. Written only by the thread running the
// process; the engine marks the start of every slice and adds each slice's tail to `acc`.
struct ServiceOpRaw {
  Ticks work;
  std::int32_t channel;
  std::uint8_t kind;  // 0 read, 1 write, 2 read of end-of-stream
};
// A firing's counts (Process::declare_counts) attached to the operation that follows them.
struct CountedOpRaw {
  std::uint32_t op;  // index into ops
  std::array<std::uint32_t, 4> n;
};
struct alignas(64) ServiceLog {
  std::vector<ServiceOpRaw> ops;
  std::vector<CountedOpRaw> counted;
  std::array<std::uint32_t, 4> pending{};  // declared since the last operation
  bool has_pending = false;
  // Both in ticks, or both in thread CPU nanoseconds (cpu_clock).
  Ticks mark = 0;  // start of the current stretch of work
  Ticks acc = 0;   // work since the last operation in earlier slices
  bool cpu_clock = false;
  bool declared_mode = false;  // ServiceClock::declared: the process's declarations count
  Ticks declared = 0;          // declared since the last operation (ns)
  Ticks clock_cost = 0;  // what one read of the CPU clock adds to a measured stretch
  bool full = false;
  std::atomic<std::size_t>* used = nullptr;  // shared budget of operations
  std::atomic<bool>* truncated = nullptr;
  std::size_t cap = 0;
  void op(Ticks now, int channel, std::uint8_t kind) noexcept;
  // The work since the last operation: what was declared (declared_mode), else the clock's
  // stretches; resets.
  Ticks take_work(Ticks measured) noexcept {
    const Ticks w = declared_mode ? declared : measured;
    declared = 0;
    return w;
  }
  // The clock the stretches are measured with: `now` (ticks), or the thread's CPU time.
  Ticks clock(Ticks now) const noexcept { return cpu_clock ? thread_cpu_ns() : now; }
  // A stretch from mark to t, less the clock's own cost.
  Ticks stretch(Ticks t) const noexcept { return t > mark + clock_cost ? t - mark - clock_cost : 0; }
  static Ticks thread_cpu_ns() noexcept;
};

}  // namespace detail

// none: working; read / write: parked on a channel; yield: gave up the processor; timed: in
// virtual time, its clock ran past another process's next event (work_for), and it resumes at
// its own time, still holding its processor.
enum class WaitKind : std::uint8_t { none, read, write, yield, timed };

class ChannelBase {
 public:
  ChannelBase(const ChannelBase&) = delete;
  ChannelBase& operator=(const ChannelBase&) = delete;
  virtual ~ChannelBase() = default;

  const std::string& name() const noexcept { return name_; }
  PortBase& out_port() const noexcept { return *out_port_; }
  PortBase& in_port() const noexcept { return *in_port_; }
  Process& producer() const noexcept { return *producer_; }
  Process& consumer() const noexcept { return *consumer_; }
  const std::string& type_name() const noexcept { return type_name_; }
  std::size_t depth() const noexcept { return depth_; }
  std::size_t initial_depth() const noexcept { return initial_depth_; }
  int index() const noexcept { return index_; }

  std::uint64_t pushed() const noexcept { return tail_.load(std::memory_order_acquire); }
  std::uint64_t popped() const noexcept { return head_.load(std::memory_order_acquire); }
  std::size_t occupancy() const noexcept {
    const std::uint64_t h = head_.load(std::memory_order_acquire);
    const std::uint64_t t = tail_.load(std::memory_order_acquire);
    return static_cast<std::size_t>(t - h);
  }
  bool closed() const noexcept { return closed_.load(std::memory_order_acquire); }

  // --- the producer's side -------------------------------------------------------------------
  bool has_space() noexcept {
    const std::uint64_t t = tail_.load(std::memory_order_relaxed);
    if (t - head_cache_ < depth_) return true;
    head_cache_ = head_.load(std::memory_order_seq_cst);
    return t - head_cache_ < depth_;
  }
  // Marks the end of the stream; the consumer drains what is left, then reads end-of-stream.
  void close();

  // --- the consumer's side -------------------------------------------------------------------
  bool has_data() noexcept {
    const std::uint64_t h = head_.load(std::memory_order_relaxed);
    if (tail_cache_ != h) return true;
    tail_cache_ = tail_.load(std::memory_order_seq_cst);
    return tail_cache_ != h;
  }

  // The consumer read end-of-stream (closed and drained): recorded under record_service.
  void note_end_of_stream() noexcept {
    if (writer_waiting_.load(std::memory_order_relaxed) & kRecords) [[unlikely]] record_end_of_stream();
  }

  // Another process failed (the run unwinds), or a stop was requested (interrupt.hpp): the
  // process that sees it first ends the run with Interrupted.
  void check_cancelled() const {
    if (ctx_->cancelled.load(std::memory_order_relaxed)) throw GraphCancelled{};
    if (stop_requested()) [[unlikely]] throw Interrupted{};
  }

  // --- profile (read after the run) ----------------------------------------------------------
  struct Counters {
    std::uint64_t tokens = 0;
    std::size_t high_water = 0;
    double occupancy_area = 0;  // token-ticks
    Ticks full_wait = 0;        // producer parked on full
    Ticks empty_wait = 0;       // consumer parked on empty
    std::uint64_t full_waits = 0, empty_waits = 0;
  };
  // Closes the occupancy integrals at time `end` and returns the counters.
  Counters counters(Ticks end) const noexcept;

 protected:
  ChannelBase(std::string name, PortBase& out, PortBase& in, std::size_t depth);
  virtual void resize_buffer(std::size_t new_capacity) = 0;
  // Between runs: drops what a run left behind (tokens, counters, a grown depth) so the next
  // run starts as the first did.
  void reset_for_run();
  static std::size_t capacity_for(std::size_t depth) noexcept {
    std::size_t c = 1;
    while (c < depth) c <<= 1;
    return c;
  }

  // Producer-side bookkeeping after the token is in the slot at position t.
  void after_push(std::uint64_t t) noexcept {
    const Ticks now = ctx_->now();
    area_p_ += static_cast<double>(t) * static_cast<double>(now - last_p_);
    last_p_ = now;
    // The seq_cst store and the seq_cst load of the flag below pair with park()'s seq_cst flag
    // raise and re-check (a Dekker handshake): one side always sees the other.
    // (Two constant-order stores: a memory order chosen at run time compiles to seq_cst.)
    if (ctx_->concurrent) tail_.store(t + 1, std::memory_order_seq_cst);
    else tail_.store(t + 1, std::memory_order_release);
    std::uint64_t occ = t + 1 - head_cache_;
    if (occ > high_water_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      occ = t + 1 - head_cache_;
      if (occ > high_water_) high_water_ = static_cast<std::size_t>(occ);
    }
    // One test for both the parked reader and the recording (kRecords, the producer records).
    if (const std::uint8_t f = reader_waiting_.load(std::memory_order_seq_cst)) notify_reader(f, occ, now);
  }
  void after_pop(std::uint64_t h) noexcept {
    const Ticks now = ctx_->now();
    area_c_ += static_cast<double>(h) * static_cast<double>(now - last_c_);
    last_c_ = now;
    if (ctx_->concurrent) head_.store(h + 1, std::memory_order_seq_cst);
    else head_.store(h + 1, std::memory_order_release);
    if (const std::uint8_t f = writer_waiting_.load(std::memory_order_seq_cst)) notify_writer(f, now);
  }
  // Out of line, called when the flag byte is not zero: records the operation (kRecords), then
  // wakes the parked process (kParked) now or later.
  void notify_reader(std::uint8_t flags, std::uint64_t occupancy, Ticks now) noexcept;
  void notify_writer(std::uint8_t flags, Ticks now) noexcept;
  void record_end_of_stream() noexcept;
  void record(const Process& p, Ticks now, std::uint8_t kind) noexcept;

  // The bits of reader_waiting_ / writer_waiting_.
  using Flags = std::atomic<std::uint8_t>;
  static constexpr std::uint8_t kParked = 1;   // the reader (writer) is parked on this channel
  static constexpr std::uint8_t kRecords = 2;  // the producer (consumer) records: record_service
  // Parks: raises kParked (seq_cst, the Dekker handshake with after_push / after_pop).
  static void raise_parked(Flags& f) noexcept { f.fetch_or(kParked, std::memory_order_seq_cst); }
  // Clears kParked; true for the one party that cleared it (and must wake the process). An
  // exchange that writes kRecords back as it was: it does not change during a run.
  static bool take_parked(Flags& f) noexcept {
    const std::uint8_t keep = f.load(std::memory_order_relaxed) & kRecords;
    return (f.exchange(keep, std::memory_order_acq_rel) & kParked) != 0;
  }
  static bool is_parked(const Flags& f, std::memory_order order) noexcept { return (f.load(order) & kParked) != 0; }

  std::uint64_t mask_ = 0;

  // Producer's line.
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  std::uint64_t head_cache_ = 0;
  double area_p_ = 0;
  Ticks last_p_ = 0;
  std::size_t high_water_ = 0;
  Ticks full_wait_ = 0;
  std::uint64_t full_waits_ = 0;
  Ticks reader_deferred_at_ = 0;
  bool reader_wake_deferred_ = false;

  // Consumer's line.
  alignas(64) std::atomic<std::uint64_t> head_{0};
  std::uint64_t tail_cache_ = 0;
  double area_c_ = 0;
  Ticks last_c_ = 0;
  Ticks empty_wait_ = 0;
  std::uint64_t empty_waits_ = 0;
  Ticks writer_deferred_at_ = 0;
  bool writer_wake_deferred_ = false;

  // Shared flags. reader_waiting_ is tested by the producer after every push, writer_waiting_
  // by the consumer after every pop: kParked (the other side waits) | kRecords (the testing side
  // records).
  alignas(64) Flags reader_waiting_{0};
  Flags writer_waiting_{0};
  std::atomic<bool> closed_{false};

  // Set at build time.
  std::string name_;
  std::string type_name_;
  PortBase* out_port_;
  PortBase* in_port_;
  Process* producer_;
  Process* consumer_;
  std::size_t depth_;
  std::size_t initial_depth_;
  int index_ = -1;
  detail::RunContext* ctx_ = nullptr;

  friend class Graph;
  friend class GraphBuilder;
  friend class detail::Engine;
  friend void detail::defer_wake(Process&, ChannelBase&);
};

template <class T>
class Channel final : public ChannelBase {
 public:
  Channel(std::string name, PortBase& out, PortBase& in, std::size_t depth)
      : ChannelBase(std::move(name), out, in, depth) {
    resize_buffer(capacity_for(depth));
  }

  // Producer: requires has_space().
  void push(T&& v) noexcept(std::is_nothrow_move_assignable_v<T>) {
    const std::uint64_t t = tail_.load(std::memory_order_relaxed);
    slots_[t & mask_] = std::move(v);
    after_push(t);
  }
  // Consumer: requires has_data().
  T pop() noexcept(std::is_nothrow_move_constructible_v<T>) {
    const std::uint64_t h = head_.load(std::memory_order_relaxed);
    T v = std::move(slots_[h & mask_]);
    after_pop(h);
    return v;
  }

 private:
  // Only while no process runs (between runs, or at quiescence when growing a full channel).
  // Tokens still held (a run that deadlocked or failed) move over; reset_for_run empties the
  // ring first, so they are released.
  void resize_buffer(std::size_t new_capacity) override {
    std::unique_ptr<T[]> fresh(new T[new_capacity]);
    const std::uint64_t h = head_.load(std::memory_order_relaxed);
    const std::uint64_t t = tail_.load(std::memory_order_relaxed);
    const std::uint64_t new_mask = new_capacity - 1;
    for (std::uint64_t i = h; i != t; ++i) fresh[i & new_mask] = std::move(slots_[i & mask_]);
    slots_ = std::move(fresh);
    mask_ = new_mask;
  }
  std::unique_ptr<T[]> slots_;
};

}  // namespace mcpl
