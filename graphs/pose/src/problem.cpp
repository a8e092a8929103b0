// A pose-estimation problem from a design and a frame: the object loaded and checked against
// the frame, its nodes (with their unary units' setups and masks) and message streams, and the
// stages the design may replicate. The draws are draws.cpp, the messages messages.cpp.
#include "mcpl/pose/problem.hpp"

#include <set>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "mcpl/geometry/eigen.hpp"
#include "mcpl/nbp/cpu_bounds.hpp"
#include "mcpl/nbp/joint_model.hpp"
#include "mcpl/scene/toolparts.hpp"

namespace mcpl::pose {

namespace fs = std::filesystem;

namespace {

constexpr double kNear = 0.05;  // m: the raster cores' near plane

// The labels.txt of a dataset ("label part" lines), looked up beside the annotations folder.
std::map<std::string, int> read_label_names(const scene::Frame& f) {
  std::map<std::string, int> out;
  if (f.annotation_dir.empty()) return out;
  for (const fs::path& file : {f.annotation_dir.parent_path() / "labels.txt", f.annotation_dir / "labels.txt"}) {
    std::ifstream in(file);
    if (!in) continue;
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ls(line);
      int label = 0;
      std::string name;
      if (ls >> label >> name) out[name] = label;
    }
    break;
  }
  return out;
}

raster::Vertex3<double> vertex(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }

// The mesh a raster core draws for a part: simplified to the design's tolerance, then to its
// triangle budget (synth.yaml's mesh_tolerance_mm and triangle_budget; 0: as loaded).
model::Mesh drawn_mesh(const model::Mesh& loaded, const SynthConfig& sy) {
  model::Mesh m = loaded;
  (void)model::simplify_to_tolerance(m, sy.mesh_tolerance_mm / 1000.0);
  (void)model::simplify(m, sy.triangle_budget);
  return m;
}

// A unary unit's setup for a mesh seen through the frame's observation with `label` as its mask.
std::shared_ptr<const raster::UnarySetup> unary_setup(const Problem& p, const model::Mesh& mesh, std::uint16_t label) {
  auto s = std::make_shared<raster::UnarySetup>();
  const scene::Camera& c = p.frame.camera;
  s->camera = {c.fx, c.fy, c.cx, c.cy};
  s->vertices.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) s->vertices.push_back(vertex(v));
  s->triangles = mesh.triangles;
  const Eigen::AlignedBox3f b = mesh.bounds();
  s->centre = vertex(b.center());
  s->observation = {c.width, c.height, p.depth_m.data(), p.labels.data()};
  s->segmentation = std::make_shared<raster::LabelIntegral>(p.labels.data(), c.width, c.height, label);
  s->label = label;
  s->depth_threshold = p.design.runtime.depth_threshold;
  s->near = kNear;
  s->window = p.design.synth.raster_memory;
  s->params = p.design.runtime.unary;
  // A closed, outward mesh seen from outside: its back faces are always hidden (same counts).
  s->cull_back_faces = raster::is_closed_outward_mesh<double>(s->vertices, s->triangles);
  return s;
}

// Principal axes (columns, largest variance first) of weighted points.
Eigen::Matrix3d principal_axes(const std::vector<Eigen::Vector3d>& pts, const std::vector<double>& w, Eigen::Vector3d& mean, Eigen::Vector3d& var) {
  double total = 0;
  mean.setZero();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    mean += w[i] * pts[i];
    total += w[i];
  }
  mean /= total;
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < pts.size(); ++i) c += w[i] * (pts[i] - mean) * (pts[i] - mean).transpose();
  c /= total;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(c);
  Eigen::Matrix3d axes;
  for (int k = 0; k < 3; ++k) axes.col(k) = es.eigenvectors().col(2 - k);
  var = Eigen::Vector3d(es.eigenvalues()(2), es.eigenvalues()(1), es.eigenvalues()(0));
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  return axes;
}

