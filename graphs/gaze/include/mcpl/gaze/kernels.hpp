#pragma once
// The CPU side of the gaze region's kernels (graphs/gaze/kernels/mcpl/gaze/region.hpp): the
// noise reduction and the box generation run in the number type a run asks for, their inputs
// quantised to it and their outputs given back as doubles (exact: every value of these formats
// is a double). The pipeline's two processes call these; mcpl lower records what they saw.
#include <cstring>
#include <string>

#include "mcpl/gaze/region.hpp"

namespace mcpl::gaze {

// The numbers of the noise reduction and the proposals: double (the default), float, or the
// fixed-point format of the lowered design (kde_fixed_format()).
enum class KernelNumeric { double_, float_, fixed };
KernelNumeric parse_kernel_numeric(const std::string& s);  // std::invalid_argument naming the choices
std::string to_string(KernelNumeric n);
// ap_fixed<32,13>: 12 integer bits for a pixel of frames up to 2048 px (and the squares of the
// KDE's offsets clamped to 16 h), 19 fraction bits (2e-6 of a kernel's value).
const char* kde_fixed_format();

using KdeFixed = ap_fixed<32, 13>;
using hls_region::Config;
using hls_region::Estimate;
using hls_region::Points;
using hls_region::Proposals;
using hls_region::Result;

// Why the kernels cannot run this configuration in `n`, or "" when they can: in fixed point a
// frame side over 4095 px, a bandwidth under side / 4096 (an offset over h would overflow), a
// cluster radius of 64 px or more (its square would). The pipeline refuses these at build.
std::string kernel_problem(KernelNumeric n, double bandwidth_px, double cluster_radius_px, int width, int height);

// The configuration as the kernels see it in `n` (its numbers quantised), as doubles.
Config<double> kernel_config(KernelNumeric n, double bandwidth_px, double cluster_radius_px, bool reject, int width, int height);
// The points quantised to `n`, as doubles: what the kernels read.
Points<double> quantised(KernelNumeric n, const Points<double>& in);
// reduce_noise and propose in `n`, on quantised inputs (the two functions above).
Estimate<double> run_reduce_noise(KernelNumeric n, const Config<double>& c, const Points<double>& in);
Proposals run_propose(KernelNumeric n, const Config<double>& c, const Estimate<double>& e);

// A plain-data value with every byte set (padding zero), so that records compare bit for bit.
template <class T>
T zeroed() {
  T t;
  std::memset(static_cast<void*>(&t), 0, sizeof t);
  return t;
}

}  // namespace mcpl::gaze
