#pragma once
// The coroutine type of a process body. A body is `Task run()`, a loop of `co_await in.read()`,
// work, `co_await out.write(v)`, like the HLS function it lowers to. Tasks nest: a body may
// `co_await` a helper Task, and the helper's channel waits suspend the whole process (symmetric
// transfer, no thread per process, no stack per process).
#include <coroutine>
#include <exception>
#include <utility>

namespace mcpl {

class Task {
 public:
  struct promise_type {
    std::coroutine_handle<> continuation;  // the awaiting parent; null for a process body
    std::exception_ptr error;

    Task get_return_object() noexcept { return Task{Handle::from_promise(*this)}; }
    std::suspend_always initial_suspend() noexcept { return {}; }
    struct FinalAwaiter {
      bool await_ready() noexcept { return false; }
      std::coroutine_handle<> await_suspend(std::coroutine_handle<promise_type> h) noexcept {
        auto c = h.promise().continuation;
        return c ? c : std::noop_coroutine();
      }
      void await_resume() noexcept {}
    };
    FinalAwaiter final_suspend() noexcept { return {}; }
    void return_void() noexcept {}
    void unhandled_exception() noexcept { error = std::current_exception(); }
  };
  using Handle = std::coroutine_handle<promise_type>;

  Task() noexcept = default;
  explicit Task(Handle h) noexcept : h_(h) {}
  Task(Task&& o) noexcept : h_(std::exchange(o.h_, {})) {}
  Task& operator=(Task&& o) noexcept {
    if (this != &o) {
      reset();
      h_ = std::exchange(o.h_, {});
    }
    return *this;
  }
  Task(const Task&) = delete;
  Task& operator=(const Task&) = delete;
  ~Task() { reset(); }

  // Awaiting a nested task runs it to completion (it may suspend on channels meanwhile).
  bool await_ready() const noexcept { return !h_ || h_.done(); }
  std::coroutine_handle<> await_suspend(std::coroutine_handle<> caller) noexcept {
    h_.promise().continuation = caller;
    return h_;
  }
  void await_resume() const {
    if (h_ && h_.promise().error) std::rethrow_exception(h_.promise().error);
  }

  bool valid() const noexcept { return static_cast<bool>(h_); }
  bool done() const noexcept { return !h_ || h_.done(); }
  Handle handle() const noexcept { return h_; }
  std::exception_ptr error() const noexcept { return h_ ? h_.promise().error : nullptr; }
  // Destroys the frame: the body's locals are destroyed as if it had unwound.
  void reset() noexcept {
    if (h_) {
      h_.destroy();
      h_ = {};
    }
  }

 private:
  Handle h_;
};

}  // namespace mcpl
