// raster_bench: how fast one raster core is. For each tool, the first frame of data/scenes: every
// target part, N particles perturbed around its true pose (1 cm, 0.1 rad), each rendered into
// the window that mcpl configure would choose and compared with the observation. Prints renders
// per second and pixels (fragments) per second, per tool and over all.
//
//   --baseline            also time the raster core as it was before the optimisation (frozen
//                         below: a vertex transformed per triangle, every pixel of each bounding
//                         box tested, both windings drawn) on the same particles, print both and
//                         check that the counts are the same
//   --no-cull             draw both windings even where the mesh is closed and outward-oriented
//   --triangle-budget N   simplify every part to at most N triangles first (model::LoadOptions)
//   --mesh-tolerance-mm X simplify every part as far as its surface stays within X mm first
//   --float               also time the portable kernel in float on the same particles, and
//                         report how far its counts are from double's
//
// Times are the thread's CPU time (seconds in --json). counts_hash in --json is a hash of every particle's counts: equal hashes, equal results.
#include <nlohmann/json.hpp>

#include <ctime>
#include <cstring>
#include <iomanip>
#include <iostream>

#include "mcpl/geometry/eigen.hpp"
#include "mcpl/geometry/random.hpp"
#include "mcpl/model/model.hpp"
#include "mcpl/pose/config.hpp"
#include "mcpl/raster/unary_unit.hpp"
#include "mcpl/scene/toolparts.hpp"

namespace fs = std::filesystem;
using namespace mcpl;

namespace baseline {
// The raster core of commit a2f733f, unchanged but for the names: the "before" of
// docs/performance.md.
using raster::Intrinsics, raster::Window, raster::Vertex3, raster::ObservationView, raster::RasterCounts;
using raster::detail::ScreenVertex, raster::detail::edge, raster::detail::top_left;

template <class S, class Frag>
inline std::uint32_t raster_screen_triangle(ScreenVertex<S> a, ScreenVertex<S> b, ScreenVertex<S> c, const Window& w, Frag& frag) {
  S area = edge(a, b, c.u, c.v);
  if (area == S(0) || !(std::isfinite(static_cast<double>(area)))) return 0;
  if (area < S(0)) {
    std::swap(b, c);
    area = -area;
  }
  const S inv_area = S(1) / area;
  const int umin = std::max(w.x0, static_cast<int>(std::ceil(static_cast<double>(std::min({a.u, b.u, c.u})))));
  const int umax = std::min(w.x0 + w.width - 1, static_cast<int>(std::floor(static_cast<double>(std::max({a.u, b.u, c.u})))));
  const int vmin = std::max(w.y0, static_cast<int>(std::ceil(static_cast<double>(std::min({a.v, b.v, c.v})))));
  const int vmax = std::min(w.y0 + w.height - 1, static_cast<int>(std::floor(static_cast<double>(std::max({a.v, b.v, c.v})))));
  if (umin > umax || vmin > vmax) return 0;
  const bool tl0 = top_left(b, c), tl1 = top_left(c, a), tl2 = top_left(a, b);
  std::uint32_t covered = 0;
  for (int v = vmin; v <= vmax; ++v) {
    const S pv = static_cast<S>(v);
    for (int u = umin; u <= umax; ++u) {
      const S pu = static_cast<S>(u);
      const S e0 = edge(b, c, pu, pv), e1 = edge(c, a, pu, pv), e2 = edge(a, b, pu, pv);
      if (e0 < S(0) || e1 < S(0) || e2 < S(0)) continue;
      if ((e0 == S(0) && !tl0) || (e1 == S(0) && !tl1) || (e2 == S(0) && !tl2)) continue;
      const S inv_z = (e0 * a.inv_z + e1 * b.inv_z + e2 * c.inv_z) * inv_area;
      frag(u, v, S(1) / inv_z);
      ++covered;
    }
  }
  return covered;
}

template <class S, class Frag>
std::uint32_t rasterize_triangle(const Intrinsics<S>& k, const Window& w, const Vertex3<S> (&tri)[3], S near, Frag&& frag) {
  Vertex3<S> poly[4];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const Vertex3<S>& p = tri[i];
    const Vertex3<S>& q = tri[(i + 1) % 3];
    const bool pin = p.z >= near, qin = q.z >= near;
    if (pin) poly[n++] = p;
    if (pin != qin) {
      const S t = (near - p.z) / (q.z - p.z);
      poly[n++] = Vertex3<S>{p.x + t * (q.x - p.x), p.y + t * (q.y - p.y), near};
    }
  }
  if (n < 3) return 0;
  ScreenVertex<S> s[4];
  for (int i = 0; i < n; ++i) {
    const S iz = S(1) / poly[i].z;
    s[i] = {k.fx * poly[i].x * iz + k.cx, k.fy * poly[i].y * iz + k.cy, iz};
  }
  std::uint32_t covered = baseline::raster_screen_triangle(s[0], s[1], s[2], w, frag);
  if (n == 4) covered += baseline::raster_screen_triangle(s[0], s[2], s[3], w, frag);
  return covered;
}

