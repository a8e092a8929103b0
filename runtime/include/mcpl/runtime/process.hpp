#pragma once
// Processes and their ports. A process is a class with named, typed ports as members and a
// coroutine body:
//
//   struct Scale : mcpl::Process {
//     mcpl::In<float> in{this, "in"};
//     mcpl::Out<float> out{this, "out"};
//     float k = 2;
//     mcpl::Task run() override {
//       while (auto v = co_await in.read()) co_await out.write(*v * k);
//     }  // outputs are closed when the body returns
//   };
//
// `read()` yields std::nullopt once the stream is closed and drained. The body never sees the
// scheduler: a blocking read or write suspends the coroutine and the executor resumes it when
// the channel changes state.
#include <array>
#include <chrono>
#include <coroutine>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <typeindex>
#include <utility>
#include <vector>

#include "mcpl/runtime/channel.hpp"
#include "mcpl/runtime/rate.hpp"
#include "mcpl/runtime/rng.hpp"
#include "mcpl/runtime/task.hpp"

namespace mcpl {

class Process;

class PortBase {
 public:
  PortBase(const PortBase&) = delete;
  PortBase& operator=(const PortBase&) = delete;
  virtual ~PortBase() = default;

  const std::string& name() const noexcept { return name_; }
  Process& owner() const noexcept { return *owner_; }
  bool is_input() const noexcept { return is_input_; }
  std::type_index type() const noexcept { return type_; }
  const std::string& type_name() const noexcept { return type_name_; }
  ChannelBase* channel() const noexcept { return channel_; }
  bool connected() const noexcept { return channel_ != nullptr; }
  // "process.port", the name used in messages and in GraphBuilder::connect.
  std::string full_name() const;

  // Declared rate: tokens this port moves per firing of its process (a rational, so a
  // distribute over k replicas writes 1/k per output). Undeclared ports have rate 0; the graph's
  // description (describe.hpp) solves the firings per iteration from the declared ones.
  const Rate& rate() const noexcept { return rate_; }
  void set_rate(Rate r) noexcept { rate_ = r; }

 protected:
  PortBase(Process* owner, std::string name, bool is_input, std::type_index type, std::string type_name);
  // Output ports make the channel of their token type.
  virtual std::unique_ptr<ChannelBase> make_channel(std::string name, PortBase& in, std::size_t depth) = 0;

  Process* owner_;
  std::string name_;
  bool is_input_;
  std::type_index type_;
  std::string type_name_;
  ChannelBase* channel_ = nullptr;
  Rate rate_{0, 1};

  // Between runs of the graph: what the port counted in the last run.
  virtual void reset_for_run() noexcept {}

  friend class GraphBuilder;
  friend class Process;
};

namespace detail {
struct ProcessStats {
  Ticks work = 0;      // resumed and running its body
  Ticks wait_in = 0;   // parked on an empty input
  Ticks wait_out = 0;  // parked on a full output
  Ticks ready = 0;     // woken, waiting for a worker thread
  std::uint64_t slices = 0;
};
struct TraceSlice {
  Ticks begin, end;
  WaitKind kind;  // none = working; read/write = waiting on `channel`
  int channel;
};
struct TraceCounter {
  Ticks at;
  int channel;
  std::uint32_t occupancy;
};
struct TraceBuffer;  // owned by the engine
}  // namespace detail

class Process {
 public:
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  virtual ~Process() = default;

  // The body. Called once per run; the coroutine it returns is resumed by the executor.
  virtual Task run() = 0;

  const std::string& name() const noexcept { return name_; }
  // Kind of process, for profiles and the HLS lowering (the class name unless overridden).
  virtual std::string kind() const;
  const std::vector<PortBase*>& inputs() const noexcept { return inputs_; }
  const std::vector<PortBase*>& outputs() const noexcept { return outputs_; }
  int index() const noexcept { return index_; }

  // The process's own random stream, seeded from the run seed and the process's stream name.
  Rng& rng() noexcept { return rng_; }
  // A random stream for one token, keyed by the token's index in its stream (In::index()).
  // Replicas of a process share the stream name, so a replicated stage draws the same numbers
  // for the same token whichever replica takes it.
  Rng rng_at(std::uint64_t token_index) const noexcept { return Rng(mix_keys(stream_key_, token_index)); }
  const std::string& stream_name() const noexcept { return stream_name_.empty() ? name_ : stream_name_; }
  // The scheduling hint GraphBuilder::set_priority gave (0: none).
  unsigned priority() const noexcept { return priority_; }

  // Gives the processor to other processes (for bodies that poll with read_nb / write_nb).
  struct YieldAwaiter {
    Process* p;
    bool await_ready() const noexcept { return false; }
    void await_suspend(std::coroutine_handle<> h) noexcept { p->suspend_on(h, nullptr, WaitKind::yield); }
    void await_resume() const { p->check_cancelled(); }
  };
  YieldAwaiter yield() noexcept { return YieldAwaiter{this}; }

