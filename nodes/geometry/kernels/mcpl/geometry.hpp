#pragma once
// The geometry kernels of mcpl: SE(3) poses and unit dual quaternions, templated on the number
// type (float, double, later the HLS build's fixed<W,I>), with no heap, no exceptions and loops
// of fixed length. Conventions are stated in quat.hpp and dual_quat.hpp and in docs/geometry.md:
// Hamilton quaternions (w, x, y, z); q = q_r + eps q_d with q_d = 0.5 t q_r; products compose
// right to left (a * b applies b first). Eigen interop is apart, in mcpl/geometry/eigen.hpp.
#include "mcpl/geometry/math.hpp"
#include "mcpl/geometry/linalg.hpp"
#include "mcpl/geometry/quat.hpp"
#include "mcpl/geometry/dual_quat.hpp"
#include "mcpl/geometry/pose.hpp"
#include "mcpl/geometry/random.hpp"
