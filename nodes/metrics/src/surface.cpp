// Surface samples, area moments, and the closest-point grid.
#include "mcpl/metrics/surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mcpl::metrics {

namespace {

// splitmix64 (Steele, Lea, Flood 2014): tiny, fixed, the same numbers everywhere.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

struct Tri {
  Eigen::Vector3d a, b, c;
};

Tri triangle(const model::Mesh& mesh, std::size_t t) {
  const auto& i = mesh.triangles[t];
  return {mesh.vertices[i[0]].cast<double>(), mesh.vertices[i[1]].cast<double>(), mesh.vertices[i[2]].cast<double>()};
}

double area_of(const Tri& t) { return 0.5 * (t.b - t.a).cross(t.c - t.a).norm(); }

// Ericson, Real-Time Collision Detection, 5.1.5: the closest point of triangle abc to p.
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

std::vector<Eigen::Vector3d> sample_surface(const model::Mesh& mesh, std::size_t count, std::uint64_t seed) {
  std::vector<double> cumulative(mesh.triangles.size());
  double total = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) cumulative[t] = (total += area_of(triangle(mesh, t)));
  std::vector<Eigen::Vector3d> out;
  if (count == 0 || !(total > 0)) return out;
  out.reserve(count);
  SplitMix64 rng{seed};
  for (std::size_t i = 0; i < count; ++i) {
    const double u = (static_cast<double>(i) + rng.uniform()) / static_cast<double>(count) * total;
    auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
    if (it == cumulative.end()) --it;
    // Zero-area triangles have no width in the cumulative sum, so upper_bound never lands on one.
    const Tri tri = triangle(mesh, static_cast<std::size_t>(it - cumulative.begin()));
    double r1 = rng.uniform(), r2 = rng.uniform();
    if (r1 + r2 > 1) {
      r1 = 1 - r1;
      r2 = 1 - r2;
    }
    out.push_back(tri.a + r1 * (tri.b - tri.a) + r2 * (tri.c - tri.a));
  }
  // Shuffled (Fisher-Yates, same generator) so that any prefix is spread over the whole surface.
  for (std::size_t i = out.size() - 1; i > 0; --i)
    std::swap(out[i], out[static_cast<std::size_t>(rng.next() % (i + 1))]);
  return out;
}

SurfaceMoments surface_moments(const model::Mesh& mesh) {
  SurfaceMoments m;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Tri tri = triangle(mesh, t);
    const double area = area_of(tri);
    const Eigen::Vector3d sum = tri.a + tri.b + tri.c;
    m.area += area;
    first += area / 3 * sum;
    // Over a triangle, E[x x^T] = (a a^T + b b^T + c c^T + (a+b+c)(a+b+c)^T) / 12.
    second += area / 12 *
              (tri.a * tri.a.transpose() + tri.b * tri.b.transpose() + tri.c * tri.c.transpose() + sum * sum.transpose());
  }
  if (m.area > 0) {
    m.centroid = first / m.area;
    m.covariance = second / m.area - m.centroid * m.centroid.transpose();
  }
  return m;
}

SurfaceIndex::SurfaceIndex(const model::Mesh& mesh) {
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Tri tri = triangle(mesh, t);
    // Zero-area triangles add no surface (and would divide by zero in the closest point).
    if (!((tri.b - tri.a).cross(tri.c - tri.a).squaredNorm() > 0)) continue;
    a_.push_back(tri.a);
    b_.push_back(tri.b);
    c_.push_back(tri.c);
    box_.extend(tri.a).extend(tri.b).extend(tri.c);
  }
  if (a_.empty()) throw std::invalid_argument("metrics: SurfaceIndex of a mesh without a triangle of non-zero area");
  const double pad = 1e-6 * box_.diagonal().norm() + 1e-12;
  box_.min().array() -= pad;
  box_.max().array() += pad;
  const Eigen::Vector3d extent = box_.sizes();

  // Cubic cells, about four per triangle (at most 64^3 of them); a flat part gets one layer.
  const auto n = static_cast<double>(a_.size());
  const auto cells_for = [&](double h) {
    return ((extent / h).array().ceil().max(1.0)).prod();
  };
  cell_ = extent.maxCoeff();
  while (cells_for(cell_ * 0.8) <= std::min(4 * n, 262144.0)) cell_ *= 0.8;
  dims_ = (extent / cell_).array().ceil().max(1.0).cast<int>();

  const auto cell_index = [&](const Eigen::Vector3i& i) {
    return static_cast<std::size_t>((i.z() * dims_.y() + i.y()) * dims_.x() + i.x());
  };
  const auto cell_of = [&](const Eigen::Vector3d& p) {
    Eigen::Vector3i i = ((p - box_.min()) / cell_).array().floor().cast<int>();
    return i.cwiseMax(0).cwiseMin(dims_ - Eigen::Vector3i::Ones()).eval();
  };
  const auto total = static_cast<std::size_t>(dims_.prod());
  std::vector<std::uint32_t> counts(total + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      offsets_.assign(total + 1, 0);
      for (std::size_t k = 0; k < total; ++k) offsets_[k + 1] = offsets_[k] + counts[k];
      items_.resize(offsets_[total]);
      std::fill(counts.begin(), counts.end(), 0);
    }
    for (std::size_t t = 0; t < a_.size(); ++t) {
      const Eigen::Vector3i lo = cell_of(a_[t].cwiseMin(b_[t]).cwiseMin(c_[t]));
      const Eigen::Vector3i hi = cell_of(a_[t].cwiseMax(b_[t]).cwiseMax(c_[t]));
      for (int z = lo.z(); z <= hi.z(); ++z)
        for (int y = lo.y(); y <= hi.y(); ++y)
          for (int x = lo.x(); x <= hi.x(); ++x) {
            const std::size_t k = cell_index({x, y, z});
            if (pass == 1) items_[offsets_[k] + counts[k]] = static_cast<std::uint32_t>(t);
            ++counts[k];
          }
    }
  }
  // Chebyshev distance (in cells) from every cell to the nearest cell holding a triangle:
  // multi-source breadth-first search over the 26-neighbourhood. A query starts at that shell.
  empty_radius_.assign(total, std::numeric_limits<std::uint16_t>::max());
  std::vector<std::uint32_t> frontier;
  for (std::size_t k = 0; k < total; ++k)
    if (offsets_[k + 1] > offsets_[k]) {
      empty_radius_[k] = 0;
      frontier.push_back(static_cast<std::uint32_t>(k));
    }
  for (std::uint16_t level = 1; !frontier.empty(); ++level) {
    std::vector<std::uint32_t> next;
    for (const std::uint32_t k : frontier) {
      const int x = static_cast<int>(k % static_cast<std::uint32_t>(dims_.x()));
      const int y = static_cast<int>((k / static_cast<std::uint32_t>(dims_.x())) % static_cast<std::uint32_t>(dims_.y()));
      const int z = static_cast<int>(k / static_cast<std::uint32_t>(dims_.x() * dims_.y()));
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Eigen::Vector3i n3(x + dx, y + dy, z + dz);
            if ((n3.array() < 0).any() || (n3.array() >= dims_.array()).any()) continue;
            const std::size_t m = cell_index(n3);
            if (empty_radius_[m] != std::numeric_limits<std::uint16_t>::max()) continue;
            empty_radius_[m] = level;
            next.push_back(static_cast<std::uint32_t>(m));
          }
    }
    frontier.swap(next);
  }
}

