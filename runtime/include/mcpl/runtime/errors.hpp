#pragma once
// The runtime's exceptions. GraphError: bad wiring found while building (user input).
// ProcessFailure: a process body threw; carries the process name and the original exception.
// ChannelError: misuse of a channel at run time (a write after close).
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <typeinfo>

namespace mcpl {

struct RunResult;

class GraphError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ChannelError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

class ProcessFailure : public std::runtime_error {
 public:
  ProcessFailure(std::string process, std::exception_ptr cause, const std::string& what)
      : std::runtime_error("process '" + process + "' failed: " + what),
        process_(std::move(process)),
        cause_(std::move(cause)) {}
  const std::string& process() const noexcept { return process_; }
  const std::exception_ptr& cause() const noexcept { return cause_; }
  [[noreturn]] void rethrow_cause() const { std::rethrow_exception(cause_); }
  // What the run had done until it failed (RunStatus::failed): the profile up to the failure,
  // and the trace when one was asked for, to write out and look at. Null when the failure came
  // before the run started (a body that threw before its first statement).
  const std::shared_ptr<const RunResult>& partial() const noexcept { return partial_; }
  void set_partial(std::shared_ptr<const RunResult> r) { partial_ = std::move(r); }

 private:
  std::string process_;
  std::exception_ptr cause_;
  std::shared_ptr<const RunResult> partial_;
};

// Thrown inside the other processes' channel operations once one process has failed, so that
// they unwind; never escapes run().
class GraphCancelled : public std::exception {
 public:
  const char* what() const noexcept override { return "graph cancelled"; }
};

// Demangled name of a type, for messages.
std::string demangle(const char* mangled);
template <class T>
std::string type_name() {
  return demangle(typeid(T).name());
}

}  // namespace mcpl
