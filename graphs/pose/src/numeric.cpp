// The estimators' loop in the design's number formats (`mcpl run --numeric fixed|float`):
// Algorithms 1-3 over the same kernels and the same per-particle steps as the lowered region
// (graphs/pose/kernels/mcpl/pose/region.hpp), every number in its role's format. The problem's
// double data (meshes, observation, masks, configuration, the initial beliefs) is brought into
// the formats once; every iteration then computes in them, and the beliefs are read back in
// double for the report. In double it is the fused loop (estimate_fused), whose bits are the
// graph's (Estimator.GraphMatchesTheFusedLoopOnEveryExecutorAndCoreCount).
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>

#include "ap_fixed.h"
#include "mcpl/nbp/belief.hpp"
#include "mcpl/nbp/cpu_bounds.hpp"
#include "mcpl/nbp/neighbour.hpp"
#include "mcpl/pose/numeric.hpp"
#include "mcpl/pose/steps.hpp"
#include "mcpl/runtime/interrupt.hpp"

namespace mcpl::pose {

namespace {

namespace hr = hls_region;
using D = UniformNumbers<double>;

template <class N>
struct Loop {
  typedef typename N::pose P;
  typedef typename N::weight Wt;
  typedef typename N::raster F;
  typedef geometry::DualQuat<P> X;

  struct NodeData {
    hr::UnaryConfig<N> unary;
    std::vector<raster::Vertex3<typename F::coord>> vertices;
    typename hr::SamplerConfig<N>::proposal proposal;
    std::vector<typename hr::SamplerConfig<N>::mask_pixel> mask;
  };
  struct Msg {
    std::vector<X> particles;
    std::vector<Wt> w, phi;
  };
  // A raster core's memory and scratch, per thread.
  struct Scratch {
    explicit Scratch(int window, std::size_t vertices, std::size_t triangles)
        : zbuf(static_cast<std::size_t>(window) * static_cast<std::size_t>(window)), fbuf(zbuf.size()), stamp(zbuf.size(), 0), posed(vertices),
          camera(vertices), todo(triangles) {}
    std::vector<typename F::depth> zbuf;
    std::vector<uint8_t> fbuf;
    std::vector<uint32_t> stamp;
    uint32_t generation = 0;
    std::vector<raster::detail::PosedVertex<typename F::screen>> posed;
    std::vector<raster::Vertex3<typename F::coord>> camera;
    std::vector<uint32_t> todo;
    std::vector<Wt> slots;
  };

  const Problem& p;
  std::size_t m;
  std::vector<NodeData> nodes;
  std::vector<hr::PairwiseConfig<N>> pairwise;
  std::vector<typename F::depth> depth;

  explicit Loop(const Problem& problem) : p(problem), m(static_cast<std::size_t>(problem.particles())) {
    for (double z : p.depth_m) depth.push_back(numeric::convert<typename F::depth>(z));
    for (std::size_t n = 0; n < p.nodes.size(); ++n) {
      const Node& node = p.nodes[n];
      NodeData d;
      d.unary = hr::converted<hr::UnaryConfig<N>>(unary_config(*node.unary));
      for (const auto& v : node.unary->vertices) d.vertices.push_back(hr::converted<raster::Vertex3<typename F::coord>>(v));
      d.proposal = hr::converted<typename hr::SamplerConfig<N>::proposal>(proposal_config(node));
      for (const auto& px : node.mask) d.mask.push_back(hr::converted<typename hr::SamplerConfig<N>::mask_pixel>(px));
      nodes.push_back(std::move(d));
    }
    for (std::size_t e = 0; e < p.streams.size(); ++e) pairwise.push_back(hr::converted<hr::PairwiseConfig<N>>(pairwise_config(p, e)));
  }

  Wt unary(std::size_t node, const X& x, Scratch& s) const {
    const NodeData& d = nodes[node];
    return hr::unary_of<N, raster::kCpuWindow, raster::kCpuMaxVertices, raster::kCpuMaxTriangles>(
        d.unary, x, d.vertices.data(), p.nodes[node].unary->triangles.data(), depth.data(), p.labels.data(),
        p.nodes[node].unary->segmentation->table().data(), s.zbuf.data(), s.fbuf.data(), s.stamp.data(), s.generation, s.posed.data(), s.camera.data(),
        s.todo.data());
  }