double SurfaceIndex::search(const Eigen::Vector3d& p, Eigen::Vector3d* closest, double cap2) const {
  if (!p.allFinite()) {
    if (closest) closest->setConstant(std::numeric_limits<double>::quiet_NaN());
    return std::numeric_limits<double>::quiet_NaN();
  }
  // The grid spans [min, min + dims * cell]; q is p clamped into it.
  const Eigen::Vector3d lo = box_.min();
  const Eigen::Vector3d hi = lo + cell_ * dims_.cast<double>();
  const Eigen::Vector3d q = p.cwiseMax(lo).cwiseMin(hi);
  const double outside2 = (p - q).squaredNorm();
  const Eigen::Vector3i c0 =
      ((q - lo) / cell_).array().floor().cast<int>().max(0).min((dims_ - Eigen::Vector3i::Ones()).array()).matrix();
  const int rmax = (c0.cwiseMax(dims_ - Eigen::Vector3i::Ones() - c0)).maxCoeff();

  double best2 = cap2;  // only triangles nearer than the cap are of interest
  const auto visit = [&](int x, int y, int z) {
    const auto k = static_cast<std::size_t>((z * dims_.y() + y) * dims_.x() + x);
    for (std::uint32_t i = offsets_[k]; i < offsets_[k + 1]; ++i) {
      const std::uint32_t t = items_[i];
      const Eigen::Vector3d c = closest_on_triangle(p, a_[t], b_[t], c_[t]);
      const double d2 = (p - c).squaredNorm();
      if (d2 < best2) {
        best2 = d2;
        if (closest) *closest = c;
      }
    }
  };
  // Shells nearer than the cell's empty radius hold no triangle.
  const int first = empty_radius_[static_cast<std::size_t>((c0.z() * dims_.y() + c0.y()) * dims_.x() + c0.x())];
  for (int r = first; r <= rmax; ++r) {
    // Shell r lies outside the block of cells within r - 1 of q's cell: any of its points is
    // at least gap from q along an axis where the block has a wall with cells beyond it, and
    // p is farther still along the axes where it lies outside the grid.
    if (r > 0) {
      double gap = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a) {
        if (c0(a) - (r - 1) > 0) gap = std::min(gap, q(a) - (lo(a) + (c0(a) - (r - 1)) * cell_));
        if (c0(a) + (r - 1) < dims_(a) - 1) gap = std::min(gap, lo(a) + (c0(a) + r) * cell_ - q(a));
      }
      if (!std::isfinite(gap) || outside2 + gap * gap >= best2) break;
    }
    const int x0 = std::max(c0.x() - r, 0), x1 = std::min(c0.x() + r, dims_.x() - 1);
    const int y0 = std::max(c0.y() - r, 0), y1 = std::min(c0.y() + r, dims_.y() - 1);
    for (int x = x0; x <= x1; ++x)
      for (int y = y0; y <= y1; ++y) {
        if (std::abs(x - c0.x()) == r || std::abs(y - c0.y()) == r) {
          for (int z = std::max(c0.z() - r, 0); z <= std::min(c0.z() + r, dims_.z() - 1); ++z) visit(x, y, z);
        } else {
          if (c0.z() - r >= 0) visit(x, y, c0.z() - r);
          if (r > 0 && c0.z() + r < dims_.z()) visit(x, y, c0.z() + r);
        }
      }
  }
  return best2;
}

double SurfaceIndex::squared_distance(const Eigen::Vector3d& p) const {
  return search(p, nullptr, std::numeric_limits<double>::infinity());
}

double SurfaceIndex::distance(const Eigen::Vector3d& p, double cap) const {
  return std::sqrt(search(p, nullptr, cap * cap));
}

Eigen::Vector3d SurfaceIndex::closest_point(const Eigen::Vector3d& p) const {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  search(p, &c, std::numeric_limits<double>::infinity());
  return c;
}

}  // namespace mcpl::metrics
