#pragma once
// Pinhole camera and a stand-in for a 2D detector (YOLO-style boxes, seed 001): the projected
// 3D box of each visible object, clipped to the image, with pixel noise; misses grow with
// occlusion (ray-cast visibility) and distance; false positives at random places. Boxes are
// written COCO-style (image_id = frame index).
//
//   p_detect = (1 - miss_probability) * visible^occlusion_exponent / (1 + (d / miss_distance)^4)
//
// The camera looks along the LiDAR x axis from `position` (LiDAR frame), turned by `rpy`.

#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/io/calibration.hpp"
#include "liotrack/io/object.hpp"
#include "liotrack/io/sensor_data.hpp"

namespace liotrack {

struct CameraConfig {
  bool enabled = true;
  int width = 1242;                  ///< px (KITTI image_02)
  int height = 375;                  ///< px
  double fx = 721.5377;              ///< px (KITTI P2)
  double fy = 721.5377;              ///< px
  double cx = 609.5593;              ///< px
  double cy = 172.854;               ///< px
  Vec3 position = Vec3(0.27, 0.0, -0.08);  ///< m, optical centre in the LiDAR frame
  Vec3 rpy = Vec3::Zero();           ///< deg, camera body rotation in the LiDAR frame (R = Rz Ry Rx)
  double pixel_noise = 2.0;          ///< px, 1-sigma per box edge
  double miss_probability = 0.05;    ///< misses of a fully visible, near object
  double miss_distance = 60.0;       ///< m, distance at which the detection probability halves
  double occlusion_exponent = 1.0;   ///< p_detect scales with visible^exponent
  double min_height = 12.0;          ///< px, smaller boxes are never detected
  double false_positives = 0.3;      ///< mean number per image (Poisson)

  template <class V>
  void fields(V& v) {
    v("enabled", enabled, "simulate the camera detector");
    v("width", width, "px");
    v("height", height, "px");
    v("fx", fx, "px, focal length x");
    v("fy", fy, "px, focal length y");
    v("cx", cx, "px, principal point x");
    v("cy", cy, "px, principal point y");
    v("position", position, "m, optical centre in the LiDAR frame");
    v("rpy", rpy, "deg, camera rotation in the LiDAR frame");
    v("pixel_noise", pixel_noise, "px, 1-sigma noise of each box edge");
    v("miss_probability", miss_probability, "miss rate of a near, fully visible object");
    v("miss_distance", miss_distance, "m, distance at which the detection probability halves");
    v("occlusion_exponent", occlusion_exponent, "detection probability ~ visible^exponent");
    v("min_height", min_height, "px, minimum box height");
    v("false_positives", false_positives, "mean false positives per image");
  }
  void validate() const;
};

/// COCO category (id, name) of an object class: person 1, bicycle 2, car 3, truck 8, boat 9;
/// buoy is not a COCO class and gets 100.
[[nodiscard]] std::pair<int, std::string> coco_category(ObjectClass cls);

/// What the camera could see of one object.
struct CameraTruth {
  int id = 0;
  ObjectClass cls = ObjectClass::Car;
  Box2 box;                  ///< px, projected 3D box clipped to the image
  double truncation = 0.0;   ///< 1 - clipped area / unclipped area
  double visible = 1.0;      ///< ray-cast visible fraction
  double distance = 0.0;     ///< m, camera to box centre
};

class CameraModel {
 public:
  explicit CameraModel(CameraConfig config);
  [[nodiscard]] const CameraConfig& config() const { return config_; }
  /// Intrinsics and extrinsics in the io format.
  [[nodiscard]] const Camera& camera() const { return camera_; }
  /// T_lidar_cam (camera optical frame: x right, y down, z forward).
  [[nodiscard]] SE3 T_lidar_cam() const { return camera_.T_cam_lidar.inverse(); }

  /// Projection of a LiDAR-frame box: (unclipped, clipped) image boxes, or nullopt when the
  /// box is behind the camera or outside the image.
  [[nodiscard]] std::optional<std::pair<Box2, Box2>> project(const Box3& box_lidar) const;

  /// Noisy detections of the truths plus false positives.
  [[nodiscard]] std::vector<Detection2D> detect(std::span<const CameraTruth> truths, int image_id,
                                                std::mt19937_64& rng) const;

 private:
  CameraConfig config_;
  Camera camera_;
};

}  // namespace liotrack
