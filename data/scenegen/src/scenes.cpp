#include "mcpl/datagen/scenes.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <unordered_set>

#include "mcpl/raster/depth_renderer.hpp"
#include "mcpl/runtime/rng.hpp"
#include "mcpl/scene/bop.hpp"
#include "mcpl/scene/toolparts.hpp"

namespace mcpl::datagen {

namespace fs = std::filesystem;
using Eigen::Isometry3d;
using Eigen::Vector3d;

int LabelTable::label_of(const std::string& part) {
  auto it = index_.find(part);
  if (it != index_.end()) return it->second;
  names_.push_back(part);
  const int label = static_cast<int>(names_.size());
  index_.emplace(part, label);
  return label;
}

int LabelTable::find(const std::string& part) const {
  auto it = index_.find(part);
  return it == index_.end() ? 0 : it->second;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// Primitive clutter: everyday table-top things, as URDF primitives.
struct PrimitiveSpec {
  const char* name;
  const char* geometry;
  const char* rgba;
};
constexpr PrimitiveSpec kPrimitives[] = {
    {"box_block", "<box size=\"0.09 0.06 0.05\"/>", "0.20 0.45 0.80 1"},
    {"box_small", "<box size=\"0.04 0.04 0.04\"/>", "0.85 0.75 0.20 1"},
    {"can", "<cylinder radius=\"0.033\" length=\"0.115\"/>", "0.75 0.15 0.15 1"},
    {"ball", "<sphere radius=\"0.035\"/>", "0.30 0.70 0.30 1"},
};

std::string primitive_urdf(const PrimitiveSpec& p) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<robot name=\"" << p.name << "\">\n  <link name=\"" << p.name << "\">\n    <visual>\n"
    << "      <geometry>" << p.geometry << "</geometry>\n      <material name=\"" << p.name << "_colour\"><color rgba=\"" << p.rgba
    << "\"/></material>\n    </visual>\n  </link>\n</robot>\n";
  return o.str();
}

// A uniformly random articulation within the limits.
model::JointConfiguration random_configuration(const model::ArticulatedModel& m, Rng& rng) {
  model::JointConfiguration q;
  for (const auto& e : m.edges()) {
    if (!e.movable() || e.mimic) continue;
    q[e.name] = e.bounded() ? rng.uniform(e.lower, e.upper) : rng.uniform(-kPi, kPi);
  }
  return q;
}

struct Placed {
  const LibraryObject* object = nullptr;
  model::JointConfiguration joints;
  std::vector<Isometry3d> object_T_part;
  Isometry3d world_T_object = Isometry3d::Identity();
  Eigen::AlignedBox2d footprint;  // on the table, world x-y
  std::unordered_set<std::int64_t> cells;  // 1 cm cells of the table the object covers
  bool target = false;
};

constexpr double kCell = 0.01;
std::int64_t cell_key(long x, long y) { return (static_cast<std::int64_t>(x) << 32) ^ static_cast<std::int64_t>(y & 0xffffffff); }

// The table cells under an object: every triangle sampled at better than the cell size, each
// sample marking its cell and the eight around it (a 1 cm margin).
std::unordered_set<std::int64_t> covered_cells(const LibraryObject& obj, const std::vector<Isometry3d>& world_T_part) {
  std::unordered_set<std::int64_t> cells;
  for (std::size_t i = 0; i < obj.model.parts().size(); ++i) {
    const auto& mesh = obj.model.parts()[i].mesh;
    for (const auto& t : mesh.triangles) {
      const Vector3d a = world_T_part[i] * mesh.vertices[t[0]].cast<double>();
      const Vector3d b = world_T_part[i] * mesh.vertices[t[1]].cast<double>();
      const Vector3d c = world_T_part[i] * mesh.vertices[t[2]].cast<double>();
      const double longest = std::max({(b - a).head<2>().norm(), (c - b).head<2>().norm(), (a - c).head<2>().norm()});
      const int n = std::max(1, static_cast<int>(std::ceil(longest / (0.5 * kCell))));
      for (int j = 0; j <= n; ++j)
        for (int k = 0; j + k <= n; ++k) {
          const Vector3d p = a + (b - a) * (static_cast<double>(j) / n) + (c - a) * (static_cast<double>(k) / n);
          const long cx = std::lround(std::floor(p.x() / kCell)), cy = std::lround(std::floor(p.y() / kCell));
          for (long dx = -1; dx <= 1; ++dx)
            for (long dy = -1; dy <= 1; ++dy) cells.insert(cell_key(cx + dx, cy + dy));
        }
    }
  }
  return cells;
}

// Lays the object on the table (z = 0): its thinnest extent upright, a random side up, a random
// yaw, its footprint centred at xy.
Placed lay_on_table(const LibraryObject& obj, const model::JointConfiguration& q, const Eigen::Vector2d& xy, Rng& rng) {
  Placed p;
  p.object = &obj;
  p.joints = q;
  p.object_T_part = obj.model.forward_kinematics(q);
  Eigen::AlignedBox3d box;
  for (std::size_t i = 0; i < obj.model.parts().size(); ++i)
    for (const auto& v : obj.model.parts()[i].mesh.vertices) box.extend(p.object_T_part[i] * v.cast<double>());
  const Vector3d size = box.sizes();
  int thin = 0;
  for (int k = 1; k < 3; ++k)
    if (size[k] < size[thin]) thin = k;
  // Rotation taking the thin axis to world z, the sign chosen at random.
  Vector3d axis = Vector3d::Zero();
  axis[thin] = rng.uniform() < 0.5 ? 1.0 : -1.0;
  const Eigen::Quaterniond up = Eigen::Quaterniond::FromTwoVectors(axis, Vector3d::UnitZ());
  const Eigen::AngleAxisd yaw(rng.uniform(-kPi, kPi), Vector3d::UnitZ());
  // A slight tilt: objects do not lie perfectly flat.
  const Eigen::AngleAxisd tilt(rng.normal(0, 0.03), Vector3d(rng.normal(), rng.normal(), 0).normalized());
  Isometry3d r = Isometry3d::Identity();
  r.linear() = (tilt * yaw * up).toRotationMatrix();
  Eigen::AlignedBox3d placed;
  for (std::size_t i = 0; i < obj.model.parts().size(); ++i)
    for (const auto& v : obj.model.parts()[i].mesh.vertices) placed.extend(r * (p.object_T_part[i] * v.cast<double>()));
  const Vector3d c = placed.center();
  r.pretranslate(Vector3d(xy.x() - c.x(), xy.y() - c.y(), -placed.min().z()));
  p.world_T_object = r;
  p.footprint = Eigen::AlignedBox2d(Eigen::Vector2d(placed.min().x(), placed.min().y()) + (xy - c.head<2>()),
                                    Eigen::Vector2d(placed.max().x(), placed.max().y()) + (xy - c.head<2>()));
  std::vector<Isometry3d> world_T_part;
  for (const auto& q2 : p.object_T_part) world_T_part.push_back(r * q2);
  p.cells = covered_cells(obj, world_T_part);
  return p;
}

// Depth images hold millimetres in 16 bits: nothing beyond 65 m.
constexpr double kFarthest = 60.0;

// The nearest distance from which the camera sees all of a placed object: the sphere about the
// aim point (the footprint's centre on the table, give or take the aim's 2 cm of noise) through
// the object's farthest vertex, inside the narrower half-angle of the view with a 15 % margin.
double fitting_distance(const Placed& p, const Eigen::Vector2d& centre, const scene::Camera& cam) {
  const Vector3d aim(centre.x(), centre.y(), 0.01);
  double r = 0;
  for (std::size_t i = 0; i < p.object->model.parts().size(); ++i)
    for (const auto& v : p.object->model.parts()[i].mesh.vertices) r = std::max(r, (p.world_T_object * p.object_T_part[i] * v.cast<double>() - aim).norm());
  r += 0.06;  // the aim's noise, three sigmas
  const double half = std::min(std::atan(0.5 * cam.width / cam.fx), std::atan(0.5 * cam.height / cam.fy));
  return 1.15 * r / std::sin(half);
}

[[noreturn]] void too_large(const std::string& name, double metres) {
  throw std::runtime_error("scene generator: '" + name + "' is too large for its frames: to fit the camera's view it must be seen from " +
                           std::to_string(static_cast<int>(metres)) + " m or more, beyond the " + std::to_string(static_cast<int>(kFarthest)) +
                           " m a depth image in millimetres holds");
}

// Before laying it on the table (which covers it in 1 cm cells): an object whose largest extent
// alone needs the camera beyond the depth images' range.
void refuse_if_too_large(const LibraryObject& obj, const scene::Camera& cam, const SceneOptions& o) {
  Eigen::AlignedBox3d box;
  const auto at_rest = obj.model.forward_kinematics(model::JointConfiguration{});
  for (std::size_t i = 0; i < obj.model.parts().size(); ++i)
    for (const auto& v : obj.model.parts()[i].mesh.vertices) box.extend(at_rest[i] * v.cast<double>());
  const double half = std::min(std::atan(0.5 * cam.width / cam.fx), std::atan(0.5 * cam.height / cam.fy));
  const double nearest = 1.15 * 0.5 * box.sizes().maxCoeff() / std::sin(half);
  if (nearest * o.camera_distance_max / o.camera_distance_min > kFarthest) too_large(obj.name, nearest);
}

// Camera looking at `at` from `distance`, `elevation` above the table, `azimuth` around it.
Isometry3d look_at(const Vector3d& at, double distance, double elevation, double azimuth, double roll) {
  const Vector3d eye = at + distance * Vector3d(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                                                std::sin(elevation));
  const Vector3d f = (at - eye).normalized();
  const Vector3d right = f.cross(Vector3d::UnitZ()).normalized();
  const Vector3d down = f.cross(right);
  Isometry3d world_T_camera = Isometry3d::Identity();
  world_T_camera.linear().col(0) = right;
  world_T_camera.linear().col(1) = down;
  world_T_camera.linear().col(2) = f;
  world_T_camera.linear() = world_T_camera.linear() * Eigen::AngleAxisd(roll, Vector3d::UnitZ()).toRotationMatrix();
  world_T_camera.translation() = eye;
  return world_T_camera.inverse();
}

// The table as a 6 m square around the point the optical axis meets it, built from the plane and
// the camera alone, so that a frame's annotations draw the same quad again.
void draw_table(raster::DepthRenderer& r, const scene::Plane& table) {
  const Vector3d n = table.normal.normalized();
  // The optical axis (0, 0, t) meets n . x + d = 0 at t = -d / n.z.
  const double t = std::abs(n.z()) > 1e-9 ? -table.offset / n.z() : 1.0;
  const Vector3d centre(0, 0, t);
  Vector3d e1 = n.cross(Vector3d::UnitX());
  if (e1.norm() < 1e-6) e1 = n.cross(Vector3d::UnitY());
  e1.normalize();
  const Vector3d e2 = n.cross(e1);
  const double h = 3.0;
  const std::vector<Eigen::Vector3f> v{(centre - h * e1 - h * e2).cast<float>(), (centre + h * e1 - h * e2).cast<float>(),
                                       (centre + h * e1 + h * e2).cast<float>(), (centre - h * e1 + h * e2).cast<float>()};
  const std::vector<raster::Triangle> tri{{0, 1, 2}, {0, 2, 3}};
  r.draw(v, tri, Isometry3d::Identity(), raster::DepthRenderer::kNoLabel);
}

raster::Intrinsics<double> intrinsics(const scene::Camera& c) { return {c.fx, c.fy, c.cx, c.cy}; }

cv::Mat to_mat(const std::vector<float>& v, int w, int h) { return cv::Mat(h, w, CV_32FC1, const_cast<float*>(v.data())).clone(); }

cv::Vec3b bgr(const Eigen::Vector4d& rgba) {
  auto c = [](double x) { return static_cast<unsigned char>(std::clamp(std::lround(255.0 * x), 0L, 255L)); };
  return cv::Vec3b(c(rgba[2]), c(rgba[1]), c(rgba[0]));
}

}  // namespace

