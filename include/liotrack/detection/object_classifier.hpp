#pragma once
// Class and score of a cluster from its size, shape and point count: one rule per class
// (Car, Pedestrian, Cyclist, Boat), all thresholds in ClassifierConfig.
//
// A rule accepts a cluster when its visible rectangle (length >= width) lies within
// [min_length, max_length] x [0, max_width], its top is min_height..max_height above the
// surface, its lowest point at most max_clearance above it (objects stand on the ground or
// float), and it has at least min_points points. The surface is the local ground under the
// cluster (Surface::Ground), or the water plane z = water_level of the working frame
// (Surface::Water: boats 4-15 m long on water; the ground segmentation has no plane there).
// Among the accepting rules the highest score wins; no rule: Unknown, with the visible box.
//
//   score = exp(-0.5 ((h - h_typ) / (0.25 h_typ))^2)                        height
//         * 0.5 (min(1, l_vis / l_typ) + min(1, w_vis / w_typ))              how much was seen
//         * min(1, n / (3 min_points))                                       support
// in (0, 1], l_vis, w_vis along the completed box's axes (box_fitting.hpp, complete_box).

#include <cstddef>

#include "liotrack/core/config.hpp"
#include "liotrack/detection/box_fitting.hpp"
#include "liotrack/io/object.hpp"

namespace liotrack {

enum class Surface : std::uint8_t { Ground, Water };
inline constexpr EnumNames<Surface, 2> kSurfaceNames{{{Surface::Ground, "ground"}, {Surface::Water, "water"}}};

struct ClassRule {
  bool enabled = true;
  double min_length = 1.0;     ///< m, shortest visible long side
  double max_length = 6.2;     ///< m, longest visible long side
  double max_width = 2.6;      ///< m, widest visible short side
  double min_height = 1.2;     ///< m, lowest top above the surface
  double max_height = 1.9;     ///< m, highest top above the surface
  double max_clearance = 0.8;  ///< m, highest lowest point above the surface
  std::size_t min_points = 15; ///< points in the cluster
  Surface surface = Surface::Ground;
  Vec3 typical_size = Vec3(4.2, 1.75, 1.5);  ///< m, (l, w, h) for completion and score
  double complete_length = 3.4;  ///< m, a visible length below this becomes the typical length
  double complete_width = 1.45;  ///< m, a visible width below this becomes the typical width
  double face_width = 2.2;       ///< m, a thin face up to this long, seen head-on, is a width

  template <class V>
  void fields(V& v) {
    v("enabled", enabled, "report this class");
    v("min_length", min_length, "m, shortest visible long side");
    v("max_length", max_length, "m, longest visible long side");
    v("max_width", max_width, "m, widest visible short side");
    v("min_height", min_height, "m, lowest top above the surface");
    v("max_height", max_height, "m, highest top above the surface");
    v("max_clearance", max_clearance, "m, highest lowest point above the surface");
    v("min_points", min_points, "points in the cluster");
    v("surface", surface, "ground|water", kSurfaceNames);
    v("typical_size", typical_size, "m, (l, w, h) for completion and score");
    v("complete_length", complete_length, "m, shorter visible lengths become typical");
    v("complete_width", complete_width, "m, narrower visible widths become typical");
    v("face_width", face_width, "m, a head-on thin face up to this long is a width");
  }
  /// Throws ConfigError naming the field (without the rule's prefix).
  void validate() const;
  [[nodiscard]] BoxPrior prior() const { return {typical_size, complete_length, complete_width, face_width}; }
};

struct ClassifierConfig {
  ClassRule car;
  ClassRule pedestrian{true, 0.2, 1.2, 1.0, 1.1, 2.1, 0.5, 8, Surface::Ground, Vec3(0.7, 0.6, 1.75), 0.3, 0.3, 1.0};
  ClassRule cyclist{true, 1.1, 2.2, 1.0, 1.2, 2.1, 0.5, 10, Surface::Ground, Vec3(1.8, 0.6, 1.75), 1.5, 0.4, 0.9};
  ClassRule boat{false, 3.0, 15.5, 6.0, 0.6, 5.0, 1.0, 10, Surface::Water, Vec3(8.0, 3.0, 2.5), 4.0, 1.8, 5.0};
  double water_level = -2.0;   ///< m, z of the water surface in the working frame (Surface::Water rules)

  template <class V>
  void fields(V& v) {
    v("car", car, "Car rule");
    v("pedestrian", pedestrian, "Pedestrian rule");
    v("cyclist", cyclist, "Cyclist rule");
    v("boat", boat, "Boat rule (harbour)");
    v("water_level", water_level, "m, z of the water in the working frame");
  }
  /// Throws ConfigError naming the field (e.g. "car.max_length").
  void validate() const;
};

struct Classification {
  ObjectClass cls = ObjectClass::Unknown;
  double score = 0.0;  ///< (0, 1] for a class, 0 for Unknown
  Box3 box;            ///< completed box (Unknown: the visible box)
};

/// The best accepting rule for the shape, seen from sensor_xy.
[[nodiscard]] Classification classify(const ClusterShape& shape, const ClassifierConfig& config,
                                      const Vec2& sensor_xy = Vec2::Zero());

}  // namespace liotrack
