#pragma once
// Internal: the builders of the six tools (one file each) and what they share.
#include <Eigen/Geometry>

#include "mcpl/datagen/tools.hpp"

namespace mcpl::datagen::detail {

// Materials: name, colour and density (kg/m^3) of the solid the part is modelled as.
struct Material {
  const char* name;
  Eigen::Vector4d rgba;
  double density;
};

// Maps a mesh built about +z (revolve) onto +x: (x, y, z) -> (z, x, y), a rotation.
Eigen::Isometry3d z_to_x();

ToolPart make_part(std::string name, const Material& m, std::string frame, Mesh mesh);

Tool make_clamp();
Tool make_grey_pliers();
Tool make_red_pliers();
Tool make_longnose_pliers();
Tool make_screwdriver();
Tool make_flashlight();

}  // namespace mcpl::datagen::detail
