// The lowered design's resources (mcpl/pose/hw_model.hpp): every process instance of the graph
// and every stream between them, priced from the operators its kernel instantiates
// (hw/operators.hpp) at the design's number formats and static sizes. The inventories below
// count the arithmetic of each kernel in graphs/pose/kernels and nodes/*/kernels; what they
// leave out is listed in docs/hardware-model.md.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "graph_processes.hpp"
#include "mcpl/hw/operators.hpp"
#include "mcpl/numeric/format_name.hpp"
#include "mcpl/pose/hw_model.hpp"
#include "mcpl/pose/numeric.hpp"

namespace mcpl::pose {

namespace {

using hw::Resources;

int width_of(const std::map<std::string, std::string>& f, const std::string& role) {
  std::string why;
  const auto n = numeric::parse_format_name(f.at(role), why);
  return n ? n->width : 32;
}
bool is_float(const std::map<std::string, std::string>& f, const std::string& role) {
  std::string why;
  const auto n = numeric::parse_format_name(f.at(role), why);
  return !n || n->kind == numeric::FormatName::Kind::floating;
}

struct Widths {
  int pose, coord, depth, screen, weight;
  bool weight_float;
};

// A weight-format operation: floating point or fixed.
Resources weight_add(const Widths& w) { return w.weight_float ? hw::float_add() : hw::add(w.weight); }
Resources weight_multiply(const Widths& w) { return w.weight_float ? hw::float_multiply() : hw::multiply(w.weight, w.weight); }
Resources weight_exp(const Widths& w) { return w.weight_float ? hw::float_exp() : Resources{4, 1, 400, 400}; }

// A dual-quaternion product in the pose format: three quaternion products (16 multiplies, 12
// adds each), fully pipelined at II=1.
Resources dq_product(const Widths& w) { return 48.0 * hw::multiply(w.pose, w.pose) + 36.0 * hw::add(2 * w.pose); }

// One raster core (nodes/raster/kernels): the part's mesh and the W x W depth buffer in BRAM;
// per vertex a 3 x 3 rotation and translation in the coordinate format and a perspective divide
// in the screen format; per triangle the edge functions' set-up; per fragment three edge
// functions stepped (adds), the depth interpolated (three multiplies) and compared with the
// observation; the seven counters of the likelihood.
Resources raster_core(const Widths& w, long vertices, long triangles, int window) {
  Resources r;
  r += 9.0 * hw::multiply(w.coord, w.pose) + 12.0 * hw::add(w.coord);
  r += 2.0 * hw::multiply(w.screen, w.coord) + hw::divide(w.screen) + 4.0 * hw::add(w.screen);
  r += 6.0 * hw::multiply(w.screen, w.screen) + 6.0 * hw::add(w.screen);
  r += 3.0 * hw::multiply(w.screen, w.depth) + 6.0 * hw::add(w.screen) + 2.0 * hw::add(w.depth);
  r += 7.0 * hw::add(32);
  const int index = std::max(1, static_cast<int>(std::ceil(std::log2(std::max(2L, vertices)))));
  r.bram18 += hw::bram18(vertices, 3 * w.coord) + hw::bram18(triangles, 3 * index) + hw::bram18(static_cast<long>(window) * window, w.depth);
  r.lut += 1500;  // control: the loops' state machines and address generation (estimate)
  r.ff += 2000;
  return r;
}

// One pairwise-potential core: two dual-quaternion products (the joint limits about mu_ut), the
// distance to the range, the exponential and the weight's product, in the weight format.
Resources pairwise_core(const Widths& w) {
  Resources r = 2.0 * dq_product(w) + 8.0 * hw::add(2 * w.pose) + hw::multiply(2 * w.pose, 2 * w.pose);
  r += weight_exp(w) + 2.0 * weight_multiply(w);
  r.lut += 800;
  r.ff += 1000;
  return r;
}

// A sampler (belief or pairwise): the jitter and its composition with the pose, a dual-quaternion
// product; the random engine's draws.
Resources sampler(const Widths& w) {
  Resources r = dq_product(w) + 8.0 * hw::add(w.pose) + 4.0 * hw::multiply(w.pose, w.pose);
  r += Resources{0, 0, 400, 600};  // the counter-based random engine: 64-bit mixing in LUTs
  return r;
}

// Bits of one particle of the iteration memory, of one stream token.
int particle_bits(const Widths& w) { return 8 * w.pose; }

}  // namespace

DesignResources predict_resources(const Problem& p, const hw::Device& device, Architecture arch) {
  const auto f = design_formats(p);
  const Widths w{width_of(f, "pose"), width_of(f, "coord"), width_of(f, "depth"), width_of(f, "screen"), width_of(f, "weight"), is_float(f, "weight")};
  const long M = p.particles();
  EstimateResult unused;
  const Graph g = build_graph(p, unused, {});
  // The part a raster core renders: its stage's node (belief_unary: the stream's s, message_unary: t).
  std::map<std::string, std::size_t> node_of_stage;
  for (const Stream& s : p.streams) {
    node_of_stage[s.name + "/belief_unary"] = s.to;
    node_of_stage[s.name + "/message_unary"] = s.from;
  }
  const auto stage_of = [](const std::string& name) {
    const auto slash = name.rfind('/');
    const std::string last = slash == std::string::npos ? "" : name.substr(slash + 1);
    const bool numbered = !last.empty() && std::all_of(last.begin(), last.end(), [](char c) { return c >= '0' && c <= '9'; });
    return numbered ? name.substr(0, slash) : name;
  };
  // Each process's and stream's resources, with the message stream it belongs to (-1: none, a
  // resampler; a message memory counts as none too: every stream's message is kept, shared
  // datapath or not).
  struct Item {
    std::string kind;
    int stream;
    Resources r;
  };
  std::vector<Item> items;
  const auto stream_of = [&p](const std::string& name, const std::string& kind) {
    if (kind == "resampler" || kind == "message_memory" || kind == "estimates") return -1;
    for (std::size_t e = 0; e < p.streams.size(); ++e)
      if (name.rfind(p.streams[e].name + "/", 0) == 0) return static_cast<int>(e);
    return -1;
  };
  for (const auto& proc : g.processes()) {
    const std::string kind = proc->kind();
    Resources r;
    if (kind == "raster_core") {
      const auto it = node_of_stage.find(stage_of(proc->name()));
      const Node& n = p.nodes.at(it == node_of_stage.end() ? 0 : it->second);
      r = raster_core(w, static_cast<long>(n.unary->vertices.size()), static_cast<long>(n.unary->triangles.size()), n.unary->window);
    } else if (kind == "pairwise_core") {
      r = pairwise_core(w);
    } else if (kind == "belief_sampler" || kind == "pairwise_sampler") {
      r = sampler(w);
    } else if (kind == "adder_tree") {
      r = static_cast<double>(std::max<std::size_t>(1, proc->inputs().size())) * weight_add(w) + weight_multiply(w);
    } else if (kind == "weight_merger") {
      r = weight_multiply(w);
    } else if (kind == "message_memory") {
      // The message being assembled and the one being served (a ping-pong): particles, weights,
      // belief unaries; the normalisation's sum and divide.
      r = Resources{0, 2 * (hw::bram18(M, particle_bits(w)) + 2 * hw::bram18(M, w.weight)), 0, 0} + weight_add(w) + weight_multiply(w);
    } else if (kind == "resampler") {
      // Its messages' slots, the cumulative weights, the new belief; the products over incoming
      // messages, the sum, the search's compares.
      const double k = static_cast<double>(proc->inputs().size());
      r = Resources{0, k * (hw::bram18(M, particle_bits(w)) + hw::bram18(M, w.weight)) + hw::bram18(M, w.weight) + hw::bram18(M, particle_bits(w)), 0, 0};
      r += k * weight_multiply(w) + weight_add(w) + 2.0 * hw::add(w.weight) + sampler(w);
    } else if (kind == "neighbour_fetch") {
      r = Resources{0, 0, 200, 300};  // address generation over the neighbours' messages
    } else if (kind == "distribute" || kind == "collect") {
      r = Resources{0, 0, static_cast<double>(particle_bits(w) + 32) * static_cast<double>(std::max(proc->inputs().size(), proc->outputs().size())) / 4.0,
                    static_cast<double>(particle_bits(w) + 32)};
    } else if (kind == "estimates") {
      continue;  // the host's
    }
    items.push_back({kind, stream_of(proc->name(), kind), r});
  }
  // The streams: FIFOs of the channels that stay streams (sets live in the memories above).
  const std::set<std::string> set_types{type_name<stages::BeliefToken>(), type_name<stages::MessageToken>(), type_name<stages::EstimateToken>()};
  for (const auto& c : g.channels()) {
    if (set_types.count(c->type_name())) continue;
    items.push_back({"streams", stream_of(c->producer().name(), c->producer().kind()), hw::fifo(static_cast<long>(c->depth()), particle_bits(w) + 32)});
  }
  // Per stream: all of them (per_stream), or only the largest stream's datapath (shared), by
  // its DSPs, then BRAM.
  int keep_stream = -2;  // -2: every stream
  if (arch == Architecture::shared) {
    std::vector<Resources> per(p.streams.size());
    for (const Item& it : items)
      if (it.stream >= 0) per[static_cast<std::size_t>(it.stream)] += it.r;
    keep_stream = 0;
    for (std::size_t e = 1; e < per.size(); ++e)
      if (per[e].dsp + per[e].bram18 > per[static_cast<std::size_t>(keep_stream)].dsp + per[static_cast<std::size_t>(keep_stream)].bram18) keep_stream = static_cast<int>(e);
  }
  DesignResources d;
  d.device = device;
  d.architecture = arch;
  for (const Item& it : items) {
    if (keep_stream != -2 && it.stream >= 0 && it.stream != keep_stream) continue;
    d.by_kind[it.kind] += it.r;
    d.total += it.r;
  }
  d.overflows = hw::overflows(d.total, device);
  return d;
}

std::string DesignResources::to_text() const {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(0);
  const auto pct = [](double u, double a) { return 100.0 * u / a; };
  os << "resources of the " << to_string(architecture) << " datapath on " << device.name << " (estimated from the kernels' operators; docs/hardware-model.md):\n";
  os << "  DSP " << total.dsp << " (" << pct(total.dsp, device.capacity.dsp) << " %), BRAM18 " << total.bram18 << " (" << pct(total.bram18, device.capacity.bram18)
     << " %), LUT " << total.lut << " (" << pct(total.lut, device.capacity.lut) << " %), FF " << total.ff << " (" << pct(total.ff, device.capacity.ff) << " %)\n";
  for (const auto& [kind, r] : by_kind)
    os << "    " << kind << ": DSP " << r.dsp << ", BRAM18 " << r.bram18 << ", LUT " << r.lut << ", FF " << r.ff << "\n";
  if (overflows.empty()) {
    os << "  fits the device\n";
  } else {
    os << "  DOES NOT FIT:\n";
    for (const auto& o : overflows) os << "    " << o.message() << "\n";
  }
  return os.str();
}

}  // namespace mcpl::pose
