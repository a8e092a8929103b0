#pragma once
// A dataflow region as data: what `mcpl lower` checks against Vitis HLS's canonical form and
// writes as a top function. Built by a graph's lowering (graphs/pose/src/lower.cpp); nothing
// here knows what the processes compute.
//
//   arguments  the top function's ports: scalars (s_axilite), configurations (a struct by value,
//              s_axilite), memories in or out (m_axi): the iteration memory and the inputs
//   streams    hls::stream<type, depth> between two processes, with the tokens per call
//   processes  one function call each, its ports in call order (streams and arguments)
#include <cstdint>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcpl::hw {

struct Argument {
  enum class Kind { scalar, config, memory_in, memory_out };
  std::string name, type;  // C identifier; C++ element type
  Kind kind = Kind::scalar;
  long elements = 1;       // memories: the array's size (the m_axi depth)
  std::string bundle;      // memories: the m_axi bundle
  // The recorded CPU run's entry that feeds it (inputs) or that it is compared with (outputs),
  // "{call}" standing for the call's number: what the testbench reads.
  std::string record;
};

struct Stream {
  std::string name, type;  // C identifier; token type
  int depth = 2;
  std::string origin;      // the CPU graph's port this stream lowers ("stream/process.port"), for messages
  // How its tokens relate to the CPU channel's, per call of the region: a CPU token that holds
  // a vector (a message, a core's terms) is `unrolled` into that many stream tokens, and
  // `preload` tokens per call carry what the CPU shares by pointer (the neighbour messages a
  // pairwise core holds). Tokens per call = CPU tokens per iteration x unrolled + preload.
  long unrolled = 1;
  long preload = 0;
};

struct Port {
  enum class Dir { in, out };
  std::string name;  // a stream's or an argument's
  Dir dir = Dir::in;
  long tokens = 0;   // streams: tokens read or written per call
};

struct Process {
  std::string name;      // the CPU graph's process name
  std::string function;  // the C function the region calls
  std::vector<Port> ports;
};

struct Region {
  std::string top;  // the top function's name
  std::vector<Argument> arguments;
  std::vector<Stream> streams;
  std::vector<Process> processes;  // in call order
};

// A break of the dataflow rules, naming the rule and what breaks it.
struct Violation {
  std::string rule, what;
};

// The canonical form's rules, checked before anything is written:
//   single-producer-consumer  every stream has one writing and one reading process; every
//                             memory argument is accessed by one process, in its direction
//                             (scalars and configurations may be read by any)
//   forward                   the calls are in an order where every stream's producer comes
//                             before its consumer (no feedback inside the region: a C
//                             simulation, which calls them in turn, would read an empty stream)
//   static rates              a stream's producer writes as many tokens per call as its consumer
//                             reads (else data is left over or a read blocks for ever)
//   depth                     every stream's depth is at least 1
//   names                     every port names a declared stream or argument, once per process
std::vector<Violation> check_dataflow(const Region& r);

struct DataflowError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Throws DataflowError with every violation, one per line, when there is any.
void require_dataflow(const Region& r);

// A graph's lowering compares its region with the CPU graph it lowers; with any mismatch it
// throws std::logic_error listing them (the lowering's bug, not the user's input).
void require_matching_graph(const std::vector<std::string>& mismatches);

// The top function's signature ("void top(...)"), as write_top writes it and a testbench
// declares it.
std::string top_signature(const Region& r);

// The top function: interface pragmas, the DATAFLOW region, one stream declaration per stream
// (with its depth), one call per process. Processes are declared in `processes_header`.
void write_top(const Region& r, const std::string& processes_header, std::ostream& os);

// A C identifier from any name ("a->b/belief_unary/0" -> "a_b__belief_unary__0").
std::string c_identifier(const std::string& name);

}  // namespace mcpl::hw
