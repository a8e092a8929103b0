// Every kernel header of nodes/*/kernels/ (all_kernels.hpp, written by CMake from the folders),
// compiled as an HLS front end sees it: -std=c++14 -fno-exceptions -fno-rtti -pedantic. Then
// the raster core and the unary likelihood run at static sizes on a RasterCoreMemory, in
// double, float and fixed point, on a cube in front of the camera, and the counts are checked
// against what the geometry says and against each other. Returns 1 on the first wrong result.
#include <stdio.h>

#include "cxx14_checks.hpp"

#include "all_kernels.hpp"

int check_geometry();  // geometry_cxx14.cpp
int check_nbp();       // nbp_cxx14.cpp
int check_proposal();  // nbp_cxx14.cpp

namespace {

int failures = 0;
void expect(bool ok, const char* what) { mcpl_cxx14::expect(failures, ok, what); }

struct Tri {
  uint32_t v[3];
  const uint32_t& operator[](int i) const { return v[i]; }
};

// A cube of side 2h centred on the origin, outward-oriented (counter-clockwise from outside).
const double h = 0.025;
const double cube_v[8][3] = {{-h, -h, -h}, {h, -h, -h}, {h, h, -h}, {-h, h, -h}, {-h, -h, h}, {h, -h, h}, {h, h, h}, {-h, h, h}};
const Tri cube_t[12] = {{{0, 2, 1}}, {{0, 3, 2}}, {{4, 5, 6}}, {{4, 6, 7}}, {{0, 1, 5}}, {{0, 5, 4}},
                        {{3, 6, 2}}, {{3, 7, 6}}, {{0, 4, 7}}, {{0, 7, 3}}, {{1, 2, 6}}, {{1, 6, 5}}};

const int kW = 64, kMaxV = 8, kMaxT = 12;
const int kImgW = 160, kImgH = 120;
const double kFront = 0.5 - h;  // depth of the face towards the camera

template <class F>
mcpl::raster::RasterCounts run_cube(mcpl::raster::Faces faces) {
  using namespace mcpl::raster;
  typedef typename F::coord C;
  typedef typename F::depth D;
  static Vertex3<C> vertices[kMaxV];
  for (int i = 0; i < kMaxV; ++i) {
    vertices[i].x = mcpl::numeric::lit<C>(cube_v[i][0]);
    vertices[i].y = mcpl::numeric::lit<C>(cube_v[i][1]);
    vertices[i].z = mcpl::numeric::lit<C>(cube_v[i][2]);
  }
  // The observation: a wall at the depth of the cube's front face, labelled as the part in a
  // rectangle that covers the cube's projection, empty (no reading) in the first rows.
  static D observed[kImgW * kImgH];
  static uint16_t labels[kImgW * kImgH];
  for (int v = 0; v < kImgH; ++v)
    for (int u = 0; u < kImgW; ++u) {
      observed[v * kImgW + u] = mcpl::numeric::lit<D>(v < 50 ? 0.0 : kFront);
      labels[v * kImgW + u] = (u >= 55 && u < 125 && v >= 20 && v < 95) ? 3 : 0;
    }
  RasterCoreConfig<F> cfg;
  cfg.camera.fx = mcpl::numeric::lit<typename F::screen>(500.0);
  cfg.camera.fy = cfg.camera.fx;
  cfg.camera.cx = mcpl::numeric::lit<typename F::screen>(80.0);
  cfg.camera.cy = mcpl::numeric::lit<typename F::screen>(60.0);
  cfg.image_width = kImgW;
  cfg.image_height = kImgH;
  cfg.window = kW;
  cfg.vertices = kMaxV;
  cfg.triangles = kMaxT;
  cfg.centre.x = cfg.centre.y = cfg.centre.z = mcpl::numeric::zero<C>();
  cfg.label = 3;
  cfg.has_labels = true;
  cfg.threshold = mcpl::numeric::lit<D>(0.01);
  cfg.near = mcpl::numeric::lit<C>(0.05);
  cfg.faces = faces;
  RasterPose<C> pose;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) pose.r[i][j] = mcpl::numeric::lit<C>(i == j ? 1.0 : 0.0);
  pose.t[0] = mcpl::numeric::lit<C>(0.01);
  pose.t[1] = mcpl::numeric::lit<C>(-0.005);
  pose.t[2] = mcpl::numeric::lit<C>(0.5);
  static RasterCoreMemory<F, kW, kMaxV, kMaxT> mem;  // zero-initialised once, kept between particles as a core keeps it
  return raster_core_kernel<F, kW, kMaxV, kMaxT>(cfg, pose, vertices, cube_t, observed, labels, mem);
}

