#pragma once
// Whether a triangle mesh is closed: what back-face culling needs (raster_core.hpp) and what
// simplification must keep (model/simplify).
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace mcpl::geometry {

// Whether a mesh is closed and consistently oriented: every undirected edge is shared by exactly
// two triangles, which run along it in opposite directions. Triangles with a repeated index fail.
inline bool is_closed_mesh(std::span<const std::array<std::uint32_t, 3>> triangles) {
  if (triangles.empty()) return false;
  std::vector<std::uint64_t> directed;  // (from << 32) | to, one per triangle side
  directed.reserve(triangles.size() * 3);
  for (const auto& tri : triangles)
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t from = tri[static_cast<std::size_t>(i)], to = tri[static_cast<std::size_t>((i + 1) % 3)];
      if (from == to) return false;
      directed.push_back((static_cast<std::uint64_t>(from) << 32) | to);
    }
  std::sort(directed.begin(), directed.end());
  // Each directed edge once (a repeat is two triangles running the same way, or more than two on
  // the edge), and its reverse present (then, with the reverse also unique, exactly two).
  for (std::size_t i = 0; i < directed.size(); ++i) {
    if (i + 1 < directed.size() && directed[i + 1] == directed[i]) return false;
    const std::uint64_t reverse = (directed[i] << 32) | (directed[i] >> 32);
    if (!std::binary_search(directed.begin(), directed.end(), reverse)) return false;
  }
  return true;
}

}  // namespace mcpl::geometry
