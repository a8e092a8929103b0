#include "mcpl/runtime/process.hpp"

#include <algorithm>

namespace mcpl {

PortBase::PortBase(Process* owner, std::string name, bool is_input, std::type_index type, std::string type_name)
    : owner_(owner), name_(std::move(name)), is_input_(is_input), type_(type), type_name_(std::move(type_name)) {}

std::string PortBase::full_name() const { return owner_->name() + "." + name_; }

std::string Process::kind() const { return demangle(typeid(*this).name()); }

void Process::check_cancelled() const {
  if (ctx_ != nullptr && ctx_->cancelled.load(std::memory_order_relaxed)) throw GraphCancelled{};
  if (stop_requested()) throw Interrupted{};
}

bool Process::WorkAwaiter::await_ready() {
  p->check_cancelled();
  if (d.count() <= 0) return true;
  if (p->ctx_ != nullptr && p->ctx_->virtual_time) {
    p->ctx_->virtual_now += static_cast<Ticks>(d.count());
    return !p->ctx_->scheduler->has_event_before(p->ctx_->virtual_now);
  }
  p->declare_work(d);  // what it costs, for the declared service clock; then it is spent
  const Ticks until = detail::ServiceLog::thread_cpu_ns() + static_cast<Ticks>(d.count());
  while (detail::ServiceLog::thread_cpu_ns() < until) {
  }
  return true;
}

void Process::declare_work(std::chrono::nanoseconds d) noexcept {
  if (ctx_ == nullptr || ctx_->service == nullptr) return;
  detail::ServiceLog& log = ctx_->service[static_cast<std::size_t>(index_)];
  if (!log.declared_mode) return;
  log.declared += static_cast<Ticks>(std::max<std::int64_t>(0, d.count()));
}

void Process::reset_for_run() {
  task_.reset();
  resume_point_ = {};
  wait_channel_ = nullptr;
  wait_kind_ = WaitKind::none;
  wait_since_ = slice_begin_ = 0;
  woken_at_.store(0, std::memory_order_relaxed);
  deferred_.clear();
  done_ = started_ = false;
  stats_ = {};
  ctx_ = nullptr;
  trace_slices_ = nullptr;
  trace_counters_ = nullptr;
  for (PortBase* q : inputs_) q->reset_for_run();
  for (PortBase* q : outputs_) q->reset_for_run();
}

void Process::declare_counts(const std::array<std::uint32_t, 4>& n) noexcept {
  if (ctx_ == nullptr || ctx_->service == nullptr) return;
  detail::ServiceLog& log = ctx_->service[static_cast<std::size_t>(index_)];
  for (std::size_t i = 0; i < n.size(); ++i) log.pending[i] += n[i];
  log.has_pending = true;
}

Task FnProcess::run() { return body_(); }

}  // namespace mcpl
