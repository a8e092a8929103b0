// The simulation side of hls_stream.h: channel storage, the two modes, the dataflow regions'
// threads and the deadlock check. Compiled apart from the kernels (it allocates and starts
// threads, which the kernels' translation unit must not).
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hls_stream.h"

namespace mcpl_hls_sim {

struct channel {
  std::string name;
  size_t token_size = 0;
  size_t depth = 0;         // 0: unbounded
  std::deque<unsigned char> bytes;
  size_t tokens() const { return bytes.size() / token_size; }
};

namespace {

struct waiter {
  const char* process;
  channel* on;
  bool full;  // waits for space (a write), else for data (a read)
};

struct region_state {
  std::string name;
  std::vector<std::thread> threads;
  std::vector<std::unique_ptr<unsigned char[]>> closures;
  int live = 0;                  // processes started and not yet returned
  std::vector<waiter*> blocked;  // processes waiting with no wake-up pending
  struct call {
    const char* process;
    void (*fn)(const void*);
    const void* closure;
  };
  std::vector<call> pending;     // concurrent mode: started by join()
};

// One lock for every channel and region: a simulation, not a fast path.
std::mutex lock;
std::condition_variable changed;
int leftovers = 0;
thread_local const char* current_process = nullptr;  // set on a region's process threads
thread_local region_state* current_region = nullptr;

[[noreturn]] void fail(const std::string& message) {
  std::fprintf(stderr, "csim: error: %s\n", message.c_str());
  std::fflush(stdout);
  std::fflush(stderr);
  std::_Exit(1);  // other threads may hold or wait on the lock: no destructors
}

mode initial_mode() {
  const char* e = std::getenv("MCPL_HLS_SIM");
  if (e == nullptr || std::strcmp(e, "") == 0 || std::strcmp(e, "sequential") == 0) return sequential;
  if (std::strcmp(e, "concurrent") == 0) return concurrent;
  fail(std::string("MCPL_HLS_SIM is '") + e + "': expected 'sequential' or 'concurrent'");
}
mode& the_mode() {
  static mode m = initial_mode();
  return m;
}

std::string who() { return current_process ? std::string("process '") + current_process + "'" : "the testbench"; }

// Called with the lock held when a process has just blocked or returned.
void check_deadlock(region_state& r) {
  if (r.live == 0 || static_cast<int>(r.blocked.size()) < r.live) return;
  std::string m = "deadlock in dataflow region '" + r.name + "': every live process is blocked\n";
  for (const waiter* w : r.blocked) {
    m += "  process '" + std::string(w->process) + "' " + (w->full ? "writes" : "reads") + " stream '" + w->on->name +
         "', which is " + (w->full ? "FULL (depth " + std::to_string(w->on->depth) + ")" : std::string("EMPTY")) + "\n";
  }
  m += "csim: a stream on this cycle is too shallow for the schedule (co-simulation would hang here)";
  fail(m);
}

// Wakes the processes waiting on c for `full` (space) or !full (data): they re-check.
void wake(channel* c, bool full) {
  if (current_region == nullptr) return;
  auto& b = current_region->blocked;
  for (size_t i = 0; i < b.size();)
    if (b[i]->on == c && b[i]->full == full) b.erase(b.begin() + static_cast<long>(i));
    else ++i;
  changed.notify_all();
}

// Blocks the calling process until `ready` holds (concurrent mode, on a process thread).
template <class Ready>
void block(std::unique_lock<std::mutex>& held, channel* c, bool full, Ready ready) {
  region_state& r = *current_region;
  while (!ready()) {
    waiter w{current_process, c, full};
    r.blocked.push_back(&w);
    check_deadlock(r);
    changed.wait(held, [&] {
      for (const waiter* x : r.blocked)
        if (x == &w) return false;
      return true;  // someone woke this waiter
    });
  }
}

bool bounded_blocking() { return the_mode() == concurrent && current_process != nullptr; }

}  // namespace

void set_mode(mode m) { the_mode() = m; }
mode current_mode() { return the_mode(); }

channel* channel_open(const char* name, size_t token_size, int depth) {
  auto* c = new channel;
  c->name = name && *name ? name : "(unnamed)";
  c->token_size = token_size;
  // A stream declared in a dataflow region is bounded in concurrent mode; the testbench's
  // streams (the region's interface) are not.
  if (the_mode() == concurrent && current_region != nullptr) c->depth = depth > 0 ? static_cast<size_t>(depth) : 2;
  return c;
}

void channel_close(channel* c) {
  {
    std::lock_guard<std::mutex> g(lock);
    if (!c->bytes.empty()) {
      ++leftovers;
      std::fprintf(stderr, "csim: warning: hls::stream '%s' contains leftover data (%zu tokens), which may result in RTL simulation hanging\n",
                   c->name.c_str(), c->tokens());
    }
  }
  delete c;
}

void channel_read(channel* c, void* token) {
  std::unique_lock<std::mutex> held(lock);
  if (bounded_blocking()) {
    block(held, c, false, [&] { return !c->bytes.empty(); });
  } else if (c->bytes.empty()) {
    fail("hls::stream '" + c->name + "' is read while empty, by " + who() +
         " (in RTL simulation the read would wait forever)");
  }
  unsigned char* out = static_cast<unsigned char*>(token);
  for (size_t i = 0; i < c->token_size; ++i) {
    out[i] = c->bytes.front();
    c->bytes.pop_front();
  }
  wake(c, true);
}

void channel_write(channel* c, const void* token) {
  std::unique_lock<std::mutex> held(lock);
  if (bounded_blocking() && c->depth > 0) block(held, c, true, [&] { return c->tokens() < c->depth; });
  const unsigned char* in = static_cast<const unsigned char*>(token);
  c->bytes.insert(c->bytes.end(), in, in + c->token_size);
  wake(c, false);
}

bool channel_read_nb(channel* c, void* token) {
  std::lock_guard<std::mutex> g(lock);
  if (c->bytes.empty()) return false;
  unsigned char* out = static_cast<unsigned char*>(token);
  for (size_t i = 0; i < c->token_size; ++i) {
    out[i] = c->bytes.front();
    c->bytes.pop_front();
  }
  wake(c, true);
  return true;
}

bool channel_write_nb(channel* c, const void* token) {
  std::lock_guard<std::mutex> g(lock);
  if (c->depth > 0 && c->tokens() >= c->depth) return false;
  const unsigned char* in = static_cast<const unsigned char*>(token);
  c->bytes.insert(c->bytes.end(), in, in + c->token_size);
  wake(c, false);
  return true;
}

bool channel_empty(channel* c) {
  std::lock_guard<std::mutex> g(lock);
  return c->bytes.empty();
}
bool channel_full(channel* c) {
  std::lock_guard<std::mutex> g(lock);
  return c->depth > 0 && c->tokens() >= c->depth;
}
size_t channel_size(channel* c) {
  std::lock_guard<std::mutex> g(lock);
  return c->tokens();
}
const char* channel_name(channel* c) { return c->name.c_str(); }

int leftover_streams() {
  std::lock_guard<std::mutex> g(lock);
  return leftovers;
}
void reset_leftovers() {
  std::lock_guard<std::mutex> g(lock);
  leftovers = 0;
}

region::region(const char* name) : impl_(new region_state) {
  auto* r = static_cast<region_state*>(impl_);
  r->name = name;
  if (current_region != nullptr && current_process == nullptr) fail("dataflow region '" + r->name + "' opened inside region '" + current_region->name + "'");
  current_region = r;
}

region::~region() {
  auto* r = static_cast<region_state*>(impl_);
  for (auto& t : r->threads)
    if (t.joinable()) t.join();
  if (current_region == r) current_region = nullptr;
  delete r;
}

void region::call_erased(const char* process, void (*fn)(const void*), const void* closure, size_t size) {
  auto* r = static_cast<region_state*>(impl_);
  if (the_mode() == sequential) {
    const char* outer = current_process;
    current_process = process;
    fn(closure);
    current_process = outer;
    return;
  }
  // The closure holds references to the region's streams and arguments, which live until
  // join(): copy its bytes. The threads start together in join(), so that no process can
  // look deadlocked before its partners exist.
  r->closures.emplace_back(new unsigned char[size]);
  std::memcpy(r->closures.back().get(), closure, size);
  r->pending.push_back({process, fn, r->closures.back().get()});
}

void region::join() {
  auto* r = static_cast<region_state*>(impl_);
  {
    std::lock_guard<std::mutex> g(lock);
    r->live = static_cast<int>(r->pending.size());
  }
  for (const auto& p : r->pending)
    r->threads.emplace_back([r, p] {
      current_process = p.process;
      current_region = r;
      p.fn(p.closure);
      std::lock_guard<std::mutex> g(lock);
      --r->live;
      check_deadlock(*r);
      changed.notify_all();
    });
  for (auto& t : r->threads) t.join();
  r->threads.clear();
  r->pending.clear();
  r->closures.clear();
}

}  // namespace mcpl_hls_sim