template <class S>
RasterCounts raster_core(const Intrinsics<S>& k, std::span<const Vertex3<S>> vertices, std::span<const std::array<std::uint32_t, 3>> triangles,
                         const S (&r)[3][3], const S (&t)[3], const Vertex3<S>& centre, const ObservationView<S>& obs,
                         std::uint16_t label, S threshold, S near, raster::RasterMemory<S>& mem) {
  namespace d = raster::detail;
  auto to_camera = [&](const Vertex3<S>& p) {
    return Vertex3<S>{r[0][0] * p.x + r[0][1] * p.y + r[0][2] * p.z + t[0], r[1][0] * p.x + r[1][1] * p.y + r[1][2] * p.z + t[1],
                      r[2][0] * p.x + r[2][1] * p.y + r[2][2] * p.z + t[2]};
  };
  RasterCounts c;
  c.window = raster::centred_window(k, obs.width, obs.height, to_camera(centre), mem.size);
  if (c.window.width == 0) return c;
  if (++mem.generation == 0) {
    std::fill(mem.stamp.begin(), mem.stamp.end(), 0u);
    mem.generation = 1;
  }
  const std::uint32_t gen = mem.generation;
  const int w = mem.size;
  for (const auto& tri : triangles) {
    const Vertex3<S> v[3] = {to_camera(vertices[tri[0]]), to_camera(vertices[tri[1]]), to_camera(vertices[tri[2]])};
    baseline::rasterize_triangle(k, c.window, v, near, [&](int u, int vv, S z) {
      const std::size_t cell = static_cast<std::size_t>((vv - c.window.y0) * w + (u - c.window.x0));
      if (mem.stamp[cell] == gen) {
        if (!(z < mem.depth[cell])) return;
        d::add(c, mem.flags[cell], -1);
      } else {
        mem.stamp[cell] = gen;
        ++c.rendered;
      }
      const std::size_t px = static_cast<std::size_t>(vv) * static_cast<std::size_t>(obs.width) + static_cast<std::size_t>(u);
      const S zo = obs.depth[px];
      const bool own = obs.labels && obs.labels[px] == label;
      std::uint8_t f = own ? d::kOverlap : 0;
      if (!(zo > S(0))) f |= d::kMissing;
      else if (std::abs(static_cast<double>(z - zo)) <= static_cast<double>(threshold)) f |= d::kInlier;
      else if (zo < z && !own) f |= d::kOccluded;
      mem.depth[cell] = z;
      mem.flags[cell] = f;
      d::add(c, f, +1);
    });
  }
  return c;
}

