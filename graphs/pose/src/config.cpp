#include "mcpl/pose/config.hpp"

#include "mcpl/io/atomic_file.hpp"

#include "mcpl/numeric/format_name.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <fstream>
#include <set>

namespace mcpl::pose {

namespace fs = std::filesystem;

std::string to_string(Algorithm a) {
  switch (a) {
    case Algorithm::nbp: return "nbp";
    case Algorithm::rigid_pf: return "pf";
    case Algorithm::parts_pf: return "parts-pf";
  }
  return "nbp";
}

Algorithm parse_algorithm(const std::string& s) {
  if (s == "nbp") return Algorithm::nbp;
  if (s == "pf") return Algorithm::rigid_pf;
  if (s == "parts-pf") return Algorithm::parts_pf;
  throw ConfigError("unknown algorithm '" + s + "' (expected nbp, pf or parts-pf)");
}

namespace {
constexpr double kToolPartsFocal = 536.544;  // pixels: the ToolParts camera the designs are sized for
}  // namespace

Design configure(const model::ArticulatedModel& m, const fs::path& urdf, const ConfigureOptions& o) {
  if (o.particles < 1) throw ConfigError("the number of particles must be at least 1 (got " + std::to_string(o.particles) + ")");
  if (o.iterations < 1) throw ConfigError("the number of iterations must be at least 1 (got " + std::to_string(o.iterations) + ")");
  if (o.raster_cores < 1) throw ConfigError("a unary unit needs at least 1 raster core (got " + std::to_string(o.raster_cores) + ")");
  if (!(o.view_distance > 0.05)) throw ConfigError("the view distance must be more than 0.05 m");
  if (!(o.mesh_tolerance_px >= 0 && o.mesh_tolerance_px <= 100)) throw ConfigError("the mesh tolerance must be 0 to 100 pixels");
  if (o.pixel_step < 1 || o.pixel_step > kMaxPixelStep)
    throw ConfigError("the pixel step must be 1 to " + std::to_string(kMaxPixelStep) + " (got " + std::to_string(o.pixel_step) + ")");
  Design d;
  SynthConfig& s = d.synth;
  s.algorithm = o.algorithm;
  s.object = m.name();
  s.urdf = fs::absolute(urdf).lexically_normal().string();
  s.raster_cores = o.raster_cores;
  s.pixel_step = o.pixel_step;
  bool neighbour_of_neighbour = false;
  for (std::size_t i = 0; i < m.parts().size(); ++i) neighbour_of_neighbour = neighbour_of_neighbour || m.neighbours(i).size() >= 2;
  s.pairwise_cores = o.pairwise_cores >= 0 ? o.pairwise_cores : (neighbour_of_neighbour && o.algorithm == Algorithm::nbp ? 1 : 0);
  if (o.raster_memory > 0) {
    s.raster_memory = o.raster_memory;
  } else {
    // The largest part's largest extent, seen at the view distance by the ToolParts camera
    // through the decimated sensor.
    double extent = 0;
    for (const auto& p : m.parts())
      if (!p.mesh.empty()) extent = std::max(extent, static_cast<double>(p.mesh.bounds().sizes().maxCoeff()));
    const int w = static_cast<int>(std::ceil(kToolPartsFocal * extent / o.view_distance / o.pixel_step / 10.0)) * 10;
    s.raster_memory = std::clamp(w, 16, 320);
  }
  // A pixel of what the raster cores see is pixel_step camera pixels, view_distance / f metres
  // each at the view distance.
  s.mesh_tolerance_mm = o.mesh_tolerance_px * o.pixel_step * o.view_distance / kToolPartsFocal * 1000.0;
  RuntimeConfig& r = d.runtime;
  r.particles = o.particles;
  r.iterations = o.iterations;
  r.object = s.object;
  r.urdf = s.urdf;
  r.seed = o.seed;
  return d;
}

namespace {

void write_file(const fs::path& file, const std::string& header, const YAML::Emitter& e) {
  try {
    io::write_file(file, header + e.c_str() + "\n");
  } catch (const std::runtime_error& x) {
    throw ConfigError(x.what());
  }
}

}  // namespace

void write_synth(const SynthConfig& c, const fs::path& file) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "algorithm" << YAML::Value << to_string(c.algorithm);
  e << YAML::Key << "object" << YAML::Value << c.object;
  e << YAML::Key << "urdf" << YAML::Value << c.urdf;
  e << YAML::Key << "raster_cores" << YAML::Value << c.raster_cores << YAML::Comment("per unary unit");
  e << YAML::Key << "pairwise_cores" << YAML::Value << c.pairwise_cores;
  e << YAML::Key << "pixel_step" << YAML::Value << c.pixel_step << YAML::Comment("the raster cores see every n-th pixel of every n-th row");
  e << YAML::Key << "raster_memory" << YAML::Value << c.raster_memory << YAML::Comment("W: the window is W x W pixels");
  e << YAML::Key << "mesh_tolerance_mm" << YAML::Value << c.mesh_tolerance_mm
    << YAML::Comment("each part's mesh simplified as far as its surface stays within this; 0 = as loaded");
  e << YAML::Key << "triangle_budget" << YAML::Value << c.triangle_budget << YAML::Comment("per part; 0 = no cap");
  if (!c.replicas.empty()) {
    e << YAML::Key << "replicas" << YAML::Value << YAML::BeginMap;
    for (const auto& [k, v] : c.replicas) e << YAML::Key << k << YAML::Value << v;
    e << YAML::EndMap;
  }
  e << YAML::Key << "fifo_depths" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : c.fifo_depths) e << YAML::Key << k << YAML::Value << v;
  e << YAML::EndMap;
  e << YAML::Key << "number_formats" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : c.number_formats) e << YAML::Key << k << YAML::Value << v;
  e << YAML::EndMap << YAML::EndMap;
  write_file(file, "# mcpl synthesize-time configuration: what the accelerator is (mcpl configure)\n", e);
}