SceneGenerator::SceneGenerator(std::vector<LibraryObject> library, SceneOptions options)
    : library_(std::move(library)), options_(options) {
  if (library_.empty()) throw std::invalid_argument("scene generator: the object library is empty");
  for (const auto& p : kPrimitives) {
    LibraryObject o;
    o.name = p.name;
    o.urdf = fs::path("objects") / (std::string(p.name) + ".urdf");
    o.model = model::parse_urdf(primitive_urdf(p), o.urdf);
    primitives_.push_back(std::move(o));
  }
  for (const auto& o : library_)
    for (const auto& part : o.model.parts()) labels_.label_of(part.name);
  for (const auto& o : primitives_)
    for (const auto& part : o.model.parts()) labels_.label_of(part.name);
}

void SceneGenerator::write_primitives(const fs::path& dir) const {
  fs::create_directories(dir);
  for (const auto& p : kPrimitives) {
    std::ofstream f(dir / (std::string(p.name) + ".urdf"));
    f << primitive_urdf(p);
    if (!f) throw std::runtime_error("cannot write " + (dir / p.name).string() + ".urdf");
  }
}

scene::Frame SceneGenerator::generate(const std::string& target, int index, std::uint64_t seed, const fs::path& annotation_dir) {
  const LibraryObject* tgt = nullptr;
  for (const auto& o : library_)
    if (o.name == target) tgt = &o;
  if (!tgt) {
    std::string known;
    for (const auto& o : library_) known += (known.empty() ? "" : ", ") + o.name;
    throw std::invalid_argument("unknown object '" + target + "' (known: " + known + ")");
  }
  Rng rng(mix_keys(mix_keys(seed, hash_name(target)), static_cast<std::uint64_t>(index)));
  const scene::Camera& cam = options_.camera;
  const int w = cam.width, h = cam.height;
  refuse_if_too_large(*tgt, cam, options_);

  for (int attempt = 0;; ++attempt) {
    if (attempt == 60)
      throw std::runtime_error("scene generator: no placement of '" + target + "' with every part at least " +
                               std::to_string(static_cast<int>(100 * options_.min_visible_fraction)) +
                               "% visible in 60 attempts (is the object larger than the view?)");
    std::vector<Placed> placed;
    placed.push_back(lay_on_table(*tgt, random_configuration(tgt->model, rng), Eigen::Vector2d(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)), rng));
    placed[0].target = true;
    const Eigen::Vector2d centre = placed[0].footprint.center();
    const double distance_scale = std::max(1.0, fitting_distance(placed[0], centre, cam) / options_.camera_distance_min);
    if (options_.camera_distance_max * distance_scale > kFarthest) too_large(target, options_.camera_distance_min * distance_scale);
    const double azimuth = rng.uniform(-kPi, kPi);
    const double elevation = rng.uniform(options_.elevation_min_deg, options_.elevation_max_deg) * kPi / 180.0;
    // The distances are for hand tools; an object too large to fit the view from them is seen
    // from as much farther as it needs (the range scaled, so a tool's scenes are as they were).
    const double distance = rng.uniform(options_.camera_distance_min, options_.camera_distance_max) * distance_scale;
    const Vector3d aim(centre.x() + rng.normal(0, 0.02), centre.y() + rng.normal(0, 0.02), 0.01);
    const Isometry3d camera_T_world = look_at(aim, distance, elevation, azimuth, rng.normal(0, 0.1));

    // Clutter: other library objects and primitives, each at most once.
    std::vector<const LibraryObject*> pool;
    for (const auto& o : library_)
      if (&o != tgt) pool.push_back(&o);
    for (const auto& o : primitives_) pool.push_back(&o);
    const int n_clutter = options_.clutter_min + static_cast<int>(rng.below(static_cast<std::uint64_t>(options_.clutter_max - options_.clutter_min + 1)));
    for (int c = 0; c < n_clutter && !pool.empty(); ++c) {
      const std::size_t pick = rng.below(pool.size());
      const LibraryObject* obj = pool[pick];
      pool.erase(pool.begin() + static_cast<std::ptrdiff_t>(pick));
      const bool occluder = rng.uniform() < options_.occluder_probability;
      const double radius = 0.5 * placed[0].footprint.sizes().norm();
      for (int tries = 0; tries < 30; ++tries) {
        // Occluders go between the target and the camera; the rest anywhere around.
        const double dir = occluder ? azimuth + rng.normal(0, 0.35) : rng.uniform(-kPi, kPi);
        const double reach = (occluder ? rng.uniform(0.3, 0.8) : rng.uniform(0.6, 1.3)) * radius + 0.03;
        const Eigen::Vector2d xy = centre + reach * Eigen::Vector2d(std::cos(dir), std::sin(dir));
        Placed p = lay_on_table(*obj, random_configuration(obj->model, rng), xy, rng);
        bool overlaps = false;
        for (const auto& q : placed)
          if (p.footprint.intersects(q.footprint))
            for (std::int64_t key : p.cells)
              if (q.cells.count(key)) {
                overlaps = true;
                break;
              }
        if (!overlaps) {
          placed.push_back(std::move(p));
          break;
        }
      }
    }

    // Render: the table, then every part; and each target part alone, for its visibility.
    raster::DepthRenderer r(w, h, intrinsics(cam));
    const Vector3d n_cam = camera_T_world.linear() * Vector3d::UnitZ();
    const scene::Plane table{n_cam, -n_cam.dot(camera_T_world.translation())};
    draw_table(r, table);
    scene::Frame f;
    for (const auto& p : placed) {
      scene::ObjectInstance inst;
      inst.name = p.object->name;
      inst.target = p.target;
      for (const auto& [k, v] : p.joints) inst.joints[k] = v;
      const fs::path urdf = p.object->urdf.is_absolute() ? p.object->urdf : annotation_dir.parent_path() / p.object->urdf;
      inst.urdf = fs::relative(fs::absolute(urdf), fs::absolute(annotation_dir)).generic_string();
      f.objects.push_back(std::move(inst));
      for (std::size_t i = 0; i < p.object->model.parts().size(); ++i) {
        const auto& part = p.object->model.parts()[i];
        scene::PartAnnotation a;
        a.name = part.name;
        a.label = labels_.find(part.name);
        a.camera_T_part = camera_T_world * p.world_T_object * p.object_T_part[i];
        r.draw(part.mesh.vertices, part.mesh.triangles, a.camera_T_part, static_cast<std::uint16_t>(a.label));
        f.parts.push_back(std::move(a));
      }
    }
    bool visible_enough = true;
    std::uint64_t target_unoccluded = 0, target_visible = 0;
    for (const auto& a : f.parts) {
      if (a.label == 0 || !tgt->model.find_part(a.name)) continue;
      raster::DepthRenderer alone(w, h, intrinsics(cam));
      const auto& part = tgt->model.part(a.name);
      const auto unoccluded = alone.draw(part.mesh.vertices, part.mesh.triangles, a.camera_T_part, 1);
      const auto visible = static_cast<std::uint64_t>(std::count(r.labels().begin(), r.labels().end(), static_cast<std::uint16_t>(a.label)));
      target_unoccluded += unoccluded;
      target_visible += visible;
      if (unoccluded < 30 || static_cast<double>(visible) < options_.min_part_visible_fraction * static_cast<double>(unoccluded))
        visible_enough = false;
    }
    if (static_cast<double>(target_visible) < options_.min_visible_fraction * static_cast<double>(target_unoccluded)) visible_enough = false;
    if (!visible_enough) continue;

    // The images.
    f.camera = cam;
    f.table = table;
    const cv::Mat ideal = to_mat(r.depth(), w, h), cosines = to_mat(r.cosines(), w, h);
    f.depth_gt = depth_to_mm(ideal);
    f.depth = apply_depth_noise(ideal, cosines, options_.noise, rng());
    f.labels = cv::Mat(h, w, CV_16UC1);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) f.labels.at<std::uint16_t>(v, u) = r.labels()[static_cast<std::size_t>(v * w + u)];
    // Colour: each part's URDF colour, Lambert-shaded by the incidence; the table a light wood
    // with faint grain (from the world position, so it does not move with the camera).
    std::map<int, Eigen::Vector4d> colour;
    for (const auto* set : {&library_, &primitives_})
      for (const auto& o : *set)
        for (const auto& part : o.model.parts()) colour[labels_.find(part.name)] = part.rgba.value_or(Eigen::Vector4d(0.6, 0.6, 0.6, 1));
    const Isometry3d world_T_camera = camera_T_world.inverse();
    f.rgb = cv::Mat(h, w, CV_8UC3, cv::Scalar(40, 40, 40));
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const std::size_t i = static_cast<std::size_t>(v * w + u);
        const double z = r.depth()[i];
        if (!(z > 0)) continue;
        const double shade = 0.35 + 0.65 * r.cosines()[i];
        const int label = r.labels()[i];
        Eigen::Vector4d c;
        if (label == 0) {
          const Vector3d p = world_T_camera * Vector3d((u - cam.cx) / cam.fx * z, (v - cam.cy) / cam.fy * z, z);
          const double grain = 0.5 + 0.5 * std::sin(90.0 * p.x() + 4.0 * std::sin(11.0 * p.y()));
          c = Eigen::Vector4d(0.74 + 0.06 * grain, 0.60 + 0.05 * grain, 0.44 + 0.04 * grain, 1.0);
        } else {
          c = colour[label];
        }
        f.rgb.at<cv::Vec3b>(v, u) = bgr(c * shade);
      }
    return f;
  }
}