// evaluate_unary of a2f733f.
raster::UnaryToken evaluate_unary(const raster::UnarySetup& s, const raster::ParticleToken& p, raster::RasterMemory<double>& mem) {
  const auto m = geometry::to_matrix(p.pose);
  double r[3][3], t[3];
  for (int i = 0; i < 3; ++i) {
    t[i] = m.m[i][3];
    for (int j = 0; j < 3; ++j) r[i][j] = m.m[i][j];
  }
  raster::UnaryToken out;
  out.index = p.index;
  out.counts = baseline::raster_core<double>(s.camera, s.vertices, s.triangles, r, t, s.centre, s.observation, s.label, s.depth_threshold, s.near, mem);
  out.phi = raster::unary_likelihood(out.counts, s.segmentation ? s.segmentation->count(out.counts.window) : 0, s.params);
  return out;
}
}  // namespace baseline

namespace {
// The thread's CPU time: what one core spends, whatever else runs on the machine (wall-clock time
// on a shared machine counts the other processes' turns too).
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// FNV-1a over every count of every particle, in order.
struct CountsHash {
  std::uint64_t h = 1469598103934665603ull;
  void add(std::uint64_t x) {
    for (int i = 0; i < 8; ++i) {
      h ^= (x >> (8 * i)) & 0xff;
      h *= 1099511628211ull;
    }
  }
  void add(const raster::RasterCounts& c) {
    for (std::uint64_t x : {c.rendered, c.inliers, c.occluded, c.missing, c.overlap, c.overlap_inliers, c.overlap_missing}) add(x);
    for (int x : {c.window.x0, c.window.y0, c.window.width, c.window.height}) add(static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)));
  }
};
bool same(const raster::RasterCounts& a, const raster::RasterCounts& b) {
  return a.rendered == b.rendered && a.inliers == b.inliers && a.occluded == b.occluded && a.missing == b.missing && a.overlap == b.overlap && a.overlap_inliers == b.overlap_inliers && a.overlap_missing == b.overlap_missing &&
         a.window.x0 == b.window.x0 && a.window.y0 == b.window.y0 && a.window.width == b.window.width && a.window.height == b.window.height;
}
}  // namespace

