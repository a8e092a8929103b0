// A CMU Panoptic body3DScene file (the known skeletons `mcpl hpe eval` scores against).
#include "harness.hpp"
#include "mcpl/hpe/truth.hpp"

namespace mcpl::fuzz {
int panoptic_bodies(const std::uint8_t* data, std::size_t size) {
  const auto file = write_input("body3DScene.json", data, size);
  return guarded("panoptic_bodies", [&] { (void)hpe::read_panoptic_bodies(file); });
}
}  // namespace mcpl::fuzz
MCPL_FUZZ_TARGET(mcpl::fuzz::panoptic_bodies)
