#include "liotrack/detection/object_classifier.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

namespace liotrack {

namespace {

bool finite_nonneg(double v) { return std::isfinite(v) && v >= 0.0; }

void validate_rule(const ClassRule& r, const std::string& name) {
  try {
    r.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(name + "." + e.field(), e.reason());
  }
}

}  // namespace

void ClassRule::validate() const {
  require(finite_nonneg(min_length), "min_length", "must be finite and >= 0");
  require(std::isfinite(max_length) && max_length >= min_length, "max_length", "must be finite and >= min_length");
  require(std::isfinite(max_width) && max_width > 0.0, "max_width", "must be finite and > 0");
  require(finite_nonneg(min_height), "min_height", "must be finite and >= 0");
  require(std::isfinite(max_height) && max_height >= min_height, "max_height", "must be finite and >= min_height");
  require(std::isfinite(max_clearance), "max_clearance", "must be finite");
  require(min_points >= 1, "min_points", "must be >= 1");
  require(typical_size.allFinite() && (typical_size.array() > 0.0).all(), "typical_size", "must be finite and > 0");
  require(finite_nonneg(complete_length), "complete_length", "must be finite and >= 0");
  require(finite_nonneg(complete_width), "complete_width", "must be finite and >= 0");
  require(finite_nonneg(face_width), "face_width", "must be finite and >= 0");
}

void ClassifierConfig::validate() const {
  validate_rule(car, "car");
  validate_rule(pedestrian, "pedestrian");
  validate_rule(cyclist, "cyclist");
  validate_rule(boat, "boat");
  require(std::isfinite(water_level), "water_level", "must be finite");
}

Classification classify(const ClusterShape& shape, const ClassifierConfig& config, const Vec2& sensor_xy) {
  const std::array<std::pair<const ClassRule*, ObjectClass>, 4> rules{{
      {&config.car, ObjectClass::Car},
      {&config.pedestrian, ObjectClass::Pedestrian},
      {&config.cyclist, ObjectClass::Cyclist},
      {&config.boat, ObjectClass::Boat},
  }};
  Classification best;
  best.box = visible_box(shape);
  for (const auto& [rule, cls] : rules) {
    if (!rule->enabled) continue;
    const double surface_z = rule->surface == Surface::Ground ? shape.ground_z : config.water_level;
    const double h = shape.top_z - surface_z;
    const double l = shape.rect.length;
    const double w = shape.rect.width;
    const bool accept = l >= rule->min_length && l <= rule->max_length && w <= rule->max_width &&
                        h >= rule->min_height && h <= rule->max_height &&
                        shape.bottom_z - surface_z <= rule->max_clearance && shape.num_points >= rule->min_points;
    if (!accept) continue;
    ClusterShape on_surface = shape;
    on_surface.ground_z = surface_z;
    const Box3 box = complete_box(on_surface, rule->prior(), sensor_xy);
    // Visible extents along the completed box's axes.
    const bool turned = std::abs(angle_diff_mod_pi(box.yaw, shape.rect.heading)) > 0.25 * std::numbers::pi;
    const double l_vis = turned ? w : l;
    const double w_vis = turned ? l : w;
    const Vec3& t = rule->typical_size;
    const double dh = (h - t.z()) / (0.25 * t.z());
    const double score = std::exp(-0.5 * dh * dh) *
                         0.5 * (std::min(1.0, l_vis / t.x()) + std::min(1.0, w_vis / t.y())) *
                         std::min(1.0, static_cast<double>(shape.num_points) / (3.0 * static_cast<double>(rule->min_points)));
    if (score > best.score) {
      best.cls = cls;
      best.score = score;
      best.box = box;
    }
  }
  return best;
}

}  // namespace liotrack
