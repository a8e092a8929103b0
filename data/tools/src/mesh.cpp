#include "mcpl/datagen/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace mcpl::datagen {

namespace {
constexpr double kPi = std::numbers::pi;

double signed_pow(double x, double e) { return std::copysign(std::pow(std::abs(x), e), x); }

// Index of the first vertex a tube appends, checked against the 32-bit index range.
std::uint32_t next_index(const Mesh& m) {
  if (m.vertices.size() >= 0xFFFFFFF0u) throw std::length_error("mesh too large for 32-bit indices");
  return static_cast<std::uint32_t>(m.vertices.size());
}
}  // namespace

void Mesh::append(const Mesh& other) {
  const std::uint32_t base = next_index(*this);
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  shells += other.shells;
}

Mesh& Mesh::transform(const Eigen::Isometry3d& pose) {
  if (pose.linear().determinant() < 0) throw std::invalid_argument("Mesh::transform: a reflection would turn the mesh inside out");
  for (auto& v : vertices) v = pose * v;
  return *this;
}

Eigen::AlignedBox3d Mesh::bounds() const {
  Eigen::AlignedBox3d b;
  for (const auto& v : vertices) b.extend(v);
  return b;
}

double Mesh::signed_volume() const {
  double v6 = 0;
  for (const auto& t : triangles) v6 += vertices[t[0]].dot(vertices[t[1]].cross(vertices[t[2]]));
  return v6 / 6.0;
}

Section superellipse(int n, double a, double b, double p, Vec2 centre, double p_neg_u) {
  if (n < 3 || !(a > 0) || !(b > 0) || !(p >= 1)) throw std::invalid_argument("superellipse: needs n >= 3, a, b > 0, p >= 1");
  const double pn = p_neg_u > 0 ? p_neg_u : p;
  Section s;
  s.reserve(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    const double t = 2 * kPi * j / n;
    const double c = std::cos(t), sn = std::sin(t);
    const double e = 2.0 / (c < 0 ? pn : p);
    s.emplace_back(centre.x() + a * signed_pow(c, e), centre.y() + b * signed_pow(sn, e));
  }
  return s;
}

double superellipse_radius(double theta, double a, double b, double p) {
  return std::pow(std::pow(std::abs(std::cos(theta) / a), p) + std::pow(std::abs(std::sin(theta) / b), p), -1.0 / p);
}

double polygon_radius(double theta, int sides, double apothem) {
  const double sector = 2 * kPi / sides;
  double m = std::fmod(theta, sector);
  if (m < 0) m += sector;
  return apothem / std::cos(m - sector / 2);
}

