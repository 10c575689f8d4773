#include "liotrack/tracking/tracker_config.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace liotrack {

namespace {

void check(bool ok, const std::string& field, const char* what) {
  if (!ok) throw ConfigError(field, what);
}

bool finite_positive(double x) { return std::isfinite(x) && x > 0.0; }

// Re-throws a nested config's error with the path of the field ("car.eskf.sigma_velocity").
template <class F>
void nested(const std::string& prefix, F&& validate) {
  try {
    validate();
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    const std::string head = e.field() + ": ";
    throw ConfigError(prefix + e.field(), what.rfind(head, 0) == 0 ? what.substr(head.size()) : what);
  }
}

}  // namespace

void ClassTrackingConfig::validate(const char* prefix) const {
  const std::string p = *prefix ? std::string(prefix) + "." : std::string();
  check(min_hits >= 1, p + "min_hits", "must be >= 1");
  check(max_age >= 1, p + "max_age", "must be >= 1");
  check(tentative_max_age >= 1, p + "tentative_max_age", "must be >= 1");
  check(finite_positive(max_center_distance), p + "max_center_distance", "must be finite and > 0");
  check(finite_positive(ndd_gate), p + "ndd_gate", "must be finite and > 0");
  check(finite_positive(mahalanobis_gate), p + "mahalanobis_gate", "must be finite and > 0");
  check(std::isfinite(fast_speed_enter) && fast_speed_enter >= 0.0, p + "fast_speed_enter",
        "must be finite and >= 0");
  check(std::isfinite(fast_speed_exit) && fast_speed_exit >= 0.0 && fast_speed_exit <= fast_speed_enter,
        p + "fast_speed_exit", "must be in [0, fast_speed_enter]");
  check(std::isfinite(heading_flip_speed) && heading_flip_speed >= 0.0, p + "heading_flip_speed",
        "must be finite and >= 0");
  check(heading_flip_frames >= 1, p + "heading_flip_frames", "must be >= 1");
  check(finite_positive(size_obs_sigma), p + "size_obs_sigma", "must be finite and > 0");
  check(std::isfinite(size_process_sigma) && size_process_sigma >= 0.0, p + "size_process_sigma",
        "must be finite and >= 0");
  check(std::isfinite(giou_gate) && giou_gate >= -1.0 && giou_gate <= 1.0, p + "giou_gate",
        "must be in [-1, 1]");
  check(finite_positive(distance_gate), p + "distance_gate", "must be finite and > 0");
  check(std::isfinite(high_score), p + "high_score", "must be finite");
  check(std::isfinite(low_score), p + "low_score", "must be finite");
  check(std::isfinite(report_score), p + "report_score", "must be finite");
  check(motion_updates >= 0, p + "motion_updates", "must be >= 0");
  check(std::isfinite(motion_displacement) && motion_displacement >= 0.0, p + "motion_displacement",
        "must be finite and >= 0");
  check(std::isfinite(motion_speed) && motion_speed >= 0.0, p + "motion_speed", "must be finite and >= 0");
  check(motion_window >= 1, p + "motion_window", "must be >= 1");
  check(std::isfinite(motion_consistency) && motion_consistency >= 0.0, p + "motion_consistency",
        "must be finite and >= 0");
  nested(p + "eskf.", [&] { eskf.validate(); });
}

ClassTrackingConfig default_car_config() { return {}; }

ClassTrackingConfig default_pedestrian_config() {
  ClassTrackingConfig c;
  c.max_center_distance = 2.5;
  c.heading_flip_speed = 1.0;
  c.size_obs_sigma = 0.15;
  c.eskf.sigma_velocity = Vec3(0.3, 0.3, 0.1);
  c.eskf.sigma_acceleration = Vec3(1.5, 1.5, 0.3);
  c.eskf.initial_sigma_velocity = Vec3(2.5, 2.5, 0.3);
  c.eskf.obs_sigma_position = Vec3(0.2, 0.2, 0.2);
  c.eskf.obs_sigma_rotation = Vec3(0.03, 0.03, 0.3);
  return c;
}

ClassTrackingConfig default_cyclist_config() {
  ClassTrackingConfig c;
  c.max_center_distance = 4.0;
  c.size_obs_sigma = 0.2;
  c.eskf.sigma_acceleration = Vec3(2.5, 0.7, 0.3);
  c.eskf.initial_sigma_velocity = Vec3(8.0, 2.0, 0.5);
  c.eskf.obs_sigma_position = Vec3(0.25, 0.25, 0.2);
  c.eskf.obs_sigma_rotation = Vec3(0.03, 0.03, 0.2);
  return c;
}

void TrackerConfig::validate() const {
  check(finite_positive(frame_period), "frame_period", "must be finite and > 0");
  check(std::isfinite(high_score), "high_score", "must be finite");
  check(std::isfinite(low_score) && low_score <= high_score, "low_score",
        "must be finite and <= high_score");
  check(max_corridor_length >= 0, "max_corridor_length", "must be >= 0");
  nested("ndd.", [&] { ndd.validate(); });
  nested("ab3dmot.", [&] { ab3dmot.validate(); });
  car.validate("car");
  pedestrian.validate("pedestrian");
  cyclist.validate("cyclist");
  other.validate("other");
  for (const ClassTrackingConfig* k : {&car, &pedestrian, &cyclist, &other}) {
    check(max_corridor_length == 0 || k->motion_updates == 0 || max_corridor_length >= k->motion_window,
          "max_corridor_length", "must be 0 or >= motion_window of every class with motion confirmation");
  }
}

