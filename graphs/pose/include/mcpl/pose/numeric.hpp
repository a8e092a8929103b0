#pragma once
// The estimators in a number format (`mcpl run --numeric`): double (the graph and the fused
// loop), float, or fixed point in the paper's formats (synth.yaml's number_formats). See
// src/numeric.cpp and docs/lowering.md.
#include <map>
#include <string>

#include "mcpl/pose/estimator.hpp"
#include "mcpl/pose/region_types.hpp"

namespace mcpl::pose {

enum class Numeric { double_, float_, fixed };
Numeric parse_numeric(const std::string& s);  // ConfigError naming the value
inline const char* to_string(Numeric n) { return n == Numeric::double_ ? "double" : n == Numeric::float_ ? "float" : "fixed"; }

// The fused loop with every number in `numeric`'s formats. Fixed point takes the design's
// number_formats, which must be those this build instantiates (fixed_formats()); a ConfigError
// names the role that is not. In double it is the fused loop's result bit for bit.
EstimateResult estimate_numeric(const Problem& p, Numeric numeric, int threads, const Progress& progress = {}, const IterationTap& tap = {});

// The fixed-point formats this build runs, per role (pose, weight, coord, screen, depth), and a
// design's (its number_formats over these defaults; coord follows pose unless named).
const std::map<std::string, std::string>& fixed_formats();
std::map<std::string, std::string> design_formats(const Problem& p);
// ConfigError naming the role when the design's formats are not fixed_formats().
void check_fixed_formats(const Problem& p);

// The host's configuration of a unary unit and of a stream's pairwise cores, in double.
hls_region::UnaryConfig<UniformNumbers<double>> unary_config(const raster::UnarySetup& s);
hls_region::PairwiseConfig<UniformNumbers<double>> pairwise_config(const Problem& p, std::size_t stream);

}  // namespace mcpl::pose
