// Mesh loading with assimp: every triangle of the file, the file's node transforms applied,
// welded by position with meshoptimizer.
#include <assimp/Importer.hpp>

#include <cctype>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <meshoptimizer.h>

#include <cmath>
#include <fstream>
#include <system_error>
#include <utility>

#include "mcpl/model/error.hpp"
#include "mcpl/model/mesh.hpp"

namespace mcpl::model {
namespace fs = std::filesystem;

Eigen::AlignedBox3f Mesh::bounds() const {
  Eigen::AlignedBox3f box;  // empty
  for (const auto& v : vertices) box.extend(v);
  return box;
}

void Mesh::append(const Mesh& other) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

void Mesh::transform(const Eigen::Isometry3d& pose, const Eigen::Vector3d& scale) {
  for (auto& v : vertices) {
    const Eigen::Vector3d p = pose * scale.cwiseProduct(v.cast<double>());
    v = p.cast<float>();
  }
  if (scale.x() * scale.y() * scale.z() < 0.0)
    for (auto& t : triangles) std::swap(t[1], t[2]);
}

double Mesh::signed_volume() const {
  double six_v = 0.0;
  for (const auto& t : triangles) {
    const Eigen::Vector3d a = vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = vertices[t[2]].cast<double>();
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

namespace {

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return e;
}

// Appends the triangles of node and its children, each vertex mapped by `outer` * the node
// chain's transforms, to soup (three vertices per triangle).
void collect(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& parent,
             const Eigen::Matrix4d& outer, std::vector<Eigen::Vector3f>& soup) {
  const Eigen::Matrix4d local = parent * to_eigen(node.mTransformation);
  const Eigen::Matrix4d full = outer * local;
  const bool mirrored = full.topLeftCorner<3, 3>().determinant() < 0.0;
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const unsigned mi = node.mMeshes[i];
    if (mi >= scene.mNumMeshes) continue;
    const aiMesh& mesh = *scene.mMeshes[mi];
    const auto corner = [&](unsigned index) {
      const aiVector3D& v = mesh.mVertices[index];
      const Eigen::Vector4d p = full * Eigen::Vector4d(v.x, v.y, v.z, 1.0);
      // + 0.0f turns -0 into +0 so that welding by bits does not keep both.
      return Eigen::Vector3f(static_cast<float>(p.x()) + 0.0f, static_cast<float>(p.y()) + 0.0f, static_cast<float>(p.z()) + 0.0f);
    };
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices < 3) continue;  // points and lines
      bool in_range = true;
      for (unsigned k = 0; k < face.mNumIndices; ++k) in_range = in_range && face.mIndices[k] < mesh.mNumVertices;
      if (!in_range) continue;  // ValidateDataStructure refuses these; never read past the vertices
      // A polygon as a fan of triangles (a triangle as itself): our triangulation, not assimp's,
      // whose post-process aborts the program on some malformed faces (found by fuzzing).
      for (unsigned k = 1; k + 1 < face.mNumIndices; ++k) {
        const Eigen::Vector3f a = corner(face.mIndices[0]), b = corner(face.mIndices[k]), c = corner(face.mIndices[k + 1]);
        soup.push_back(a);
        soup.push_back(mirrored ? c : b);
        soup.push_back(mirrored ? b : c);
      }
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    collect(scene, *node.mChildren[c], local, outer, soup);
}

// assimp's PLY reader never returns on a header without its end_header line (found by fuzzing:
// `mcpl model` hung on one): a PLY file must have it within its first 64 KB.
void check_ply_header(const fs::path& file, const std::string& name) {
  std::ifstream in(file, std::ios::binary);
  std::string head(64 * 1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  const bool looks_ply = head.rfind("ply", 0) == 0 && head.size() > 3 && (head[3] == '\n' || head[3] == '\r');
  std::string ext = file.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!looks_ply && ext != ".ply") return;
  std::size_t at = 0;
  while (at < head.size()) {
    const std::size_t end = head.find('\n', at);
    std::string line = head.substr(at, end == std::string::npos ? std::string::npos : end - at);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    if (line == "end_header") return;
    if (end == std::string::npos) break;
    at = end + 1;
  }
  throw ModelError(name, "", "not a readable PLY file: its header has no end_header line (in its first 64 KB)");
}

}  // namespace

Mesh load_mesh(const fs::path& file, const Eigen::Vector3d& scale, const Eigen::Isometry3d& origin) {
  const std::string name = file.string();
  std::error_code ec;
  const fs::file_status st = fs::status(file, ec);
  if (ec || !fs::exists(st)) throw ModelError(name, "", "mesh file not found");
  if (fs::is_directory(st)) throw ModelError(name, "", "is a directory, not a mesh file");
  if (std::ifstream probe(file, std::ios::binary); !probe)
    throw ModelError(name, "", "mesh file cannot be opened for reading");
  if (fs::file_size(file, ec) == 0 && !ec) throw ModelError(name, "", "mesh file is empty");
  if (!scale.allFinite() || !origin.matrix().allFinite())
    throw ModelError(name, "", "non-finite scale or origin for the mesh");
  check_ply_header(file, name);

  Assimp::Importer importer;
  // The COLLADA <unit> is applied (assimp puts it in the root node); its <up_axis> is not: URDF
  // tools (rviz, Gazebo) use the vertices as written, in the link frame.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // No assimp post-process but the validation: collect() triangulates (assimp's triangulation
  // asserts, and Debian's assimp aborts on a failed assert, on some malformed faces).
  const aiScene* scene = importer.ReadFile(name, aiProcess_ValidateDataStructure);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "unknown assimp error";
    throw ModelError(name, "", "cannot read the mesh (corrupt or unsupported file): " + why);
  }

  Eigen::Matrix4d outer = Eigen::Matrix4d::Identity();
  outer.topLeftCorner<3, 3>() = origin.linear() * scale.asDiagonal();
  outer.topRightCorner<3, 1>() = origin.translation();
  std::vector<Eigen::Vector3f> soup;
  collect(*scene, *scene->mRootNode, Eigen::Matrix4d::Identity(), outer, soup);
  if (soup.empty()) throw ModelError(name, "", "the mesh file contains no triangles");
  for (const auto& v : soup)
    if (!v.allFinite()) throw ModelError(name, "", "the mesh has a non-finite vertex");

  std::vector<unsigned int> remap(soup.size());
  const std::size_t unique = meshopt_generateVertexRemap(remap.data(), nullptr, soup.size(), soup.data(),
                                                         soup.size(), sizeof(Eigen::Vector3f));
  Mesh mesh;
  mesh.vertices.resize(unique);
  meshopt_remapVertexBuffer(mesh.vertices.data(), soup.data(), soup.size(), sizeof(Eigen::Vector3f),
                            remap.data());
  mesh.triangles.resize(soup.size() / 3);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    mesh.triangles[t] = {remap[3 * t], remap[3 * t + 1], remap[3 * t + 2]};
  return mesh;
}

}  // namespace mcpl::model
