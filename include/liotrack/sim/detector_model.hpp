#pragma once
// A stand-in for a LiDAR 3D detector (CenterPoint / PointRCNN): ground-truth boxes with
// Gaussian position, size and yaw noise; a heading flipped by 180 degrees with probability
// flip_probability, and persistently for a fraction of the parked cars (their flip state is a
// two-state Markov chain with a mean run of persistent_flip_run frames: the confusion of
// seed 000, Fig. 5); misses rising with distance and occlusion; false positives; scores on
// the scale of the KITTI PointRCNN detections (about -1 to 13, higher is better).
//
//   p_detect = (1 - miss_probability) * visible^occlusion_exponent / (1 + (d / miss_distance)^4)
//
// Detected classes follow the KITTI detectors: Car (also vans and trucks), Pedestrian,
// Cyclist, and Boat / Buoy for the harbour.

#include <optional>
#include <random>
#include <span>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/io/object.hpp"

namespace liotrack {

struct DetectorConfig {
  bool enabled = true;
  double max_range = 70.0;            ///< m, nothing is detected beyond
  double position_noise = 0.15;       ///< m, 1-sigma along the LiDAR x and y axes
  double height_noise = 0.05;         ///< m, 1-sigma of the box centre height
  double size_noise = 0.05;           ///< relative 1-sigma of l, w, h
  double yaw_noise = 2.0;             ///< deg, 1-sigma
  double flip_probability = 0.05;     ///< per detection (objects without a persistent flip)
  double persistent_flip_fraction = 0.3;  ///< of the parked cars
  double persistent_flip_run = 20.0;  ///< frames, mean run of the flipped / unflipped state
  double miss_probability = 0.03;     ///< of a near, fully visible object
  double miss_distance = 50.0;        ///< m, distance at which the detection probability halves
  double occlusion_exponent = 1.5;    ///< p_detect ~ visible^exponent
  double false_positives = 0.5;       ///< mean number per frame (Poisson)
  double score_mean = 8.0;            ///< of a fully visible true positive
  double score_std = 1.5;
  double false_positive_score = 1.0;  ///< mean score of a false positive

  template <class V>
  void fields(V& v) {
    v("enabled", enabled, "simulate 3D detections");
    v("max_range", max_range, "m, detection range");
    v("position_noise", position_noise, "m, 1-sigma x/y noise");
    v("height_noise", height_noise, "m, 1-sigma z noise");
    v("size_noise", size_noise, "relative 1-sigma size noise");
    v("yaw_noise", yaw_noise, "deg, 1-sigma yaw noise");
    v("flip_probability", flip_probability, "probability of a 180-degree heading flip");
    v("persistent_flip_fraction", persistent_flip_fraction, "fraction of parked cars with persistent flips");
    v("persistent_flip_run", persistent_flip_run, "frames, mean run of a persistent flip state");
    v("miss_probability", miss_probability, "miss rate of a near, fully visible object");
    v("miss_distance", miss_distance, "m, distance at which the detection probability halves");
    v("occlusion_exponent", occlusion_exponent, "detection probability ~ visible^exponent");
    v("false_positives", false_positives, "mean false positives per frame");
    v("score_mean", score_mean, "mean score of a visible true positive");
    v("score_std", score_std, "score 1-sigma");
    v("false_positive_score", false_positive_score, "mean score of a false positive");
  }
  void validate() const;
};

/// One object as the detector sees it.
struct DetectorTruth {
  int id = 0;
  ObjectClass cls = ObjectClass::Car;
  Box3 box;                       ///< LiDAR frame
  double distance = 0.0;          ///< m
  double visible = 1.0;           ///< ray-cast visible fraction
  std::optional<bool> persistent_flip;  ///< state of a persistently confused object
};

class DetectorModel {
 public:
  explicit DetectorModel(DetectorConfig config);
  [[nodiscard]] const DetectorConfig& config() const { return config_; }

  /// The class a KITTI-style detector reports, or nullopt if it does not detect the class.
  [[nodiscard]] static std::optional<ObjectClass> detected_class(ObjectClass cls);

  /// Detections (id = -1) of the truths plus false positives of `fp_classes` on the ground
  /// plane z = ground_z (LiDAR frame).
  [[nodiscard]] std::vector<Object3D> detect(std::span<const DetectorTruth> truths, int frame,
                                             std::span<const ObjectClass> fp_classes, double ground_z,
                                             std::mt19937_64& rng) const;

  /// Next state of a persistent flip chain.
  [[nodiscard]] bool next_flip_state(bool flipped, std::mt19937_64& rng) const;

 private:
  DetectorConfig config_;
};

/// Typical (l, w, h) of a class (m).
[[nodiscard]] Vec3 typical_size(ObjectClass cls);

}  // namespace liotrack