void write_runtime(const RuntimeConfig& c, const fs::path& file) {
  YAML::Emitter e;
  e.SetDoublePrecision(9);
  e << YAML::BeginMap;
  e << YAML::Key << "particles" << YAML::Value << c.particles << YAML::Comment("per directed edge (NBP) or per filter (PF)");
  e << YAML::Key << "iterations" << YAML::Value << c.iterations;
  e << YAML::Key << "object" << YAML::Value << c.object;
  e << YAML::Key << "urdf" << YAML::Value << c.urdf;
  e << YAML::Key << "seed" << YAML::Value << c.seed;
  e << YAML::Key << "likelihood" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "depth_threshold" << YAML::Value << c.depth_threshold << YAML::Key << "depth_lambda" << YAML::Value << c.unary.depth_lambda
    << YAML::Key << "rgb_lambda" << YAML::Value << c.unary.rgb_lambda << YAML::Key << "min_pixels" << YAML::Value << c.unary.min_pixels
    << YAML::Key << "floor" << YAML::Value << c.unary.floor << YAML::EndMap;
  e << YAML::Key << "pairwise" << YAML::Value << YAML::BeginMap << YAML::Key << "rotation_weight" << YAML::Value << c.pairwise.rotation_weight
    << YAML::Key << "beta" << YAML::Value << c.pairwise.beta << YAML::EndMap;
  e << YAML::Key << "jitter" << YAML::Value << YAML::BeginMap << YAML::Key << "translation0" << YAML::Value << c.jitter.translation0
    << YAML::Key << "rotation0" << YAML::Value << c.jitter.rotation0 << YAML::Key << "decay" << YAML::Value << c.jitter.decay
    << YAML::Key << "translation_floor" << YAML::Value << c.jitter.translation_floor << YAML::Key << "rotation_floor" << YAML::Value
    << c.jitter.rotation_floor << YAML::Key << "reinit0" << YAML::Value << c.jitter.reinit0 << YAML::Key << "reinit_floor" << YAML::Value
    << c.jitter.reinit_floor << YAML::EndMap;
  e << YAML::EndMap;
  write_file(file, "# mcpl runtime configuration: how the accelerator is used (mcpl configure)\n", e);
}

namespace {

std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", x);  // whole bounds in full (1048576, not 1.04858e+06)
  return b;
}

