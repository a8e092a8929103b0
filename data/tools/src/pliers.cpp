// Pliers: two halves crossing at a pivot, each half a pinch (jaw and pivot boss, bare steel) and a
// handle (the arm behind the pivot with its coloured grip), rigidly joined. The halves meet in a
// lap joint: at the pivot each is half as thick, the fixed (_left) half on top (+z).
//
// Frames (the pliers lying jaws forward along +x, top face up +z): the pinches' frames are at the
// pivot, the handles' frames on the pivot line (y = 0) at the back edge of the boss. The _left half
// is the one whose handle is on the left (+y); its jaw crosses the pivot to the right (-y). The
// _right half is the same shape turned over (a half turn about x), and opens by turning about the
// pivot: the joint value is the angle between the jaws (0: closed).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "builders.hpp"

namespace mcpl::datagen::detail {

namespace {
constexpr double kPi = std::numbers::pi;

struct PliersSpec {
  const char* name;
  const char* description;
  double jaw_length;          // pivot to tip
  double boss_radius;
  double thickness, tip_thickness;
  double jaw_root_width, jaw_tip_width;  // one jaw, in the plane
  double taper_power;         // how the jaw narrows towards the tip (1: linearly)
  double tip_round;           // fillet radius at the tip
  double serr_from, serr_to;  // serrated gripping zone, as fractions of the jaw length
  double serr_pitch, serr_depth;
  double pipe_at, pipe_radius, pipe_depth;  // round pipe-grip notch (fraction of the jaw length; 0 depth: none)
  double cut_from, cut_to, cut_depth;       // wire-cutter relief near the pivot (m from the pivot)
  double handle_length;       // pivot to the handle's end
  double handle_width, handle_thickness;   // the grip's section (full widths)
  double handle_spread;       // the handle's centre line at its end (y)
  double handle_bow;          // extra outward bow at mid-length
  double grip_from;           // where the coloured grip starts (fraction of the handle)
  double rib_pitch, rib_depth;
  double opening;             // upper joint limit (rad)
  Material handle_material;
  Material pinch_material;
};

// The inner (gripping) face's recess below y = 0 at distance x from the pivot.
double jaw_recess(const PliersSpec& p, double x) {
  double g = 0;
  const double L = p.jaw_length;
  if (x >= p.serr_from * L && x <= p.serr_to * L) {
    const double ph = (x - p.serr_from * L) / p.serr_pitch;
    g += p.serr_depth * (1 - std::abs(2 * (ph - std::floor(ph)) - 1));
  }
  if (p.pipe_depth > 0) {
    const double d = (x - p.pipe_at * L) / p.pipe_radius;
    if (std::abs(d) < 1) g += p.pipe_depth * std::sqrt(1 - d * d);
  }
  if (p.cut_depth > 0 && x > p.cut_from && x < p.cut_to) g += p.cut_depth * std::sin(kPi * (x - p.cut_from) / (p.cut_to - p.cut_from));
  return g;
}

double jaw_width(const PliersSpec& p, double x) {
  const double R = p.boss_radius;
  if (x <= R) return p.jaw_root_width;
  const double f = std::pow((x - R) / (p.jaw_length - R), p.taper_power);
  return p.jaw_root_width + (p.jaw_tip_width - p.jaw_root_width) * f;
}

double jaw_thickness(const PliersSpec& p, double x) {
  const double R = p.boss_radius;
  if (x <= R) return p.thickness;
  return p.thickness + (p.tip_thickness - p.thickness) * (x - R) / (p.jaw_length - R);
}

// The pinch of the _left half in the pivot frame: the jaw on the right (y <= 0), the boss on top.
Mesh pinch(const PliersSpec& p) {
  const double R = p.boss_radius, L = p.jaw_length;
  const double x0 = 0.1 * R;
  // Sample the jaw finely enough to resolve every tooth, the pipe notch and the cutter.
  std::vector<double> xs;
  for (int i = 0; i <= 24; ++i) xs.push_back(x0 + (L - x0) * i / 24.0);
  for (double x = p.serr_from * L; x <= p.serr_to * L + 1e-12; x += p.serr_pitch / 2) xs.push_back(x);
  if (p.pipe_depth > 0)
    for (int i = -8; i <= 8; ++i) xs.push_back(p.pipe_at * L + p.pipe_radius * std::sin(kPi / 2 * i / 8.0));
  if (p.cut_depth > 0)
    for (int i = 0; i <= 6; ++i) xs.push_back(p.cut_from + (p.cut_to - p.cut_from) * i / 6.0);
  for (int i = 0; i <= 4; ++i) xs.push_back(R + 0.003 * i / 4.0);  // the lap joint's shoulder
  std::sort(xs.begin(), xs.end());
  std::vector<double> s;
  for (double x : xs) {
    const double v = std::clamp((x - x0) / (L - x0), 0.0, 1.0);
    if (s.empty() || v - s.back() > 1e-5) s.push_back(v);
  }
  s.back() = 1.0;

  SweepSpec j;
  j.path = [=](double t) { return Vec3(x0 + (L - x0) * t, 0, 0); };  // advancing +x: u = +y, v = +z
  j.shape = [&p, x0, L, R](double t) {
    const double x = x0 + (L - x0) * t;
    const double w = jaw_width(p, x), th = jaw_thickness(p, x);
    const double g = std::min(jaw_recess(p, x), w - 0.0012);
    const double zhi = th / 2, zlo = -th / 2 * smoothstep(R, R + 0.003, x);  // half thickness in the lap joint
    return SlabShape{(-w - g) / 2, (zlo + zhi) / 2, (w - g) / 2, (zhi - zlo) / 2};
  };
  j.s_values = s;
  j.n = 20;
  j.p = 8;          // the gripping face (+u) flat
  j.p_neg_u = 2.5;  // the outer edge round
  j.round_end = p.tip_round;
  Mesh m = sweep(j);

  const double top = p.thickness / 2 + 0.0003;  // the boss stands a little proud of the jaw
  m.append(revolve({{0, 0}, {R, 0}, {R, top - 0.0006}, {R - 0.0006, top}, {0, top}}, 40));
  const double rr = 0.36 * R;  // the rivet head
  m.append(revolve({{0, top - 0.0005}, {rr, top - 0.0005}, {rr, top + 0.0006}, {0.75 * rr, top + 0.0011}, {0, top + 0.0013}}, 24));
  return m;
}

// The handle of the _left half in the pivot frame: from inside the boss back along -x on the left.
Mesh handle(const PliersSpec& p) {
  const double R = p.boss_radius;
  const double x0 = 0.2 * R, x1 = -p.handle_length;
  const double root_half = 0.42 * R;  // half-width where the arm leaves the boss
  const auto x_of = [=](double t) { return x0 + (x1 - x0) * t; };
  const auto half_width = [&p, root_half](double t) {
    const double neck = root_half + (0.36 * p.handle_width - root_half) * smoothstep(0.0, 0.18, t);
    const double grip = p.handle_width / 2;
    return neck + (grip - neck) * smoothstep(p.grip_from - 0.06, p.grip_from + 0.04, t);
  };
  const auto centre_y = [&p, root_half](double t) {
    return root_half + (p.handle_spread - root_half) * std::pow(t, 0.8) + p.handle_bow * std::sin(kPi * t);
  };
  const double length = x0 - x1;
  std::vector<double> s = uniform(28);
  for (double l = p.grip_from * length; l < length; l += p.rib_pitch / 4) s.push_back(l / length);  // the ribs
  for (int i = 0; i <= 4; ++i) s.push_back((x0 - (-R - 0.004 * i / 4.0)) / length);             // the lap shoulder
  std::sort(s.begin(), s.end());
  std::vector<double> su;
  for (double v : s)
    if (v >= 0 && v <= 1 && (su.empty() || v - su.back() > 1e-5)) su.push_back(v);
  su.back() = 1.0;

  SweepSpec h;
  h.path = [=](double t) { return Vec3(x_of(t), centre_y(t), 0); };
  h.shape = [=, &p](double t) {
    const double x = x_of(t);
    const double grip = smoothstep(p.grip_from - 0.06, p.grip_from + 0.04, t);
    const double l = t * length - p.grip_from * length;
    const double rib = l > 0 ? p.rib_depth * 0.5 * (1 + std::cos(2 * kPi * l / p.rib_pitch)) * grip : 0.0;
    const double th = p.thickness + (p.handle_thickness - p.thickness) * grip;
    const double zhi = th / 2 + rib, zlo = -(th / 2 + rib) * smoothstep(-R, -R - 0.004, x);
    return SlabShape{0, (zlo + zhi) / 2, half_width(t) + rib, (zhi - zlo) / 2};
  };
  h.s_values = su;
  h.n = 20;
  h.p = 2.6;
  h.round_end = 0.006;
  Mesh m = sweep(h);
  // The arm must stay on its own side of the pivot line outside the lap joint.
  for (double t = 0; t <= 1.0; t += 0.01)
    if (x_of(t) < -R && centre_y(t) - half_width(t) - p.rib_depth < 0.0005)
      throw std::logic_error(std::string(p.name) + ": the handle crosses the pivot line");
  return m;
}

Tool make_pliers(const PliersSpec& p) {
  const std::string n = p.name;
  const double R = p.boss_radius;
  Eigen::Isometry3d to_handle_frame = Eigen::Isometry3d::Identity();
  to_handle_frame.translation() = Vec3(R, 0, 0);  // the handle frame sits at (-R, 0, 0) of the pivot frame
  const Mesh pm = pinch(p);
  Mesh hm = handle(p);
  hm.transform(to_handle_frame);

  Tool t;
  t.name = n;
  t.description = p.description;
  const std::string pivot = "the pivot, x along the closed jaws towards the tip, z the pivot axis";
  const std::string back = "on the pivot line at the back of the boss (-" + format_fixed(R * 1000, 1) + " mm from the pivot along x)";
  t.parts.push_back(make_part(n + "_pinch_left", p.pinch_material, pivot + "; the fixed half's jaw lies at -y", pm));
  t.parts.push_back(make_part(n + "_handle_left", p.handle_material, back + "; the handle lies at +y", hm));
  t.parts.push_back(make_part(n + "_pinch_right", p.pinch_material, pivot + " of the turned-over half", pm));
  t.parts.push_back(make_part(n + "_handle_right", p.handle_material, back + " of the turned-over half", hm));

  ToolJoint hl{n + "_handle_left_fixed", JointType::fixed, n + "_pinch_left", n + "_handle_left", {}, Vec3::UnitX(), 0, 0, 0, 0, ""};
  hl.origin.xyz = Vec3(-R, 0, 0);
  ToolJoint pv{n + "_pivot", JointType::revolute, n + "_pinch_left", n + "_pinch_right", {}, -Vec3::UnitZ(), 0, p.opening, 10, 2,
               "jaw opening angle (rad); the right half is the left one turned over about x"};
  pv.origin.rpy = Vec3(kPi, 0, 0);
  ToolJoint hr{n + "_handle_right_fixed", JointType::fixed, n + "_pinch_right", n + "_handle_right", {}, Vec3::UnitX(), 0, 0, 0, 0, ""};
  hr.origin.xyz = Vec3(-R, 0, 0);
  t.joints = {hl, pv, hr};
  return t;
}

const Material kJawSteel{"polished_steel", {0.72, 0.73, 0.75, 1.0}, 7850};
const Material kDarkSteel{"dark_steel", {0.45, 0.46, 0.48, 1.0}, 7850};
// Handles: a steel arm in a plastic grip, modelled as one solid of their mean density.
const Material kGreyGrip{"grey_grip", {0.46, 0.48, 0.51, 1.0}, 5200};
const Material kRedGrip{"red_grip", {0.80, 0.09, 0.08, 1.0}, 5200};
const Material kBlueGrip{"blue_grip", {0.10, 0.32, 0.72, 1.0}, 5200};
}  // namespace

Tool make_grey_pliers() {
  PliersSpec p{"grey_pliers",
               "slip-joint combination pliers, about 170 mm: tapered serrated jaws with a round pipe-grip notch, grey grips",
               0.040, 0.0115, 0.0095, 0.0060, 0.0100, 0.0050, 1.0, 0.0020,
               0.55, 0.97, 0.0016, 0.0005,
               0.40, 0.0042, 0.0028,
               0, 0, 0,
               0.128, 0.017, 0.013, 0.021, 0.003, 0.20, 0.008, 0.0004,
               0.50, kGreyGrip, kJawSteel};
  return make_pliers(p);
}

Tool make_red_pliers() {
  PliersSpec p{"red_pliers",
               "lineman's pliers, about 190 mm: broad square-nosed serrated jaws with a wire cutter by the pivot, red grips",
               0.042, 0.0135, 0.0115, 0.0085, 0.0120, 0.0095, 1.3, 0.0012,
               0.45, 0.97, 0.0018, 0.0006,
               0, 0, 0,
               0.0145, 0.0265, 0.0012,
               0.150, 0.019, 0.014, 0.024, 0.004, 0.18, 0.009, 0.0004,
               0.50, kRedGrip, kDarkSteel};
  return make_pliers(p);
}

Tool make_longnose_pliers() {
  PliersSpec p{"longnose_pliers",
               "long-nose (needle-nose) pliers, about 200 mm: long thin tapering jaws, a cutter by the pivot, blue grips",
               0.072, 0.0095, 0.0085, 0.0026, 0.0085, 0.0016, 0.9, 0.0010,
               0.45, 0.98, 0.0012, 0.0004,
               0, 0, 0,
               0.0105, 0.0195, 0.0008,
               0.125, 0.016, 0.012, 0.020, 0.003, 0.18, 0.007, 0.0003,
               0.45, kBlueGrip, kJawSteel};
  return make_pliers(p);
}

}  // namespace mcpl::datagen::detail
