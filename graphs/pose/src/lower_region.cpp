// The pose graph as an HLS dataflow region: the CPU graph's processes (graph.cpp) one for one,
// its channels as streams with the synth.yaml depths of the ports they lower, and its two
// feedback channels (resampler -> belief samplers, message memory -> neighbour fetches of the
// next iteration) turned into the iteration memory: arrays between calls of the region.
//
// Every process is a function whose body calls hls_region:: (graphs/pose/kernels/mcpl/pose/
// region.hpp) or, for the routing processes whose port count depends on the design, a loop
// written here. Argument and record names use indices (s<e> for stream e, n<k> for node k).
#include <sstream>

#include "mcpl/nbp/neighbour.hpp"
#include "mcpl/pose/lower.hpp"

namespace mcpl::pose {

namespace {

using hw::Argument;
using hw::Port;
using Dir = hw::Port::Dir;

const char* kNum = "weight_t";  // the weight format (src/sizes.h)

std::string tok(const std::string& t) { return "hls_region::" + t + "<numbers_t>"; }

// The depth of the stream that lowers the CPU channel leaving `port`: synth.yaml's fifo_depths
// by that name, else its "default", else the graph's 16 (graph.cpp's depth_of).
int depth_of(const Problem& p, const std::string& port, int fallback = -1) {
  const auto& d = p.design.synth.fifo_depths;
  if (auto it = d.find(port); it != d.end()) return static_cast<int>(it->second);
  if (fallback > 0) return fallback;
  if (auto it = d.find("default"); it != d.end()) return static_cast<int>(it->second);
  return 16;
}

class Builder {
 public:
  Builder(const Problem& p) : p_(p), m_(p.particles()) {
    r_.top = "mcpl_region";
    scalar("seed", "uint64_t");
    scalar("iteration", "int");
  }

  hw::Region build(std::string* code) {
    for (std::size_t e = 0; e < p_.streams.size(); ++e) stream_processes(e);
    for (std::size_t n = 0; n < p_.nodes.size(); ++n) resampler(n);
    if (code) *code = code_.str();
    return std::move(r_);
  }

 private:
  void scalar(const std::string& name, const std::string& type) { r_.arguments.push_back({name, type, Argument::Kind::scalar, 1, "", ""}); }
  std::string config(const std::string& name, const std::string& type, const std::string& record) {
    r_.arguments.push_back({name, type, Argument::Kind::config, 1, "", record});
    return name;
  }
  std::string memory(const std::string& name, const std::string& type, long elements, bool in, const std::string& record,
                     const std::string& bundle) {
    r_.arguments.push_back({name, type, in ? Argument::Kind::memory_in : Argument::Kind::memory_out, std::max(1L, elements), bundle, record});
    return name;
  }
  std::string stream(const std::string& name, const std::string& type, int depth, const std::string& origin, long unrolled = 1, long preload = 0) {
    r_.streams.push_back({name, type, depth, origin, unrolled, preload});
    return name;
  }
  const Argument& arg(const std::string& name) const {
    for (const Argument& a : r_.arguments)
      if (a.name == name) return a;
    throw std::logic_error("lower: no argument " + name);
  }
  const hw::Stream& str(const std::string& name) const {
    for (const hw::Stream& s : r_.streams)
      if (s.name == name) return s;
    throw std::logic_error("lower: no stream " + name);
  }

