#pragma once
// Oriented 3D boxes (x, y, z, l, w, h, yaw) and axis-aligned 2D image boxes.
//
// A Box3 lives in a frame the caller names (LiDAR, world, ...). Its centre is the geometric
// centre, l is along the box x axis (heading), w along y, h along z; yaw rotates the box about
// the frame's z axis. This is the LiDAR-frame convention of the KITTI devkit after conversion
// from camera-rect (bottom centre, rotation_y); see docs/frames.md.

#include <array>

#include "liotrack/geometry/se3.hpp"

namespace liotrack {

struct Box3 {
  Vec3 center = Vec3::Zero();  ///< m, geometric centre
  Vec3 size = Vec3::Ones();    ///< m, (l, w, h) along the box axes
  double yaw = 0.0;            ///< rad, about the frame's z axis

  [[nodiscard]] double length() const { return size.x(); }
  [[nodiscard]] double width() const { return size.y(); }
  [[nodiscard]] double height() const { return size.z(); }
  [[nodiscard]] double volume() const { return size.prod(); }

  /// T_frame_box: box axes and centre in the box's frame.
  [[nodiscard]] SE3 pose() const { return SE3::from_xyz_yaw(center, yaw); }
  static Box3 from_pose(const SE3& T_frame_box, const Vec3& size);

  /// The box expressed in another frame: T_other_frame * box. Roll and pitch of the transform
  /// are dropped (boxes stay upright); the heading follows the rotated x axis (its azimuth;
  /// 0 if the transform turns the box x axis vertical). Exact round trip only for transforms
  /// that rotate about z.
  [[nodiscard]] Box3 transformed(const SE3& T_other_frame) const;

  /// The 8 corners: bottom face (z = -h/2) counter-clockwise from (+l/2, +w/2), then the top face.
  [[nodiscard]] std::array<Vec3, 8> corners() const;

  /// Whether p lies inside the box grown by `margin` (m) on every side (negative shrinks).
  [[nodiscard]] bool contains(const Vec3& p, double margin = 0.0) const;

  /// The same box with yaw + pi, wrapped to (-pi, pi] (identical as a set of points).
  [[nodiscard]] Box3 flipped() const;
};

/// Axis-aligned image box in pixels: (x1, y1) top-left, (x2, y2) bottom-right, x2 >= x1.
struct Box2 {
  double x1 = 0.0;
  double y1 = 0.0;
  double x2 = 0.0;
  double y2 = 0.0;

  [[nodiscard]] double width() const { return x2 - x1; }
  [[nodiscard]] double height() const { return y2 - y1; }
  [[nodiscard]] double area() const { return width() > 0 && height() > 0 ? width() * height() : 0.0; }
  [[nodiscard]] bool empty() const { return !(x2 > x1 && y2 > y1); }
  /// From COCO's [x, y, width, height].
  static Box2 from_xywh(double x, double y, double w, double h) { return {x, y, x + w, y + h}; }
  /// Intersection with the image [0, width] x [0, height]; a box outside the image becomes
  /// empty(). Throws std::invalid_argument unless both image sizes are positive.
  [[nodiscard]] Box2 clipped(double image_width, double image_height) const;
};

}  // namespace liotrack