  static std::vector<Particle> to_double(const std::vector<X>& v) {
    std::vector<Particle> out;
    out.reserve(v.size());
    for (const X& x : v) out.push_back(geometry::cast<double>(x));
    return out;
  }
  static std::vector<Particle> read_back(std::vector<Particle> v) {
    if (!std::is_same<P, double>::value)
      for (Particle& x : v) x = geometry::normalise(x);
    return v;
  }
  static Message to_double(const Msg& msg) {
    Message out;
    out.particles = to_double(msg.particles);
    for (const Wt& w : msg.w) out.weights.push_back(numeric::to_double(w));
    for (const Wt& w : msg.phi) out.belief_unary.push_back(numeric::to_double(w));
    return out;
  }

  EstimateResult run(int threads, const Progress& progress, const IterationTap& tap) {
    const std::size_t streams = p.streams.size();
    const int cores = std::max(1, p.design.synth.pairwise_cores);
    std::vector<std::vector<X>> belief(p.nodes.size());
    std::vector<X> estimates(p.nodes.size());
    for (std::size_t n = 0; n < p.nodes.size(); ++n) {
      for (const Particle& x : initial_belief(p, n)) belief[n].push_back(geometry::cast<P>(x));
      estimates[n] = belief[n].front();
    }
    std::vector<Msg> prev(streams), next(streams);
    for (std::size_t e = 0; e < streams; ++e) {
      const Message m0 = initial_message(p, e);
      for (std::size_t i = 0; i < m; ++i) {
        prev[e].particles.push_back(geometry::cast<P>(m0.particles[i]));
        prev[e].w.push_back(numeric::convert<Wt>(m0.weights[i]));
        prev[e].phi.push_back(numeric::convert<Wt>(m0.belief_unary[i]));
      }
      next[e] = prev[e];
    }
    std::size_t most_vertices = 1, most_triangles = 1;
    for (const Node& n : p.nodes) {
      most_vertices = std::max(most_vertices, n.unary->vertices.size());
      most_triangles = std::max(most_triangles, n.unary->triangles.size());
    }
    tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
    tbb::enumerable_thread_specific<Scratch> scratch([&] { return Scratch(p.design.synth.raster_memory, most_vertices, most_triangles); });
    std::uint64_t renders_per_iteration = 0;
    for (const Stream& s : p.streams) renders_per_iteration += m * (s.pairwise ? 2 : 1);
    EstimateResult r;
    for (int it = 1; it <= p.iterations(); ++it) {
      throw_if_stopped();  // Ctrl-C: between iterations (runtime/interrupt.hpp)
      const auto t0 = std::chrono::steady_clock::now();
      std::vector<Particle> estimates_in_d;
      std::vector<std::vector<Particle>> belief_in_d;
      std::vector<Message> prev_d;
      if (tap) {
        for (const auto& b : belief) belief_in_d.push_back(to_double(b));
        estimates_in_d = to_double(estimates);
        for (const Msg& msg : prev) prev_d.push_back(to_double(msg));
      }
      std::vector<typename hr::SamplerConfig<N>::sample> sample(streams);
      for (std::size_t e = 0; e < streams; ++e) sample[e] = hr::converted<typename hr::SamplerConfig<N>::sample>(belief_sample_config(p, e, it));
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, streams * m, 8), [&](const tbb::blocked_range<std::size_t>& range) {
          Scratch& sc = scratch.local();
          for (std::size_t k = range.begin(); k != range.end(); ++k) {
            const std::size_t e = k / m, i = k % m;
            const Stream& s = p.streams[e];
            const NodeData& to = nodes[s.to];
            // Belief sampler, the three datastreams, the weight merger: region.hpp's steps.
            Rng g = particle_rng(p.seed(), Draw::belief_sampler, e, it, i);
            const X& b = belief[s.to][i];
            const X mu = nbp::belief_sample(sample[e], to.proposal, to.mask.data(), static_cast<int>(i), b, s.pairwise, s.pairwise ? belief[s.from][i] : b, g);
            const Wt phi_s = unary(s.to, mu, sc);
            Wt w_unary = numeric::one<Wt>(), w_neigh = numeric::one<Wt>();
            if (s.pairwise) {
              Rng g2 = particle_rng(p.seed(), Draw::pairwise_sampler, e, it, i);
              w_unary = unary(s.from, nbp::pairwise_sample(pairwise[e].joint, mu, pairwise[e].s_is_parent, g2), sc);
            }
            for (std::size_t u : s.neighbours) {
              sc.slots.resize(m);
              for (int c = 0; c < cores; ++c)
                nbp::pairwise_core<nbp::kCpuMaxParticles>(pairwise[e].joint, pairwise[e].s_is_parent, mu, prev[u].particles.data(), prev[u].w.data(),
                                                          nbp::partition(static_cast<int>(m), c, cores), pairwise[e].rotation_weight, pairwise[e].beta,
                                                          sc.slots.data());
              w_neigh = w_neigh * nbp::adder_tree<nbp::kCpuMaxParticles>(sc.slots.data(), static_cast<int>(m));
            }
            next[e].particles[i] = mu;
            next[e].w[i] = nbp::merge_weights(w_unary, w_neigh);
            next[e].phi[i] = phi_s;
          }
        });
      });
      for (std::size_t e = 0; e < streams; ++e) nbp::normalise_weights<nbp::kCpuMaxParticles>(next[e].w.data(), static_cast<int>(m));
      for (std::size_t n = 0; n < p.nodes.size(); ++n) {
        const auto& in = p.nodes[n].incoming;
        const std::size_t kk = in.size();
        std::vector<X> particles, out(m);
        std::vector<Wt> w, phi, combined(kk * m);
        std::vector<int> picks(m);
        for (std::size_t e : in) {
          particles.insert(particles.end(), next[e].particles.begin(), next[e].particles.end());
          w.insert(w.end(), next[e].w.begin(), next[e].w.end());
          phi.insert(phi.end(), next[e].phi.begin(), next[e].phi.end());
        }
        Rng g = particle_rng(p.seed(), Draw::resampler, n, it, 0);
        if (nbp::belief_update<nbp::kCpuMaxMessages, nbp::kCpuMaxParticles>(static_cast<int>(kk), static_cast<int>(m), particles.data(), w.data(), phi.data(),
                                                                             g, combined.data(), picks.data(), out.data())) {
          estimates[n] = particles[static_cast<std::size_t>(nbp::estimate_slot<nbp::kCpuMaxMessages * nbp::kCpuMaxParticles>(combined.data(),
                                                                                                                            static_cast<int>(kk * m)))];
          belief[n] = std::move(out);
        }
      }
      std::vector<Particle> est_d = to_double(estimates);
      if (tap) {
        std::vector<std::vector<Particle>> belief_out_d;
        for (const auto& b : belief) belief_out_d.push_back(to_double(b));
        std::vector<Message> next_d;
        for (const Msg& msg : next) next_d.push_back(to_double(msg));
        tap(IterationRecord{it, belief_in_d, prev_d, estimates_in_d, belief_out_d, next_d, est_d});
      }
      std::swap(prev, next);
      r.renders += renders_per_iteration;
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      r.iteration_ms.push_back(ms);
      if (progress) progress(it, ms, est_d);
    }
    // Read back as the host uses them: a fixed-point quaternion is unit only to its format's
    // resolution, so the results are normalised (in double, a no-op but for rounding: skipped).
    r.estimates = read_back(to_double(estimates));
    for (const auto& b : belief) r.beliefs.push_back(read_back(to_double(b)));
    r.output_hash = belief_hash(r.beliefs);
    return r;
  }
};

