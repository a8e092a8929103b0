// A BOP scene's JSON files through read_bop: the input is scene_camera.json, then, after a NUL
// byte (which JSON text cannot hold), scene_gt.json (none without the NUL); image 0, beside a
// depth image of the harness's.
#include <algorithm>

#include "mcpl/scene/bop.hpp"
#include "scene_files.hpp"

namespace mcpl::fuzz {
int bop(const std::uint8_t* data, std::size_t size) {
  const auto dir = scratch() / "bop/000000";
  static const bool ready = [&] {
    write_depth_png(dir / "depth/000000.png");
    return true;
  }();
  (void)ready;
  const std::uint8_t* nul = std::find(data, data + size, std::uint8_t{0});
  (void)write_input("bop/000000/scene_camera.json", data, static_cast<std::size_t>(nul - data));
  std::error_code ec;
  if (nul == data + size) std::filesystem::remove(dir / "scene_gt.json", ec);
  else (void)write_input("bop/000000/scene_gt.json", nul + 1, static_cast<std::size_t>(data + size - nul - 1));
  return guarded("bop", [&] { (void)scene::read_bop(dir, 0); });
}
}  // namespace mcpl::fuzz
MCPL_FUZZ_TARGET(mcpl::fuzz::bop)
