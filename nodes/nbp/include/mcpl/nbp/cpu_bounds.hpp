#pragma once
// The static sizes of the NBP kernels as the CPU instantiates them. A loop of a kernel exits at
// the real size, so on the CPU the bounds are only limits: the most particles of a message and
// the most incoming messages of a node the CPU accepts. (An HLS build instantiates the same
// kernels with the design's own sizes: `mcpl lower`.)
namespace mcpl::nbp {

inline constexpr int kCpuMaxParticles = 1 << 24;
inline constexpr int kCpuMaxMessages = 64;

}  // namespace mcpl::nbp
