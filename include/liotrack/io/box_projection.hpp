#pragma once
// The image box of a 3D box: the bounding rectangle of its projection, clipped to the image.

#include <optional>

#include "liotrack/geometry/box.hpp"
#include "liotrack/io/calibration.hpp"

namespace liotrack {

/// Projects the 8 corners of `box_lidar` (LiDAR frame) through camera.T_cam_lidar and
/// camera.P and returns their bounding rectangle clipped to [0, width] x [0, height].
/// Corners behind the camera are not dropped: the box edges are clipped at the plane where
/// the projective depth (third row of P times the point) equals `near_plane` (m), and the
/// points where edges cross it take their place, so a box that extends behind the camera
/// still gets the image region it covers. nullopt when the whole box is behind the near plane
/// or its projection misses the image.
std::optional<Box2> project_box(const Box3& box_lidar, const Camera& camera, double near_plane = 0.1);

}  // namespace liotrack
