#pragma once
// The viewing pyramid of a 2D detection box (seed 001, Sec. IV-B and IV-B3): four planes
// through the camera's optical centre and the box edges, plus near and far depth limits.
//
// With P = [M | p4] and a camera-frame point X, pixel u = (P0 . X~) / (P2 . X~), where Pi is row
// i of P and X~ = [X; 1]. For depth P2 . X~ > 0:
//   u >= x1  <=>  (P0 - x1 P2) . X~ >= 0,     u <= x2  <=>  (x2 P2 - P0) . X~ >= 0,
// and likewise for v with P1. Each is a plane through the optical centre (P C~ = 0). A point is
// inside when all four hold and near <= d <= far, where d = (P2 . X~) / |M row 2| is the depth
// along the optical axis (the camera z for P = K [I | t], e.g. KITTI's P2). The planes are
// mapped into the LiDAR frame once (pi_lidar = T_cam_lidar^T pi_cam), so a sweep is tested
// without transforming or projecting its points. Points on a plane count as inside (closed frustum).

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/io/calibration.hpp"

namespace liotrack {

using Vec4 = Eigen::Vector4d;

struct FrustumConfig {
  double inflate_px = 0.0;     ///< px, grows every edge of the box
  double inflate_ratio = 0.0;  ///< fraction of the box width/height added to each side
  double near = 0.5;           ///< m, minimum camera depth
  double far = 80.0;           ///< m, maximum camera depth
  bool clip_to_image = true;   ///< clip the (inflated) box to the image before building planes

  template <class V>
  void fields(V& v) {
    v("inflate_px", inflate_px, "px, margin added to every edge of a 2D box");
    v("inflate_ratio", inflate_ratio, "fraction of the box size added to each side");
    v("near", near, "m, minimum depth in the camera frame");
    v("far", far, "m, maximum depth in the camera frame");
    v("clip_to_image", clip_to_image, "clip the inflated box to the image");
  }
  void validate() const;
};

class Frustum {
 public:
  /// The pyramid of `box` (pixels) for `camera`. Throws std::invalid_argument for an empty box
  /// (after inflation and clipping) or a non-finite one.
  Frustum(const Box2& box, const Camera& camera, const FrustumConfig& config = {});

  /// Membership of a camera-frame point.
  [[nodiscard]] bool contains_cam(const Vec3& p_cam) const;
  /// Membership of a LiDAR-frame point (planes mapped through camera.T_cam_lidar).
  [[nodiscard]] bool contains_lidar(const Vec3& p_lidar) const;

  /// The box the planes pass through (after inflation and clipping).
  [[nodiscard]] const Box2& box() const { return box_; }
  /// Planes in the camera frame (near, left, right, far, top, bottom); inside means >= 0.
  [[nodiscard]] const std::array<Vec4, 6>& planes_cam() const { return planes_cam_; }
  [[nodiscard]] const std::array<Vec4, 6>& planes_lidar() const { return planes_lidar_; }

 private:
  friend class FrustumSet;
  Frustum();  // contains nothing: every plane is 0 . X + (-1) >= 0
  void build(const Box2& box, const Camera& camera, double near, double far);

  Box2 box_;
  std::array<Vec4, 6> planes_cam_;
  std::array<Vec4, 6> planes_lidar_;
};

/// The frustums of the boxes of one image, selected together. With G = P [R | t]_cam_lidar
/// (LiDAR points to homogeneous pixels), a point is first tested on its depth
/// d = G2 . X~ / |M row 2| (near <= d <= far: one dot product rejects everything behind the
/// camera); only then are its pixel (u, v) = (G0 . X~, G1 . X~) / (G2 . X~) computed and
/// compared with the union of the boxes and, through a column index over u, with the boxes
/// of its column. For positive depth this is the four-plane test of Frustum (the planes are
/// exactly u = x1, u = x2, v = y1, v = y2), evaluated once per point instead of once per box.
class FrustumSet {
 public:
  FrustumSet() = default;
  /// One frustum per box; boxes that are empty after inflation and clipping, or non-finite,
  /// get an empty frustum (valid(i) false) that contains nothing.
  FrustumSet(std::span<const Box2> boxes, const Camera& camera, const FrustumConfig& config = {});

  [[nodiscard]] std::size_t size() const { return frustums_.size(); }
  [[nodiscard]] bool valid(std::size_t i) const { return valid_[i] != 0; }
  [[nodiscard]] const Frustum& operator[](std::size_t i) const { return frustums_[i]; }

  /// For each box, the indices (increasing) of the LiDAR-frame points inside its frustum. A
  /// point may belong to several. Non-finite points are never inside.
  [[nodiscard]] std::vector<std::vector<std::uint32_t>> select(std::span<const Vec3> points_lidar) const;

 private:
  std::vector<Frustum> frustums_;
  std::vector<char> valid_;
  Eigen::Matrix<double, 3, 4> G_ = Eigen::Matrix<double, 3, 4>::Zero();  // P T_cam_lidar
  double w_near_ = 0.0;  // near and far as values of G2 . X~
  double w_far_ = 0.0;
  Box2 union_;
  double col_scale_ = 0.0;                            // columns per pixel
  std::vector<std::vector<std::uint32_t>> columns_;   // boxes overlapping each column
};

}  // namespace liotrack