// The paper's formats (synth.yaml's defaults, docs/lowering.md): 16-bit poses, 12-bit depth,
// float weights; the mesh in the pose's format, the screen role (edge functions, the
// back-projection) 48 bits with 20 integer bits.
typedef Numbers<ap_fixed<16, 4>, float, ap_fixed<16, 4>, ap_fixed<48, 20>, ap_ufixed<12, 2> > PaperFixed;

}  // namespace

hls_region::UnaryConfig<UniformNumbers<double>> unary_config(const raster::UnarySetup& s) {
  hls_region::UnaryConfig<D> c{};
  c.raster.camera = s.camera;
  c.raster.image_width = s.observation.width;
  c.raster.image_height = s.observation.height;
  c.raster.window = s.window;
  c.raster.vertices = static_cast<int>(s.vertices.size());
  c.raster.triangles = static_cast<int>(s.triangles.size());
  c.raster.centre = s.centre;
  c.raster.label = s.label;
  c.raster.has_labels = s.observation.labels != nullptr;
  c.raster.threshold = s.depth_threshold;
  c.raster.near = s.near;
  c.raster.faces = s.cull_back_faces ? raster::Faces::front : raster::Faces::both;
  c.params = s.params;
  c.has_segmentation = s.segmentation != nullptr;
  return c;
}

