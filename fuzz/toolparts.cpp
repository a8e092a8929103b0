// A ToolParts frame's annotations (ROOT/annotations/ID_poses.yaml, hand-edited YAML) through
// read_toolparts, beside a depth image of the harness's.
#include "mcpl/scene/toolparts.hpp"
#include "scene_files.hpp"

namespace mcpl::fuzz {
int toolparts(const std::uint8_t* data, std::size_t size) {
  static const bool ready = [] {
    write_depth_png(scratch() / "toolparts/images/test/fuzz_0000000000_depth.png");
    return true;
  }();
  (void)ready;
  const auto poses = write_input("toolparts/annotations/fuzz_0000000000_poses.yaml", data, size);
  return guarded("toolparts", [&] { (void)scene::read_toolparts(poses); });
}
}  // namespace mcpl::fuzz
MCPL_FUZZ_TARGET(mcpl::fuzz::toolparts)
