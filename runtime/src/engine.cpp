#include "engine.hpp"

#include "mcpl/runtime/describe.hpp"

#include <algorithm>
#include <map>
#include <sstream>

namespace mcpl::detail {

Engine::Engine(Graph& g, const RunOptions& options, bool concurrent, std::string executor_name, int threads)
    : graph_(g), options_(options), executor_name_(std::move(executor_name)), threads_(threads) {
  ctx_.scheduler = this;
  ctx_.concurrent = concurrent;
  ctx_.virtual_time = options.clock == ClockKind::virtual_time;
  ns_per_tick_ = ctx_.virtual_time ? 1.0 : ns_per_tick();
  ctx_.max_defer_ticks = static_cast<Ticks>(options.max_defer_us * 1000.0 / ns_per_tick_);
}

WaitKind Engine::suspended_on(const Process& p) noexcept { return p.wait_kind_; }
bool Engine::finished(const Process& p) noexcept { return p.done_; }

Engine::~Engine() {
  // Whatever is still suspended (a deadlock) is unwound here at the latest.
  for (auto& p : graph_.processes_) p->task_.reset();
}

void Engine::wake(Process& p) {
  p.woken_at_.store(clock(), std::memory_order_release);
  enqueue(p);
}

RunResult Engine::run() {
  if (graph_.has_run_) graph_.reset_run_state();  // a graph runs again as it ran the first time
  graph_.has_run_ = true;
  const std::size_t n = graph_.processes_.size();
  if (options_.trace) {
    trace_slices_.resize(n);
    trace_counters_.resize(n);
  }
  if (options_.record_service) {
    service_logs_ = std::vector<ServiceLog>(n);
    // Virtual time records its own clock: the declared work, exactly.
    const bool declared = options_.service_clock == RunOptions::ServiceClock::declared && !ctx_.virtual_time;
    const bool cpu = (options_.service_clock == RunOptions::ServiceClock::thread_cpu || declared) && !ctx_.virtual_time;
    Ticks cost = 0;
    if (cpu) {  // the least of a few back-to-back reads: the clock's own share of a stretch
      cost = ~Ticks{0};
      for (int i = 0; i < 64; ++i) {
        const Ticks a = ServiceLog::thread_cpu_ns(), b = ServiceLog::thread_cpu_ns();
        cost = std::min(cost, b - a);
      }
    }
    for (auto& l : service_logs_) {
      l.used = &service_used_;
      l.truncated = &service_truncated_;
      l.cap = options_.service_op_cap;
      l.cpu_clock = cpu;
      l.declared_mode = declared;
      l.clock_cost = cost;
    }
    ctx_.service = service_logs_.data();
  }
  for (auto& c : graph_.channels_) {
    c->ctx_ = &ctx_;
    if (options_.record_service) {  // both ends record: the producer's bit, the consumer's bit
      c->reader_waiting_.fetch_or(ChannelBase::kRecords, std::memory_order_relaxed);
      c->writer_waiting_.fetch_or(ChannelBase::kRecords, std::memory_order_relaxed);
    }
  }
  for (auto& up : graph_.processes_) {
    Process& p = *up;
    p.ctx_ = &ctx_;
    p.stream_key_ = mix_keys(options_.seed, hash_name(p.stream_name()));
    p.rng_.reseed(mix_keys(p.stream_key_, 0x5eedULL));
    p.deferred_.reserve(p.inputs().size() + p.outputs().size());
    if (options_.trace) {
      p.trace_slices_ = &trace_slices_[static_cast<std::size_t>(p.index())];
      p.trace_counters_ = &trace_counters_[static_cast<std::size_t>(p.index())];
    }
    try {
      p.task_ = p.run();
    } catch (...) {
      throw ProcessFailure(p.name(), std::current_exception(), "its body threw before its first statement");
    }
    if (!p.task_.valid()) throw GraphError("process '" + p.name() + "' returned no coroutine from run()");
    p.resume_point_ = p.task_.handle();
  }
  live_.store(static_cast<int>(n));

  std::optional<DeadlockReport> deadlock;
  Ticks end = 0;
  within([&] {
    start_ = clock();
    for (auto& c : graph_.channels_) c->last_p_ = c->last_c_ = start_;
    for (auto& p : graph_.processes_) wake(*p);
    for (;;) {
      drive();
      if (first_error_ || live_.load() == 0) break;
      if (options_.grow_full_channels && grow_one_full_channel()) continue;
      deadlock = diagnose();
      break;
    }
    end = clock();
  });

  // Parked processes (deadlock or failure) close their last wait at the end of the run.
  for (auto& p : graph_.processes_)
    if (!p->done_) account_wait(*p, end);
  // Unwind every suspended body now: nothing of this run stays alive past run().
  for (auto& p : graph_.processes_) p->task_.reset();

  if (first_error_) {
    std::string what = "unknown exception";
    try {
      std::rethrow_exception(first_error_);
    } catch (const Interrupted&) {
      throw;  // a stop was requested: not a failure of the process that saw it
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    ProcessFailure failure(first_error_process_, first_error_, what);
    auto partial = std::make_shared<RunResult>();
    partial->status = RunStatus::failed;
    partial->profile = make_profile(end);
    if (options_.trace) partial->trace = make_trace();
    failure.set_partial(std::move(partial));
    throw failure;
  }

  RunResult r;
  r.status = deadlock ? RunStatus::deadlocked : RunStatus::completed;
  r.deadlock = std::move(deadlock);
  r.grown = grown_;
  r.profile = make_profile(end);
  if (options_.trace) r.trace = make_trace();
  if (options_.record_service) r.service = make_service(!r.deadlock);
  for (auto& c : graph_.channels_) {
    c->reader_waiting_.fetch_and(static_cast<std::uint8_t>(~ChannelBase::kRecords), std::memory_order_relaxed);
    c->writer_waiting_.fetch_and(static_cast<std::uint8_t>(~ChannelBase::kRecords), std::memory_order_relaxed);
  }
  return r;
}

void Engine::account_wait(Process& p, Ticks woke) {
  if (p.wait_channel_ == nullptr || woke < p.wait_since_) return;
  const Ticks w = woke - p.wait_since_;
  if (p.wait_kind_ == WaitKind::read) {
    p.stats_.wait_in += w;
    p.wait_channel_->empty_wait_ += w;  // the consumer's own counter
    ++p.wait_channel_->empty_waits_;
  } else if (p.wait_kind_ == WaitKind::write) {
    p.stats_.wait_out += w;
    p.wait_channel_->full_wait_ += w;  // the producer's own counter
    ++p.wait_channel_->full_waits_;
  }
  if (p.trace_slices_) record_slice(p, p.wait_since_, woke, p.wait_kind_, p.wait_channel_);
}

void Engine::run_process(Process& p) {
  auto* e = static_cast<Engine*>(p.ctx_->scheduler);
  e->run_slices(p);
  e->slices_done_.fetch_add(1, std::memory_order_release);
}

bool Engine::can_resume(Process& p) const {
  if (p.wait_channel_ == nullptr || ctx_.cancelled.load(std::memory_order_relaxed)) return true;
  ChannelBase& c = *p.wait_channel_;
  if (p.wait_kind_ == WaitKind::read) return c.has_data() || c.closed();
  if (p.wait_kind_ == WaitKind::write) return c.has_space();
  return true;
}

void Engine::run_slices(Process& p) {
  const Ticks woke = p.woken_at_.load(std::memory_order_acquire);
  // A wake can be stale: the waker tests the flag, the parked side consumes what the waker saw
  // and parks again, then the waker's exchange clears the new flag. The woken process checks
  // its own condition and, if it does not hold, simply parks again.
  if (p.started_ && !can_resume(p) && !park(p, woke)) return;
  Ticks now = clock();
  // Clocks of two cores may differ by a few ticks: never let a wait end after the resume.
  const Ticks woke_at = woke < now ? woke : now;
  if (p.started_) account_wait(p, woke_at);
  p.started_ = true;
  p.stats_.ready += now - woke_at;
  for (;;) {
    p.wait_channel_ = nullptr;
    p.wait_kind_ = WaitKind::none;
    p.slice_begin_ = now;
    ServiceLog* const log = ctx_.service ? &ctx_.service[static_cast<std::size_t>(p.index())] : nullptr;
    if (log) [[unlikely]]
      log->mark = log->clock(now);
    p.resume_point_.resume();
    now = clock();
    p.stats_.work += now - p.slice_begin_;
    if (log) [[unlikely]]
      log->acc += log->stretch(log->clock(now));
    ++p.stats_.slices;
    if (p.trace_slices_) record_slice(p, p.slice_begin_, now, WaitKind::none, nullptr);
    if (p.task_.done()) {
      finish(p, now);
      return;
    }
    flush_deferred(p);
    p.wait_since_ = now;
    if (p.trace_counters_) record_counters(p, now);
    if (p.wait_kind_ == WaitKind::yield) {
      p.woken_at_.store(now, std::memory_order_release);
      enqueue_yield(p);  // to the back of the queue
      return;
    }
    if (p.wait_kind_ == WaitKind::timed) {  // virtual time: working on, from its own time
      p.woken_at_.store(now, std::memory_order_release);
      enqueue_timed(p);
      return;
    }
    if (!park(p, now)) return;  // from here on p belongs to whoever wakes it
  }
}

bool Engine::park(Process& p, Ticks) {
  ChannelBase& c = *p.wait_channel_;
  if (p.wait_kind_ == WaitKind::read) {
    ChannelBase::raise_parked(c.reader_waiting_);
    if (c.has_data() || c.closed()) return ChannelBase::take_parked(c.reader_waiting_);
  } else {
    ChannelBase::raise_parked(c.writer_waiting_);
    if (c.has_space()) return ChannelBase::take_parked(c.writer_waiting_);
  }
  return false;
}

void Engine::flush_deferred(Process& p) {
  for (ChannelBase* c : p.deferred_) {
    if (&c->producer() == &p) {
      c->reader_wake_deferred_ = false;
      // Only wake a reader that has something to read: it may have parked again meanwhile.
      if (ChannelBase::is_parked(c->reader_waiting_, std::memory_order_acquire) && c->occupancy() > 0 &&
          ChannelBase::take_parked(c->reader_waiting_))
        wake(c->consumer());
    }
    if (&c->consumer() == &p) {
      c->writer_wake_deferred_ = false;
      if (ChannelBase::is_parked(c->writer_waiting_, std::memory_order_acquire) && c->occupancy() < c->depth_ &&
          ChannelBase::take_parked(c->writer_waiting_))
        wake(c->producer());
    }
  }
  p.deferred_.clear();
}

void Engine::finish(Process& p, Ticks now) {
  p.done_ = true;
  if (std::exception_ptr e = p.task_.error()) {
    bool cancelled = false;
    try {
      std::rethrow_exception(e);
    } catch (const GraphCancelled&) {
      cancelled = true;
    } catch (...) {
    }
    if (!cancelled) {
      std::lock_guard lock(error_mutex_);
      if (!first_error_) {
        first_error_ = e;
        first_error_process_ = p.name();
      }
      ctx_.cancelled.store(true, std::memory_order_seq_cst);
    }
  } else if (!ctx_.cancelled.load(std::memory_order_relaxed)) {
    for (PortBase* out : p.outputs()) out->channel()->close();
  }
  flush_deferred(p);
  if (p.trace_counters_) record_counters(p, now);
  live_.fetch_sub(1, std::memory_order_acq_rel);
}

bool Engine::grow_one_full_channel() {
  ChannelBase* best = nullptr;
  for (auto& up : graph_.processes_) {
    Process& p = *up;
    if (p.done_ || p.wait_kind_ != WaitKind::write) continue;
    ChannelBase* c = p.wait_channel_;
    if (c->consumer().done_ || c->occupancy() < c->depth_) continue;
    if (!best || c->depth_ < best->depth_) best = c;
  }
  if (!best || best->depth_ + 1 > options_.max_grown_depth) return false;
  best->depth_ += 1;
  if (best->depth_ > best->mask_ + 1) best->resize_buffer(ChannelBase::capacity_for(best->depth_));
  auto it = std::find_if(grown_.begin(), grown_.end(), [&](const GrownChannel& g) { return g.channel == best->name(); });
  if (it == grown_.end()) grown_.push_back({best->name(), best->initial_depth_, best->depth_});
  else it->needed_depth = best->depth_;
  if (ChannelBase::take_parked(best->writer_waiting_)) wake(best->producer());
  return true;
}

DeadlockReport Engine::diagnose() const {
  DeadlockReport r;
  const std::size_t n = graph_.processes_.size();
  std::vector<int> next(n, -1);  // wait-for graph: whom each parked process waits for
  std::vector<int> wait_of(n, -1);
  for (auto& up : graph_.processes_) {
    const Process& p = *up;
    if (p.done_ || p.wait_channel_ == nullptr) continue;
    const ChannelBase& c = *p.wait_channel_;
    WaitingProcess w;
    w.process = p.name();
    w.channel = c.name();
    w.reading = p.wait_kind_ == WaitKind::read;
    w.depth = c.depth();
    const Process& other = w.reading ? c.producer() : c.consumer();
    w.other_end = other.name();
    w.other_end_done = other.done_;
    if (!w.reading && c.occupancy() >= c.depth()) r.artificial = r.artificial || !other.done_;
    wait_of[static_cast<std::size_t>(p.index())] = static_cast<int>(r.waiting.size());
    if (!other.done_) next[static_cast<std::size_t>(p.index())] = other.index();
    r.waiting.push_back(std::move(w));
  }
  // Each node has at most one successor: walk from every node, mark the cycles found.
  std::vector<int> state(n, 0);  // 0 new, 1 on the current walk, 2 finished
  for (std::size_t s = 0; s < n; ++s) {
    if (state[s] != 0) continue;
    std::vector<int> walk;
    int v = static_cast<int>(s);
    while (v >= 0 && state[static_cast<std::size_t>(v)] == 0) {
      state[static_cast<std::size_t>(v)] = 1;
      walk.push_back(v);
      v = next[static_cast<std::size_t>(v)];
    }
    if (v >= 0 && state[static_cast<std::size_t>(v)] == 1) {
      std::vector<WaitingProcess> cycle;
      auto at = std::find(walk.begin(), walk.end(), v);
      for (; at != walk.end(); ++at) cycle.push_back(r.waiting[static_cast<std::size_t>(wait_of[static_cast<std::size_t>(*at)])]);
      r.cycles.push_back(std::move(cycle));
    }
    for (int w : walk) state[static_cast<std::size_t>(w)] = 2;
  }

  std::ostringstream m;
  m << "deadlock in graph '" << graph_.name() << "': no process can run and " << r.waiting.size()
    << (r.waiting.size() == 1 ? " waits" : " wait") << "\n";
  for (const auto& w : r.waiting) {
    m << "  '" << w.process << "' waits to " << (w.reading ? "read" : "write") << " channel '" << w.channel << "' ("
      << (w.reading ? "EMPTY" : "FULL") << ", depth " << w.depth << ")";
    if (w.other_end_done) m << ", but '" << w.other_end << "' has finished";
    m << "\n";
  }
  for (const auto& cyc : r.cycles) {
    m << "  cycle: ";
    for (const auto& w : cyc) m << "'" << w.process << "' -[" << w.channel << ": " << (w.reading ? "EMPTY" : "FULL") << "]-> ";
    m << "'" << cyc.front().process << "'\n";
  }
  if (r.artificial)
    m << "  a channel is full: this is an artificial deadlock; deepen the FULL channel or let the run grow it "
         "(RunOptions::grow_full_channels, --grow-fifos)";
  else
    m << "  every wait is on an EMPTY channel (or on a finished process): a true deadlock, more depth will not help";
  r.message = m.str();
  return r;
}

void Engine::record_slice(Process& p, Ticks begin, Ticks end, WaitKind kind, const ChannelBase* ch) {
  if (trace_truncated_.load(std::memory_order_relaxed)) return;
  if (trace_events_.fetch_add(1, std::memory_order_relaxed) >= options_.trace_event_cap) {
    trace_truncated_.store(true, std::memory_order_relaxed);
    return;
  }
  p.trace_slices_->push_back({begin, end, kind, ch ? ch->index() : -1});
}

void Engine::record_counters(Process& p, Ticks at) {
  for (const auto* ports : {&p.inputs(), &p.outputs()}) {
    for (const PortBase* q : *ports) {
      if (trace_truncated_.load(std::memory_order_relaxed)) return;
      if (trace_events_.fetch_add(1, std::memory_order_relaxed) >= options_.trace_event_cap) {
        trace_truncated_.store(true, std::memory_order_relaxed);
        return;
      }
      p.trace_counters_->push_back({at, q->channel()->index(), static_cast<std::uint32_t>(q->channel()->occupancy())});
    }
  }
}

std::uint64_t Engine::ns_since_start(Ticks t) const {
  return t > start_ ? static_cast<std::uint64_t>(to_ns(static_cast<double>(t - start_))) : 0;
}

Profile Engine::make_profile(Ticks end) const {
  // The graph's structure (describe.cpp), then what this run did on it, channel by channel and
  // process by process in the graph's order.
  Profile prof = structure_of(graph_);
  prof.executor = executor_name_;
  prof.threads = threads_;
  const double wall_ticks = static_cast<double>(end - start_);
  prof.wall_ns = to_ns(wall_ticks);
  const double wall = prof.wall_ns > 0 ? prof.wall_ns : 1.0;
  for (std::size_t i = 0; i < graph_.channels_.size(); ++i) {
    const auto k = graph_.channels_[i]->counters(end);
    ChannelProfile& cp = prof.channels[i];
    cp.tokens = k.tokens;
    cp.high_water = k.high_water;
    cp.mean_occupancy = wall_ticks > 0 ? k.occupancy_area / wall_ticks : 0.0;
    cp.full_wait_ns = to_ns(static_cast<double>(k.full_wait));
    cp.empty_wait_ns = to_ns(static_cast<double>(k.empty_wait));
    cp.full_waits = k.full_waits;
    cp.empty_waits = k.empty_waits;
    cp.full_share = cp.full_wait_ns / wall;
    cp.empty_share = cp.empty_wait_ns / wall;
  }
  for (std::size_t i = 0; i < graph_.processes_.size(); ++i) {
    const Process& p = *graph_.processes_[i];
    ProcessProfile& pp = prof.processes[i];
    pp.work_ns = to_ns(static_cast<double>(p.stats_.work));
    pp.wait_in_ns = to_ns(static_cast<double>(p.stats_.wait_in));
    pp.wait_out_ns = to_ns(static_cast<double>(p.stats_.wait_out));
    pp.ready_ns = to_ns(static_cast<double>(p.stats_.ready));
    pp.slices = p.stats_.slices;
    pp.work_share = pp.work_ns / wall;
    pp.wait_in_share = pp.wait_in_ns / wall;
    pp.wait_out_share = pp.wait_out_ns / wall;
  }
  return prof;
}

Trace Engine::make_trace() const {
  Trace t;
  t.cap = options_.trace_event_cap;
  t.truncated = trace_truncated_.load();
  for (const auto& p : graph_.processes_) t.process_names.push_back(p->name());
  for (const auto& c : graph_.channels_) t.channel_names.push_back(c->name());
  for (std::size_t i = 0; i < trace_slices_.size(); ++i)
    for (const auto& s : trace_slices_[i])
      t.slices.push_back({static_cast<int>(i), ns_since_start(s.begin), ns_since_start(s.end),
                          s.kind == WaitKind::none ? 0 : (s.kind == WaitKind::read ? 1 : 2), s.channel});
  for (const auto& v : trace_counters_)
    for (const auto& c : v) t.counters.push_back({c.channel, ns_since_start(c.at), c.occupancy});
  std::sort(t.counters.begin(), t.counters.end(),
            [](const Trace::Counter& a, const Trace::Counter& b) { return a.at_ns < b.at_ns; });
  return t;
}

ServiceRecord Engine::make_service(bool completed) const {
  ServiceRecord r;
  r.truncated = service_truncated_.load();
  r.completed = completed;
  for (const auto& p : graph_.processes_) {
    r.processes.push_back(p->name());
    r.kinds.push_back(p->kind());
  }
  for (const auto& c : graph_.channels_) {
    ServiceRecord::ChannelInfo ci;
    ci.name = c->name();
    ci.out_port = c->out_port().full_name();
    ci.producer = c->producer().index();
    ci.consumer = c->consumer().index();
    ci.depth = c->initial_depth();
    ci.high_water = c->counters(start_).high_water;
    r.channels.push_back(std::move(ci));
  }
  const auto ns = [this](Ticks t) { return static_cast<std::uint64_t>(to_ns(static_cast<double>(t))); };
  for (const auto& l : service_logs_) {
    std::vector<ServiceRecord::Op> ops;
    ops.reserve(l.ops.size());
    const auto op_ns = [&](Ticks t) { return l.cpu_clock ? static_cast<std::uint64_t>(t) : ns(t); };
    for (const auto& o : l.ops) ops.push_back({op_ns(o.work), o.channel, static_cast<ServiceRecord::OpKind>(o.kind)});
    r.ops.push_back(std::move(ops));
    std::vector<ServiceRecord::Counted> counts;
    counts.reserve(l.counted.size());
    for (const auto& c : l.counted) counts.push_back({c.op, c.n});
    r.counts.push_back(std::move(counts));
    r.tail_ns.push_back(l.declared_mode ? l.declared : op_ns(l.acc));
  }
  return r;
}

}  // namespace mcpl::detail