hls_region::PairwiseConfig<UniformNumbers<double>> pairwise_config(const Problem& p, std::size_t stream) {
  hls_region::PairwiseConfig<D> c{};
  c.joint = p.streams[stream].joint;
  c.s_is_parent = p.streams[stream].s_is_parent;
  c.rotation_weight = p.design.runtime.pairwise.rotation_weight;
  c.beta = p.design.runtime.pairwise.beta;
  return c;
}

const std::map<std::string, std::string>& fixed_formats() {
  static const std::map<std::string, std::string> f{{"pose", "ap_fixed<16,4>"}, {"weight", "float"}, {"depth", "ap_ufixed<12,2>"},
                                                    {"coord", "ap_fixed<16,4>"}, {"screen", "ap_fixed<48,20>"}};
  return f;
}

std::map<std::string, std::string> design_formats(const Problem& p) {
  std::map<std::string, std::string> f = fixed_formats();
  for (const auto& [role, name] : p.design.synth.number_formats) f[role] = name;
  if (!p.design.synth.number_formats.count("coord") && p.design.synth.number_formats.count("pose")) f["coord"] = f["pose"];
  return f;
}

void check_fixed_formats(const Problem& p) {
  auto strip = [](const std::string& s) {
    std::string o;
    for (char c : s)
      if (c != ' ') o += c;
    return o;
  };
  const std::map<std::string, std::string> formats = design_formats(p);
  for (const auto& [role, name] : formats)
    if (!fixed_formats().count(role))
      throw ConfigError(p.synth_file.string() + ": 'number_formats." + role + "': not a role of the estimators (pose, weight, coord, screen, depth)");
  for (const char* role : {"pose", "weight", "depth", "coord", "screen"}) {  // the named roles first: coord follows pose
    const std::string& name = formats.at(role);
    const auto it = fixed_formats().find(role);
    if (strip(name) != it->second)
      throw ConfigError(p.synth_file.string() + ": 'number_formats." + role + "' = '" + name + "': this build runs fixed point in " + it->second +
                        " for this role (the paper's formats); a design in other formats is lowered with --numeric double or float and simulated "
                        "in them by scripts/csim.sh");
  }
}

Numeric parse_numeric(const std::string& s) {
  if (s == "double") return Numeric::double_;
  if (s == "float") return Numeric::float_;
  if (s == "fixed") return Numeric::fixed;
  throw ConfigError("--numeric: '" + s + "' is not one of double, float, fixed");
}

EstimateResult estimate_numeric(const Problem& p, Numeric numeric, int threads, const Progress& progress, const IterationTap& tap) {
  switch (numeric) {
    case Numeric::double_: return Loop<UniformNumbers<double>>(p).run(threads, progress, tap);
    case Numeric::float_: return Loop<UniformNumbers<float>>(p).run(threads, progress, tap);
    case Numeric::fixed: {
      check_fixed_formats(p);
      return Loop<PaperFixed>(p).run(threads, progress, tap);
    }
  }
  throw std::logic_error("estimate_numeric: unknown numeric");
}

}  // namespace mcpl::pose