// Reads one YAML file and hands out checked values, naming the file and the key on error.
class Reader {
 public:
  explicit Reader(const fs::path& file) : file_(file.string()) {
    std::error_code ec;
    if (!fs::exists(file, ec)) throw ConfigError(file_ + ": no such file");
    try {
      root_ = YAML::LoadFile(file_);
    } catch (const YAML::Exception& e) {
      throw ConfigError(file_ + ": not valid YAML: " + e.what());
    }
    if (!root_.IsMap()) throw ConfigError(file_ + ": expected a map of keys");
  }
  void known(const std::set<std::string>& keys, const YAML::Node& node, const std::string& where) const {
    for (const auto& kv : node) {
      const std::string k = kv.first.as<std::string>();
      if (!keys.count(k)) throw ConfigError(file_ + ": unknown key '" + where + k + "'");
    }
  }
  const YAML::Node& root() const { return root_; }
  template <class T>
  T get(const YAML::Node& node, const std::string& key, const std::string& where, T fallback, bool required = false) const {
    const YAML::Node v = node[key];
    if (!v) {
      if (required) throw ConfigError(file_ + ": missing key '" + where + key + "'");
      return fallback;
    }
    try {
      return v.as<T>();
    } catch (const YAML::Exception&) {
      throw ConfigError(file_ + ": '" + where + key + "' is not a valid value: '" + (v.IsScalar() ? v.Scalar() : std::string("...")) + "'");
    }
  }
  double number(const YAML::Node& node, const std::string& key, const std::string& where, double fallback, double lo, double hi) const {
    const double x = get<double>(node, key, where, fallback);
    if (!std::isfinite(x)) throw ConfigError(file_ + ": '" + where + key + "' is not a finite number");
    if (x < lo || x > hi)
      throw ConfigError(file_ + ": '" + where + key + "' = " + num(x) + " is outside [" + num(lo) + ", " + num(hi) + "]");
    return x;
  }
  int integer(const YAML::Node& node, const std::string& key, const std::string& where, int fallback, int lo, int hi) const {
    const double x = number(node, key, where, fallback, lo, hi);
    if (x != std::floor(x)) throw ConfigError(file_ + ": '" + where + key + "' must be a whole number");
    return static_cast<int>(x);
  }
  std::string path(const std::string& p) const {
    const fs::path q(p);
    return q.is_absolute() ? p : (fs::path(file_).parent_path() / q).lexically_normal().string();
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  YAML::Node root_;
};

}  // namespace

SynthConfig read_synth(const fs::path& file) {
  Reader r(file);
  const auto& n = r.root();
  r.known({"algorithm", "object", "urdf", "raster_cores", "pairwise_cores", "pixel_step", "raster_memory", "mesh_tolerance_mm", "triangle_budget", "replicas", "fifo_depths",
           "number_formats"},
          n, "");
  SynthConfig c;
  try {
    c.algorithm = parse_algorithm(r.get<std::string>(n, "algorithm", "", "", true));
  } catch (const ConfigError& e) {
    throw ConfigError(r.file() + ": 'algorithm': " + e.what());
  }
  c.object = r.get<std::string>(n, "object", "", "");
  c.urdf = r.path(r.get<std::string>(n, "urdf", "", "", true));
  c.raster_cores = r.integer(n, "raster_cores", "", c.raster_cores, 1, 1024);
  c.pairwise_cores = r.integer(n, "pairwise_cores", "", c.pairwise_cores, 0, 1024);
  c.pixel_step = r.integer(n, "pixel_step", "", c.pixel_step, 1, kMaxPixelStep);
  c.raster_memory = r.integer(n, "raster_memory", "", c.raster_memory, 8, 1024);
  c.mesh_tolerance_mm = r.number(n, "mesh_tolerance_mm", "", 0, 0, 1000);
  c.triangle_budget = static_cast<std::size_t>(r.integer(n, "triangle_budget", "", 0, 0, 1 << 24));
  if (const auto f = n["fifo_depths"]) {
    c.fifo_depths.clear();
    for (const auto& kv : f) c.fifo_depths[kv.first.as<std::string>()] = static_cast<std::size_t>(r.integer(f, kv.first.as<std::string>(), "fifo_depths.", 2, 1, 1 << 20));
    if (!c.fifo_depths.count("default")) c.fifo_depths["default"] = 16;
  }
  if (const auto f = n["replicas"]) {
    if (!f.IsMap()) throw ConfigError(r.file() + ": 'replicas' must be a map of stage name to count");
    for (const auto& kv : f) c.replicas[kv.first.as<std::string>()] = r.integer(f, kv.first.as<std::string>(), "replicas.", 1, 1, 1024);
  }
  if (const auto f = n["number_formats"])
    for (const auto& kv : f) {
      const std::string role = kv.first.as<std::string>(), name = kv.second.as<std::string>();
      std::string why;
      if (!numeric::parse_format_name(name, why)) throw ConfigError(r.file() + ": 'number_formats." + role + "' = '" + name + "': " + why);
      c.number_formats[role] = name;
    }
  return c;
}