  // A process: its ports (names of streams and arguments, in call order) and its body.
  void process(const std::string& cpu_name, std::vector<Port> ports, const std::string& body) {
    const std::string fn = hw::c_identifier(cpu_name);
    code_ << "// " << cpu_name << "\nstatic void " << fn << "(";
    for (std::size_t i = 0; i < ports.size(); ++i) {
      const Port& port = ports[i];
      code_ << (i ? ", " : "");
      bool is_stream = false;
      for (const hw::Stream& s : r_.streams) is_stream = is_stream || s.name == port.name;
      if (is_stream) {
        code_ << "hls::stream<" << str(port.name).type << ">& " << port.name;
      } else {
        const Argument& a = arg(port.name);
        switch (a.kind) {
          case Argument::Kind::scalar: code_ << a.type << " " << a.name; break;
          case Argument::Kind::config: code_ << "const " << a.type << "& " << a.name; break;
          case Argument::Kind::memory_in: code_ << "const " << a.type << " " << a.name << "[" << a.elements << "]"; break;
          case Argument::Kind::memory_out: code_ << a.type << " " << a.name << "[" << a.elements << "]"; break;
        }
      }
    }
    code_ << ") {\n" << body << "}\n\n";
    r_.processes.push_back({cpu_name, fn, std::move(ports)});
  }

  static Port in(const std::string& n, long tokens = 0) { return {n, Dir::in, tokens}; }
  static Port out(const std::string& n, long tokens = 0) { return {n, Dir::out, tokens}; }

  // Tokens core c of R receives of M (replicate()'s round robin).
  long share(int c, int r) const { return (m_ - c + r - 1) / r; }

  // A unary unit (one or R raster cores behind distribute / collect): reads `in`, returns its
  // output stream. node: the part it renders.
  std::string unary_stage(const std::string& stage, std::size_t e, std::size_t node, const std::string& in_stream) {
    const std::string S = "s" + std::to_string(e), N = "n" + std::to_string(node), id = hw::c_identifier(stage);
    const int R = stage_replicas(p_, stage, p_.design.synth.raster_cores);
    const std::string ptok = tok("ParticleTok"), utok = tok("UnaryTok");
    std::vector<std::string> core_in, core_out;
    if (R == 1) {
      core_in.push_back(in_stream);
      core_out.push_back(stream(id + "_out", utok, depth_of(p_, stage + ".out"), stage + ".out"));
    } else {
      for (int c = 0; c < R; ++c) {
        core_in.push_back(stream(id + "_d" + std::to_string(c), ptok, depth_of(p_, stage + "/distribute.out" + std::to_string(c)),
                                 stage + "/distribute.out" + std::to_string(c)));
        core_out.push_back(stream(id + "_c" + std::to_string(c), utok, depth_of(p_, stage + "/" + std::to_string(c) + ".out"),
                                  stage + "/" + std::to_string(c) + ".out"));
      }
      std::ostringstream b;
      std::vector<Port> ports{in(in_stream, m_)};
      for (int c = 0; c < R; ++c) ports.push_back(out(core_in[static_cast<std::size_t>(c)], share(c, R)));
      b << "  for (int i = 0; i < kM; ++i) {\n    const " << ptok << " t = " << in_stream << ".read();\n    switch (i % " << R << ") {\n";
      for (int c = 0; c < R; ++c) b << "      case " << c << ": " << core_in[static_cast<std::size_t>(c)] << ".write(t); break;\n";
      b << "    }\n  }\n";
      process(stage + "/distribute", ports, b.str());
    }
    for (int c = 0; c < R; ++c) {
      const std::string core = R == 1 ? stage : stage + "/" + std::to_string(c), cid = hw::c_identifier(core);
      const std::string cfg = config(cid + "_cfg", tok("UnaryConfig"), N + ".unary");
      const std::string v = memory(cid + "_vertices", "raster::Vertex3<coord_t>", vertices(node), true, N + ".vertices", "gmem_" + N);
      const std::string t = memory(cid + "_triangles", "hls_region::Triangle", triangles(node), true, N + ".triangles", "gmem_" + N);
      const std::string d = memory(cid + "_depth", "depth_t", pixels(), true, "depth", "gmem_obs");
      const std::string l = memory(cid + "_labels", "uint16_t", pixels(), true, "labels", "gmem_obs");
      const std::string g = memory(cid + "_segmentation", "uint32_t", sat(), true, N + ".segmentation", "gmem_" + N);
      const long tokens = R == 1 ? m_ : share(c, R);
      std::ostringstream b;
      b << "  // The core's memory: W x W cells and the posed mesh, its own BRAM.\n"
        << "  static raster::RasterCoreMemory<numbers_t::raster, kW, kV_" << N << ", kT_" << N << "> mem;\n"
        << "  hls_region::unary_core<numbers_t, kW, kV_" << N << ", kT_" << N << ">(" << tokens << ", " << cfg << ", " << v << ", " << t << ", " << d
        << ", " << l << ", " << g << ", " << core_in[static_cast<std::size_t>(c)] << ", " << core_out[static_cast<std::size_t>(c)] << ", mem);\n";
      process(core, {in(cfg), in(v), in(t), in(d), in(l), in(g), in(core_in[static_cast<std::size_t>(c)], tokens), out(core_out[static_cast<std::size_t>(c)], tokens)},
              b.str());
    }
    if (R == 1) return core_out.front();
    const std::string o = stream(id + "_out", utok, depth_of(p_, stage + "/collect.out"), stage + "/collect.out");
    std::ostringstream b;
    std::vector<Port> ports;
    for (int c = 0; c < R; ++c) ports.push_back(in(core_out[static_cast<std::size_t>(c)], share(c, R)));
    ports.push_back(out(o, m_));
    b << "  for (int i = 0; i < kM; ++i) {\n    " << utok << " t;\n    switch (i % " << R << ") {\n";
    for (int c = 0; c < R; ++c) b << "      case " << c << ": t = " << core_out[static_cast<std::size_t>(c)] << ".read(); break;\n";
    b << "    }\n    " << o << ".write(t);\n  }\n";
    process(stage + "/collect", ports, b.str());
    return o;
  }

