#pragma once
// The raster core on the CPU: the kernel of raster_core_kernel.hpp (one source with the HLS
// build) over a RasterMemory the process owns, and the mesh checks and the segmentation table
// its callers need around it.
#include <cstdint>
#include <algorithm>
#include <array>
#include <span>
#include <vector>

#include "mcpl/geometry/mesh_topology.hpp"
#include "mcpl/raster/raster_core_kernel.hpp"
#include "mcpl/raster/segmentation.hpp"

namespace mcpl::raster {

// The observation as a raster core reads it (the frame's buffers, not copied).
template <class S>
struct ObservationView {
  int width = 0, height = 0;
  const S* depth = nullptr;              // metres, 0 = no reading; row-major
  const std::uint16_t* labels = nullptr; // segmentation: the part label seen at each pixel
};

// The loop bounds of the CPU's kernel instance: the window and the mesh sizes are known at run
// time only, so the bounds are the largest the CPU accepts (a loop exits at the real size).
inline constexpr int kCpuWindow = 1 << 14;
inline constexpr int kCpuMaxVertices = 1 << 30;
inline constexpr int kCpuMaxTriangles = 1 << 30;

// The raster-core memory of one core: W x W cells, and the core's scratch for the posed mesh
// (grown to the largest mesh the core has seen, then reused: no allocation per particle).
template <class S>
struct RasterMemory {
  explicit RasterMemory(int w) : size(w), depth(static_cast<std::size_t>(w) * static_cast<std::size_t>(w)), flags(depth.size()),
                                 stamp(depth.size(), 0) {}
  int size;
  std::vector<S> depth;
  std::vector<std::uint8_t> flags;
  std::vector<std::uint32_t> stamp;
  std::uint32_t generation = 0;
  // Scratch of one call, meaningless between calls: the posed mesh, and the triangles left to draw.
  std::vector<detail::PosedVertex<S>> posed;
  std::vector<Vertex3<S>> camera;
  std::vector<std::uint32_t> todo;
};

// One particle through one raster core, in one number type S. vertices are in the part frame;
// (r, t) is the particle: camera_T_part as a row-major rotation and a translation. `centre`
// (part frame) is the point the window is centred on (the part's bounding-box centre). `label`
// is the part's segmentation label. faces: see RasterCoreConfig.
template <class S>
RasterCounts raster_core(const Intrinsics<S>& k, std::span<const Vertex3<S>> vertices, std::span<const std::array<std::uint32_t, 3>> triangles,
                         const S (&r)[3][3], const S (&t)[3], const Vertex3<S>& centre, const ObservationView<S>& obs,
                         std::uint16_t label, S threshold, S near, RasterMemory<S>& mem, Faces faces = Faces::both) {
  using F = UniformFormats<S>;
  RasterCoreConfig<F> cfg;
  cfg.camera = k;
  cfg.image_width = obs.width;
  cfg.image_height = obs.height;
  cfg.window = mem.size;
  cfg.vertices = static_cast<int>(vertices.size());
  cfg.triangles = static_cast<int>(triangles.size());
  cfg.centre = centre;
  cfg.label = label;
  cfg.has_labels = obs.labels != nullptr;
  cfg.threshold = threshold;
  cfg.near = near;
  cfg.faces = faces;
  RasterPose<S> pose;
  for (int i = 0; i < 3; ++i) {
    pose.t[i] = t[i];
    for (int j = 0; j < 3; ++j) pose.r[i][j] = r[i][j];
  }
  if (mem.posed.size() < vertices.size()) {
    mem.posed.resize(vertices.size());
    mem.camera.resize(vertices.size());
  }
  if (mem.todo.size() < triangles.size()) mem.todo.resize(triangles.size());
  return raster_core_kernel<F, kCpuWindow, kCpuMaxVertices, kCpuMaxTriangles>(cfg, pose, vertices.data(), triangles.data(), obs.depth, obs.labels,
                                                                              mem.depth.data(), mem.flags.data(), mem.stamp.data(), mem.generation,
                                                                              mem.posed.data(), mem.camera.data(), mem.todo.data());
}

// Whether a mesh is closed and consistently oriented (with signed_volume > 0 the orientation is
// outward: what Faces::front needs).
using geometry::is_closed_mesh;

// Signed volume of a mesh (positive for a closed mesh whose triangles are counter-clockwise
// seen from outside).
template <class S>
double signed_volume(std::span<const Vertex3<S>> vertices, std::span<const std::array<std::uint32_t, 3>> triangles) {
  double v6 = 0;
  for (const auto& tri : triangles) {
    const Vertex3<S>&a = vertices[tri[0]], &b = vertices[tri[1]], &c = vertices[tri[2]];
    const double ax = static_cast<double>(a.x), ay = static_cast<double>(a.y), az = static_cast<double>(a.z);
    const double bx = static_cast<double>(b.x), by = static_cast<double>(b.y), bz = static_cast<double>(b.z);
    const double cx = static_cast<double>(c.x), cy = static_cast<double>(c.y), cz = static_cast<double>(c.z);
    v6 += ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
  }
  return v6 / 6.0;
}

// Closed and outward-oriented: back-face culling (Faces::front) changes no count for a camera
// outside the mesh.
template <class S>
bool is_closed_outward_mesh(std::span<const Vertex3<S>> vertices, std::span<const std::array<std::uint32_t, 3>> triangles) {
  return is_closed_mesh(triangles) && signed_volume(vertices, triangles) > 0;
}

// Pixels of one label in any window, in O(1): a summed-area table of the segmentation.
class LabelIntegral {
 public:
  LabelIntegral(const std::uint16_t* labels, int width, int height, std::uint16_t label)
      : w_(width), h_(height), sum_(static_cast<std::size_t>(width + 1) * static_cast<std::size_t>(height + 1), 0) {
    for (int v = 0; v < height; ++v) {
      std::uint32_t row = 0;
      for (int u = 0; u < width; ++u) {
        row += labels[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u)] == label;
        at(u + 1, v + 1) = at(u + 1, v) + row;
      }
    }
  }
  std::uint32_t count(const Window& win) const { return window_count(sum_.data(), w_, win); }
  std::uint32_t total() const { return get(w_, h_); }
  // The table, (width + 1) x (height + 1) row-major: what window_count reads.
  const std::vector<std::uint32_t>& table() const { return sum_; }

 private:
  std::uint32_t& at(int u, int v) { return sum_[static_cast<std::size_t>(v) * static_cast<std::size_t>(w_ + 1) + static_cast<std::size_t>(u)]; }
  std::uint32_t get(int u, int v) const {
    return sum_[static_cast<std::size_t>(v) * static_cast<std::size_t>(w_ + 1) + static_cast<std::size_t>(u)];
  }
  int w_, h_;
  std::vector<std::uint32_t> sum_;
};

}  // namespace mcpl::raster
