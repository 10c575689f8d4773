#pragma once
// KITTI tracking labels (training/label_02/SSSS.txt), one object a line, space-separated:
//
//   frame track_id type truncated occluded alpha x1 y1 x2 y2 h w l x y z rotation_y [score]
//
// type: Car Van Truck Pedestrian Person_sitting Cyclist Tram Misc DontCare; (x1, y1, x2, y2)
// the box in image_02 pixels; h w l in m; (x, y, z) the bottom centre of the box in rectified
// camera coordinates (x right, y down, z forward), m; rotation_y about the camera y axis, rad
// (0: the box length along camera x). DontCare regions have track_id -1 and placeholder 3D values.
//
// Conversion to Object3D (LiDAR frame, geometric centre, yaw about LiDAR z; docs/frames.md):
//   centre_rect  = (x, y - h/2, z)                       (y points down)
//   centre_lidar = T_rect_lidar^-1 * centre_rect         (T_rect_lidar = camera.T_cam_lidar)
//   yaw          = heading of R_lidar_rect * (cos ry, 0, -sin ry) in the LiDAR x-y plane
// which is yaw = -rotation_y - pi/2 up to the small rotation of the calibration. The inverse
// (object_to_kitti_label) solves for the rotation_y whose heading maps onto yaw exactly, so a
// label goes there and back to within rounding.

#include <filesystem>
#include <optional>
#include <vector>

#include "liotrack/io/calibration.hpp"
#include "liotrack/io/object.hpp"

namespace liotrack {

struct KittiLabel {
  int frame = 0;
  int track_id = -1;
  ObjectClass type = ObjectClass::Unknown;
  double truncated = 0.0;  ///< 0..1 (tracking labels: 0, 1, 2 = degree of truncation)
  int occluded = 0;        ///< 0 visible, 1 partly, 2 largely occluded, 3 unknown
  double alpha = -10.0;    ///< rad, observation angle; -10 when unknown
  Box2 bbox{-1.0, -1.0, -1.0, -1.0};  ///< px; (-1, -1, -1, -1) when the object has no image box
  double h = 0.0;          ///< m
  double w = 0.0;          ///< m
  double l = 0.0;          ///< m
  Vec3 location = Vec3::Zero();  ///< m, bottom centre, rectified camera frame
  double rotation_y = 0.0;       ///< rad
  std::optional<double> score;   ///< tracker output / detections only
};

/// Every line of a label file (blank lines skipped). Wrong column count (17 or 18), an unknown
/// type or a value that is not a finite number is an InputError naming the line and field.
std::vector<KittiLabel> read_kitti_labels(const std::filesystem::path& path);

/// Writes labels in the same layout; values read back exactly (shortest round-trip notation).
void write_kitti_labels(const std::filesystem::path& path, const std::vector<KittiLabel>& labels);

/// Label -> object in the LiDAR frame (`camera.T_cam_lidar` is the rectified camera's pose).
/// image_box = bbox; score = label score or 1; a DontCare label keeps cls DontCare and its image
/// box, with a zero-size box at the origin.
Object3D kitti_label_to_object(const KittiLabel& label, const Camera& camera);
/// Same through a Calibration; std::invalid_argument when it has no camera.
Object3D kitti_label_to_object(const KittiLabel& label, const Calibration& calib);

/// Object in the LiDAR frame -> label: location and rotation_y inverted exactly from the box,
/// alpha = rotation_y - atan2(x, z) wrapped to (-pi, pi], bbox = project_box() of the box
/// ((-1, -1, -1, -1) when it is behind the camera or outside the image). DontCare objects are
/// written with the KITTI placeholders (truncated = occluded = -1, alpha = -10, h w l = -1000,
/// x y z = -10 -1 -1, rotation_y = -1) and their image_box. The score is kept when `with_score`.
KittiLabel object_to_kitti_label(const Object3D& object, const Camera& camera, bool with_score = false);
KittiLabel object_to_kitti_label(const Object3D& object, const Calibration& calib, bool with_score = false);

/// The labels of one file as objects, grouped by frame: result[f] holds the objects of frame f
/// (size: max frame + 1, or `num_frames` when larger).
std::vector<std::vector<Object3D>> kitti_labels_by_frame(const std::vector<KittiLabel>& labels,
                                                         const Camera& camera, std::size_t num_frames = 0);

}  // namespace liotrack
