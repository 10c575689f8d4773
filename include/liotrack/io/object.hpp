#pragma once
// Objects in a frame: labelled ground truth, detections and tracker output share one type.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "liotrack/geometry/box.hpp"

namespace liotrack {

/// Object classes of KITTI plus the maritime ones.
enum class ObjectClass : std::uint8_t {
  Unknown,
  Car,
  Van,
  Truck,
  Pedestrian,
  PersonSitting,
  Cyclist,
  Tram,
  Misc,
  DontCare,
  Boat,
  Buoy,
  /// "Person": how KITTI's tracking label files spell a sitting person (the object
  /// benchmark's Person_sitting). TrackEval takes it as Pedestrian's distractor; the devkit
  /// does not load it (docs/metrics.md).
  Person,
};

/// KITTI spelling ("Car", "Person_sitting", "DontCare", ...); "Unknown" for Unknown.
std::string_view to_string(ObjectClass c);
/// Inverse of to_string(); nullopt for an unknown name.
std::optional<ObjectClass> class_from_string(std::string_view name);

/// One object in one frame.
struct Object3D {
  int frame = 0;                 ///< frame index in its sequence
  int id = -1;                   ///< track id; -1 when it has none (a detection)
  ObjectClass cls = ObjectClass::Unknown;
  Box3 box;                      ///< in the frame named by the owner (LiDAR unless stated)
  double score = 1.0;            ///< detector or track confidence; higher is better
  std::optional<Box2> image_box; ///< pixels in the (left colour) camera image, when known
  Vec3 velocity = Vec3::Zero();  ///< m/s, in the same frame as `box` (tracks only)
  // KITTI label attributes (kept so that labels round-trip and evaluation can filter):
  double truncation = 0.0;       ///< 0 (fully visible) .. 1 (leaving the image)
  int occlusion = 0;             ///< 0 visible, 1 partly, 2 largely occluded, 3 unknown
  double alpha = 0.0;            ///< rad, observation angle in the camera
};

}  // namespace liotrack
