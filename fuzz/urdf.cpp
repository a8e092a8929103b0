// URDF text through our pre-pass and urdfdom, and the model built from it (meshes not loaded:
// fuzz_mesh reads those).
#include "harness.hpp"
#include "mcpl/model/model.hpp"

namespace mcpl::fuzz {
int urdf(const std::uint8_t* data, std::size_t size) {
  return guarded("urdf", [&] {
    model::LoadOptions o;
    o.load_meshes = false;
    (void)model::parse_urdf(std::string(reinterpret_cast<const char*>(data), size), scratch() / "robot.urdf", o);
  });
}
}  // namespace mcpl::fuzz
MCPL_FUZZ_TARGET(mcpl::fuzz::urdf)
