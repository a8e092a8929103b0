#include "mcpl/datagen/stl.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <stdexcept>

namespace mcpl::datagen {

namespace {
void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
void put_f32(std::string& out, float f) { put_u32(out, std::bit_cast<std::uint32_t>(f)); }
}  // namespace

std::string stl_bytes(const Mesh& m, std::string_view header) {
  if (header.substr(0, 5) == "solid") throw std::invalid_argument("stl: a binary STL header must not start with 'solid'");
  if (m.triangles.size() > 0xFFFFFFFFu) throw std::length_error("stl: too many triangles");
  std::string out(kStlHeaderBytes, '\0');
  out.replace(0, std::min(header.size(), kStlHeaderBytes), header.substr(0, kStlHeaderBytes));
  out.reserve(kStlHeaderBytes + 4 + kStlTriangleBytes * m.triangles.size());
  put_u32(out, static_cast<std::uint32_t>(m.triangles.size()));
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& t = m.triangles[i];
    Eigen::Vector3f p[3];
    for (int k = 0; k < 3; ++k) {
      const Vec3& v = m.vertices.at(t[static_cast<std::size_t>(k)]);
      if (!v.allFinite()) throw std::invalid_argument("stl: triangle " + std::to_string(i) + " has a non-finite vertex");
      p[k] = v.cast<float>();
    }
    // The normal of the triangle as stored (float vertices), computed in double.
    const Vec3 a = p[0].cast<double>(), b = p[1].cast<double>(), c = p[2].cast<double>();
    const Vec3 nrm = (b - a).cross(c - a);
    if (!(nrm.norm() > 0)) throw std::invalid_argument("stl: triangle " + std::to_string(i) + " is degenerate");
    const Eigen::Vector3f n = nrm.normalized().cast<float>();
    for (int k = 0; k < 3; ++k) put_f32(out, n[k]);
    for (const auto& q : p)
      for (int k = 0; k < 3; ++k) put_f32(out, q[k]);
    out.push_back('\0');
    out.push_back('\0');
  }
  return out;
}

void write_bytes(const std::filesystem::path& path, std::string_view bytes) {
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write '" + path.string() + "'");
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!f.flush()) throw std::runtime_error("error while writing '" + path.string() + "'");
}

}  // namespace mcpl::datagen
