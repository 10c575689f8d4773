#include "liotrack/fusion/obstacle_measurement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "liotrack/cloud/voxel_downsample.hpp"

namespace liotrack {

namespace {


double iou(const Box2& a, const Box2& b) {
  const Box2 i{std::max(a.x1, b.x1), std::max(a.y1, b.y1), std::min(a.x2, b.x2), std::min(a.y2, b.y2)};
  const double inter = i.area();
  const double uni = a.area() + b.area() - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

// Bird's-eye direction out of the view through the left (u = 0) or right (u = width) image
// border: the outward normal of that side plane of the image's frustum. With P = [M | p4] the
// plane u = u_b is (P0 - u_b P2) . X~ = 0, inside where (P0 - u_b P2) . X~ >= 0 for the left
// border (and the opposite sign for the right one), so the outward normal in the camera frame
// is -(P0 - u_b P2)_{0:3} (left) or (P0 - u_b P2)_{0:3} (right).
Vec2 cut_direction(const Camera& camera, const SE3& T_inertial_lidar, bool left) {
  const double u_b = left ? 0.0 : static_cast<double>(camera.width);
  const Vec3 n_cam = (camera.P.row(0) - u_b * camera.P.row(2)).head<3>().transpose();
  const Vec3 out_cam = left ? Vec3(-n_cam) : n_cam;
  const Vec3 out = T_inertial_lidar.so3() * (camera.T_cam_lidar.so3().inverse() * out_cam);
  const Vec2 d = out.head<2>();
  return d.norm() > 1e-9 ? Vec2(d.normalized()) : Vec2::Zero();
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
  require(std::isfinite(merge_gap) && merge_gap >= 0.0, "merge_gap", "must be finite and >= 0");
  require(std::isfinite(box_bearing_slack) && box_bearing_slack >= 0.0, "box_bearing_slack", "must be finite and >= 0");
  require(std::isfinite(max_length) && max_length > 0.0, "max_length", "must be finite and > 0");
  require(std::isfinite(border_px) && border_px >= 0.0, "border_px", "must be finite and >= 0");
  require(std::isfinite(face_view.grazing_angle) && face_view.grazing_angle >= 0.0, "grazing_angle", "must be >= 0 deg");
  require(std::isfinite(face_view.full_angle) && face_view.full_angle > face_view.grazing_angle && face_view.full_angle <= 90.0,
          "full_angle", "must be in (grazing_angle, 90] deg");
}

CompletedRect centre_on_box(const ObstacleMeasurement& m, const CompletedRect& rect) {
  if (m.G_inertial.isZero()) return rect;
  const Eigen::Matrix<double, 3, 4>& G = m.G_inertial;
  // Midpoint of the image columns of the corners at the camera's height; nullopt behind it.
  auto mid_u = [&](const Vec2& c) -> std::optional<double> {
    const Vec2 u(std::cos(rect.heading), std::sin(rect.heading));
    const Vec2 v(-u.y(), u.x());
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const double a : {-0.5, 0.5}) {
      for (const double b : {-0.5, 0.5}) {
        const Vec2 p = c + a * rect.length * u + b * rect.width * v;
        const Vec3 h = G * Eigen::Vector4d(p.x(), p.y(), m.camera_z, 1.0);
        if (!(h.z() > 0.1)) return std::nullopt;
        lo = std::min(lo, h.x() / h.z());
        hi = std::max(hi, h.x() / h.z());
      }
    }
    return 0.5 * (lo + hi);
  };
  const Vec2 los = rect.center - m.sensor_xy;
  if (los.norm() < 1e-6) return rect;
  const Vec2 t(-los.y() / los.norm(), los.x() / los.norm());  // across the line of sight
  CompletedRect out = rect;
  for (int it = 0; it < 2; ++it) {
    const auto m0 = mid_u(out.center);
    const auto m1 = mid_u(out.center + 0.1 * t);
    if (!m0 || !m1 || std::abs(*m1 - *m0) < 1e-9) return rect;
    out.center += 0.1 * (m.box_centre_u - *m0) / (*m1 - *m0) * t;
  }
  const double unexplained = std::max({0.0, rect.length - rect.visible_length, rect.width - rect.visible_width});
  if ((out.center - rect.center).norm() > 0.5 * unexplained + m.bearing_slack) return rect;
  return out;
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
  Cluster chosen = cands[best].members;
  if (config.merge_gap > 0.0) {
    // Single linkage at merge_gap among the box's clusters, starting from the chosen one.
    const double g2 = config.merge_gap * config.merge_gap;
    std::vector<char> joined(cands.size(), 0);
    joined[best] = 1;
    for (bool grew = true; grew;) {
      grew = false;
      for (std::size_t j = 0; j < cands.size(); ++j) {
        if (joined[j]) continue;
        const bool close = std::any_of(cands[j].members.begin(), cands[j].members.end(), [&](std::size_t p) {
          return std::any_of(chosen.begin(), chosen.end(), [&](std::size_t q) {
            return (rel[p].head<2>() - rel[q].head<2>()).squaredNorm() <= g2;
          });
        });
        if (!close) continue;
        joined[j] = 1;
        chosen.insert(chosen.end(), cands[j].members.begin(), cands[j].members.end());
        grew = true;
      }
    }
  }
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
  const bool cut_left = box.x1 <= config.border_px;
  const bool cut_right = box.x2 >= camera.width - config.border_px;
  m.truncated = cut_left || cut_right;
  if (cut_left != cut_right) m.cut = cut_direction(camera, T_inertial_lidar, cut_left);
  m.prior = config.complete_hidden_extent ? config.priors.of(cls) : Vec2::Zero();
  m.face_view = config.face_view;
  if (config.box_bearing && !m.truncated) {
    const Mat4 T_cam_inertial = (T_inertial_lidar * camera.T_cam_lidar.inverse()).inverse().matrix();
    m.G_inertial = camera.P * T_cam_inertial;
    m.box_centre_u = 0.5 * (box.x1 + box.x2);
    m.camera_z = (T_inertial_lidar * camera.T_cam_lidar.inverse()).translation().z();
    m.bearing_slack = config.box_bearing_slack;
  }
  m.completed = complete_cut(complete_rect(m.visible, m.sensor_xy, m.prior, std::nullopt, m.face_view), m.visible,
                             m.cut, m.sensor_xy, m.prior);
  m.completed = centre_on_box(m, m.completed);
  return m;
}

}  // namespace liotrack
