// Simplification to a triangle budget with meshoptimizer's edge-collapse simplifier.
#include <meshoptimizer.h>

#include <stdexcept>

#include "mcpl/geometry/mesh_topology.hpp"
#include "mcpl/model/mesh.hpp"

namespace mcpl::model {

namespace {

// The mesh rebuilt from the simplifier's n indices in out, its unused vertices dropped.
void keep(Mesh& mesh, std::vector<unsigned int>& out, std::size_t n) {
  out.resize(n);
  std::vector<Eigen::Vector3f> vertices(mesh.vertices.size());
  const std::size_t used = meshopt_optimizeVertexFetch(vertices.data(), out.data(), out.size(), mesh.vertices.data(), mesh.vertices.size(),
                                                       sizeof(Eigen::Vector3f));
  vertices.resize(used);
  mesh.vertices = std::move(vertices);
  mesh.triangles.resize(n / 3);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) mesh.triangles[t] = {out[3 * t], out[3 * t + 1], out[3 * t + 2]};
}

std::vector<unsigned int> index_list(const Mesh& mesh) {
  std::vector<unsigned int> indices;
  indices.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) indices.insert(indices.end(), t.begin(), t.end());
  return indices;
}

}  // namespace

SimplifyResult simplify_to_tolerance(Mesh& mesh, double tolerance) {
  SimplifyResult r;
  r.before = r.after = mesh.triangle_count();
  if (!(tolerance > 0) || mesh.triangles.empty()) return r;
  const float* positions = mesh.vertices.front().data();
  const std::size_t stride = sizeof(Eigen::Vector3f);
  const float scale = meshopt_simplifyScale(positions, mesh.vertices.size(), stride);
  if (!(scale > 0)) return r;
  const std::vector<unsigned int> indices = index_list(mesh);
  // A closed mesh must stay closed (back-face culling depends on it): where the collapses open
  // it, a smaller tolerance is tried, down to a sixteenth, before the mesh is kept as it is.
  const bool closed = geometry::is_closed_mesh(mesh.triangles) && mesh.signed_volume() > 0;
  std::vector<unsigned int> out(indices.size());
  float error = 0.0f;
  std::size_t n = 0;
  for (double t = tolerance; t >= tolerance / 16; t /= 2) {
    // A target of one triangle: the error limit is what stops it.
    n = meshopt_simplify(out.data(), indices.data(), indices.size(), positions, mesh.vertices.size(), stride, 3, static_cast<float>(t / scale), 0,
                         &error);
    if (n == 0 || n == indices.size()) return r;
    if (!closed) break;
    std::vector<std::array<std::uint32_t, 3>> tris(n / 3);
    for (std::size_t i = 0; i < tris.size(); ++i) tris[i] = {out[3 * i], out[3 * i + 1], out[3 * i + 2]};
    if (geometry::is_closed_mesh(tris)) break;
    n = 0;
  }
  if (n == 0) return r;
  keep(mesh, out, n);
  if (closed && !(mesh.signed_volume() > 0)) throw std::logic_error("simplify_to_tolerance: a closed mesh turned inside out");
  r.after = mesh.triangle_count();
  r.error = error;
  return r;
}

SimplifyResult simplify(Mesh& mesh, std::size_t triangle_budget, const SimplifyOptions& options) {
  SimplifyResult r;
  r.before = r.after = mesh.triangle_count();
  if (triangle_budget == 0 || r.before <= triangle_budget) return r;

  const std::vector<unsigned int> indices = index_list(mesh);
  const float* positions = mesh.vertices.front().data();
  const std::size_t stride = sizeof(Eigen::Vector3f);
  const std::size_t target = 3 * triangle_budget;

  std::vector<unsigned int> out(indices.size());
  float error = 0.0f;
  std::size_t n = meshopt_simplify(out.data(), indices.data(), indices.size(), positions,
                                   mesh.vertices.size(), stride, target, options.max_error, 0, &error);
  bool sloppy = false;
  if (n > target && options.sloppy_fallback) {
    // The fallback is there to reach the budget: its error is not limited.
    std::vector<unsigned int> rough(indices.size());
    float rough_error = 0.0f;
    const std::size_t m = meshopt_simplifySloppy(rough.data(), indices.data(), indices.size(), positions,
                                                 mesh.vertices.size(), stride, target, 1.0f, &rough_error);
    if (m > 0 && m < n) {
      out.swap(rough);
      n = m;
      error = rough_error;
      sloppy = true;
    }
  }
  if (n == 0) return r;  // nothing would be left: keep the mesh as it is
  keep(mesh, out, n);
  r.after = mesh.triangle_count();
  r.error = error;
  r.sloppy = sloppy;
  return r;
}

}  // namespace mcpl::model