// Section 5.1 gives random orientations; the mask says more. Its back-projected points have
// principal axes, and for the parts of a tool (bars, handles, jaws: longer than wide, wider than
// thick) those are the mesh's own principal axes seen from outside: four rotations (the proper
// sign choices) put one frame on the other.
void mask_frame(Node& n, const model::Mesh& mesh, const scene::Camera& cam) {
  constexpr std::size_t kMinPixels = 30;
  if (n.mask.size() < kMinPixels) return;
  std::vector<Eigen::Vector3d> pts, tri;
  std::vector<double> ones, area;
  const std::size_t step = std::max<std::size_t>(1, n.mask.size() / 4000);
  for (std::size_t i = 0; i < n.mask.size(); i += step) {
    const nbp::MaskPixel& m = n.mask[i];
    pts.emplace_back((m.u - cam.cx) / cam.fx * m.z, (m.v - cam.cy) / cam.fy * m.z, m.z);
    ones.push_back(1.0);
  }
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(), c = mesh.vertices[t[2]].cast<double>();
    tri.push_back((a + b + c) / 3.0);
    area.push_back(0.5 * (b - a).cross(c - a).norm() + 1e-12);
  }
  Eigen::Vector3d mean_obs, var_obs, mean_mesh, var_mesh;
  const Eigen::Matrix3d obs = principal_axes(pts, ones, mean_obs, var_obs);
  const Eigen::Matrix3d mesh_axes = principal_axes(tri, area, mean_mesh, var_mesh);
  // Only an elongated view of an elongated part gives a first axis worth trusting.
  if (!(var_obs(0) > 2.0 * var_obs(1)) || !(var_mesh(0) > 2.0 * var_mesh(1))) return;
  for (const double s0 : {1.0, -1.0})
    for (const double s1 : {1.0, -1.0}) {
      Eigen::Matrix3d signed_obs = obs;
      signed_obs.col(0) *= s0;
      signed_obs.col(1) *= s1;
      signed_obs.col(2) *= s0 * s1;  // stays a rotation
      const Eigen::Matrix3d r = signed_obs * mesh_axes.transpose();  // camera_R_part
      n.mask_orientations.push_back(geometry::quat_from_eigen(Eigen::Quaterniond(r).normalized()));
    }
  n.mask_centroid = mean_obs;
}

Node make_node(const Problem& p, std::string name, const model::Mesh& mesh, std::uint16_t label) {
  Node n;
  n.name = std::move(name);
  n.unary = unary_setup(p, mesh, label);
  const Eigen::AlignedBox3f b = mesh.bounds();
  n.centre = b.center().cast<double>();
  n.depth_offset = 0.5 * static_cast<double>(b.sizes().minCoeff());
  n.mask = nbp::mask_pixels(p.labels.data(), p.depth_m.data(), p.frame.camera.width, p.frame.camera.height, label);
  mask_frame(n, mesh, p.frame.camera);
  return n;
}

void check_consistent(const Design& d, const std::string& where) {
  if (d.synth.object != d.runtime.object)
    throw ConfigError(where + ": synth.yaml is for object '" + d.synth.object + "' but runtime.yaml for '" + d.runtime.object + "'");
}

}  // namespace

Design read_design(const fs::path& synth_file, const fs::path& runtime_file) {
  Design d;
  d.synth = read_synth(synth_file);
  d.runtime = read_runtime(runtime_file);
  check_consistent(d, runtime_file.string());
  return d;
}

fs::path urdf_of(const Design& d, const fs::path& runtime_file) {
  fs::path urdf = d.runtime.urdf;
  return urdf.is_relative() ? runtime_file.parent_path() / urdf : urdf;
}

Problem make_problem(const fs::path& synth_file, const fs::path& runtime_file, const fs::path& scene_path, const model::LoadOptions& load) {
  const Design d = read_design(synth_file, runtime_file);
  scene::Frame f = scene::read_toolparts(scene_path);
  Problem p = make_problem(d, runtime_file.parent_path(), f, load);
  p.synth_file = synth_file;
  p.runtime_file = runtime_file;
  return p;
}

