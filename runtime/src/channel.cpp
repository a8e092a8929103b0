#include <time.h>

#include "mcpl/runtime/channel.hpp"

#include "mcpl/runtime/process.hpp"

namespace mcpl {

ChannelBase::ChannelBase(std::string name, PortBase& out, PortBase& in, std::size_t depth)
    : type_name_(out.type_name()),
      out_port_(&out),
      in_port_(&in),
      producer_(&out.owner()),
      consumer_(&in.owner()),
      depth_(depth),
      initial_depth_(depth) {
  name_ = std::move(name);
}

void ChannelBase::reset_for_run() {
  head_.store(0, std::memory_order_relaxed);
  tail_.store(0, std::memory_order_relaxed);
  depth_ = initial_depth_;
  resize_buffer(capacity_for(depth_));  // empty now: a fresh ring, the old tokens released
  head_cache_ = tail_cache_ = 0;
  area_p_ = area_c_ = 0;
  last_p_ = last_c_ = 0;
  high_water_ = 0;
  full_wait_ = empty_wait_ = 0;
  full_waits_ = empty_waits_ = 0;
  reader_deferred_at_ = writer_deferred_at_ = 0;
  reader_wake_deferred_ = writer_wake_deferred_ = false;
  reader_waiting_.store(0, std::memory_order_relaxed);
  writer_waiting_.store(0, std::memory_order_relaxed);
  closed_.store(false, std::memory_order_relaxed);
  ctx_ = nullptr;
}

void ChannelBase::close() {
  if (closed_.exchange(true, std::memory_order_seq_cst)) return;
  if (ctx_ == nullptr) return;
  // End of stream is always delivered at once: the reader has nothing else to wait for.
  if (is_parked(reader_waiting_, std::memory_order_seq_cst) && take_parked(reader_waiting_))
    ctx_->scheduler->wake(*consumer_);
}

void ChannelBase::notify_reader(std::uint8_t flags, std::uint64_t occupancy, Ticks now) noexcept {
  if (flags & kRecords) record(*producer_, now, 1);
  if (!(flags & kParked)) return;
  const bool now_or_never = !ctx_->concurrent || 2 * occupancy >= depth_ ||
                            (reader_wake_deferred_ && now - reader_deferred_at_ >= ctx_->max_defer_ticks);
  if (now_or_never) {
    if (take_parked(reader_waiting_)) ctx_->scheduler->wake(*consumer_);
    return;
  }
  if (!reader_wake_deferred_) {
    reader_wake_deferred_ = true;
    reader_deferred_at_ = now;
    detail::defer_wake(*producer_, *this);
  }
}

void ChannelBase::notify_writer(std::uint8_t flags, Ticks now) noexcept {
  if (flags & kRecords) record(*consumer_, now, 0);
  if (!(flags & kParked)) return;
  bool now_or_never = !ctx_->concurrent || (writer_wake_deferred_ && now - writer_deferred_at_ >= ctx_->max_defer_ticks);
  if (!now_or_never) {
    const std::uint64_t occ = tail_.load(std::memory_order_acquire) - head_.load(std::memory_order_relaxed);
    now_or_never = 2 * (depth_ - occ) >= depth_;
  }
  if (now_or_never) {
    if (take_parked(writer_waiting_)) ctx_->scheduler->wake(*producer_);
    return;
  }
  if (!writer_wake_deferred_) {
    writer_wake_deferred_ = true;
    writer_deferred_at_ = now;
    detail::defer_wake(*consumer_, *this);
  }
}

void ChannelBase::record_end_of_stream() noexcept { record(*consumer_, ctx_->now(), 2); }

void ChannelBase::record(const Process& p, Ticks now, std::uint8_t kind) noexcept {
  ctx_->service[static_cast<std::size_t>(p.index())].op(now, index_, kind);
}

ChannelBase::Counters ChannelBase::counters(Ticks end) const noexcept {
  Counters c;
  const std::uint64_t t = tail_.load(std::memory_order_acquire);
  const std::uint64_t h = head_.load(std::memory_order_acquire);
  c.tokens = t;
  c.high_water = high_water_;
  const double ap = area_p_ + static_cast<double>(t) * static_cast<double>(end > last_p_ ? end - last_p_ : 0);
  const double ac = area_c_ + static_cast<double>(h) * static_cast<double>(end > last_c_ ? end - last_c_ : 0);
  c.occupancy_area = ap > ac ? ap - ac : 0.0;
  c.full_wait = full_wait_;
  c.empty_wait = empty_wait_;
  c.full_waits = full_waits_;
  c.empty_waits = empty_waits_;
  return c;
}

namespace detail {
void defer_wake(Process& waker, ChannelBase& ch) { waker.deferred_.push_back(&ch); }

void ServiceLog::op(Ticks now, int channel, std::uint8_t kind) noexcept {
  if (full) return;
  if (used->fetch_add(1, std::memory_order_relaxed) >= cap) {
    full = true;
    truncated->store(true, std::memory_order_relaxed);
    return;
  }
  const Ticks t = clock(now);
  if (has_pending) {
    counted.push_back({static_cast<std::uint32_t>(ops.size()), pending});
    pending = {};
    has_pending = false;
  }
  ops.push_back({take_work(acc + stretch(t)), static_cast<std::int32_t>(channel), kind});
  acc = 0;
  mark = t;
}

Ticks ServiceLog::thread_cpu_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<Ticks>(ts.tv_sec) * 1'000'000'000ull + static_cast<Ticks>(ts.tv_nsec);
}
}  // namespace detail

}  // namespace mcpl