  // Work of a known cost, `co_await work_for(d)`: the way a process declares what it costs, so
  // that the same body runs on both clocks (RunOptions::clock). In virtual time the engine's
  // clock advances by d and no CPU time is spent (the process lets any process with an earlier
  // event go first); on the wall clock the thread busy-works until it has had d of CPU time,
  // so preemption on a busy machine delays the work but does not shorten it, and d counts as
  // declared work (declare_work) for the service record's `declared` clock.
  struct WorkAwaiter {
    Process* p;
    std::chrono::nanoseconds d;
    bool await_ready();
    void await_suspend(std::coroutine_handle<> h) noexcept { p->suspend_on(h, nullptr, WaitKind::timed); }
    void await_resume() const { p->check_cancelled(); }
  };
  [[nodiscard]] WorkAwaiter work_for(std::chrono::nanoseconds d) noexcept { return WorkAwaiter{this, d}; }

  // The work a kernel just did, priced by its cost model (its own count of what it did: the
  // vertices, triangles and fragments of a raster core), for the service record's `declared`
  // clock (RunOptions::service_clock): the same on every machine and under any load, where a
  // clock measures the machine too. Does not take time or change the schedule; one test when
  // the run records nothing.
  void declare_work(std::chrono::nanoseconds d) noexcept;
  // Up to four counts of what the firing did (a raster core: vertices posed, triangles set up,
  // triangles rasterised, fragments shaded), added up until the next channel operation and
  // recorded with it (ServiceRecord::counts), for models that price work on another machine
  // (hw/model: the FPGA's cycles). Their meaning is the process kind's; recorded on any
  // service clock, ignored when the run records nothing.
  void declare_counts(const std::array<std::uint32_t, 4>& n) noexcept;

  // Used by the awaiters of the ports.
  void suspend_on(std::coroutine_handle<> h, ChannelBase* ch, WaitKind kind) noexcept {
    resume_point_ = h;
    wait_channel_ = ch;
    wait_kind_ = kind;
  }
  void check_cancelled() const;

 protected:
  Process() = default;

 private:
  void add_port(PortBase* p) { (p->is_input() ? inputs_ : outputs_).push_back(p); }
  // Between runs (Graph::reset_run_state): the engine's bookkeeping back to a built process's.
  void reset_for_run();

  std::string name_;
  std::string stream_name_;  // set for replicas: the name of the replicated stage
  unsigned priority_ = 0;
  std::vector<PortBase*> inputs_, outputs_;
  int index_ = -1;

  // Per-run state, owned by whoever runs the process at the moment.
  Rng rng_;
  std::uint64_t stream_key_ = 0;
  Task task_;
  std::coroutine_handle<> resume_point_;
  ChannelBase* wait_channel_ = nullptr;
  WaitKind wait_kind_ = WaitKind::none;
  Ticks wait_since_ = 0;
  Ticks slice_begin_ = 0;
  std::atomic<Ticks> woken_at_{0};  // written by the waker; its release/acquire orders the handover
  std::vector<ChannelBase*> deferred_;
  bool done_ = false;
  bool started_ = false;
  detail::ProcessStats stats_;
  detail::RunContext* ctx_ = nullptr;
  std::vector<detail::TraceSlice>* trace_slices_ = nullptr;
  std::vector<detail::TraceCounter>* trace_counters_ = nullptr;

  friend class PortBase;
  friend class GraphBuilder;
  friend class Graph;
  friend class detail::Engine;
  friend void detail::defer_wake(Process&, ChannelBase&);
  template <class T>
  friend class In;
  template <class T>
  friend class Out;
};

// ---------------------------------------------------------------------------------------------
// Ports

template <class T>
class Out;

template <class T>
class In final : public PortBase {
 public:
  using value_type = T;
  In(Process* owner, std::string name) : PortBase(owner, std::move(name), true, typeid(T), mcpl::type_name<T>()) {
    owner->add_port(this);
  }

  struct ReadAwaiter {
    In* port;
    std::optional<T> value;
    bool await_ready() {
      Channel<T>& c = port->chan();
      c.check_cancelled();
      if (c.has_data()) {
        value.emplace(c.pop());
        ++port->count_;
        return true;
      }
      if (c.closed()) {
        if (c.has_data()) {  // pushed just before the close
          value.emplace(c.pop());
          ++port->count_;
        }  // else end of stream: await_resume records it
        return true;
      }
      return false;
    }
    void await_suspend(std::coroutine_handle<> h) noexcept { port->owner_->suspend_on(h, &port->chan(), WaitKind::read); }
    std::optional<T> await_resume() {
      if (!value) {
        Channel<T>& c = port->chan();
        c.check_cancelled();
        if (c.has_data()) {
          value.emplace(c.pop());
          ++port->count_;
        } else if (!c.closed()) {
          throw ChannelError("internal: reader of '" + c.name() + "' resumed on an empty open channel");
        } else {
          c.note_end_of_stream();
        }
      }
      return std::move(value);
    }
  };
  // Blocking read: suspends while the channel is empty; std::nullopt at end of stream.
  [[nodiscard]] ReadAwaiter read() noexcept { return ReadAwaiter{this, std::nullopt}; }