Problem make_problem(const Design& design, const fs::path& design_dir, const scene::Frame& camera_frame, const model::LoadOptions& load_in) {
  Problem p;
  p.design = design;
  const RuntimeConfig& rt = design.runtime;
  const SynthConfig& sy = design.synth;
  scene::validate(camera_frame, camera_frame.id);
  // Everything the estimator reads is the frame through the design's sensor; only the overlay
  // is drawn at the camera's own resolution.
  p.picture = camera_frame.rgb.empty() ? camera_frame.depth : camera_frame.rgb;
  p.picture_camera = camera_frame.camera;
  p.frame = scene::decimate(camera_frame, sy.pixel_step);
  const scene::Frame& frame = p.frame;

  fs::path urdf = rt.urdf;
  if (urdf.is_relative()) urdf = design_dir / urdf;
  // The model as the object is: the metrics (ADD-S against the part's surface) and the
  // kinematics read it. Only the raster cores draw simplified meshes (drawn_mesh).
  p.model = model::load_urdf(urdf, load_in);
  if (p.model.name() != rt.object)
    throw ConfigError("runtime.yaml: object '" + rt.object + "' but " + urdf.string() + " describes '" + p.model.name() + "'");
  if (const scene::ObjectInstance* target = frame.target(); target && target->name != p.model.name())
    throw ConfigError("scene " + frame.id + " shows '" + target->name + "' but the configuration estimates '" + p.model.name() + "'");
  for (const auto& part : p.model.parts())
    if (part.mesh.empty()) throw model::ModelError(urdf.string(), "link '" + part.name + "'", "the part has no mesh to render");

  // The observation, in the raster cores' units.
  const scene::Camera& cam = frame.camera;
  const std::size_t pixels = static_cast<std::size_t>(cam.width) * static_cast<std::size_t>(cam.height);
  p.depth_m.resize(pixels);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(cam.width) + static_cast<std::size_t>(u);
      p.depth_m[i] = frame.depth_m(u, v);
    }
  if (frame.labels.empty()) throw scene::SceneError(frame.id + ": no segmentation (label image); the unary likelihood needs one");
  cv::Mat labels16;
  frame.labels.convertTo(labels16, CV_16U);
  p.labels.assign(pixels, 0);
  for (int v = 0; v < cam.height; ++v) std::memcpy(&p.labels[static_cast<std::size_t>(v) * static_cast<std::size_t>(cam.width)],
                                                   labels16.ptr<std::uint16_t>(v), sizeof(std::uint16_t) * static_cast<std::size_t>(cam.width));

  // Each part's label: the frame's annotation, else the dataset's labels.txt.
  const auto names = read_label_names(frame);
  std::vector<std::uint16_t> part_label;
  for (const auto& part : p.model.parts()) {
    int label = -1;
    if (const scene::PartAnnotation* a = frame.part(part.name)) label = a->label;
    else if (auto it = names.find(part.name); it != names.end()) label = it->second;
    if (label <= 0 || label > 65535)
      throw scene::SceneError(frame.id + ": no segmentation label for part '" + part.name +
                              "' (neither the frame's annotation nor a labels.txt beside it names it)");
    part_label.push_back(static_cast<std::uint16_t>(label));
  }
  std::size_t object_pixels = 0;
  for (std::uint16_t l : p.labels) object_pixels += std::find(part_label.begin(), part_label.end(), l) != part_label.end();
  if (object_pixels == 0) throw scene::SceneError(frame.id + ": no pixel of the segmentation belongs to '" + p.model.name() + "'");

  if (sy.algorithm == Algorithm::rigid_pf) {
    // One node: the object as a rigid body at its default articulation, its mask every part's.
    const auto fk = p.model.forward_kinematics(p.model.default_configuration());
    model::Mesh all;
    for (std::size_t i = 0; i < p.model.parts().size(); ++i) {
      model::Mesh m = drawn_mesh(p.model.parts()[i].mesh, sy);
      m.transform(fk[i]);
      all.append(m);
      p.parts.push_back({p.model.parts()[i].name, 0, fk[i]});
    }
    constexpr std::uint16_t kObject = 1;
    for (std::uint16_t& l : p.labels) l = std::find(part_label.begin(), part_label.end(), l) != part_label.end() ? kObject : 0;
    p.nodes.push_back(make_node(p, p.model.name(), all, kObject));
  } else {
    for (std::size_t i = 0; i < p.model.parts().size(); ++i) {
      p.nodes.push_back(make_node(p, p.model.parts()[i].name, drawn_mesh(p.model.parts()[i].mesh, sy), part_label[i]));
      p.parts.push_back({p.model.parts()[i].name, i, Eigen::Isometry3d::Identity()});
    }
  }
  // A part hidden entirely starts from the whole object's mask.
  std::vector<nbp::MaskPixel> object_mask;
  for (const Node& n : p.nodes) object_mask.insert(object_mask.end(), n.mask.begin(), n.mask.end());
  for (Node& n : p.nodes)
    if (n.mask.empty()) n.mask = object_mask;

  if (sy.algorithm == Algorithm::nbp) {
    for (const model::Edge& e : p.model.edges()) {
      for (const bool to_parent : {true, false}) {
        Stream s;
        s.to = to_parent ? e.parent : e.child;
        s.from = to_parent ? e.child : e.parent;
        s.pairwise = true;
        s.joint = nbp::joint_model(e);
        s.s_is_parent = to_parent;  // the message is about the parent
        s.name = p.nodes[s.from].name + "->" + p.nodes[s.to].name;
        p.streams.push_back(std::move(s));
      }
    }
    for (std::size_t e = 0; e < p.streams.size(); ++e) {
      Stream& s = p.streams[e];
      for (std::size_t u = 0; u < p.streams.size(); ++u)
        if (p.streams[u].to == s.from && p.streams[u].from != s.to) s.neighbours.push_back(u);
      if (!s.neighbours.empty() && sy.pairwise_cores < 1)
        throw ConfigError("synth.yaml: pairwise_cores is 0 but message " + s.name + " needs Datastream2 (part '" + p.nodes[s.from].name +
                          "' has more than one neighbour); set pairwise_cores to 1 or more");
    }
  }
  // A node no message is about (a part-based filter, the rigid filter, a part without joints)
  // is its own filter: a stream s -> s weighed by its unary alone.
  for (std::size_t n = 0; n < p.nodes.size(); ++n) {
    bool has = false;
    for (const Stream& s : p.streams) has = has || s.to == n;
    if (!has) {
      Stream s;
      s.to = s.from = n;
      s.name = p.nodes[n].name;
      p.streams.push_back(std::move(s));
    }
  }
  for (std::size_t e = 0; e < p.streams.size(); ++e) p.nodes[p.streams[e].to].incoming.push_back(e);
  for (const Node& n : p.nodes)
    if (n.incoming.size() > static_cast<std::size_t>(nbp::kCpuMaxMessages))
      throw model::ModelError(urdf.string(), "link '" + n.name + "'",
                              "has " + std::to_string(n.incoming.size()) + " joints; a part may have at most " + std::to_string(nbp::kCpuMaxMessages));
  // Every per-stage replica count must name a stage this design has.
  std::set<std::string> stages;
  for (const ReplicableStage& st : replicable_stages(p)) stages.insert(st.name);
  for (const auto& [name, k] : sy.replicas)
    if (!stages.count(name)) {
      std::string known;
      for (const auto& n : stages) known += (known.empty() ? "" : ", ") + n;
      throw ConfigError((p.synth_file.empty() ? std::string("synth.yaml") : p.synth_file.string()) + ": 'replicas." + name + "' is not a replicable stage of this design (" +
                        to_string(sy.algorithm) + " on " + p.model.name() + "; its stages: " + known + ")");
    }
  return p;
}

std::vector<ReplicableStage> replicable_stages(const Problem& p) {
  std::vector<ReplicableStage> out;
  const SynthConfig& sy = p.design.synth;
  for (const Stream& s : p.streams) {
    const int pairwise = std::max(1, sy.pairwise_cores);
    out.push_back({s.name + "/belief_unary", "raster_core", "raster_cores", sy.raster_cores, sy.raster_cores});
    if (s.pairwise) out.push_back({s.name + "/message_unary", "raster_core", "raster_cores", sy.raster_cores, sy.raster_cores});
    if (!s.neighbours.empty())
      out.push_back({s.name + "/pairwise_core", "pairwise_core", "pairwise_cores", pairwise, pairwise, /*split=*/true});
  }
  for (ReplicableStage& st : out) st.replicas = stage_replicas(p, st.name, st.synth_wide);
  return out;
}

int stage_replicas(const Problem& p, const std::string& stage, int fallback) {
  const auto it = p.design.synth.replicas.find(stage);
  return it != p.design.synth.replicas.end() ? it->second : fallback;
}

}  // namespace mcpl::pose
