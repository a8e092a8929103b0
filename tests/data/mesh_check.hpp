#pragma once
// Test helpers written apart from the generator: a binary STL reader, the checks of a closed,
// outward-oriented mesh, and a point-in-mesh test (winding number along a ray).
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace mcpl::test {

struct StlMesh {
  std::string header;
  std::vector<Eigen::Vector3d> vertices;           // welded: one per distinct float position
  std::vector<std::array<int, 3>> triangles;
  std::vector<Eigen::Vector3f> stored_normals;
};

inline std::string read_all(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream o;
  o << f.rdbuf();
  return o.str();
}

// Parses a binary STL; on a malformed file returns nullopt and says why in `error`.
inline std::optional<StlMesh> parse_binary_stl(const std::string& bytes, std::string& error) {
  if (bytes.size() < 84) return error = "shorter than 84 bytes", std::nullopt;
  StlMesh m;
  m.header = bytes.substr(0, 80);
  if (m.header.rfind("solid", 0) == 0) return error = "header starts with 'solid'", std::nullopt;
  const auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]);
    return v;
  };
  const auto f32 = [&](std::size_t at) {
    const std::uint32_t b = u32(at);
    float f;
    std::memcpy(&f, &b, 4);
    return f;
  };
  const std::uint32_t n = u32(80);
  if (bytes.size() != 84 + 50ull * n)
    return error = "size " + std::to_string(bytes.size()) + " does not match " + std::to_string(n) + " triangles", std::nullopt;
  std::map<std::array<float, 3>, int> index;
  for (std::uint32_t t = 0; t < n; ++t) {
    const std::size_t at = 84 + 50ull * t;
    m.stored_normals.emplace_back(f32(at), f32(at + 4), f32(at + 8));
    std::array<int, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      const std::array<float, 3> p{f32(at + 12 + 12 * k), f32(at + 16 + 12 * k), f32(at + 20 + 12 * k)};
      for (float c : p)
        if (!std::isfinite(c)) return error = "non-finite coordinate", std::nullopt;
      auto [it, fresh] = index.emplace(p, static_cast<int>(m.vertices.size()));
      if (fresh) m.vertices.emplace_back(p[0], p[1], p[2]);
      tri[static_cast<std::size_t>(k)] = it->second;
    }
    if (bytes[at + 48] != 0 || bytes[at + 49] != 0) return error = "non-zero attribute", std::nullopt;
    m.triangles.push_back(tri);
  }
  return m;
}

struct Topology {
  bool closed = false;      // every edge in exactly two triangles
  bool oriented = false;    // ... which use it in opposite directions
  int degenerate = 0;       // triangles with a repeated vertex or no area
  int bad_normals = 0;      // stored normal not the unit normal of the vertex order
  int shells = 0;           // connected components
  double volume = 0;        // signed
  std::string first_problem;
};

inline Topology check_topology(const StlMesh& m) {
  Topology t;
  std::map<std::pair<int, int>, int> directed;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& tr = m.triangles[i];
    const Eigen::Vector3d a = m.vertices[static_cast<std::size_t>(tr[0])], b = m.vertices[static_cast<std::size_t>(tr[1])],
                          c = m.vertices[static_cast<std::size_t>(tr[2])];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (tr[0] == tr[1] || tr[1] == tr[2] || tr[0] == tr[2] || !(n.norm() > 0)) {
      ++t.degenerate;
      continue;
    }
    const Eigen::Vector3d sn = m.stored_normals[i].cast<double>();
    if (std::abs(sn.norm() - 1) > 1e-5 || sn.dot(n.normalized()) < 0.999) ++t.bad_normals;
    t.volume += a.dot(b.cross(c)) / 6;
    for (int k = 0; k < 3; ++k) ++directed[{tr[static_cast<std::size_t>(k)], tr[static_cast<std::size_t>((k + 1) % 3)]}];
  }
  t.closed = t.oriented = true;
  for (const auto& [e, count] : directed) {
    const auto rev = directed.find({e.second, e.first});
    const int back = rev == directed.end() ? 0 : rev->second;
    if (count + back != 2) {
      t.closed = false;
      if (t.first_problem.empty()) t.first_problem = "an edge is used by " + std::to_string(count + back) + " triangles";
    } else if (count != 1) {
      t.oriented = false;
      if (t.first_problem.empty()) t.first_problem = "an edge is used twice in the same direction";
    }
  }
  // Connected components by union-find over the triangles' vertices.
  std::vector<int> parent(m.vertices.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  const auto root = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  };
  for (const auto& tr : m.triangles) {
    parent[static_cast<std::size_t>(root(tr[1]))] = root(tr[0]);
    parent[static_cast<std::size_t>(root(tr[2]))] = root(tr[0]);
  }
  for (std::size_t i = 0; i < parent.size(); ++i)
    if (root(static_cast<int>(i)) == static_cast<int>(i)) ++t.shells;
  return t;
}

inline Eigen::AlignedBox3d bounds(const StlMesh& m) {
  Eigen::AlignedBox3d b;
  for (const auto& v : m.vertices) b.extend(v);
  return b;
}

// Winding number of a closed oriented mesh about p, counted along one ray: the number of shells
// (overlapping ones included) that contain p.
inline int winding(const StlMesh& m, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = Eigen::Vector3d(0.5773, 0.5781, 0.5766).normalized();
  int w = 0;
  for (const auto& tr : m.triangles) {
    const Eigen::Vector3d a = m.vertices[static_cast<std::size_t>(tr[0])], b = m.vertices[static_cast<std::size_t>(tr[1])],
                          c = m.vertices[static_cast<std::size_t>(tr[2])];
    const Eigen::Vector3d e1 = b - a, e2 = c - a, h = d.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-18) continue;
    const Eigen::Vector3d s = p - a;
    const double u = s.dot(h) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    if (e2.dot(q) / det <= 0) continue;  // behind p
    w += det < 0 ? 1 : -1;               // leaving through an outward face: p was inside
  }
  return w;
}

// Area-weighted vertex normals (outward for an outward-oriented mesh).
inline std::vector<Eigen::Vector3d> vertex_normals(const StlMesh& m) {
  std::vector<Eigen::Vector3d> n(m.vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& tr : m.triangles) {
    const Eigen::Vector3d a = m.vertices[static_cast<std::size_t>(tr[0])], b = m.vertices[static_cast<std::size_t>(tr[1])],
                          c = m.vertices[static_cast<std::size_t>(tr[2])];
    const Eigen::Vector3d fn = (b - a).cross(c - a);
    for (int k : tr) n[static_cast<std::size_t>(k)] += fn;
  }
  for (auto& v : n)
    if (v.norm() > 0) v.normalize();
  return n;
}

}  // namespace mcpl::test
