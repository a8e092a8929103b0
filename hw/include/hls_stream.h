// hls::stream<T, DEPTH> for simulating an emitted HLS project on the CPU, where Vitis is not
// installed. Two modes (mcpl_hls_sim::set_mode, or MCPL_HLS_SIM=concurrent in the environment):
//
//  sequential  C simulation as Vitis does it: the processes of a dataflow region are called
//              one after the other and streams are unbounded. Reading an empty stream is an
//              error naming the stream and the process; data left in a stream when it goes
//              out of scope is reported with the stream's name (in RTL it would hang).
//  concurrent  every process of a dataflow region on its own thread, every stream declared
//              in the region bounded at its depth (DEPTH, or 2 as Vitis's default); a read of
//              an empty or a write to a full stream blocks. When every live process of the
//              region is blocked the run stops and reports each blocked process, the stream
//              and FULL or EMPTY: cosim's deadlock, caught without an RTL simulation.
//
// The region is written with three macros that an HLS tool sees as plain calls
// (mcpl_dataflow.h in an emitted project defines them for Vitis):
//
//   void top(...) {
//   #pragma HLS DATAFLOW
//     MCPL_DATAFLOW_BEGIN(top);
//     hls::stream<int, 4> s("s");
//     MCPL_DATAFLOW_CALL(producer, in, s);
//     MCPL_DATAFLOW_CALL(consumer, s, out);
//     MCPL_DATAFLOW_END;
//   }
//
// Everything that allocates or starts threads lives in hw/sim/hls_sim.cpp, not in this
// header: a translation unit of kernels and processes that includes it references no
// operator new, malloc or free (scripts/csim.sh checks that with nm).
#ifndef MCPL_HLS_STREAM_H
#define MCPL_HLS_STREAM_H

#define MCPL_HLS_SIM 1

#include <stddef.h>
#include <string.h>

#include <type_traits>

namespace mcpl_hls_sim {

enum mode { sequential, concurrent };
void set_mode(mode m);
mode current_mode();

struct channel;
channel* channel_open(const char* name, size_t token_size, int depth);
void channel_close(channel* c);  // reports leftover data
void channel_read(channel* c, void* token);
void channel_write(channel* c, const void* token);
bool channel_read_nb(channel* c, void* token);
bool channel_write_nb(channel* c, const void* token);
bool channel_empty(channel* c);
bool channel_full(channel* c);
size_t channel_size(channel* c);
const char* channel_name(channel* c);

// Streams that went out of scope with data in them since the program started (or since the
// last reset_leftovers()); a testbench fails on it.
int leftover_streams();
void reset_leftovers();

// A dataflow region: sequential mode runs each call at once; concurrent mode starts a thread
// per call and join() waits for all of them (or reports the deadlock and ends the program).
class region {
 public:
  explicit region(const char* name);
  ~region();
  template <class F>
  void call(const char* process, const F& f) {
    static_assert(std::is_trivially_copyable<F>::value, "a dataflow call captures by reference");
    call_erased(process, &invoke<F>, &f, sizeof(F));
  }
  void join();

 private:
  template <class F>
  static void invoke(const void* f) {
    (*static_cast<const F*>(f))();
  }
  void call_erased(const char* process, void (*fn)(const void*), const void* closure, size_t size);
  void* impl_;
  region(const region&);
  region& operator=(const region&);
};

}  // namespace mcpl_hls_sim

#define MCPL_DATAFLOW_BEGIN(name) ::mcpl_hls_sim::region mcpl_dataflow_region_(#name)
#define MCPL_DATAFLOW_CALL(fn, ...) mcpl_dataflow_region_.call(#fn, [&]() { fn(__VA_ARGS__); })
#define MCPL_DATAFLOW_END mcpl_dataflow_region_.join()

namespace hls {

// stream<T> is the stream of unspecified depth (2 in concurrent simulation, as Vitis's
// default); stream<T, DEPTH> derives from it, so a process taking stream<T>& accepts both.
template <class T, int DEPTH = 0>
class stream;

template <class T>
class stream<T, 0> {
  static_assert(std::is_trivially_copyable<T>::value, "hls::stream tokens are plain data");

 public:
  stream() : c_(mcpl_hls_sim::channel_open("", sizeof(T), 0)) {}
  explicit stream(const char* name) : c_(mcpl_hls_sim::channel_open(name, sizeof(T), 0)) {}
  ~stream() { mcpl_hls_sim::channel_close(c_); }

  T read() {
    T t;
    mcpl_hls_sim::channel_read(c_, &t);
    return t;
  }
  void read(T& t) { mcpl_hls_sim::channel_read(c_, &t); }
  void operator>>(T& t) { read(t); }
  void write(const T& t) { mcpl_hls_sim::channel_write(c_, &t); }
  void operator<<(const T& t) { write(t); }
  bool read_nb(T& t) { return mcpl_hls_sim::channel_read_nb(c_, &t); }
  bool write_nb(const T& t) { return mcpl_hls_sim::channel_write_nb(c_, &t); }
  bool empty() const { return mcpl_hls_sim::channel_empty(c_); }
  bool full() const { return mcpl_hls_sim::channel_full(c_); }
  size_t size() const { return mcpl_hls_sim::channel_size(c_); }
  const char* name() const { return mcpl_hls_sim::channel_name(c_); }

 protected:
  stream(const char* name, int depth) : c_(mcpl_hls_sim::channel_open(name, sizeof(T), depth)) {}

 private:
  mcpl_hls_sim::channel* c_;
  stream(const stream&);
  stream& operator=(const stream&);
};

template <class T, int DEPTH>
class stream : public stream<T, 0> {
  static_assert(DEPTH >= 1, "hls::stream: the depth must be at least 1");

 public:
  stream() : stream<T, 0>("", DEPTH) {}
  explicit stream(const char* name) : stream<T, 0>(name, DEPTH) {}
};

}  // namespace hls

#endif  // MCPL_HLS_STREAM_H