cv::Mat render_annotations(const scene::Frame& f, const fs::path& annotation_dir) {
  raster::DepthRenderer r(f.camera.width, f.camera.height, intrinsics(f.camera));
  if (f.table) draw_table(r, *f.table);
  for (const auto& o : f.objects) {
    const fs::path urdf = fs::path(o.urdf).is_absolute() ? fs::path(o.urdf) : annotation_dir / o.urdf;
    const model::ArticulatedModel m = model::load_urdf(urdf);
    for (const auto& part : m.parts()) {
      const scene::PartAnnotation* a = f.part(part.name);
      if (!a) throw scene::SceneError(annotation_dir.string() + ": frame " + f.id + " has no pose for part '" + part.name + "' of " + o.name);
      r.draw(part.mesh.vertices, part.mesh.triangles, a->camera_T_part, static_cast<std::uint16_t>(a->label));
    }
  }
  return depth_to_mm(to_mat(r.depth(), f.camera.width, f.camera.height));
}

void write_dataset(SceneGenerator& gen, const DatasetSpec& spec, const fs::path& out,
                   const std::function<void(int, int, const std::string&)>& progress) {
  if (spec.scenes < 1) throw std::invalid_argument("the number of scenes per object must be at least 1");
  gen.write_primitives(out / "objects");
  const fs::path annotations = out / "annotations";
  fs::create_directories(annotations);
  scene::BopWriter bop(out / "bop", "test", 0);
  const int total = spec.scenes * static_cast<int>(spec.targets.size());
  int image = 0;
  for (const auto& target : spec.targets)
    for (int i = 0; i < spec.scenes; ++i) {
      scene::Frame f = gen.generate(target, i, spec.seed, annotations);
      char id[64];
      std::snprintf(id, sizeof id, "%s_%010d", target.c_str(), i);
      f.id = id;
      scene::write_toolparts(out, "test", f);
      bop.add(f, image);
      ++image;
      if (progress) progress(image, total, f.id);
    }
  bop.finish();
  // The label table, so that a reader can name every label.
  std::ofstream labels(out / "labels.txt");
  labels << "# label part\n";
  for (std::size_t i = 0; i < gen.labels().names().size(); ++i) labels << i + 1 << " " << gen.labels().names()[i] << "\n";
}

}  // namespace mcpl::datagen
