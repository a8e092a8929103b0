#pragma once
// A full-image depth renderer: z-buffered depth, a label per pixel (which part is visible), and
// the cosine between the surface normal and the viewing ray (the depth-camera noise model needs
// grazing angles). Built on rasterize_triangle; used for ground truth by the scene generator
// and as the reference the raster core is tested against.
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "mcpl/raster/rasterizer.hpp"

namespace mcpl::raster {

using Triangle = std::array<std::uint32_t, 3>;

class DepthRenderer {
 public:
  static constexpr std::uint16_t kNoLabel = 0;

  DepthRenderer(int width, int height, const Intrinsics<double>& k, double near = 0.05)
      : width_(width), height_(height), k_(k), near_(near),
        depth_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0.0f),
        label_(depth_.size(), kNoLabel),
        cosine_(depth_.size(), 0.0f) {}

  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  const Intrinsics<double>& intrinsics() const noexcept { return k_; }

  void clear() {
    std::fill(depth_.begin(), depth_.end(), 0.0f);
    std::fill(label_.begin(), label_.end(), kNoLabel);
    std::fill(cosine_.begin(), cosine_.end(), 0.0f);
  }

  // Draws a mesh (vertices in its own frame) at camera_T_mesh; the nearest surface wins.
  // Returns the number of pixels the mesh won at the time it was drawn.
  std::uint64_t draw(std::span<const Eigen::Vector3f> vertices, std::span<const Triangle> triangles,
                     const Eigen::Isometry3d& camera_T_mesh, std::uint16_t label) {
    const Eigen::Matrix3d r = camera_T_mesh.linear();
    const Eigen::Vector3d t = camera_T_mesh.translation();
    const Window whole{0, 0, width_, height_};
    std::uint64_t won = 0;
    for (const Triangle& tri : triangles) {
      Vertex3<double> v[3];
      Eigen::Vector3d p[3];
      for (int i = 0; i < 3; ++i) {
        p[i] = r * vertices[tri[static_cast<std::size_t>(i)]].cast<double>() + t;
        v[i] = {p[i].x(), p[i].y(), p[i].z()};
      }
      Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
      const double len = n.norm();
      if (!(len > 0)) continue;
      n /= len;
      rasterize_triangle(k_, whole, v, near_, [&](int u, int vv, double z) {
        const std::size_t i = static_cast<std::size_t>(vv) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(u);
        const float zf = static_cast<float>(z);
        if (depth_[i] == 0.0f || zf < depth_[i]) {
          depth_[i] = zf;
          label_[i] = label;
          // Viewing ray through the pixel.
          const Eigen::Vector3d ray((u - k_.cx) / k_.fx, (vv - k_.cy) / k_.fy, 1.0);
          cosine_[i] = static_cast<float>(std::abs(n.dot(ray.normalized())));
          ++won;
        }
      });
    }
    return won;
  }

  // Metres, 0 where no surface was drawn; row-major, width x height.
  const std::vector<float>& depth() const noexcept { return depth_; }
  const std::vector<std::uint16_t>& labels() const noexcept { return label_; }
  // |cos| of the angle between the surface normal and the viewing ray (1: facing the camera).
  const std::vector<float>& cosines() const noexcept { return cosine_; }

 private:
  int width_, height_;
  Intrinsics<double> k_;
  double near_;
  std::vector<float> depth_;
  std::vector<std::uint16_t> label_;
  std::vector<float> cosine_;
};

}  // namespace mcpl::raster
