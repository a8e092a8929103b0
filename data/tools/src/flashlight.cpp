// The flashlight: an aluminium body (the base: tail cap with its switch, knurled grip) and the
// head (the light: a flared reflector housing with cooling grooves, a bezel and a recessed lens),
// rigidly joined. Both frames are at the centre of the body's front end, x towards the lens.
#include <cmath>

#include "builders.hpp"

namespace mcpl::datagen::detail {

namespace {
const Material kBody{"black_anodised_aluminium", {0.08, 0.08, 0.09, 1.0}, 2700};
const Material kHead{"silver_aluminium", {0.74, 0.75, 0.77, 1.0}, 2700};

Mesh base() {
  const std::vector<ProfilePoint> prof{
      {0, -0.1370}, {0.0035, -0.1367}, {0.0055, -0.1359}, {0.0065, -0.1349}, {0.0068, -0.1340},  // the switch boot
      {0.0122, -0.1340}, {0.0130, -0.1332}, {0.0130, -0.1260}, {0.0124, -0.1255}, {0.0124, -0.1245},  // the tail cap
      {0.0130, -0.1240}, {0.0130, -0.1195}, {0.0125, -0.1185},                                         // and its groove
      {0.0125, -0.1125}, {0.0125, -0.1120}, {0.0125, -0.0900}, {0.0125, -0.0600}, {0.0125, -0.0305},  // the knurled grip
      {0.0125, -0.0300}, {0.0125, -0.0040}, {0.0118, -0.0030}, {0.0118, 0.0}};
  // Sixteen straight grooves along the grip.
  const auto knurl = [prof](std::size_t k, double theta) {
    const double z = prof[k].z;
    if (z < -0.1121 || z > -0.0304) return 1.0;
    return 1 - 0.035 * std::pow(0.5 + 0.5 * std::cos(16 * theta), 2);
  };
  Mesh m = revolve(prof, 64, knurl);
  m.transform(z_to_x());
  return m;
}

Mesh head() {
  std::vector<ProfilePoint> prof{{0.0135, -0.0040}, {0.0135, 0.0080}, {0.0140, 0.0100}, {0.0150, 0.0160}, {0.0165, 0.0220},
                                 {0.0180, 0.0280}, {0.0190, 0.0320}, {0.0196, 0.0340}, {0.0200, 0.0350}};
  for (int g = 0; g < 3; ++g) {  // cooling grooves round the bezel
    const double z = 0.0370 + 0.0035 * g;
    prof.push_back({0.0200, z});
    prof.push_back({0.0192, z + 0.0004});
    prof.push_back({0.0192, z + 0.0016});
    prof.push_back({0.0200, z + 0.0020});
  }
  for (const auto& p : std::vector<ProfilePoint>{{0.0200, 0.0490}, {0.0196, 0.0500}, {0.0178, 0.0500}, {0.0175, 0.0478},
                                                 {0.0150, 0.0476}, {0.0100, 0.0476}, {0.0050, 0.0476}, {0, 0.0477}})
    prof.push_back(p);
  Mesh m = revolve(prof, 64);
  m.transform(z_to_x());
  return m;
}
}  // namespace

Tool make_flashlight() {
  Tool t;
  t.name = "flashlight";
  t.description = "aluminium flashlight, 187 mm: a 25 mm knurled body with a tail switch and a 40 mm head with a recessed lens";
  const std::string frame = "centre of the body's front end, x along the axis towards the lens";
  t.parts.push_back(make_part("flashlight_base", kBody, frame, base()));
  t.parts.push_back(make_part("flashlight_light", kHead, frame, head()));
  t.joints = {{"flashlight_light_fixed", JointType::fixed, "flashlight_base", "flashlight_light", {}, Vec3::UnitX(), 0, 0, 0, 0, ""}};
  return t;
}

}  // namespace mcpl::datagen::detail
