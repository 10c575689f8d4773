#include "liotrack/sim/camera_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace liotrack {

namespace {
}

void CameraConfig::validate() const {
  require(width >= 16 && width <= 10000, "camera.width", "must be in [16, 10000] px");
  require(height >= 16 && height <= 10000, "camera.height", "must be in [16, 10000] px");
  require(std::isfinite(fx) && fx > 0.0, "camera.fx", "must be positive");
  require(std::isfinite(fy) && fy > 0.0, "camera.fy", "must be positive");
  require(std::isfinite(cx) && std::isfinite(cy), "camera.cx", "principal point must be finite");
  require(position.allFinite(), "camera.position", "must be finite");
  require(rpy.allFinite(), "camera.rpy", "must be finite");
  require(pixel_noise >= 0.0 && std::isfinite(pixel_noise), "camera.pixel_noise", "must be >= 0");
  require(miss_probability >= 0.0 && miss_probability <= 1.0, "camera.miss_probability", "must be in [0, 1]");
  require(miss_distance > 0.0 && std::isfinite(miss_distance), "camera.miss_distance", "must be positive");
  require(occlusion_exponent >= 0.0 && std::isfinite(occlusion_exponent), "camera.occlusion_exponent",
          "must be >= 0");
  require(min_height >= 0.0 && std::isfinite(min_height), "camera.min_height", "must be >= 0");
  require(false_positives >= 0.0 && false_positives <= 100.0, "camera.false_positives", "must be in [0, 100]");
}

std::pair<int, std::string> coco_category(ObjectClass cls) {
  switch (cls) {
    case ObjectClass::Pedestrian:
    case ObjectClass::PersonSitting:
    case ObjectClass::Person: return {1, "person"};
    case ObjectClass::Cyclist: return {2, "bicycle"};
    case ObjectClass::Car:
    case ObjectClass::Van: return {3, "car"};
    case ObjectClass::Truck: return {8, "truck"};
    case ObjectClass::Boat: return {9, "boat"};
    case ObjectClass::Buoy: return {100, "buoy"};
    default: return {0, "unknown"};
  }
}

CameraModel::CameraModel(CameraConfig config) : config_(config) {
  config_.validate();
  // Optical axes (x right, y down, z forward) in a forward-looking body frame (x fwd, y left, z up).
  Mat3 R_body_optical;
  R_body_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const SO3 R_lidar_body = SO3::from_rpy(config_.rpy.x() * kDeg, config_.rpy.y() * kDeg, config_.rpy.z() * kDeg);
  const SE3 T_lidar_cam(R_lidar_body * SO3::from_matrix(R_body_optical), config_.position);
  camera_.T_cam_lidar = T_lidar_cam.inverse();
  camera_.P.setZero();
  camera_.P(0, 0) = config_.fx;
  camera_.P(1, 1) = config_.fy;
  camera_.P(0, 2) = config_.cx;
  camera_.P(1, 2) = config_.cy;
  camera_.P(2, 2) = 1.0;
  camera_.width = config_.width;
  camera_.height = config_.height;
}

std::optional<std::pair<Box2, Box2>> CameraModel::project(const Box3& box_lidar) const {
  constexpr double kNear = 0.1;
  const auto corners = box_lidar.corners();
  std::array<Vec3, 8> c;
  for (std::size_t i = 0; i < 8; ++i) c[i] = camera_.T_cam_lidar * corners[i];
  std::vector<Vec3> pts;
  for (const auto& p : c) {
    if (p.z() >= kNear) pts.push_back(p);
  }
  // Edges crossing the near plane contribute their crossing point.
  static constexpr int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                        {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (const auto& e : kEdges) {
    const Vec3& a = c[static_cast<std::size_t>(e[0])];
    const Vec3& b = c[static_cast<std::size_t>(e[1])];
    if ((a.z() < kNear) != (b.z() < kNear)) {
      const double s = (kNear - a.z()) / (b.z() - a.z());
      pts.push_back(a + s * (b - a));
    }
  }
  if (pts.empty()) return std::nullopt;
  Box2 b{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
         -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& p : pts) {
    const double u = config_.fx * p.x() / p.z() + config_.cx;
    const double v = config_.fy * p.y() / p.z() + config_.cy;
    b.x1 = std::min(b.x1, u);
    b.y1 = std::min(b.y1, v);
    b.x2 = std::max(b.x2, u);
    b.y2 = std::max(b.y2, v);
  }
  const Box2 clipped = b.clipped(config_.width, config_.height);
  if (clipped.empty()) return std::nullopt;
  return std::make_pair(b, clipped);
}

std::vector<Detection2D> CameraModel::detect(std::span<const CameraTruth> truths, int image_id,
                                             std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Detection2D> out;
  for (const auto& t : truths) {
    // Draw every number for every truth so that one object's fate does not shift the others'.
    const double u = uni(rng);
    const double e[4] = {n(rng), n(rng), n(rng), n(rng)};
    const double ns = n(rng);
    if (t.box.height() < config_.min_height) continue;
    const double p = (1.0 - config_.miss_probability) * std::pow(std::clamp(t.visible, 0.0, 1.0), config_.occlusion_exponent) /
                     (1.0 + std::pow(t.distance / config_.miss_distance, 4.0));
    if (u >= p) continue;
    Box2 b{t.box.x1 + config_.pixel_noise * e[0], t.box.y1 + config_.pixel_noise * e[1],
           t.box.x2 + config_.pixel_noise * e[2], t.box.y2 + config_.pixel_noise * e[3]};
    if (b.x2 < b.x1) std::swap(b.x1, b.x2);
    if (b.y2 < b.y1) std::swap(b.y1, b.y2);
    b = b.clipped(config_.width, config_.height);
    if (b.empty()) continue;
    Detection2D d;
    d.image_id = image_id;
    d.bbox = b;
    d.score = std::clamp(0.8 - 0.3 * (1.0 - t.visible) + 0.08 * ns, 0.05, 1.0);
    std::tie(d.category_id, d.category) = coco_category(t.cls);
    d.track_id = t.id;  // the object that made the box (for evaluation; false positives keep -1)
    out.push_back(d);
  }
  std::poisson_distribution<int> fp(config_.false_positives);
  const int n_fp = config_.false_positives > 0.0 ? fp(rng) : 0;
  for (int k = 0; k < n_fp; ++k) {
    const bool person = uni(rng) < 0.3;
    const double h = 15.0 + 100.0 * uni(rng);
    const double w = person ? 0.4 * h : (1.2 + 0.8 * uni(rng)) * h;
    const double x = uni(rng) * (config_.width - w);
    const double y = uni(rng) * (config_.height - h);
    Detection2D d;
    d.image_id = image_id;
    d.bbox = Box2{x, y, x + w, y + h}.clipped(config_.width, config_.height);
    d.score = std::clamp(0.35 + 0.1 * n(rng), 0.05, 1.0);
    std::tie(d.category_id, d.category) = coco_category(person ? ObjectClass::Pedestrian : ObjectClass::Car);
    if (!d.bbox.empty()) out.push_back(d);
  }
  return out;
}

}  // namespace liotrack