  void stream_processes(std::size_t e) {
    const Stream& s = p_.streams[e];
    const std::string P = s.name + "/", S = "s" + std::to_string(e), id = hw::c_identifier(s.name);
    const std::string to = "n" + std::to_string(s.to), from = "n" + std::to_string(s.from);
    const std::string ptok = tok("ParticleTok");
    // Belief sampler.
    const std::string bs = P + "belief_sampler", bsid = hw::c_identifier(bs);
    const std::string ds0 = stream(id + "_ds0", ptok, depth_of(p_, bs + ".ds0"), bs + ".ds0");
    const std::string ds1 = s.pairwise ? stream(id + "_ds1", ptok, depth_of(p_, bs + ".ds1"), bs + ".ds1") : "";
    const std::string ds2 = !s.neighbours.empty() ? stream(id + "_ds2", ptok, depth_of(p_, bs + ".ds2"), bs + ".ds2") : "";
    const std::string mu = stream(id + "_mu", ptok, depth_of(p_, bs + ".mu"), bs + ".mu");
    {
      const std::string cfg = config(bsid + "_cfg", "hls_region::SamplerConfig<numbers_t>::sample", "call{call}." + S + ".sampler");
      const std::string prop = config(bsid + "_proposal", "hls_region::SamplerConfig<numbers_t>::proposal", to + ".proposal");
      const std::string mask = memory(bsid + "_mask", "hls_region::SamplerConfig<numbers_t>::mask_pixel", mask_size(s.to), true, to + ".mask", "gmem_" + to);
      const std::string bel_s = memory(bsid + "_belief", "hls_region::DualQuat<pose_t>", m_, true, "call{call}." + to + ".belief_in", "gmem_iter");
      const std::string bel_t =
          s.pairwise ? memory(bsid + "_neighbour_belief", "hls_region::DualQuat<pose_t>", m_, true, "call{call}." + from + ".belief_in", "gmem_iter") : "";
      std::vector<Port> ports{in("seed"), in("iteration"), in(cfg), in(prop), in(mask), in(bel_s)};
      if (s.pairwise) ports.push_back(in(bel_t));
      ports.push_back(out(ds0, m_));
      if (s.pairwise) ports.push_back(out(ds1, m_));
      if (!ds2.empty()) ports.push_back(out(ds2, m_));
      ports.push_back(out(mu, m_));
      std::ostringstream b;
      b << "  hls_region::Absent none1, none2;\n  (void)none1;\n  (void)none2;\n"
        << "  hls_region::belief_sampler<numbers_t, kM, " << (s.pairwise ? "true" : "false") << ">(seed, " << e << ", iteration, " << cfg << ", " << prop
        << ", " << mask << ", " << bel_s << ", " << (s.pairwise ? bel_t : bel_s) << ", " << ds0 << ", " << (s.pairwise ? ds1 : "none1") << ", "
        << (ds2.empty() ? "none2" : ds2) << ", " << mu << ");\n";
      process(bs, ports, b.str());
    }
    // Datastream0.
    const std::string bu = unary_stage(P + "belief_unary", e, s.to, ds0);
    // Datastream1.
    std::string mu_out;
    if (s.pairwise) {
      const std::string ps = P + "pairwise_sampler", psid = hw::c_identifier(ps);
      const std::string cfg = config(psid + "_cfg", tok("PairwiseConfig"), S + ".pairwise");
      const std::string o = stream(psid + "_out", ptok, depth_of(p_, ps + ".out"), ps + ".out");
      std::ostringstream b;
      b << "  hls_region::pairwise_sampler<numbers_t, kM>(seed, " << e << ", iteration, " << cfg << ".joint, " << cfg << ".s_is_parent, " << ds1 << ", " << o
        << ");\n";
      process(ps, {in("seed"), in("iteration"), in(cfg), in(ds1, m_), out(o, m_)}, b.str());
      mu_out = unary_stage(P + "message_unary", e, s.from, o);
    }
    // Datastream2.
    std::string w_neigh;
    if (!s.neighbours.empty()) {
      const int cores = stage_replicas(p_, P + "pairwise_core", std::max(1, p_.design.synth.pairwise_cores));
      const int K = static_cast<int>(s.neighbours.size());
      const std::string nf = P + "neighbour_fetch", nfid = hw::c_identifier(nf);
      std::vector<std::string> msgs, fetch, terms;
      for (int k = 0; k < K; ++k)
        msgs.push_back(memory(nfid + "_message" + std::to_string(k), tok("MessageSlot"), m_, true,
                              "call{call}.s" + std::to_string(s.neighbours[static_cast<std::size_t>(k)]) + ".message_in", "gmem_iter"));
      auto len = [&](int c) {
        const nbp::Partition part = nbp::partition(m_, c, cores);
        return static_cast<long>(part.end - part.begin);
      };
      for (int c = 0; c < cores; ++c) {
        // The core's partition of every neighbour message first (the CPU job points to them).
        fetch.push_back(stream(id + "_fetch" + std::to_string(c), tok("FetchTok"), depth_of(p_, nf + ".core" + std::to_string(c)), nf + ".core" + std::to_string(c), 1,
                               K * len(c)));
        const std::string core = P + "pairwise_core/" + std::to_string(c);
        // A CPU token holds the job's K x len terms, the stream one each.
        terms.push_back(stream(hw::c_identifier(core) + "_out", kNum, depth_of(p_, core + ".out"), core + ".out", K * len(c)));
      }
      {
        std::vector<Port> ports;
        for (const auto& m : msgs) ports.push_back(in(m));
        ports.push_back(in(ds2, m_));
        for (int c = 0; c < cores; ++c) ports.push_back(out(fetch[static_cast<std::size_t>(c)], K * len(c) + m_));
        std::ostringstream b;
        b << "  // The neighbour messages' slots, each core its partition, then every mu_ts to every core.\n";
        for (int k = 0; k < K; ++k)
          for (int c = 0; c < cores; ++c)
            b << "  {\n    const nbp::Partition part = nbp::partition(kM, " << c << ", " << cores << ");\n"
              << "    for (int j = 0; j < kM; ++j) {\n      if (j < part.begin) continue;\n      if (j >= part.end) break;\n"
              << "      " << tok("FetchTok") << " t;\n      t.pose = " << msgs[static_cast<std::size_t>(k)] << "[j].particle;\n      t.w = " << msgs[static_cast<std::size_t>(k)]
              << "[j].w;\n      " << fetch[static_cast<std::size_t>(c)] << ".write(t);\n    }\n  }\n";
        b << "  for (int i = 0; i < kM; ++i) {\n    const " << ptok << " x = " << ds2 << ".read();\n    " << tok("FetchTok") << " job;\n    job.pose = x.pose;\n"
          << "    job.w = numeric::one<weight_t>();\n";
        for (int c = 0; c < cores; ++c) b << "    " << fetch[static_cast<std::size_t>(c)] << ".write(job);\n";
        b << "  }\n";
        process(nf, ports, b.str());
      }
      for (int c = 0; c < cores; ++c) {
        const std::string core = P + "pairwise_core/" + std::to_string(c), cid = hw::c_identifier(core);
        const std::string cfg = config(cid + "_cfg", tok("PairwiseConfig"), S + ".pairwise");
        std::ostringstream b;
        b << "  hls_region::pairwise_core<numbers_t, kM, " << K << ", " << c << ", " << cores << ">(" << cfg << ", " << fetch[static_cast<std::size_t>(c)] << ", "
          << terms[static_cast<std::size_t>(c)] << ");\n";
        process(core, {in(cfg), in(fetch[static_cast<std::size_t>(c)], K * len(c) + m_), out(terms[static_cast<std::size_t>(c)], m_ * K * len(c))}, b.str());
      }
      {
        const std::string at = P + "adder_tree";
        w_neigh = stream(hw::c_identifier(at) + "_out", kNum, depth_of(p_, at + ".out"), at + ".out");
        std::vector<Port> ports;
        for (int c = 0; c < cores; ++c) ports.push_back(in(terms[static_cast<std::size_t>(c)], m_ * K * len(c)));
        ports.push_back(out(w_neigh, m_));
        std::ostringstream b;
        b << "  weight_t slots[kM];\n  for (int i = 0; i < kM; ++i) {\n    weight_t w = numeric::one<weight_t>();\n    for (int u = 0; u < " << K << "; ++u) {\n";
        for (int c = 0; c < cores; ++c)
          b << "      {\n        const nbp::Partition part = nbp::partition(kM, " << c << ", " << cores << ");\n"
            << "        for (int j = 0; j < kM; ++j) {\n          if (j < part.begin) continue;\n          if (j >= part.end) break;\n          slots[j] = "
            << terms[static_cast<std::size_t>(c)] << ".read();\n        }\n      }\n";
        b << "      w = w * nbp::adder_tree<kM>(slots, kM);\n    }\n    " << w_neigh << ".write(w);\n  }\n";
        process(at, ports, b.str());
      }
    }
    // Weight merger and message memory.
    const std::string wm = P + "weight_merger", wmid = hw::c_identifier(wm);
    const std::string weight = stream(wmid + "_out", tok("WeightTok"), depth_of(p_, wm + ".out"), wm + ".out");
    {
      std::vector<Port> ports{in(bu, m_)};
      if (!mu_out.empty()) ports.push_back(in(mu_out, m_));
      if (!w_neigh.empty()) ports.push_back(in(w_neigh, m_));
      ports.push_back(out(weight, m_));
      std::ostringstream b;
      b << "  hls_region::AbsentWeight one1, one2;\n  (void)one1;\n  (void)one2;\n"
        << "  hls_region::weight_merger<numbers_t, kM>(" << bu << ", " << (mu_out.empty() ? "one1" : mu_out) << ", " << (w_neigh.empty() ? "one2" : w_neigh) << ", "
        << weight << ");\n";
      process(wm, ports, b.str());
    }
    const std::string mm = P + "message_memory", mmid = hw::c_identifier(mm);
    const std::string msg_out = memory(mmid + "_message", tok("MessageSlot"), m_, false, "call{call}." + S + ".message_out", "gmem_iter");
    // The CPU sends the message whole, the stream slot by slot.
    const std::string to_res = stream(mmid + "_to_resampler", tok("MessageSlot"), depth_of(p_, mm + ".to_belief", 2), mm + ".to_belief", m_);
    {
      std::ostringstream b;
      b << "  hls_region::message_memory<numbers_t, kM>(" << mu << ", " << weight << ", " << msg_out << ", " << to_res << ");\n";
      process(mm, {in(mu, m_), in(weight, m_), out(msg_out), out(to_res, m_)}, b.str());
    }
    to_resampler_[s.to].push_back(to_res);
  }

