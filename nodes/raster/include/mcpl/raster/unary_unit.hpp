#pragma once
// The unary unit as processes: a raster-core process (one core, a stage that replicate() turns
// into R cores behind an order-preserving distribute/collect, as the FPGA replicates raster cores
// per unary unit) that turns each particle token into its unary likelihood.
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "mcpl/geometry/dual_quat.hpp"
#include "mcpl/raster/raster_core.hpp"
#include "mcpl/raster/unary.hpp"
#include "mcpl/runtime/adapters.hpp"
#include "mcpl/runtime/burst.hpp"

namespace mcpl::raster {

// What every core of a unary unit reads: one part's mesh and the observation (shared, read-only).
struct UnarySetup {
  Intrinsics<double> camera;
  std::vector<Vertex3<double>> vertices;  // the part's mesh, part frame
  std::vector<std::array<std::uint32_t, 3>> triangles;
  Vertex3<double> centre{0, 0, 0};        // the window's centre, part frame
  ObservationView<double> observation;
  std::shared_ptr<const LabelIntegral> segmentation;  // of the part's label
  std::uint16_t label = 0;
  double depth_threshold = 0.01;
  double near = 0.05;
  int window = 150;  // W
  UnaryParams params;
  // Skip back faces (Faces::front): about half the triangles, and no count changes — but only for
  // a closed, outward-oriented mesh seen from outside; set it from is_closed_outward_mesh(vertices,
  // triangles). Off by default: every triangle is drawn, whatever the mesh.
  bool cull_back_faces = false;
};

struct ParticleToken {
  std::uint32_t index = 0;  // the particle's slot in its message
  geometry::DualQuat<double> pose;  // camera_T_part
};

struct UnaryToken {
  std::uint32_t index = 0;
  double phi = 0;
  RasterCounts counts;
};

// Evaluates one particle: the kernel call the process makes (and the fused baseline calls).
inline UnaryToken evaluate_unary(const UnarySetup& s, const ParticleToken& p, RasterMemory<double>& mem) {
  const auto m = geometry::to_matrix(p.pose);
  double r[3][3], t[3];
  for (int i = 0; i < 3; ++i) {
    t[i] = m.m[i][3];
    for (int j = 0; j < 3; ++j) r[i][j] = m.m[i][j];
  }
  UnaryToken out;
  out.index = p.index;
  out.counts = raster_core<double>(s.camera, s.vertices, s.triangles, r, t, s.centre, s.observation, s.label, s.depth_threshold, s.near, mem,
                                   s.cull_back_faces ? Faces::front : Faces::both);
  out.phi = unary_likelihood(out.counts, s.segmentation ? s.segmentation->count(out.counts.window) : 0, s.params);
  return out;
}

// The raster core's work as its cost model prices it, for the service record's `declared` clock
// (what stream balancing decides on): a constant per particle, then per vertex posed, per
// triangle rasterised and per fragment shaded. The prices are a least-squares fit of the
// kernel's measured CPU time per particle (clamp, screwdriver, flashlight; 25,600 particles;
// docs/profiling.md): median error 12 % per particle, within 15 % over each part's particles.
// A count of what the core did, so the same on every machine and under any load.
inline std::chrono::nanoseconds raster_work(std::size_t vertices, const RasterCounts& c) {
  constexpr double per_particle = 21'550, per_vertex = 17.6, per_triangle = 22.8, per_fragment = 24.8;  // ns
  const double ns = per_particle + per_vertex * static_cast<double>(vertices) + per_triangle * c.triangles + per_fragment * c.fragments;
  return std::chrono::nanoseconds(static_cast<std::int64_t>(ns));
}

// The window memory of the raster cores that run on this thread, one per window size. On the
// FPGA each core has its own; on a CPU a kernel call never suspends, so the cores a thread runs
// one after another can share one, and the graph's 8 cores a unary unit times 8 units (5 MB at
// an 80-pixel window) stay one memory a thread, in its cache, as the fused loop's scratch
// does (docs/performance.md). The memory is cleared per call (its stamps), so sharing it changes
// no count.
inline RasterMemory<double>& thread_raster_memory(int window) {
  thread_local std::vector<std::unique_ptr<RasterMemory<double>>> pool;
  for (const auto& m : pool)
    if (m->size == window) return *m;
  pool.push_back(std::make_unique<RasterMemory<double>>(window));
  return *pool.back();
}

// One raster core as a process: a map from particles to their unary likelihoods, in order (the
// window memory: its thread's, thread_raster_memory).
struct RasterCoreKernel {
  explicit RasterCoreKernel(std::shared_ptr<const UnarySetup> s) : setup(std::move(s)) {}
  UnaryToken operator()(const ParticleToken& p, Firing& at) {
    UnaryToken t = evaluate_unary(*setup, p, thread_raster_memory(setup->window));
    at.declare(raster_work(setup->vertices.size(), t.counts));
    // For the FPGA's cycle model (graphs/pose hw_pricing): vertices posed, triangles set up (all
    // of them: each is culled or rasterised), fragments shaded, and the cells of the W x W
    // window memory the core clears and counts.
    at.count(static_cast<std::uint32_t>(setup->vertices.size()), static_cast<std::uint32_t>(setup->triangles.size()), t.counts.fragments,
             static_cast<std::uint32_t>(setup->window * setup->window));
    return t;
  }
  std::shared_ptr<const UnarySetup> setup;
};
using RasterCoreProcess = Map<ParticleToken, UnaryToken, RasterCoreKernel>;
// The same core on bursts of particles (runtime/burst.hpp), as the pose graph streams them.
using RasterBurstProcess = Map<Burst<ParticleToken>, Burst<UnaryToken>, Each<RasterCoreKernel>>;

}  // namespace mcpl::raster
