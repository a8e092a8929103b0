#pragma once
// Triangle meshes of object parts: loading (assimp: STL binary and ASCII, OBJ, PLY, DAE, and
// whatever else assimp reads), the URDF primitives (box, cylinder, sphere) as meshes, and
// simplification to a triangle budget (meshoptimizer).
//
// A Mesh is indexed and welded: vertices at bit-identical positions are shared, so a binary STL
// cube has 8 vertices and 12 triangles. Triangles are counter-clockwise seen from outside
// (the files' order; mirrored by a negative scale, the order is flipped back).
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include <Eigen/Geometry>

namespace mcpl::model {

struct Mesh {
  std::vector<Eigen::Vector3f> vertices;                  // metres, in the part frame
  std::vector<std::array<std::uint32_t, 3>> triangles;    // indices into vertices

  std::size_t triangle_count() const noexcept { return triangles.size(); }
  std::size_t vertex_count() const noexcept { return vertices.size(); }
  bool empty() const noexcept { return triangles.empty(); }
  // Axis-aligned bounds of the vertices (empty box for an empty mesh).
  Eigen::AlignedBox3f bounds() const;
  // Appends other's triangles (indices shifted); vertices are not re-welded across the two.
  void append(const Mesh& other);
  // v <- pose * (scale .* v); the triangle order is flipped when scale mirrors (odd number of
  // negative components) so that triangles stay counter-clockwise from outside.
  void transform(const Eigen::Isometry3d& pose, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());
  // Signed volume (positive for a closed mesh with outward, counter-clockwise triangles).
  double signed_volume() const;
};

// Loads every triangle of a mesh file (node transforms of the file applied, COLLADA's <unit>
// applied and its <up_axis> ignored, as ROS tools do), then v <- origin * (scale .* v).
// Throws ModelError(file, "", reason) when the file is missing, unreadable, of an unknown format,
// has no triangle, or has a non-finite vertex.
Mesh load_mesh(const std::filesystem::path& file,
               const Eigen::Vector3d& scale = Eigen::Vector3d::Ones(),
               const Eigen::Isometry3d& origin = Eigen::Isometry3d::Identity());

// URDF primitives, centred at the origin of their frame (URDF's conventions: a box of edge
// lengths size; a cylinder of the given radius along z, from -length/2 to +length/2; a sphere).
// Closed and welded. segments: around the cylinder's axis and the sphere's (>= 3); the sphere has
// segments/2 rings (>= 2). Triangles: box 12, cylinder 4*segments,
// sphere 2*segments*(rings-1).
Mesh make_box(const Eigen::Vector3d& size);
Mesh make_cylinder(double radius, double length, int segments = 32);
Mesh make_sphere(double radius, int segments = 32);

struct SimplifyOptions {
  // Largest deformation allowed, relative to the mesh's extent (meshoptimizer's target_error).
  // The default does not limit the error: the budget decides.
  float max_error = 1.0f;
  // When the topology-preserving simplifier stops above the budget (at max_error, or because
  // the rest cannot collapse without changing the topology, e.g. at non-manifold edges), fall
  // back to meshopt_simplifySloppy (vertex clustering), which reaches the budget whatever the
  // error but may open holes and merge pieces. Off by default.
  bool sloppy_fallback = false;
};

struct SimplifyResult {
  std::size_t before = 0;   // triangles before
  std::size_t after = 0;    // triangles after (the achieved count; may exceed the budget)
  float error = 0.0f;       // deformation, relative to the extent
  bool sloppy = false;      // whether the result is the sloppy fallback's
};

// Simplifies mesh in place to at most triangle_budget triangles (approximately: see
// SimplifyOptions) with meshopt_simplify (edge collapses, topology kept); unused vertices are
// dropped. A mesh already within the budget, or a budget of 0, is left unchanged. If the
// simplifier would leave no triangle at all the mesh is left unchanged.
SimplifyResult simplify(Mesh& mesh, std::size_t triangle_budget, const SimplifyOptions& options = {});

// Simplifies mesh in place as far as its surface stays within `tolerance` (metres, the
// deformation meshoptimizer measures, made absolute by the mesh's extent) of where it was: a
// mesh at the resolution a camera can show, given what a pixel is at the distance it is seen
// from. Edge collapses only (topology kept); a tolerance of 0 leaves the mesh unchanged.
SimplifyResult simplify_to_tolerance(Mesh& mesh, double tolerance);

}  // namespace mcpl::model
