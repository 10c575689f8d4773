#include "liotrack/sim/detector_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace liotrack {

namespace {
}

void DetectorConfig::validate() const {
  require(max_range > 0.0 && std::isfinite(max_range), "detector.max_range", "must be positive");
  require(position_noise >= 0.0 && std::isfinite(position_noise), "detector.position_noise", "must be >= 0");
  require(height_noise >= 0.0 && std::isfinite(height_noise), "detector.height_noise", "must be >= 0");
  require(size_noise >= 0.0 && size_noise < 0.5, "detector.size_noise", "must be in [0, 0.5)");
  require(yaw_noise >= 0.0 && yaw_noise < 90.0, "detector.yaw_noise", "must be in [0, 90) deg");
  require(flip_probability >= 0.0 && flip_probability <= 1.0, "detector.flip_probability", "must be in [0, 1]");
  require(persistent_flip_fraction >= 0.0 && persistent_flip_fraction <= 1.0, "detector.persistent_flip_fraction",
          "must be in [0, 1]");
  require(persistent_flip_run >= 1.0 && std::isfinite(persistent_flip_run), "detector.persistent_flip_run",
          "must be >= 1 frame");
  require(miss_probability >= 0.0 && miss_probability <= 1.0, "detector.miss_probability", "must be in [0, 1]");
  require(miss_distance > 0.0 && std::isfinite(miss_distance), "detector.miss_distance", "must be positive");
  require(occlusion_exponent >= 0.0 && std::isfinite(occlusion_exponent), "detector.occlusion_exponent",
          "must be >= 0");
  require(false_positives >= 0.0 && false_positives <= 100.0, "detector.false_positives", "must be in [0, 100]");
  require(std::isfinite(score_mean), "detector.score_mean", "must be finite");
  require(score_std >= 0.0 && std::isfinite(score_std), "detector.score_std", "must be >= 0");
  require(std::isfinite(false_positive_score), "detector.false_positive_score", "must be finite");
}

Vec3 typical_size(ObjectClass cls) {
  switch (cls) {
    case ObjectClass::Car: return {4.3, 1.8, 1.5};
    case ObjectClass::Van: return {5.2, 2.0, 2.2};
    case ObjectClass::Truck: return {10.0, 2.5, 3.4};
    case ObjectClass::Pedestrian: return {0.7, 0.6, 1.75};
    case ObjectClass::Cyclist: return {1.8, 0.6, 1.75};
    case ObjectClass::Boat: return {8.0, 3.0, 2.0};
    case ObjectClass::Buoy: return {1.0, 1.0, 1.6};
    default: return {1.0, 1.0, 1.0};
  }
}

DetectorModel::DetectorModel(DetectorConfig config) : config_(config) { config_.validate(); }

std::optional<ObjectClass> DetectorModel::detected_class(ObjectClass cls) {
  switch (cls) {
    case ObjectClass::Car:
    case ObjectClass::Van:
    case ObjectClass::Truck: return ObjectClass::Car;
    case ObjectClass::Pedestrian: return ObjectClass::Pedestrian;
    case ObjectClass::Cyclist: return ObjectClass::Cyclist;
    case ObjectClass::Boat: return ObjectClass::Boat;
    case ObjectClass::Buoy: return ObjectClass::Buoy;
    default: return std::nullopt;
  }
}

bool DetectorModel::next_flip_state(bool flipped, std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  return uni(rng) < 1.0 / config_.persistent_flip_run ? !flipped : flipped;
}

std::vector<Object3D> DetectorModel::detect(std::span<const DetectorTruth> truths, int frame,
                                            std::span<const ObjectClass> fp_classes, double ground_z,
                                            std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Object3D> out;
  for (const auto& t : truths) {
    // A fixed number of draws per truth keeps the objects' noise independent of each other.
    const double u_det = uni(rng);
    const double u_flip = uni(rng);
    const double e[7] = {n(rng), n(rng), n(rng), n(rng), n(rng), n(rng), n(rng)};
    const auto cls = detected_class(t.cls);
    if (!cls || t.distance > config_.max_range) continue;
    const double visible = std::clamp(t.visible, 0.0, 1.0);
    const double p = (1.0 - config_.miss_probability) * std::pow(visible, config_.occlusion_exponent) /
                     (1.0 + std::pow(t.distance / config_.miss_distance, 4.0));
    if (u_det >= p) continue;
    Object3D d;
    d.frame = frame;
    d.id = -1;
    d.cls = *cls;
    d.box = t.box;
    d.box.center += Vec3(config_.position_noise * e[0], config_.position_noise * e[1], config_.height_noise * e[2]);
    d.box.size = t.box.size.cwiseProduct(Vec3(1.0 + config_.size_noise * e[3], 1.0 + config_.size_noise * e[4],
                                              1.0 + config_.size_noise * e[5]));
    const bool flip = t.persistent_flip ? *t.persistent_flip : u_flip < config_.flip_probability;
    d.box.yaw = wrap_angle(t.box.yaw + config_.yaw_noise * kDeg * e[6] + (flip ? std::numbers::pi : 0.0));
    d.score = config_.score_mean - 4.0 * (1.0 - visible) - 2.0 * t.distance / config_.miss_distance +
              config_.score_std * n(rng);
    out.push_back(d);
  }
  std::poisson_distribution<int> fp(config_.false_positives);
  const int n_fp = (config_.false_positives > 0.0 && !fp_classes.empty()) ? fp(rng) : 0;
  for (int k = 0; k < n_fp; ++k) {
    const auto idx = static_cast<std::size_t>(uni(rng) * static_cast<double>(fp_classes.size()));
    const ObjectClass cls = fp_classes[std::min(idx, fp_classes.size() - 1)];
    const double r = 5.0 + uni(rng) * (0.7 * config_.max_range - 5.0);
    const double az = 2.0 * std::numbers::pi * uni(rng);
    Object3D d;
    d.frame = frame;
    d.id = -1;
    d.cls = cls;
    d.box.size = typical_size(cls) * (0.8 + 0.4 * uni(rng));
    d.box.center = Vec3(r * std::cos(az), r * std::sin(az), ground_z + 0.5 * d.box.size.z());
    d.box.yaw = wrap_angle(2.0 * std::numbers::pi * uni(rng));
    d.score = config_.false_positive_score + config_.score_std * n(rng);
    out.push_back(d);
  }
  return out;
}

}  // namespace liotrack