const ClassTrackingConfig* TrackerConfig::for_class(ObjectClass cls) const {
  switch (cls) {
    case ObjectClass::Car:
    case ObjectClass::Van:
    case ObjectClass::Truck:
    case ObjectClass::Tram:
      return &car;
    case ObjectClass::Pedestrian:
    case ObjectClass::PersonSitting:
    case ObjectClass::Person:
      return &pedestrian;
    case ObjectClass::Cyclist:
      return &cyclist;
    case ObjectClass::Misc:
    case ObjectClass::Boat:
    case ObjectClass::Buoy:
      return &other;
    case ObjectClass::Unknown:
    case ObjectClass::DontCare:
      return nullptr;
  }
  return nullptr;
}

TrackerConfig TrackerConfig::preset(TrackerMethod method) {
  TrackerConfig c;
  c.method = method;
  if (method != TrackerMethod::Ab3dmot) return c;
  // AB3DMOT, KITTI with PointRCNN detections (its get_param()): every detection is used, tracks
  // are reported while they coast (time_since_update < max_age) and in the first min_hits
  // frames; tentative tracks coast like confirmed ones.
  c.high_score = -1e9;
  c.low_score = -1e9;
  c.second_stage = false;
  c.confirmed_first = false;
  c.report_lost = true;
  c.report_warmup = true;
  const auto baseline = [](ClassTrackingConfig k, AssignmentMethod a, BaselineMetric m,
                           double gate, int min_hits, int max_age) {
    k.assignment = a;
    k.baseline_metric = m;
    if (m == BaselineMetric::Giou3d) k.giou_gate = gate;
    if (m == BaselineMetric::Distance3d) k.distance_gate = gate;
    k.min_hits = min_hits;
    k.max_age = max_age;
    k.tentative_max_age = max_age;
    k.max_center_distance = 20.0;  // never binding before the GIoU / distance gate
    return k;
  };
  c.car = baseline(c.car, AssignmentMethod::Optimal, BaselineMetric::Giou3d, -0.2, 3, 2);
  c.pedestrian = baseline(c.pedestrian, AssignmentMethod::Greedy, BaselineMetric::Giou3d, -0.4, 1, 4);
  c.cyclist = baseline(c.cyclist, AssignmentMethod::Optimal, BaselineMetric::Distance3d, 2.0, 3, 4);
  c.other = c.car;
  return c;
}

TrackerConfig TrackerConfig::kitti_pointrcnn(TrackerMethod method) {
  TrackerConfig c = preset(method);
  if (method == TrackerMethod::Ab3dmot) return c;  // AB3DMOT's own KITTI/PointRCNN values
  // Tuned on KITTI tracking 0002 0004 0005 0011 0020 (PointRCNN, KITTI 2D rules), checked on
  // 0000 0003 0007 0009 0017 (docs/benchmarks.md, "Tracking"). Cars: confirmed at the second
  // hit, kept through 10 missed frames (re-found after occlusions), detections below 0 dropped,
  // reported while the mean detection score is >= 2. Pedestrians: tracks start at score >= 2
  // and are reported while their mean score is >= 2 (PointRCNN's pedestrian false positives
  // score mostly below 2).
  c.car.min_hits = 2;
  c.car.max_age = 10;
  c.car.low_score = 0.0;
  c.car.report_score = 2.0;
  c.pedestrian.high_score = 2.0;
  c.pedestrian.report_score = 2.0;
  c.other = c.car;
  return c;
}

TrackerConfig TrackerConfig::harbour(TrackerMethod method) {
  if (method == TrackerMethod::Ab3dmot) return preset(method);
  return with_harbour_boats(preset(method));
}

TrackerConfig TrackerConfig::with_harbour_boats(TrackerConfig c) {
  // Chosen on the simulated harbour, seeds 1-3, 60 s (docs/detection.md, "Tracks in the
  // harbour"): boats travel at 2-6 m/s; pier sides, quay-wall pieces and moored boats jitter
  // with the changing view, and a partial view completed moves the box centre 1-3 m at once,
  // but none of them keeps moving. Five tests in a row outlast such a jump inside the
  // three-update window.
  // Boat tracks start from every detection; the global threshold is the floor of every
  // class (max(global, class)), so the other classes keep the old global as their own.
  for (ClassTrackingConfig* k : {&c.car, &c.pedestrian, &c.cyclist}) k->high_score = std::max(k->high_score, c.high_score);
  c.high_score = 0.0;
  c.other.motion_updates = 5;
  c.other.motion_displacement = 1.0;
  c.other.motion_speed = 1.0;
  c.other.motion_window = 3;
  c.other.motion_consistency = 0.5;
  return c;
}

}  // namespace liotrack
