#pragma once
// A small, exact binary STL writer: an 80-byte header, a little-endian uint32 triangle count, then
// per triangle the unit normal and the three vertices as little-endian float32 and a zero uint16.
// The bytes depend only on the mesh and the header, so the same mesh always gives the same file.
#include <filesystem>
#include <string>
#include <string_view>

#include "mcpl/datagen/mesh.hpp"

namespace mcpl::datagen {

inline constexpr std::size_t kStlHeaderBytes = 80;
inline constexpr std::size_t kStlTriangleBytes = 50;

// The file's bytes. The header is cut or zero-padded to 80 bytes and must not start with "solid"
// (readers would take the file for ASCII STL). Throws on a degenerate triangle (its normal is
// undefined) or a non-finite coordinate.
std::string stl_bytes(const Mesh& m, std::string_view header);

// Writes bytes to a file, creating its folder; throws with the path on failure.
void write_bytes(const std::filesystem::path& path, std::string_view bytes);

}  // namespace mcpl::datagen
