// The URDF primitives as closed, welded triangle meshes centred at the origin. Every face is
// oriented outwards (counter-clockwise seen from outside): the shapes are convex and contain the
// origin, so a triangle is outward when its normal points away from the origin.
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mcpl/model/mesh.hpp"

namespace mcpl::model {
namespace {

void add_triangle(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  const Eigen::Vector3f& pa = m.vertices[a];
  const Eigen::Vector3f n = (m.vertices[b] - pa).cross(m.vertices[c] - pa);
  const Eigen::Vector3f centre = (pa + m.vertices[b] + m.vertices[c]) / 3.0f;
  if (n.dot(centre) < 0.0f)
    m.triangles.push_back({a, c, b});
  else
    m.triangles.push_back({a, b, c});
}

// a, b, c, d in cyclic order around the quad.
void add_quad(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  add_triangle(m, a, b, c);
  add_triangle(m, a, c, d);
}

std::uint32_t add_vertex(Mesh& m, double x, double y, double z) {
  m.vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  return static_cast<std::uint32_t>(m.vertices.size() - 1);
}

}  // namespace

Mesh make_box(const Eigen::Vector3d& size) {
  if (!(size.array() > 0.0).all() || !size.allFinite())
    throw std::invalid_argument("make_box: every edge length must be positive and finite");
  Mesh m;
  const Eigen::Vector3d h = size / 2.0;
  // Corner i: bit 0 selects +x, bit 1 +y, bit 2 +z.
  for (int i = 0; i < 8; ++i)
    add_vertex(m, (i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  add_quad(m, 0, 2, 6, 4);  // -x
  add_quad(m, 1, 3, 7, 5);  // +x
  add_quad(m, 0, 1, 5, 4);  // -y
  add_quad(m, 2, 3, 7, 6);  // +y
  add_quad(m, 0, 1, 3, 2);  // -z
  add_quad(m, 4, 5, 7, 6);  // +z
  return m;
}

Mesh make_cylinder(double radius, double length, int segments) {
  if (!(radius > 0.0) || !(length > 0.0) || !std::isfinite(radius) || !std::isfinite(length))
    throw std::invalid_argument("make_cylinder: radius and length must be positive and finite");
  if (segments < 3) throw std::invalid_argument("make_cylinder: at least 3 segments");
  Mesh m;
  const auto n = static_cast<std::uint32_t>(segments);
  const double hz = length / 2.0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    add_vertex(m, radius * std::cos(a), radius * std::sin(a), -hz);
    add_vertex(m, radius * std::cos(a), radius * std::sin(a), hz);   // 2i: bottom, 2i+1: top
  }
  const std::uint32_t bottom = add_vertex(m, 0, 0, -hz);
  const std::uint32_t top = add_vertex(m, 0, 0, hz);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    add_quad(m, 2 * i, 2 * j, 2 * j + 1, 2 * i + 1);
    add_triangle(m, bottom, 2 * i, 2 * j);
    add_triangle(m, top, 2 * i + 1, 2 * j + 1);
  }
  return m;
}

Mesh make_sphere(double radius, int segments) {
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("make_sphere: radius must be positive and finite");
  if (segments < 4) throw std::invalid_argument("make_sphere: at least 4 segments");
  Mesh m;
  const auto s = static_cast<std::uint32_t>(segments);
  const std::uint32_t rings = s / 2;  // latitude bands
  const std::uint32_t south = add_vertex(m, 0, 0, -radius);
  const std::uint32_t north = add_vertex(m, 0, 0, radius);
  // Ring r (1 .. rings-1) at polar angle pi * r / rings; vertex index 2 + (r-1)*s + i.
  for (std::uint32_t r = 1; r < rings; ++r) {
    const double polar = std::numbers::pi * r / rings;
    for (std::uint32_t i = 0; i < s; ++i) {
      const double a = 2.0 * std::numbers::pi * i / s;
      add_vertex(m, radius * std::sin(polar) * std::cos(a), radius * std::sin(polar) * std::sin(a),
                 -radius * std::cos(polar));
    }
  }
  auto at = [&](std::uint32_t r, std::uint32_t i) { return 2 + (r - 1) * s + (i % s); };
  for (std::uint32_t i = 0; i < s; ++i) {
    add_triangle(m, south, at(1, i), at(1, i + 1));
    add_triangle(m, north, at(rings - 1, i), at(rings - 1, i + 1));
    for (std::uint32_t r = 1; r + 1 < rings; ++r)
      add_quad(m, at(r, i), at(r, i + 1), at(r + 1, i + 1), at(r + 1, i));
  }
  return m;
}

}  // namespace mcpl::model