Section polar_section(int n, const std::function<double(double)>& radius) {
  if (n < 3) throw std::invalid_argument("polar_section: needs n >= 3");
  Section s;
  s.reserve(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    const double t = 2 * kPi * j / n;
    const double r = radius(t);
    if (!(r > 0)) throw std::invalid_argument("polar_section: radius must be positive");
    s.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  return s;
}

Ring place(const Section& s, const Frame& f) {
  Ring r;
  r.reserve(s.size());
  for (const auto& p : s) r.push_back(f.origin + p.x() * f.u + p.y() * f.v);
  return r;
}

Mesh tube(const std::vector<Ring>& rings, const Cap& start, const Cap& end) {
  if (rings.size() < 2) throw std::invalid_argument("tube: needs at least two rings");
  const std::size_t n = rings.front().size();
  if (n < 3) throw std::invalid_argument("tube: a ring needs at least three points");
  for (const auto& r : rings)
    if (r.size() != n) throw std::invalid_argument("tube: every ring needs the same number of points");
  Mesh m;
  for (const auto& r : rings) m.vertices.insert(m.vertices.end(), r.begin(), r.end());
  const auto idx = [n](std::size_t ring, std::size_t j) { return static_cast<std::uint32_t>(ring * n + j % n); };
  for (std::size_t i = 0; i + 1 < rings.size(); ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const auto a = idx(i, j), b = idx(i, j + 1), c = idx(i + 1, j + 1), d = idx(i + 1, j);
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  const auto centre = [](const Ring& r, const Cap& cap) {
    if (cap.to_apex) return cap.apex;
    Vec3 c = Vec3::Zero();
    for (const auto& p : r) c += p;
    return Vec3(c / static_cast<double>(r.size()));
  };
  const auto c0 = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back(centre(rings.front(), start));
  for (std::size_t j = 0; j < n; ++j) m.triangles.push_back({c0, idx(0, j + 1), idx(0, j)});
  const auto c1 = static_cast<std::uint32_t>(m.vertices.size());
  const std::size_t last = rings.size() - 1;
  m.vertices.push_back(centre(rings.back(), end));
  for (std::size_t j = 0; j < n; ++j) m.triangles.push_back({c1, idx(last, j), idx(last, j + 1)});
  m.shells = 1;
  return m;
}

Mesh revolve(const std::vector<ProfilePoint>& profile, int n, const std::function<double(std::size_t, double)>& scale) {
  if (profile.size() < 2 || n < 3) throw std::invalid_argument("revolve: needs two profile points and n >= 3");
  const bool pole0 = profile.front().r == 0, pole1 = profile.back().r == 0;
  const std::size_t k0 = pole0 ? 1 : 0, k1 = pole1 ? profile.size() - 1 : profile.size();
  if (k1 < k0 + 2) throw std::invalid_argument("revolve: the profile needs at least two points off the axis");
  for (std::size_t k = k0; k < k1; ++k)
    if (!(profile[k].r > 0)) throw std::invalid_argument("revolve: only the two ends of a profile may lie on the axis");
  // A flat end cap faces -z at the start and +z at the end: the profile must leave and reach it along +z.
  if (!pole0 && !(profile[1].z > profile[0].z)) throw std::invalid_argument("revolve: a flat start must be followed by a step in +z");
  if (!pole1 && !(profile.back().z > profile[profile.size() - 2].z))
    throw std::invalid_argument("revolve: a flat end must be reached by a step in +z");
  std::vector<Ring> rings;
  for (std::size_t k = k0; k < k1; ++k) {
    Ring ring;
    for (int j = 0; j < n; ++j) {
      const double t = 2 * kPi * j / n;
      const double r = profile[k].r * (scale ? scale(k, t) : 1.0);
      ring.emplace_back(r * std::cos(t), r * std::sin(t), profile[k].z);
    }
    rings.push_back(std::move(ring));
  }
  const Cap start = pole0 ? Cap::point({0, 0, profile.front().z}) : Cap::flat();
  const Cap end = pole1 ? Cap::point({0, 0, profile.back().z}) : Cap::flat();
  return tube(rings, start, end);
}

std::vector<double> uniform(int k) {
  if (k < 2) throw std::invalid_argument("uniform: needs k >= 2");
  std::vector<double> s;
  for (int i = 0; i < k; ++i) s.push_back(static_cast<double>(i) / (k - 1));
  return s;
}

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

Mesh sweep(const SweepSpec& sp) {
  if (!sp.path || !sp.shape) throw std::invalid_argument("sweep: needs a path and a shape");
  if (sp.s_values.size() < 2 || sp.s_values.front() != 0.0 || sp.s_values.back() != 1.0)
    throw std::invalid_argument("sweep: s_values must run from 0 to 1");
  // Arc length along the path, to place the fillets at metric distances from the ends.
  constexpr int kFine = 512;
  std::vector<double> arc(kFine + 1, 0.0);
  for (int i = 1; i <= kFine; ++i)
    arc[static_cast<std::size_t>(i)] =
        arc[static_cast<std::size_t>(i - 1)] + (sp.path(static_cast<double>(i) / kFine) - sp.path(static_cast<double>(i - 1) / kFine)).norm();
  const double length = arc.back();
  const auto s_at = [&](double d) {  // path parameter at arc length d
    const auto it = std::lower_bound(arc.begin(), arc.end(), d);
    if (it == arc.begin()) return 0.0;
    if (it == arc.end()) return 1.0;
    const auto i = static_cast<double>(it - arc.begin());
    const double d0 = *(it - 1), d1 = *it;
    return (i - 1 + (d1 > d0 ? (d - d0) / (d1 - d0) : 0.0)) / kFine;
  };
  const auto fillet = [&](double s, double wanted) {
    const SlabShape sh = sp.shape(s);
    return std::min(wanted, 0.8 * std::min(sh.a, sh.b));
  };
  const double r0 = sp.round_start > 0 ? fillet(0.0, sp.round_start) : 0.0;
  const double r1 = sp.round_end > 0 ? fillet(1.0, sp.round_end) : 0.0;
  if (r0 + r1 >= length) throw std::invalid_argument("sweep: the end fillets are longer than the path");
  const double s_r0 = r0 > 0 ? s_at(r0) : 0.0, s_r1 = r1 > 0 ? s_at(length - r1) : 1.0;
  struct Sample {
    double s, inset;
  };
  std::vector<Sample> samples;
  constexpr int kFilletSteps = 4;
  if (r0 > 0)
    for (int k = 0; k < kFilletSteps; ++k) {  // quarter circle: distance r(1 - cos phi), inset r(1 - sin phi)
      const double phi = kPi / 2 * k / kFilletSteps;
      samples.push_back({s_at(r0 * (1 - std::cos(phi))), r0 * (1 - std::sin(phi))});
    }
  for (double s : sp.s_values)
    if (s >= s_r0 && s <= s_r1) samples.push_back({s, 0.0});
  if (r0 > 0 && (samples.size() == kFilletSteps || samples[kFilletSteps].s > s_r0)) samples.insert(samples.begin() + kFilletSteps, {s_r0, 0.0});
  if (r1 > 0) {
    if (samples.back().s < s_r1) samples.push_back({s_r1, 0.0});
    for (int k = kFilletSteps - 1; k >= 0; --k) {
      const double phi = kPi / 2 * k / kFilletSteps;
      samples.push_back({s_at(length - r1 * (1 - std::cos(phi))), r1 * (1 - std::sin(phi))});
    }
  }
  for (std::size_t i = 1; i < samples.size(); ++i)
    if (!(samples[i].s > samples[i - 1].s)) throw std::invalid_argument("sweep: samples must increase along the path");
  const Vec3 up = sp.up.normalized();
  std::vector<Ring> rings;
  for (const auto& smp : samples) {
    constexpr double h = 1e-4;
    const double sa = std::max(0.0, smp.s - h), sb = std::min(1.0, smp.s + h);
    Vec3 t = sp.path(sb) - sp.path(sa);
    t -= t.dot(up) * up;
    if (!(t.norm() > 0)) throw std::invalid_argument("sweep: the path must move perpendicular to 'up'");
    t.normalize();
    const Vec3 u = up.cross(t);
    const SlabShape sh = sp.shape(smp.s);
    const double a = sh.a - smp.inset, b = sh.b - smp.inset;
    rings.push_back(place(superellipse(sp.n, a, b, sp.p, {sh.uc, sh.vc}, sp.p_neg_u), {sp.path(smp.s), u, up}));
  }
  return tube(rings);
}

MassProperties mass_properties(const Mesh& m, double density) {
  MassProperties mp;
  double v = 0;
  Vec3 first = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // integral of x x^T dV
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    const double vt = a.dot(b.cross(c)) / 6.0;  // the tetrahedron (0, a, b, c)
    const Vec3 s = a + b + c;
    v += vt;
    first += vt * s / 4.0;
    second += vt / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (!(v > 0)) throw std::invalid_argument("mass_properties: the mesh has no positive volume");
  mp.volume = v;
  mp.mass = density * v;
  mp.centre = first / v;
  const Eigen::Matrix3d cov = density * second - mp.mass * mp.centre * mp.centre.transpose();  // about the centre
  mp.inertia = cov.trace() * Eigen::Matrix3d::Identity() - cov;
  return mp;
}

}  // namespace mcpl::datagen