int main(int argc, char** argv) {
  bool json = false, with_baseline = false, cull = true, with_float = false;
  int particles = 256;
  long budget = 0;
  double tolerance_mm = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json")) json = true;
    else if (!std::strcmp(argv[i], "--particles") && i + 1 < argc) particles = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--triangle-budget") && i + 1 < argc) budget = std::atol(argv[++i]);
    else if (!std::strcmp(argv[i], "--mesh-tolerance-mm") && i + 1 < argc) tolerance_mm = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--baseline")) with_baseline = true;
    else if (!std::strcmp(argv[i], "--float")) with_float = true;
    else if (!std::strcmp(argv[i], "--no-cull")) cull = false;
    else {
      std::cerr << "usage: raster_bench [--json] [--particles N] [--triangle-budget N] [--mesh-tolerance-mm X] [--baseline] [--float] [--no-cull]\n";
      return 2;
    }
  }
  if (particles < 1) {
    std::cerr << "raster_bench: --particles must be at least 1\n";
    return 2;
  }
  if (!(tolerance_mm >= 0)) {
    std::cerr << "raster_bench: --mesh-tolerance-mm must be 0 (none) or more\n";
    return 2;
  }
  if (budget < 0) {
    std::cerr << "raster_bench: --triangle-budget must be 0 (none) or more\n";
    return 2;
  }
  const fs::path scenes = fs::path(MCPL_SOURCE_DIR) / "data/scenes";
  nlohmann::json out;
  out["benchmark"] = "mcpl raster_bench";
  out["particles_per_part"] = particles;
  out["triangle_budget"] = budget;
  out["mesh_tolerance_mm"] = tolerance_mm;
  out["cull"] = cull;
  out["objects"] = nlohmann::json::array();
  double all_renders = 0, all_pixels = 0, all_seconds = 0, all_base_seconds = 0, all_float_seconds = 0;
  bool all_same = true;
  for (const char* tool : {"clamp", "grey_pliers", "red_pliers", "longnose_pliers", "screwdriver", "flashlight"}) {
    const scene::Frame f = scene::read_toolparts(scenes / "images/test" / (std::string(tool) + "_0000000000"));
    const auto* target = f.target();
    model::LoadOptions load;
    load.triangle_budget = static_cast<std::size_t>(budget);
    load.mesh_tolerance = tolerance_mm / 1000;
    const model::ArticulatedModel m = model::load_urdf(f.annotation_dir / target->urdf, load);
    std::vector<double> depth(static_cast<std::size_t>(f.camera.width * f.camera.height));
    std::vector<std::uint16_t> labels(depth.size());
    for (int v = 0; v < f.camera.height; ++v)
      for (int u = 0; u < f.camera.width; ++u) {
        depth[static_cast<std::size_t>(v * f.camera.width + u)] = f.depth_m(u, v);
        labels[static_cast<std::size_t>(v * f.camera.width + u)] = f.labels.at<std::uint16_t>(v, u);
      }
    // The window mcpl configure chooses for the camera's own pixels (this bench draws the frame at
    // its resolution; configure's default pixel step would size the window for a coarser one).
    pose::ConfigureOptions full;
    full.pixel_step = 1;
    const int window = pose::configure(m, f.annotation_dir / target->urdf, full).synth.raster_memory;
    std::uint64_t renders = 0, pixels = 0, triangles = 0;
    double seconds = 0, base_seconds = 0, float_seconds = 0;
    std::uint64_t float_rendered_diff = 0, float_inlier_diff = 0, float_pixels = 0;
    bool culled = true, counts_same = true;
    CountsHash hash;
    Rng rng(1);
    for (const auto& part : m.parts()) {
      const scene::PartAnnotation* a = f.part(part.name);
      if (!a) continue;
      auto setup = std::make_shared<raster::UnarySetup>();
      setup->camera = {f.camera.fx, f.camera.fy, f.camera.cx, f.camera.cy};
      for (const auto& v : part.mesh.vertices) setup->vertices.push_back({v.x(), v.y(), v.z()});
      setup->triangles.assign(part.mesh.triangles.begin(), part.mesh.triangles.end());
      const Eigen::Vector3f c = part.mesh.bounds().center();  // evaluated: the box is a temporary
      setup->centre = {c.x(), c.y(), c.z()};
      setup->observation = {f.camera.width, f.camera.height, depth.data(), labels.data()};
      setup->segmentation = std::make_shared<raster::LabelIntegral>(labels.data(), f.camera.width, f.camera.height, a->label);
      setup->label = static_cast<std::uint16_t>(a->label);
      setup->window = window;
      setup->cull_back_faces = cull && raster::is_closed_outward_mesh<double>(setup->vertices, setup->triangles);
      culled = culled && setup->cull_back_faces;
      const auto truth = geometry::dual_quat_from_isometry(a->camera_T_part);
      std::vector<raster::ParticleToken> ps;
      for (int i = 0; i < particles; ++i) ps.push_back({static_cast<std::uint32_t>(i), geometry::perturb(truth, rng, 0.01, 0.1)});
      raster::RasterMemory<double> mem(window);
      double sink = 0;
      std::vector<raster::UnaryToken> got(ps.size());
      const double t0 = cpu_seconds();
      for (std::size_t i = 0; i < ps.size(); ++i) got[i] = raster::evaluate_unary(*setup, ps[i], mem);
      seconds += cpu_seconds() - t0;
      for (const auto& u : got) {
        sink += u.phi;
        pixels += u.counts.rendered;
        hash.add(u.counts);
      }
      if (with_baseline) {
        raster::RasterMemory<double> base_mem(window);
        std::vector<raster::UnaryToken> base(ps.size());
        const double t1 = cpu_seconds();
        for (std::size_t i = 0; i < ps.size(); ++i) base[i] = baseline::evaluate_unary(*setup, ps[i], base_mem);
        base_seconds += cpu_seconds() - t1;
        for (std::size_t i = 0; i < ps.size(); ++i) counts_same = counts_same && same(base[i].counts, got[i].counts) && base[i].phi == got[i].phi;
      }
      if (with_float) {
        // The same particles through the portable kernel in float: its speed, and its counts'
        // distance from double's (the rendered and the inlier pixels, summed over particles).
        std::vector<raster::Vertex3<float>> fv;
        for (const auto& q : setup->vertices) fv.push_back({static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z)});
        const std::vector<float> fdepth(depth.begin(), depth.end());
        const raster::ObservationView<float> fobs{f.camera.width, f.camera.height, fdepth.data(), labels.data()};
        const raster::Intrinsics<float> fk{static_cast<float>(f.camera.fx), static_cast<float>(f.camera.fy), static_cast<float>(f.camera.cx),
                                           static_cast<float>(f.camera.cy)};
        const raster::Vertex3<float> fc{static_cast<float>(setup->centre.x), static_cast<float>(setup->centre.y), static_cast<float>(setup->centre.z)};
        raster::RasterMemory<float> fmem(window);
        std::vector<raster::RasterCounts> fgot(ps.size());
        std::vector<std::array<std::array<float, 3>, 3>> fr(ps.size());
        std::vector<std::array<float, 3>> ft(ps.size());
        for (std::size_t i = 0; i < ps.size(); ++i) {
          const auto m4 = geometry::to_matrix(ps[i].pose);
          for (int a2 = 0; a2 < 3; ++a2) {
            ft[i][static_cast<std::size_t>(a2)] = static_cast<float>(m4.m[a2][3]);
            for (int b2 = 0; b2 < 3; ++b2) fr[i][static_cast<std::size_t>(a2)][static_cast<std::size_t>(b2)] = static_cast<float>(m4.m[a2][b2]);
          }
        }
        const raster::Faces faces = setup->cull_back_faces ? raster::Faces::front : raster::Faces::both;
        const double t2 = cpu_seconds();
        for (std::size_t i = 0; i < ps.size(); ++i) {
          float r3[3][3], t3[3];
          for (int a2 = 0; a2 < 3; ++a2) {
            t3[a2] = ft[i][static_cast<std::size_t>(a2)];
            for (int b2 = 0; b2 < 3; ++b2) r3[a2][b2] = fr[i][static_cast<std::size_t>(a2)][static_cast<std::size_t>(b2)];
          }
          fgot[i] = raster::raster_core<float>(fk, fv, setup->triangles, r3, t3, fc, fobs, setup->label, static_cast<float>(setup->depth_threshold),
                                               static_cast<float>(setup->near), fmem, faces);
        }
        float_seconds += cpu_seconds() - t2;
        for (std::size_t i = 0; i < ps.size(); ++i) {
          const auto d = [](std::uint32_t x, std::uint32_t y) { return static_cast<std::uint64_t>(x > y ? x - y : y - x); };
          float_rendered_diff += d(fgot[i].rendered, got[i].counts.rendered);
          float_inlier_diff += d(fgot[i].inliers, got[i].counts.inliers);
          float_pixels += got[i].counts.rendered;
        }
      }
      renders += ps.size();
      triangles += part.mesh.triangles.size();
      if (sink < 0) std::cerr << "";  // keep the work observable
    }
    nlohmann::json o{{"name", tool}, {"window", window}, {"parts", m.parts().size()}, {"triangles", triangles},
                     {"renders", renders}, {"seconds", seconds}, {"renders_per_s", static_cast<double>(renders) / seconds},
                     {"pixels_per_s", static_cast<double>(pixels) / seconds},
                     {"mean_pixels_per_render", static_cast<double>(pixels) / static_cast<double>(renders)}, {"culled", culled},
                     {"counts_hash", hash.h}};
    if (with_float) {
      o["float_renders_per_s"] = static_cast<double>(renders) / float_seconds;
      o["float_rendered_diff_share"] = static_cast<double>(float_rendered_diff) / static_cast<double>(std::max<std::uint64_t>(1, float_pixels));
      o["float_inlier_diff_share"] = static_cast<double>(float_inlier_diff) / static_cast<double>(std::max<std::uint64_t>(1, float_pixels));
      all_float_seconds += float_seconds;
    }
    if (with_baseline) {
      o["baseline_seconds"] = base_seconds;
      o["baseline_renders_per_s"] = static_cast<double>(renders) / base_seconds;
      o["baseline_pixels_per_s"] = static_cast<double>(pixels) / base_seconds;
      o["speedup"] = base_seconds / seconds;
      o["same_counts_as_baseline"] = counts_same;
      all_same = all_same && counts_same;
    }
    out["objects"].push_back(o);
    all_renders += static_cast<double>(renders);
    all_pixels += static_cast<double>(pixels);
    all_seconds += seconds;
    all_base_seconds += base_seconds;
  }
  out["renders_per_s"] = all_renders / all_seconds;
  out["pixels_per_s"] = all_pixels / all_seconds;
  if (with_float) out["float_renders_per_s"] = all_renders / all_float_seconds;
  if (with_baseline) {
    out["baseline_renders_per_s"] = all_renders / all_base_seconds;
    out["baseline_pixels_per_s"] = all_pixels / all_base_seconds;
    out["speedup"] = all_base_seconds / all_seconds;
    out["same_counts_as_baseline"] = all_same;
  }
  const int status = with_baseline && !all_same ? 1 : 0;
  if (json) {
    std::cout << out.dump(2) << "\n";
    return status;
  }
  std::cout << "mcpl raster_bench: one raster core, one thread, " << particles << " particles per part"
            << (budget ? ", triangle budget " + std::to_string(budget) + " per part" : std::string()) << (cull ? "" : ", no culling") << "\n\n"
            << std::left << std::setw(18) << "tool" << std::right << std::setw(8) << "window" << std::setw(11) << "triangles" << std::setw(6)
            << "cull";
  if (with_baseline) std::cout << std::setw(16) << "before r/s" << std::setw(12) << "before Mp/s";
  std::cout << std::setw(14) << "renders/s" << std::setw(12) << "Mpixels/s";
  if (with_baseline) std::cout << std::setw(9) << "speedup" << std::setw(7) << "same";
  std::cout << std::setw(15) << "pixels/render" << "\n";
  for (const auto& o : out["objects"]) {
    std::cout << std::left << std::setw(18) << o["name"].get<std::string>() << std::right << std::setw(8) << o["window"].get<int>()
              << std::setw(11) << o["triangles"].get<std::uint64_t>() << std::setw(6) << (o["culled"].get<bool>() ? "yes" : "no") << std::fixed;
    if (with_baseline)
      std::cout << std::setw(16) << std::setprecision(0) << o["baseline_renders_per_s"].get<double>() << std::setw(12) << std::setprecision(2)
                << o["baseline_pixels_per_s"].get<double>() / 1e6;
    std::cout << std::setw(14) << std::setprecision(0) << o["renders_per_s"].get<double>() << std::setw(12) << std::setprecision(2)
              << o["pixels_per_s"].get<double>() / 1e6;
    if (with_baseline)
      std::cout << std::setw(9) << std::setprecision(2) << o["speedup"].get<double>() << std::setw(7)
                << (o["same_counts_as_baseline"].get<bool>() ? "yes" : "NO");
    std::cout << std::setw(15) << std::setprecision(0) << o["mean_pixels_per_render"].get<double>() << "\n";
  }
  std::cout << "\nall: " << std::setprecision(0) << out["renders_per_s"].get<double>() << " renders/s, " << std::setprecision(2)
            << out["pixels_per_s"].get<double>() / 1e6 << " Mpixels/s";
  if (with_baseline)
    std::cout << "; before: " << std::setprecision(0) << out["baseline_renders_per_s"].get<double>() << " renders/s, " << std::setprecision(2)
              << out["baseline_pixels_per_s"].get<double>() / 1e6 << " Mpixels/s; speedup " << out["speedup"].get<double>()
              << (all_same ? "; counts the same as before" : "; COUNTS DIFFER from before");
  std::cout << "\n";
  return status;
}
