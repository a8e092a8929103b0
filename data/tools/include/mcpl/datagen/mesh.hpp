#pragma once
// Triangle meshes built from closed tubes: extrusions, lofts along planar paths and surfaces of
// revolution. Every builder returns closed shells whose triangles are counter-clockwise seen
// from outside, so the mesh is watertight and its signed volume is positive.
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace mcpl::datagen {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Ring = std::vector<Vec3>;

// An indexed triangle mesh made of one or more closed shells (shells of one mesh may overlap,
// as the bodies of a CAD assembly do; they never share a vertex or an edge).
struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  int shells = 0;

  void append(const Mesh& other);
  // A rigid motion (rotation + translation); the orientation of the triangles is kept.
  Mesh& transform(const Eigen::Isometry3d& pose);
  Eigen::AlignedBox3d bounds() const;
  double signed_volume() const;
};

// A closed loop of points in a plane with axes (u, v), counter-clockwise.
using Section = std::vector<Vec2>;

// The superellipse |u/a|^p + |v/b|^p = 1 around `centre`, n points at uniform parameter from +u,
// counter-clockwise. p_neg_u (if > 0) is the exponent on the -u half, so one side can be flat
// (large p) and the other round (p near 2). Convex for every p >= 1.
Section superellipse(int n, double a, double b, double p, Vec2 centre = Vec2::Zero(), double p_neg_u = 0);
// A star-shaped section r(theta) about the origin, n points at theta = 2 pi j / n.
Section polar_section(int n, const std::function<double(double)>& radius);
// Polar radius of a superellipse and of a regular polygon with `sides` sides (a corner at theta = 0).
double superellipse_radius(double theta, double a, double b, double p);
double polygon_radius(double theta, int sides, double apothem);

// Where a section is placed: u and v in space; u x v is the direction the tube advances.
struct Frame {
  Vec3 origin, u, v;
};
Ring place(const Section& s, const Frame& f);

// How a tube end is closed: a flat fan from the ring's centroid, or a fan to an apex point.
struct Cap {
  bool to_apex = false;
  Vec3 apex = Vec3::Zero();
  static Cap flat() { return {}; }
  static Cap point(const Vec3& p) { return {true, p}; }
};

// A closed tube through rings of equal size whose points correspond by index. Each ring must be
// star-shaped about its centroid (for a flat cap), and the rings must run counter-clockwise seen
// from the direction the tube advances.
Mesh tube(const std::vector<Ring>& rings, const Cap& start = Cap::flat(), const Cap& end = Cap::flat());

// A surface of revolution about +z: profile points (r, z) from one end to the other, with the
// solid on the left of the direction of travel (r to the right, z up); an end with r == 0 closes
// at a pole, an end with r > 0 with a flat cap. `scale(k, theta)` multiplies the radius of ring k
// at angle theta (flutes, knurls); n points per ring.
struct ProfilePoint {
  double r, z;
};
Mesh revolve(const std::vector<ProfilePoint>& profile, int n,
             const std::function<double(std::size_t, double)>& scale = {});

// A loft along a planar path (perpendicular to `up`): shape(s) gives the section at the path
// parameter s in [0, 1] in the axes u = up x tangent, v = up. The path is sampled at s_values
// (increasing, from 0 to 1). round_start / round_end round the ends with a quarter-circle fillet
// of that radius (clamped to 80% of the smaller half-width), closing with a small flat cap.
struct SlabShape {
  double uc = 0, vc = 0;  // centre of the section in (u, v)
  double a = 0, b = 0;    // half-widths along u and v
};
struct SweepSpec {
  std::function<Vec3(double)> path;
  std::function<SlabShape(double)> shape;
  std::vector<double> s_values;
  Vec3 up = Vec3::UnitZ();
  int n = 24;              // points per section
  double p = 4;            // superellipse exponent (+u half)
  double p_neg_u = 0;      // exponent on the -u half (0: the same)
  double round_start = 0;  // metres
  double round_end = 0;
};
Mesh sweep(const SweepSpec& spec);

// Uniform samples 0, 1/(k-1), ..., 1 (k >= 2).
std::vector<double> uniform(int k);

// Volume, centre of mass and inertia tensor (about the centre of mass, in the mesh frame) of a
// closed mesh of uniform density, by summing the signed tetrahedra to the origin.
struct MassProperties {
  double volume = 0, mass = 0;
  Vec3 centre = Vec3::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};
MassProperties mass_properties(const Mesh& m, double density);

// Smooth 0 -> 1 step of x between e0 and e1 (3t^2 - 2t^3), clamped.
double smoothstep(double e0, double e1, double x);

}  // namespace mcpl::datagen
