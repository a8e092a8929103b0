// Mesh files through assimp and our checks: the first byte picks the format (STL, OBJ, PLY), the
// rest is the file.
#include "harness.hpp"
#include "mcpl/model/mesh.hpp"

namespace mcpl::fuzz {
int mesh(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kinds[] = {"part.stl", "part.obj", "part.ply"};
  const auto file = write_input(kinds[data[0] % 3], data + 1, size - 1);
  return guarded("mesh", [&] { (void)model::load_mesh(file); });
}
}  // namespace mcpl::fuzz
MCPL_FUZZ_TARGET(mcpl::fuzz::mesh)