RuntimeConfig read_runtime(const fs::path& file) {
  Reader r(file);
  const auto& n = r.root();
  r.known({"particles", "iterations", "object", "urdf", "seed", "likelihood", "pairwise", "jitter"}, n, "");
  RuntimeConfig c;
  c.particles = r.integer(n, "particles", "", c.particles, 1, 1 << 20);
  c.iterations = r.integer(n, "iterations", "", c.iterations, 1, 1 << 20);
  c.object = r.get<std::string>(n, "object", "", "");
  c.urdf = r.path(r.get<std::string>(n, "urdf", "", "", true));
  c.seed = r.get<std::uint64_t>(n, "seed", "", c.seed);
  if (const auto l = n["likelihood"]) {
    r.known({"depth_threshold", "depth_lambda", "rgb_lambda", "min_pixels", "floor"}, l, "likelihood.");
    c.depth_threshold = r.number(l, "depth_threshold", "likelihood.", c.depth_threshold, 1e-5, 1.0);
    c.unary.depth_lambda = r.number(l, "depth_lambda", "likelihood.", c.unary.depth_lambda, 0, 1e4);
    c.unary.rgb_lambda = r.number(l, "rgb_lambda", "likelihood.", c.unary.rgb_lambda, 0, 1e4);
    c.unary.min_pixels = static_cast<std::uint32_t>(r.integer(l, "min_pixels", "likelihood.", static_cast<int>(c.unary.min_pixels), 0, 1 << 20));
    c.unary.floor = r.number(l, "floor", "likelihood.", c.unary.floor, 0, 1);
  }
  if (const auto p = n["pairwise"]) {
    r.known({"rotation_weight", "beta"}, p, "pairwise.");
    c.pairwise.rotation_weight = r.number(p, "rotation_weight", "pairwise.", c.pairwise.rotation_weight, 0, 100);
    c.pairwise.beta = r.number(p, "beta", "pairwise.", c.pairwise.beta, 0, 1e6);
  }
  if (const auto j = n["jitter"]) {
    r.known({"translation0", "rotation0", "decay", "translation_floor", "rotation_floor", "reinit0", "reinit_floor"}, j, "jitter.");
    c.jitter.translation0 = r.number(j, "translation0", "jitter.", c.jitter.translation0, 0, 1);
    c.jitter.rotation0 = r.number(j, "rotation0", "jitter.", c.jitter.rotation0, 0, 3.2);
    c.jitter.decay = r.number(j, "decay", "jitter.", c.jitter.decay, 0, 1);
    c.jitter.translation_floor = r.number(j, "translation_floor", "jitter.", c.jitter.translation_floor, 0, 1);
    c.jitter.rotation_floor = r.number(j, "rotation_floor", "jitter.", c.jitter.rotation_floor, 0, 3.2);
    c.jitter.reinit0 = r.number(j, "reinit0", "jitter.", c.jitter.reinit0, 0, 1);
    c.jitter.reinit_floor = r.number(j, "reinit_floor", "jitter.", c.jitter.reinit_floor, 0, 1);
  }
  return c;
}

}  // namespace mcpl::pose
