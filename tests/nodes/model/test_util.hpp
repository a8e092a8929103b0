#pragma once
// Helpers of the model tests: a scratch directory per test, and writers of small mesh files in
// every format the loader must read (so that each test shows the geometry it expects).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "mcpl/model/model.hpp"

namespace mcpl::model::test {

namespace fs = std::filesystem;
using Triangle = std::array<Eigen::Vector3f, 3>;

// A fresh directory, removed when the test ends.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("mcpl_model_") + (info ? info->test_suite_name() : "x") + "_" +
                       (info ? info->name() : "y") + "_" + std::to_string(::getpid());
    for (char& c : name)
      if (c == '/') c = '_';
    path_ = fs::temp_directory_path() / name;
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& rel) const { return path_ / rel; }

 private:
  fs::path path_;
};

inline void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << p;
}

// The unit cube [0,1]^3 as 12 outward triangles.
inline std::vector<Triangle> unit_cube() {
  auto v = [](int i) {
    return Eigen::Vector3f((i & 1) ? 1.f : 0.f, (i & 2) ? 1.f : 0.f, (i & 4) ? 1.f : 0.f);
  };
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::vector<Triangle> t;
  for (const auto& q : quads) {
    t.push_back({v(q[0]), v(q[1]), v(q[2])});
    t.push_back({v(q[0]), v(q[2]), v(q[3])});
  }
  return t;
}

// A tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1), outward.
inline std::vector<Triangle> tetrahedron() {
  const Eigen::Vector3f o(0, 0, 0), x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  return {{o, y, x}, {o, x, z}, {o, z, y}, {x, y, z}};
}

// Binary STL; `declared` overrides the triangle count in the header (a truncated file).
inline void write_binary_stl(const fs::path& p, const std::vector<Triangle>& tris, long declared = -1,
                             const std::string& header_text = "mcpl test binary stl") {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  char header[80] = {};
  std::memcpy(header, header_text.data(), std::min<std::size_t>(header_text.size(), 80));
  out.write(header, 80);
  const auto n = static_cast<std::uint32_t>(declared >= 0 ? declared : static_cast<long>(tris.size()));
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : tris) {
    const Eigen::Vector3f normal = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    out.write(reinterpret_cast<const char*>(normal.data()), 12);
    for (const auto& v : t) out.write(reinterpret_cast<const char*>(v.data()), 12);
    const std::uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  }
  ASSERT_TRUE(out.good()) << p;
}

inline void write_ascii_stl(const fs::path& p, const std::vector<Triangle>& tris) {
  std::string s = "solid test\n";
  for (const auto& t : tris) {
    const Eigen::Vector3f n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    s += "  facet normal " + std::to_string(n.x()) + " " + std::to_string(n.y()) + " " + std::to_string(n.z()) +
         "\n    outer loop\n";
    for (const auto& v : t)
      s += "      vertex " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
    s += "    endloop\n  endfacet\n";
  }
  s += "endsolid test\n";
  write_file(p, s);
}

// The unit cube as an OBJ of 8 vertices and 6 quads (12 triangles once triangulated).
inline void write_obj_cube(const fs::path& p) {
  write_file(p,
             "# unit cube, quads\n"
             "o cube\n"
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
             "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n");
}

// A square pyramid as an ASCII PLY: a quad base and 4 triangles (6 triangles once triangulated).
inline void write_ply_pyramid(const fs::path& p) {
  write_file(p,
             "ply\nformat ascii 1.0\ncomment mcpl test\n"
             "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 5\nproperty list uchar int vertex_indices\nend_header\n"
             "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n"
             "4 0 3 2 1\n3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n");
}

// The same pyramid as a binary little-endian PLY.
inline void write_binary_ply_pyramid(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\n"
         "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 5\nproperty list uchar int vertex_indices\nend_header\n";
  const float v[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5f, 0.5f, 1}};
  out.write(reinterpret_cast<const char*>(v), sizeof v);
  const std::vector<std::vector<std::int32_t>> faces = {{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  for (const auto& f : faces) {
    const auto n = static_cast<unsigned char>(f.size());
    out.write(reinterpret_cast<const char*>(&n), 1);
    out.write(reinterpret_cast<const char*>(f.data()), static_cast<std::streamsize>(4 * f.size()));
  }
  ASSERT_TRUE(out.good()) << p;
}

// A COLLADA file in centimetres, Z up: a 4-vertex mesh (1,2,3) (4,2,3) (1,5,3) (1,2,6) with two
// triangles, instanced by a node translated by (10,0,0). In metres, in the file's own axes:
// (0.11,0.02,0.03) (0.14,0.02,0.03) (0.11,0.05,0.03) (0.11,0.02,0.06).
inline void write_dae(const fs::path& p) {
  write_file(p, R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tri-mesh" name="tri">
      <mesh>
        <source id="tri-pos">
          <float_array id="tri-pos-array" count="12">1 2 3  4 2 3  1 5 3  1 2 6</float_array>
          <technique_common><accessor source="#tri-pos-array" count="4" stride="3">
            <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
          </accessor></technique_common>
        </source>
        <vertices id="tri-vtx"><input semantic="POSITION" source="#tri-pos"/></vertices>
        <triangles count="2"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2 0 2 3</p></triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="Scene" name="Scene">
      <node id="n" name="n"><translate>10 0 0</translate><instance_geometry url="#tri-mesh"/></node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#Scene"/></scene>
</COLLADA>
)");
}

// <robot name="...">body</robot>
inline std::string robot(const std::string& body, const std::string& name = "test_robot") {
  return "<?xml version=\"1.0\"?>\n<robot name=\"" + name + "\">\n" + body + "</robot>\n";
}

// A link with a box visual (a part without any mesh file).
inline std::string box_link(const std::string& name, const std::string& size = "0.1 0.1 0.1") {
  return "  <link name=\"" + name + "\"><visual><geometry><box size=\"" + size +
         "\"/></geometry></visual></link>\n";
}
inline std::string mesh_link(const std::string& name, const std::string& filename, const std::string& extra = "") {
  return "  <link name=\"" + name + "\"><visual>" + extra + "<geometry><mesh filename=\"" + filename +
         "\"/></geometry></visual></link>\n";
}
inline std::string bare_link(const std::string& name) { return "  <link name=\"" + name + "\"/>\n"; }

inline std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                         const std::string& child, const std::string& inner = "") {
  return "  <joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/>" + inner + "</joint>\n";
}

inline ArticulatedModel parse(const std::string& xml, const LoadOptions& o = {}) {
  return parse_urdf(xml, "inline_test.urdf", o);
}

// Pose comparison with a message.
inline ::testing::AssertionResult near_pose(const Eigen::Isometry3d& got, const Eigen::Matrix3d& r,
                                            const Eigen::Vector3d& t, double tol = 1e-9) {
  if ((got.linear() - r).cwiseAbs().maxCoeff() <= tol && (got.translation() - t).cwiseAbs().maxCoeff() <= tol)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "got R=\n"
                                       << got.linear() << "\nt=" << got.translation().transpose() << "\nwant R=\n"
                                       << r << "\nt=" << t.transpose();
}

inline bool has_vertex(const Mesh& m, const Eigen::Vector3f& v, float tol = 1e-5f) {
  for (const auto& x : m.vertices)
    if ((x - v).cwiseAbs().maxCoeff() <= tol) return true;
  return false;
}

}  // namespace mcpl::model::test
