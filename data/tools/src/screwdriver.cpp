// The screwdriver: a fluted handle and a tip (a hexagonal shaft that flattens into a flat blade),
// rigidly joined. Both frames are at the centre of the handle's front face, x along the shaft
// towards the blade.
#include <cmath>
#include <numbers>

#include "builders.hpp"

namespace mcpl::datagen::detail {

namespace {
constexpr double kPi = std::numbers::pi;
const Material kHandle{"blue_acetate", {0.10, 0.30, 0.80, 1.0}, 1300};
const Material kChrome{"chrome_vanadium", {0.80, 0.81, 0.83, 1.0}, 7850};

Mesh handle() {
  std::vector<ProfilePoint> prof{{0, -0.100}};
  for (int k = 1; k <= 6; ++k) {  // the domed back end
    const double phi = kPi / 2 * k / 6;
    prof.push_back({0.0135 * std::sin(phi), -0.100 + 0.0065 * (1 - std::cos(phi))});
  }
  for (const auto& p : std::vector<ProfilePoint>{{0.0139, -0.0915}, {0.0141, -0.088}, {0.0143, -0.080}, {0.0145, -0.070},
                                                 {0.0145, -0.060}, {0.0143, -0.050}, {0.0140, -0.040}, {0.0137, -0.032},
                                                 {0.0130, -0.025}, {0.0114, -0.019}, {0.0101, -0.0145}, {0.0095, -0.0120},
                                                 {0.0080, -0.0105}, {0.0068, -0.0095}, {0.0068, -0.0020}, {0.0063, -0.0004},
                                                 {0.0060, 0.0}})
    prof.push_back(p);
  // Six flutes along the grip, fading out at the dome and at the taper.
  const auto flutes = [prof](std::size_t k, double theta) {
    const double z = prof[k].z;
    const double depth = 0.10 * smoothstep(-0.097, -0.088, z) * (1 - smoothstep(-0.034, -0.022, z));
    return 1 - depth * std::pow(0.5 + 0.5 * std::cos(6 * theta), 3);
  };
  Mesh m = revolve(prof, 72, flutes);
  m.transform(z_to_x());
  return m;
}

Mesh tip() {
  constexpr int n = 48;  // a multiple of 6: the hexagon's corners are sampled exactly
  const std::vector<double> xs{-0.015, -0.005, 0.010, 0.030, 0.050, 0.070, 0.086, 0.089, 0.092, 0.0945, 0.0965, 0.098, 0.0993, 0.100};
  std::vector<Ring> rings;
  for (double x : xs) {
    const double blade = smoothstep(0.086, 0.100, x);
    const Section s = polar_section(n, [blade](double th) {
      return (1 - blade) * polygon_radius(th, 6, 0.003) + blade * superellipse_radius(th, 0.0031, 0.0004, 8);
    });
    rings.push_back(place(s, {Vec3(x, 0, 0), Vec3::UnitY(), Vec3::UnitZ()}));
  }
  return tube(rings);
}
}  // namespace

Tool make_screwdriver() {
  Tool t;
  t.name = "screwdriver";
  t.description = "flat-blade screwdriver, 200 mm: a 100 mm fluted handle, 29 mm across, and a 6 mm hexagonal shaft with a 6 mm blade";
  const std::string frame = "centre of the handle's front face, x along the shaft towards the blade";
  t.parts.push_back(make_part("screwdriver_handle", kHandle, frame, handle()));
  t.parts.push_back(make_part("screwdriver_tip", kChrome, frame, tip()));
  t.joints = {{"screwdriver_tip_fixed", JointType::fixed, "screwdriver_handle", "screwdriver_tip", {}, Vec3::UnitX(), 0, 0, 0, 0, ""}};
  return t;
}

}  // namespace mcpl::datagen::detail