bool near_count(uint32_t a, uint32_t b, double rel) {
  const double d = static_cast<double>(a) - static_cast<double>(b);
  return (d < 0 ? -d : d) <= rel * static_cast<double>(b) + 1.0;
}

}  // namespace

int main() {
  using namespace mcpl::raster;
  typedef UniformFormats<double> Dbl;
  typedef UniformFormats<float> Flt;
  // Fixed point: the paper's 16-bit poses and 12-bit depth, a wide screen format (edge functions
  // of a 640-pixel image need 20 integer bits; 1/area needs the fraction bits).
  typedef Formats<ap_fixed<16, 4, AP_RND, AP_SAT>, ap_fixed<48, 20>, ap_ufixed<12, 2, AP_RND, AP_SAT> > Fix;

  const RasterCounts d = run_cube<Dbl>(Faces::both);
  // The front face spans 0.05 m at 0.475 m: 52.6 px a side, minus the first 50 rows for the
  // readings; the window is 64 px, so the whole cube is inside it.
  const double side = 500.0 * 2 * h / kFront;
  expect(near_count(d.rendered, static_cast<uint32_t>(side * side), 0.05), "double: rendered pixels of the cube's face");
  expect(d.missing > 0 && d.inliers + d.missing == d.rendered, "double: every pixel with a reading is an inlier");
  expect(d.overlap == d.rendered && d.overlap_inliers == d.inliers, "double: the labelled rectangle covers the cube");
  expect(d.fragments > d.rendered, "double: both windings drawn, back faces overdrawn");

  const RasterCounts front = run_cube<Dbl>(Faces::front);
  expect(front.rendered == d.rendered && front.inliers == d.inliers && front.fragments < d.fragments, "front faces only: the same counts, less work");

  const RasterCounts f = run_cube<Flt>(Faces::both);
  expect(near_count(f.rendered, d.rendered, 0.01) && near_count(f.inliers, d.inliers, 0.01), "float against double");

  const RasterCounts x = run_cube<Fix>(Faces::both);
  expect(near_count(x.rendered, d.rendered, 0.03), "fixed point: rendered pixels against double");
  expect(near_count(x.inliers, d.inliers, 0.03) && x.inliers + x.missing == x.rendered, "fixed point: inliers against double");

  // The unary likelihood in each weight type: the same terms, to the type's precision.
  UnaryParamsOf<double> pd;
  const UnaryTermsOf<double> ud = unary_terms(d, d.rendered, pd);
  const UnaryTermsOf<float> uf = unary_terms(d, d.rendered, convert_params<float>(pd));
  typedef ap_fixed<32, 8, AP_RND, AP_SAT> Wx;
  const UnaryTermsOf<Wx> ux = unary_terms(d, d.rendered, convert_params<Wx>(pd));
  expect(ud.iou > 0.99 && ud.depth_share == static_cast<double>(d.overlap_inliers) / (d.overlap - d.overlap_missing), "double unary terms");
  const double ef = static_cast<double>(uf.phi) - ud.phi, ex = ux.phi.to_double() - ud.phi;
  expect((ef < 0 ? -ef : ef) < 1e-6 && (ex < 0 ? -ex : ex) < 1e-4, "float and fixed unary likelihood against double");

  failures += check_geometry();
  failures += check_nbp();
  failures += check_proposal();

  if (failures == 0)
    printf("ok: every kernel compiles as C++14 without exceptions or RTTI; raster core %u/%u/%u pixels (double/float/fixed); geometry and NBP kernels in fixed point against double\n", d.rendered, f.rendered,
           x.rendered);
  return failures ? 1 : 0;
}
