// The bar clamp (a one-handed "quick-grip" clamp): a flat steel bar, a jaw fixed at its front end,
// a jaw that slides along it, and the pistol-grip handle behind the sliding jaw.
//
// Frames (x along the bar towards the fixed jaw, y along the jaws, which hang towards -y, z out of
// the clamp's plane): the bar's frame is its centre; each jaw's frame is the centre of its pad face
// on the bar's axis; the handle's frame is the centre of the sliding jaw's back face. The sliding
// joint's value is the jaw opening, the distance between the two pad faces.
#include <cmath>
#include <numbers>

#include "builders.hpp"

namespace mcpl::datagen::detail {

namespace {
constexpr double kBarLength = 0.300, kBarHeight = 0.019, kBarThickness = 0.0065;
constexpr double kTopJawAt = 0.122;      // the fixed jaw's pad face, in the bar frame
constexpr double kSlidingJawDepth = 0.026;  // the sliding jaw's thickness along the bar
constexpr double kOpeningMin = 0.06, kOpeningMax = 0.20;

const Material kSteel{"bright_steel", {0.62, 0.64, 0.66, 1.0}, 7850};
const Material kJawNylon{"black_nylon", {0.12, 0.12, 0.13, 1.0}, 1150};
const Material kHandleNylon{"yellow_nylon", {0.96, 0.74, 0.08, 1.0}, 1150};

Mesh bar() {
  SweepSpec s;
  s.path = [](double t) { return Vec3(-kBarLength / 2 + kBarLength * t, 0, 0); };
  s.shape = [](double) { return SlabShape{0, 0, kBarHeight / 2, kBarThickness / 2}; };
  s.s_values = uniform(14);
  s.n = 24;
  s.p = 8;
  s.round_start = s.round_end = 0.0015;
  return sweep(s);
}

// A jaw hanging from y_top down to y_tip, its pad face at x = 0 (the pad region sits 4 mm proud
// of the body above it), its body on the side `side` (+1: +x, -1: -x) of the face.
Mesh jaw(double side, double depth_top, double depth_tip) {
  constexpr double y_top = 0.022, y_tip = -0.090;
  SweepSpec s;
  s.path = [](double t) { return Vec3(0, y_top + (y_tip - y_top) * t, 0); };  // advancing -y: u = +x, v = +z
  s.shape = [=](double t) {
    const double y = y_top + (y_tip - y_top) * t;
    const double pad = 1 - smoothstep(-0.034, -0.026, y);  // 1 on the pad, 0 above it
    const double face = 0.004 * (1 - pad);
    const double back = depth_tip + (depth_top - depth_tip) * smoothstep(-0.060, -0.005, y);
    const double x0 = side > 0 ? face : -back, x1 = side > 0 ? back : -face;
    return SlabShape{(x0 + x1) / 2, 0, (x1 - x0) / 2, 0.012 + 0.004 * pad};
  };
  s.s_values = uniform(26);
  s.n = 32;
  s.p = 5;
  s.round_start = s.round_end = 0.006;
  return sweep(s);
}

// The handle: a housing around the bar behind the sliding jaw, a pistol grip with finger grooves
// leaning back from it, and a trigger in front of the grip.
Mesh handle() {
  constexpr double y_top = 0.024, y_end = -0.125;
  const auto y_of = [](double t) { return y_top + (y_end - y_top) * t; };
  const auto x_of = [](double y) { return -0.021 - 0.009 * smoothstep(-0.030, -0.050, y) - 0.016 * smoothstep(-0.040, -0.125, y); };
  SweepSpec g;
  g.path = [=](double t) {
    const double y = y_of(t);
    return Vec3(x_of(y), y, 0);
  };
  g.shape = [=](double t) {
    const double y = y_of(t);
    const double grip = smoothstep(-0.030, -0.052, y);
    const double a = 0.021 + (0.015 - 0.021) * grip, b = 0.017 + (0.0135 - 0.017) * grip;
    // Three finger grooves on the front (+u, towards the jaw) of the grip.
    double groove = 0;
    if (y < -0.052 && y > -0.118) groove = 0.0018 * std::pow(std::sin(std::numbers::pi * (y + 0.052) / 0.022), 2);
    return SlabShape{-groove / 2, 0, a - groove / 2, b};
  };
  g.s_values = uniform(44);
  g.n = 32;
  g.p = 3;
  g.round_start = 0.005;
  g.round_end = 0.010;
  Mesh m = sweep(g);

  SweepSpec tr;  // the trigger, from inside the housing down in front of the grip
  tr.path = [](double t) { return Vec3(-0.008 + 0.003 * t, -0.026 - 0.072 * t, 0); };
  tr.shape = [](double t) { return SlabShape{0, 0, 0.0045 - 0.001 * t, 0.0055}; };
  tr.s_values = uniform(10);
  tr.n = 20;
  tr.p = 3;
  tr.round_end = 0.004;
  m.append(sweep(tr));
  return m;
}
}  // namespace

Tool make_clamp() {
  Tool t;
  t.name = "clamp";
  t.description = "one-handed bar clamp: a 300 mm flat steel bar, a fixed and a sliding jaw with 90 mm deep jaws, "
                  "a pistol-grip handle; jaw opening 60-200 mm";
  t.parts.push_back(make_part("clamp_bar", kSteel, "centre of the bar; x along the bar towards the fixed jaw", bar()));
  t.parts.push_back(make_part("clamp_top_clamp", kJawNylon, "centre of the pad face on the bar axis; the jaw hangs towards -y",
                              jaw(+1, 0.036, 0.024)));
  t.parts.push_back(make_part("clamp_bottom_clamp", kJawNylon,
                              "centre of the pad face on the bar axis, facing the fixed jaw (+x)",
                              jaw(-1, kSlidingJawDepth, 0.020)));
  t.parts.push_back(make_part("clamp_handle", kHandleNylon, "centre of the sliding jaw's back face on the bar axis", handle()));

  ToolJoint top{"clamp_top_clamp_fixed", JointType::fixed, "clamp_bar", "clamp_top_clamp", {}, Vec3::UnitX(), 0, 0, 0, 0, ""};
  top.origin.xyz = Vec3(kTopJawAt, 0, 0);
  ToolJoint slide{"clamp_slide", JointType::prismatic, "clamp_bar", "clamp_bottom_clamp", {}, -Vec3::UnitX(),
                  kOpeningMin, kOpeningMax, 200, 0.2, "jaw opening: distance between the pad faces (m)"};
  slide.origin.xyz = Vec3(kTopJawAt, 0, 0);
  ToolJoint hdl{"clamp_handle_fixed", JointType::fixed, "clamp_bottom_clamp", "clamp_handle", {}, Vec3::UnitX(), 0, 0, 0, 0, ""};
  hdl.origin.xyz = Vec3(-kSlidingJawDepth, 0, 0);
  t.joints = {top, slide, hdl};
  return t;
}

}  // namespace mcpl::datagen::detail
