#include "liotrack/fusion/obstacle_measurement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "liotrack/cloud/voxel_downsample.hpp"

namespace liotrack {

namespace {

constexpr double kPi = std::numbers::pi;

double iou(const Box2& a, const Box2& b) {
  const Box2 i{std::max(a.x1, b.x1), std::max(a.y1, b.y1), std::min(a.x2, b.x2), std::min(a.y2, b.y2)};
  const double inter = i.area();
  const double uni = a.area() + b.area() - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

struct Candidate {
  std::vector<std::size_t> members;  // indices into the thinned, ground-free points
  double iou = 0.0;
  double range = 0.0;
};

}  // namespace

void ObstacleMeasurementConfig::validate() const {
  require(std::isfinite(voxel_size) && voxel_size >= 0.0, "voxel_size", "must be finite and >= 0");
  clustering.validate();
  require(std::isfinite(fit_iou_margin) && fit_iou_margin >= 0.0 && fit_iou_margin <= 1.0,
          "fit_iou_margin", "must be in [0, 1]");
  lshape.validate();
  priors.validate();
  require(std::isfinite(vertical_resolution) && vertical_resolution >= 0.0 && vertical_resolution < 45.0,
          "vertical_resolution", "must be in [0, 45) deg");
  require(std::isfinite(fit_cell) && fit_cell >= 0.0, "fit_cell", "must be finite and >= 0");
  require(std::isfinite(max_length) && max_length > 0.0, "max_length", "must be finite and > 0");
  require(std::isfinite(border_px) && border_px >= 0.0, "border_px", "must be finite and >= 0");
  require(std::isfinite(face_view.grazing_angle) && face_view.grazing_angle >= 0.0, "grazing_angle", "must be >= 0 deg");
  require(std::isfinite(face_view.full_angle) && face_view.full_angle > face_view.grazing_angle && face_view.full_angle <= 90.0,
          "full_angle", "must be in (grazing_angle, 90] deg");
}

std::optional<ObstacleMeasurement> measure_box(std::span<const Vec3> points_lidar, std::span<const float> ages,
                                               std::span<const std::uint32_t> indices, const Box2& box,
                                               ObjectClass cls, const Camera& camera, const SE3& T_inertial_lidar,
                                               const Vec3& up, const GroundRemovalConfig& ground,
                                               const ObstacleMeasurementConfig& config) {
  if (indices.empty()) return std::nullopt;
  // Step 1: gather, thin (the first point of a voxel: the newest sweep comes first), to inertial.
  std::vector<Vec3> local;
  local.reserve(indices.size());
  for (const std::uint32_t i : indices) local.push_back(points_lidar[i]);
  std::vector<std::size_t> thin;
  if (config.voxel_size > 0.0) {
    thin = voxel_downsample_indices(local, config.voxel_size, VoxelSelect::First);
  } else {
    thin.resize(local.size());
    for (std::size_t i = 0; i < thin.size(); ++i) thin[i] = i;
  }
  const Vec3 sensor = T_inertial_lidar.translation();
  std::vector<Vec3> inertial;
  inertial.reserve(thin.size());
  for (const std::size_t k : thin) inertial.push_back(T_inertial_lidar * local[k]);
  const GroundPlane plane = estimate_ground(inertial, sensor, up, ground);
  const std::vector<std::uint32_t> kept = remove_ground(inertial, plane, ground);
  if (kept.empty()) return std::nullopt;
  // Step 2: bird's-eye clusters, relative to the sensor (so that range-adaptive tolerances work).
  std::vector<Vec3> rel;
  rel.reserve(kept.size());
  for (const std::uint32_t k : kept) rel.push_back(inertial[k] - sensor);
  ClusteringConfig cc = config.clustering;
  cc.space = ClusterSpace::Xy;
  const std::vector<Cluster> clusters = euclidean_clusters(rel, cc);
  if (clusters.empty()) return std::nullopt;
  // Step 3: choose.
  const SE3& T_cam_lidar = camera.T_cam_lidar;
  // Half the beam spacing in pixels (focal length fy of P).
  const double half_beam_px = 0.5 * camera.P(1, 1) * std::tan(config.vertical_resolution * kPi / 180.0);
  std::vector<Candidate> cands;
  cands.reserve(clusters.size());
  for (const Cluster& cl : clusters) {
    Candidate c;
    c.members = cl;
    Vec2 mean = Vec2::Zero();
    Box2 px{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
            -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (const std::size_t m : cl) {
      mean += rel[m].head<2>();
      if (config.choice == ClusterChoice::BestFit) {
        if (const auto uv = camera.project(T_cam_lidar * local[thin[kept[m]]])) {
          px = {std::min(px.x1, uv->x()), std::min(px.y1, uv->y()), std::max(px.x2, uv->x()), std::max(px.y2, uv->y())};
        }
      }
    }
    c.range = (mean / static_cast<double>(cl.size())).norm();
    if (config.choice == ClusterChoice::BestFit && px.x2 >= px.x1) {
      px.y1 -= half_beam_px;
      px.y2 += half_beam_px;
      c.iou = iou(px, box);
    }
    cands.push_back(std::move(c));
  }
  std::size_t best = 0;  // MostPoints: clusters come largest first
  if (config.choice == ClusterChoice::Nearest) {
    for (std::size_t i = 1; i < cands.size(); ++i) {
      if (cands[i].range < cands[best].range) best = i;
    }
  } else if (config.choice == ClusterChoice::BestFit) {
    double top = 0.0;
    for (const Candidate& c : cands) top = std::max(top, c.iou);
    bool found = false;
    for (std::size_t i = 0; i < cands.size(); ++i) {
      if (cands[i].iou + config.fit_iou_margin < top) continue;
      if (!found || cands[i].range < cands[best].range) best = i;
      found = true;
    }
  }
  // Step 4: thin on a bird's-eye grid (first point of a cell: the newest sweep), fit.
  ObstacleMeasurement m;
  m.num_clusters = clusters.size();
  m.fit_iou = cands[best].iou;
  const Cluster& chosen = cands[best].members;
  std::vector<std::size_t> cell_first;
  if (config.fit_cell > 0.0) {
    std::vector<Vec3> flat;
    flat.reserve(chosen.size());
    for (const std::size_t k : chosen) flat.emplace_back(rel[k].x(), rel[k].y(), 0.0);
    cell_first = voxel_downsample_indices(flat, config.fit_cell, VoxelSelect::First);
  } else {
    cell_first.resize(chosen.size());
    for (std::size_t i = 0; i < chosen.size(); ++i) cell_first[i] = i;
  }
  m.points.reserve(cell_first.size());
  m.age.reserve(cell_first.size());
  for (const std::size_t c : cell_first) {
    const std::uint32_t t = kept[chosen[c]];
    m.points.push_back(inertial[t].head<2>());
    m.age.push_back(ages.empty() ? 0.0f : ages[indices[thin[t]]]);
  }
  m.num_points = m.points.size();
  m.visible = fit_rect(m.points, config.fit, config.lshape);
  if (m.visible.length > config.max_length) return std::nullopt;
  m.sensor_xy = sensor.head<2>();
  m.range = (m.visible.center - m.sensor_xy).norm();
  m.cls = cls;
  m.truncated = box.x1 <= config.border_px || box.x2 >= camera.width - config.border_px;
  m.prior = config.complete_hidden_extent ? config.priors.of(cls) : Vec2::Zero();
  m.face_view = config.face_view;
  m.completed = complete_rect(m.visible, m.sensor_xy, m.prior, std::nullopt, m.face_view);
  return m;
}

}  // namespace liotrack
