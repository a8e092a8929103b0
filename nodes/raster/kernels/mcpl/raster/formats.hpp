#pragma once
// The number formats of the raster kernels, one type per role:
//   coord  : the mesh (part frame, metres), the pose and the vertices in the camera frame;
//   screen : projected vertices (pixels, and 1/z), edge functions and the interpolated depth;
//   depth  : the raster-core memory, the observation's depth and the inlier threshold (metres).
// The CPU runs in one floating-point type (UniformFormats<double> or <float>); a fixed-point run
// gives each role its own ap_fixed format (docs/numerics.md says which and why).
namespace mcpl {
namespace raster {

template <class S>
struct UniformFormats {
  typedef S coord;
  typedef S screen;
  typedef S depth;
};

template <class Coord, class Screen, class Depth>
struct Formats {
  typedef Coord coord;
  typedef Screen screen;
  typedef Depth depth;
};

}  // namespace raster
}  // namespace mcpl