  void resampler(std::size_t n) {
    const Node& node = p_.nodes[n];
    const std::string name = node.name + "/resampler", id = hw::c_identifier(name), N = "n" + std::to_string(n);
    const std::vector<std::string>& ins = to_resampler_[n];
    const int K = static_cast<int>(ins.size());
    const std::string bel_in = memory(id + "_belief", "hls_region::DualQuat<pose_t>", m_, true, "call{call}." + N + ".belief_in", "gmem_iter");
    const std::string est_in = memory(id + "_estimate", tok("Estimate"), 1, true, "call{call}." + N + ".estimate_in", "gmem_iter");
    const std::string bel_out = memory(id + "_belief_out", "hls_region::DualQuat<pose_t>", m_, false, "call{call}." + N + ".belief_out", "gmem_iter");
    const std::string est_out = memory(id + "_estimate_out", tok("Estimate"), 1, false, "call{call}." + N + ".estimate_out", "gmem_iter");
    std::vector<Port> ports{in("seed"), in("iteration")};
    for (const auto& s : ins) ports.push_back(in(s, m_));
    for (const auto& a : {bel_in, est_in}) ports.push_back(in(a));
    for (const auto& a : {bel_out, est_out}) ports.push_back(out(a));
    std::ostringstream b;
    b << "  // The node's message memory: its incoming messages one after another.\n  " << tok("MessageSlot") << " slots[" << K << " * kM];\n";
    for (int k = 0; k < K; ++k) b << "  for (int i = 0; i < kM; ++i) slots[" << k << " * kM + i] = " << ins[static_cast<std::size_t>(k)] << ".read();\n";
    b << "  hls_region::resample_node<numbers_t, kM, " << K << ">(seed, " << n << ", iteration, slots, " << bel_in << ", " << est_in << "[0], " << bel_out << ", "
      << est_out << "[0]);\n";
    process(name, ports, b.str());
  }

  long vertices(std::size_t n) const { return static_cast<long>(p_.nodes[n].unary->vertices.size()); }
  long triangles(std::size_t n) const { return static_cast<long>(p_.nodes[n].unary->triangles.size()); }
  long pixels() const { return static_cast<long>(p_.frame.camera.width) * p_.frame.camera.height; }
  long sat() const { return static_cast<long>(p_.frame.camera.width + 1) * (p_.frame.camera.height + 1); }
  // The mask memory holds any mask of the frame: at most every pixel.
  long mask_size(std::size_t) const { return pixels(); }

  const Problem& p_;
  int m_;
  hw::Region r_;
  std::ostringstream code_;
  std::map<std::size_t, std::vector<std::string>> to_resampler_;
};

}  // namespace

hw::Region lower_region(const Problem& p, std::string* processes) { return Builder(p).build(processes); }

}  // namespace mcpl::pose