  // Non-blocking read, as hls::stream::read_nb. Breaks Kahn determinism: the result depends
  // on the schedule. Returns nullopt when empty (or at end of stream: see eos()).
  std::optional<T> read_nb() {
    Channel<T>& c = chan();
    c.check_cancelled();
    if (!c.has_data()) return std::nullopt;
    ++count_;
    return c.pop();
  }
  bool empty() { return !chan().has_data(); }
  // True once the stream is closed and drained.
  bool eos() { return chan().closed() && !chan().has_data(); }

  // Index of the last token read in the stream that feeds this port: 0, 1, 2, ... For a
  // replica behind replicate() it is the token's index in the stage's input stream.
  std::uint64_t index() const noexcept { return offset_ + (count_ - 1) * stride_; }
  std::uint64_t tokens_read() const noexcept { return count_; }

  // Set by replicate(): replica j of k sees tokens j, j+k, j+2k, ...
  void set_stream_position(std::uint64_t offset, std::uint64_t stride) noexcept {
    offset_ = offset;
    stride_ = stride;
  }

 private:
  Channel<T>& chan() const noexcept { return *static_cast<Channel<T>*>(channel_); }
  std::unique_ptr<ChannelBase> make_channel(std::string, PortBase&, std::size_t) override { return nullptr; }
  void reset_for_run() noexcept override { count_ = 0; }
  std::uint64_t count_ = 0;
  std::uint64_t offset_ = 0;
  std::uint64_t stride_ = 1;
};

template <class T>
class Out final : public PortBase {
 public:
  using value_type = T;
  Out(Process* owner, std::string name) : PortBase(owner, std::move(name), false, typeid(T), mcpl::type_name<T>()) {
    owner->add_port(this);
  }

  struct WriteAwaiter {
    Out* port;
    T value;
    bool written = false;
    bool await_ready() {
      Channel<T>& c = port->chan();
      c.check_cancelled();
      port->check_open();
      if (c.has_space()) {
        c.push(std::move(value));
        written = true;
      }
      return written;
    }
    void await_suspend(std::coroutine_handle<> h) noexcept { port->owner_->suspend_on(h, &port->chan(), WaitKind::write); }
    void await_resume() {
      if (written) return;
      Channel<T>& c = port->chan();
      c.check_cancelled();
      if (!c.has_space()) throw ChannelError("internal: writer of '" + c.name() + "' resumed on a full channel");
      c.push(std::move(value));  // space is guaranteed: we were woken by the only consumer
    }
  };
  // Blocking write: suspends while the channel is full.
  [[nodiscard]] WriteAwaiter write(T v) noexcept(std::is_nothrow_move_constructible_v<T>) {
    return WriteAwaiter{this, std::move(v), false};
  }
  // Non-blocking write, as hls::stream::write_nb: false (and nothing written) when full.
  bool write_nb(T v) {
    Channel<T>& c = chan();
    c.check_cancelled();
    check_open();
    if (!c.has_space()) return false;
    c.push(std::move(v));
    return true;
  }
  bool full() { return !chan().has_space(); }
  // Ends the stream. Called automatically when the body returns.
  void close() { chan().close(); }

 private:
  void check_open() const {
    if (channel_->closed()) throw ChannelError("write to '" + full_name() + "' after it was closed");
  }
  Channel<T>& chan() const noexcept { return *static_cast<Channel<T>*>(channel_); }
  std::unique_ptr<ChannelBase> make_channel(std::string name, PortBase& in, std::size_t depth) override {
    return std::make_unique<Channel<T>>(std::move(name), *this, in, depth);
  }
};

// A process whose body is a callable, for small glue and tests:
//   auto& p = b.add<FnProcess>("gen");
//   auto& out = p.output<int>("out");
//   p.body([&]() -> Task { for (int i = 0; i < 3; ++i) co_await out.write(i); });
class FnProcess final : public Process {
 public:
  template <class T>
  In<T>& input(std::string name) {
    auto port = std::make_unique<In<T>>(this, std::move(name));
    In<T>& ref = *port;
    owned_.push_back(std::move(port));
    return ref;
  }
  template <class T>
  Out<T>& output(std::string name) {
    auto port = std::make_unique<Out<T>>(this, std::move(name));
    Out<T>& ref = *port;
    owned_.push_back(std::move(port));
    return ref;
  }
  // The callable must outlive the run: it is kept here, and its coroutine refers to it.
  FnProcess& body(std::function<Task()> f) {
    body_ = std::move(f);
    return *this;
  }
  Task run() override;
  bool has_body() const noexcept { return static_cast<bool>(body_); }
  std::string kind() const override { return kind_.empty() ? "fn" : kind_; }
  FnProcess& set_kind(std::string k) {
    kind_ = std::move(k);
    return *this;
  }

 private:
  std::vector<std::unique_ptr<PortBase>> owned_;
  std::function<Task()> body_;
  std::string kind_;
};

}  // namespace mcpl
