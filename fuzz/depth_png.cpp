// A depth image (PNG, through OpenCV's decoder and our checks of its type and size) as image 0
// of a BOP scene whose camera file is the harness's.
#include "mcpl/scene/bop.hpp"
#include "scene_files.hpp"

namespace mcpl::fuzz {
int depth_png(const std::uint8_t* data, std::size_t size) {
  const auto dir = scratch() / "depth_png/000000";
  static const bool ready = [&] {
    write_text(dir / "scene_camera.json", bop_camera_json());
    return true;
  }();
  (void)ready;
  (void)write_input("depth_png/000000/depth/000000.png", data, size);
  return guarded("depth_png", [&] { (void)scene::read_bop(dir, 0); });
}
}  // namespace mcpl::fuzz
MCPL_FUZZ_TARGET(mcpl::fuzz::depth_png)
