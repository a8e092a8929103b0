// Simplification to a triangle budget with meshoptimizer's edge-collapse simplifier.
#include <meshoptimizer.h>

#include "mcpl/model/mesh.hpp"

namespace mcpl::model {

SimplifyResult simplify(Mesh& mesh, std::size_t triangle_budget, const SimplifyOptions& options) {
  SimplifyResult r;
  r.before = r.after = mesh.triangle_count();
  if (triangle_budget == 0 || r.before <= triangle_budget) return r;

  std::vector<unsigned int> indices;
  indices.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) indices.insert(indices.end(), t.begin(), t.end());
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
  out.resize(n);

  // Drop the vertices no triangle uses any more.
  std::vector<Eigen::Vector3f> vertices(mesh.vertices.size());
  const std::size_t used = meshopt_optimizeVertexFetch(vertices.data(), out.data(), out.size(),
                                                       mesh.vertices.data(), mesh.vertices.size(), stride);
  vertices.resize(used);
  mesh.vertices = std::move(vertices);
  mesh.triangles.resize(n / 3);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    mesh.triangles[t] = {out[3 * t], out[3 * t + 1], out[3 * t + 2]};
  r.after = mesh.triangle_count();
  r.error = error;
  r.sloppy = sloppy;
  return r;
}

}  // namespace mcpl::model
