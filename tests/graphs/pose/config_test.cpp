// The two configuration files: what configure chooses, the round trip, and every bad value
// rejected naming the file and the key.
#include <gtest/gtest.h>

#include <fstream>

#include "mcpl/pose/config.hpp"
#include "mcpl/pose/problem.hpp"
#include "mcpl/geometry/eigen.hpp"
#include "mcpl/scene/toolparts.hpp"

namespace mcpl::pose {
namespace {

namespace fs = std::filesystem;

fs::path urdf_of(const std::string& tool) { return fs::path(MCPL_SOURCE_DIR) / "data/objects" / tool / (tool + ".urdf"); }

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mcpl_config_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Configure, ChoosesPairwiseCoresAndWindowFromTheObject) {
  const auto clamp = model::load_urdf(urdf_of("clamp"));
  const auto sd = model::load_urdf(urdf_of("screwdriver"));
  const Design dc = configure(clamp, urdf_of("clamp"), {});
  const Design ds = configure(sd, urdf_of("screwdriver"), {});
  EXPECT_EQ(dc.synth.pairwise_cores, 1);  // the clamp's graph has neighbours of neighbours
  EXPECT_EQ(ds.synth.pairwise_cores, 0);  // two parts: unary units only (the paper's Table 3)
  EXPECT_EQ(dc.synth.raster_cores, 8);
  EXPECT_GT(dc.synth.raster_memory, ds.synth.raster_memory);  // the clamp's bar is the largest part
  EXPECT_EQ(dc.runtime.particles, 256);
  EXPECT_EQ(dc.runtime.iterations, 100);
  // Half a pixel of the decimated frame (3 camera pixels) at the view distance (0.7 m, the
  // ToolParts camera's 536.544 px focal length).
  EXPECT_EQ(dc.synth.pixel_step, 3);
  EXPECT_NEAR(dc.synth.mesh_tolerance_mm, 0.5 * 3 * 0.7 / 536.544 * 1000, 1e-9);
  ConfigureOptions o;
  o.particles = 0;
  EXPECT_THROW(configure(clamp, urdf_of("clamp"), o), ConfigError);
  o.particles = 256;
  o.mesh_tolerance_px = -1;
  EXPECT_THROW(configure(clamp, urdf_of("clamp"), o), ConfigError);
  o.mesh_tolerance_px = 0;
  EXPECT_EQ(configure(clamp, urdf_of("clamp"), o).synth.mesh_tolerance_mm, 0);
  o.pixel_step = 0;
  EXPECT_THROW(configure(clamp, urdf_of("clamp"), o), ConfigError);
  o.pixel_step = kMaxPixelStep + 1;
  EXPECT_THROW(configure(clamp, urdf_of("clamp"), o), ConfigError);
}

// The pixel step: the raster cores see the frame through a coarser sensor, the window shrinks
// with it, and the likelihood's shares at the true pose hardly move while the pixels drop to a
// quarter. The overlay's picture stays at the camera's resolution.
TEST(Configure, ThePixelStepDecimatesWhatTheRasterCoresSee) {
  const fs::path urdf = urdf_of("grey_pliers");
  const auto m = model::load_urdf(urdf);
  const scene::Frame f = scene::read_toolparts(fs::path(MCPL_SOURCE_DIR) / "data/scenes/annotations/grey_pliers_0000000000_poses.yaml");
  ConfigureOptions o;
  o.pixel_step = 1;
  const Problem full = make_problem(configure(m, urdf, o), urdf.parent_path(), f);
  o.pixel_step = 2;
  const Design d2 = configure(m, urdf, o);
  EXPECT_EQ(d2.synth.pixel_step, 2);
  EXPECT_NEAR(d2.synth.raster_memory, full.design.synth.raster_memory / 2, 10);
  const Problem half = make_problem(d2, urdf.parent_path(), f);
  EXPECT_EQ(half.frame.camera.width, f.camera.width / 2);
  EXPECT_EQ(half.frame.camera.height, f.camera.height / 2);
  EXPECT_EQ(half.picture.cols, f.camera.width);
  EXPECT_EQ(half.picture_camera.fx, f.camera.fx);
  ASSERT_EQ(half.nodes.size(), full.nodes.size());
  for (std::size_t i = 0; i < full.nodes.size(); ++i) {
    const raster::UnarySetup& a = *full.nodes[i].unary;
    const raster::UnarySetup& b = *half.nodes[i].unary;
    EXPECT_DOUBLE_EQ(b.camera.fx, a.camera.fx / 2);
    EXPECT_EQ(b.window, half.design.synth.raster_memory);
    const scene::PartAnnotation* truth = f.part(m.parts()[i].name);
    ASSERT_NE(truth, nullptr);
    raster::ParticleToken t;
    t.pose = geometry::dual_quat_from_isometry(truth->camera_T_part);
    raster::RasterMemory<double> ma(a.window), mb(b.window);
    const raster::UnaryToken ua = raster::evaluate_unary(a, t, ma), ub = raster::evaluate_unary(b, t, mb);
    const raster::UnaryTerms ta = raster::unary_terms(ua.counts, a.segmentation->count(ua.counts.window), a.params);
    const raster::UnaryTerms tb = raster::unary_terms(ub.counts, b.segmentation->count(ub.counts.window), b.params);
    const std::string part = m.parts()[i].name;
    EXPECT_NEAR(ub.counts.rendered, ua.counts.rendered / 4.0, 0.1 * ua.counts.rendered / 4.0 + 4) << part;
    EXPECT_NEAR(tb.iou, ta.iou, 0.05) << part;
    EXPECT_NEAR(tb.depth_share, ta.depth_share, 0.05) << part;
    EXPECT_GT(ua.counts.rendered, 200u) << part;  // the agreement above is not 0 against 0
    EXPECT_GT(ta.iou, 0.25) << part;
  }
}

// The design's mesh tolerance reaches the raster cores: their meshes are simplified, fewer
// triangles for a larger tolerance, back faces still culled (the meshes stay closed), while the
// problem's model keeps the object's meshes.
TEST(Configure, TheMeshToleranceSimplifiesTheProblemsMeshes) {
  const fs::path urdf = urdf_of("clamp");
  const auto m = model::load_urdf(urdf);
  const scene::Frame f = scene::read_toolparts(fs::path(MCPL_SOURCE_DIR) / "data/scenes/annotations/clamp_0000000000_poses.yaml");
  std::size_t last = 0;
  for (const double px : {2.0, 0.5, 0.0}) {
    ConfigureOptions o;
    o.mesh_tolerance_px = px;
    const Problem p = make_problem(configure(m, urdf, o), urdf.parent_path(), f);
    std::size_t triangles = 0;
    for (const auto& n : p.nodes) {
      triangles += n.unary->triangles.size();
      EXPECT_TRUE(n.unary->cull_back_faces) << n.name << " at " << px << " px";
    }
    EXPECT_GT(triangles, last) << px << " px";
    // The model keeps the object's own meshes: the metrics measure against its real surface.
    for (std::size_t i = 0; i < m.parts().size(); ++i) EXPECT_EQ(p.model.parts()[i].triangle_count(), m.parts()[i].triangle_count()) << px << " px";
    last = triangles;
  }
  std::size_t full = 0;
  for (const auto& part : m.parts()) full += part.mesh.triangle_count();
  EXPECT_EQ(last, full);  // 0: the meshes as loaded
}

TEST(ConfigFiles, RoundTrip) {
  const fs::path d = fresh("rt");
  const auto m = model::load_urdf(urdf_of("grey_pliers"));
  ConfigureOptions o;
  o.algorithm = Algorithm::parts_pf;
  o.raster_cores = 16;
  o.raster_memory = 80;
  o.particles = 64;
  o.iterations = 7;
  o.seed = 99;
  Design design = configure(m, urdf_of("grey_pliers"), o);
  design.synth.fifo_depths["predict.out -> likelihood.in"] = 33;
  design.synth.replicas["grey_pliers_handle_left/belief_unary"] = 5;
  write_synth(design.synth, d / "synth.yaml");
  write_runtime(design.runtime, d / "runtime.yaml");
  const SynthConfig s = read_synth(d / "synth.yaml");
  const RuntimeConfig r = read_runtime(d / "runtime.yaml");
  EXPECT_EQ(s.algorithm, Algorithm::parts_pf);
  EXPECT_EQ(s.raster_cores, 16);
  EXPECT_EQ(s.raster_memory, 80);
  EXPECT_EQ(s.pixel_step, design.synth.pixel_step);
  EXPECT_DOUBLE_EQ(s.mesh_tolerance_mm, design.synth.mesh_tolerance_mm);
  EXPECT_EQ(s.fifo_depths.at("predict.out -> likelihood.in"), 33u);
  EXPECT_EQ(s.replicas, design.synth.replicas);
  EXPECT_EQ(s.urdf, design.synth.urdf);
  EXPECT_EQ(r.particles, 64);
  EXPECT_EQ(r.iterations, 7);
  EXPECT_EQ(r.seed, 99u);
  EXPECT_DOUBLE_EQ(r.jitter.decay, design.runtime.jitter.decay);
  fs::remove_all(d);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "message: " << (text)

TEST(ConfigFiles, BadValuesAreRejectedNamingTheFileAndTheKey) {
  const fs::path d = fresh("bad");
  const fs::path rt = d / "runtime.yaml", sy = d / "synth.yaml";
  auto runtime_with = [&](const std::string& text) {
    std::ofstream(rt) << "urdf: x.urdf\n" << text;
    return error_of([&] { read_runtime(rt); });
  };
  EXPECT_HAS(runtime_with("particles: 0\n"), "runtime.yaml: 'particles' = 0 is outside [1, 1048576]");
  EXPECT_HAS(runtime_with("iterations: 2.5\n"), "'iterations' must be a whole number");
  EXPECT_HAS(runtime_with("likelihood:\n  depth_lambda: .nan\n"), "'likelihood.depth_lambda' is not a finite number");
  EXPECT_HAS(runtime_with("pairwise:\n  beta: lots\n"), "'pairwise.beta' is not a valid value: 'lots'");
  EXPECT_HAS(runtime_with("particle: 12\n"), "unknown key 'particle'");
  EXPECT_HAS(runtime_with("jitter: {decay: 1.5}\n"), "'jitter.decay' = 1.5 is outside [0, 1]");
  std::ofstream(rt) << "particles: 3\n";
  EXPECT_HAS(error_of([&] { read_runtime(rt); }), "missing key 'urdf'");
  std::ofstream(rt) << "particles: [1, 2\n";
  EXPECT_HAS(error_of([&] { read_runtime(rt); }), "not valid YAML");
  std::ofstream(sy) << "algorithm: gradient-descent\nurdf: x.urdf\n";
  EXPECT_HAS(error_of([&] { read_synth(sy); }), "synth.yaml: 'algorithm': unknown algorithm 'gradient-descent'");
  std::ofstream(sy) << "algorithm: nbp\nurdf: x.urdf\nmesh_tolerance_mm: -0.5\n";
  EXPECT_HAS(error_of([&] { read_synth(sy); }), "'mesh_tolerance_mm' = -0.5 is outside [0, 1000]");
  std::ofstream(sy) << "algorithm: nbp\nurdf: x.urdf\npixel_step: 0\n";
  EXPECT_HAS(error_of([&] { read_synth(sy); }), "'pixel_step' = 0 is outside [1, 8]");
  std::ofstream(sy) << "algorithm: nbp\nurdf: x.urdf\nraster_cores: 0\n";
  EXPECT_HAS(error_of([&] { read_synth(sy); }), "'raster_cores' = 0 is outside [1, 1024]");
  std::ofstream(sy) << "algorithm: nbp\nurdf: x.urdf\nreplicas:\n  a->b/belief_unary: 1.5\n";
  EXPECT_HAS(error_of([&] { read_synth(sy); }), "'replicas.a->b/belief_unary' must be a whole number");
  std::ofstream(sy) << "algorithm: nbp\nurdf: x.urdf\nreplicas: [1, 2]\n";
  EXPECT_HAS(error_of([&] { read_synth(sy); }), "'replicas' must be a map of stage name to count");
  // Number formats: widths and mode names as Vitis has them.
  const auto formats_with = [&](const std::string& f) {
    std::ofstream(sy) << "algorithm: nbp\nurdf: x.urdf\nnumber_formats:\n  pose: " << f << "\n";
    return error_of([&] { read_synth(sy); });
  };
  EXPECT_HAS(formats_with("ap_fixed<0,2>"), "'number_formats.pose' = 'ap_fixed<0,2>': the width W must be a whole number from 1 to 1024");
  EXPECT_HAS(formats_with("ap_fixed<16>"), "takes 2 to 5 arguments");
  EXPECT_HAS(formats_with("ap_fixed<16,4,AP_ROUND>"), "unknown quantisation mode 'AP_ROUND'");
  EXPECT_HAS(formats_with("ap_ufixed<12,2,AP_RND,AP_CLAMP>"), "unknown overflow mode 'AP_CLAMP'");
  EXPECT_HAS(formats_with("half"), "not a number format");
  std::ofstream(sy) << "algorithm: nbp\nurdf: x.urdf\nnumber_formats:\n  pose: ap_fixed<18, 6, AP_RND, AP_SAT>\n  weight: float\n";
  EXPECT_EQ(read_synth(sy).number_formats.at("pose"), "ap_fixed<18, 6, AP_RND, AP_SAT>");
  EXPECT_HAS(error_of([&] { read_synth(d / "none.yaml"); }), "none.yaml: no such file");
  fs::remove_all(d);
}

}  // namespace
}  // namespace mcpl::pose
