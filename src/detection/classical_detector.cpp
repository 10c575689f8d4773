#include "liotrack/detection/classical_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "liotrack/core/stopwatch.hpp"

namespace liotrack {

namespace {

template <class C>
void validate_nested(const C& c, const std::string& name) {
  try {
    c.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(name + "." + e.field(), e.reason());
  }
}

// Rotation that removes roll and pitch of R_world_lidar and keeps its heading:
// R_level_lidar = Rz(-yaw) R_world_lidar, yaw = azimuth of the LiDAR x axis in the world.
SO3 levelling_rotation(const SE3& T_world_lidar) {
  const Vec3 x = T_world_lidar.rotation().col(0);
  const double yaw = std::hypot(x.x(), x.y()) > 1e-9 ? std::atan2(x.y(), x.x()) : 0.0;
  return SO3::rot_z(-yaw) * T_world_lidar.so3();
}

// Whether any enabled rule could accept a cluster, from its axis-aligned bird's-eye extent
// (a rectangle l x w has axis-aligned sides of at most sqrt(l^2 + w^2)), its point count and
// the height of its top above the local ground (water rules: above the water). Saves fitting
// the walls, hedges and trees that no rule takes.
bool could_be_object(std::span<const Vec3> pts, std::span<const float> heights, const Vec2& lo, const Vec2& hi,
                     const ClassifierConfig& c) {
  double top_above_ground = -std::numeric_limits<double>::infinity();
  double top_z = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    top_z = std::max(top_z, pts[k].z());
    if (std::isfinite(heights[k])) top_above_ground = std::max(top_above_ground, static_cast<double>(heights[k]));
  }
  const double extent = (hi - lo).maxCoeff();
  for (const ClassRule* r : {&c.car, &c.pedestrian, &c.cyclist, &c.boat}) {
    if (!r->enabled || pts.size() < r->min_points) continue;
    if (extent > std::hypot(r->max_length, r->max_width)) continue;
    // The classifier measures the top from the mean local ground, the points from their own
    // patch planes: the 0.5 m margin keeps every cluster the classifier could accept.
    const double h = r->surface == Surface::Water ? top_z - c.water_level : top_above_ground;
    if (h > r->max_height + 0.5) continue;
    return true;
  }
  return false;
}

// Whether the visible rectangle's long axis continues into background voxels beyond either end
// (within `reach` along the axis, `offset` across it, at the cluster's heights): a piece of a
// known wall cut out by occlusion (a quay wall between moored boats), not an object in front
// of one (a boat or car stands off the wall line by at least its width or its mooring gap).
bool continues_background(const ClusterShape& shape, const SE3& T_world_work, const BackgroundMemory& memory,
                          double reach, double offset, bool any_static) {
  const double step = 0.5 * memory.config().voxel_size;
  const Vec2 e1(std::cos(shape.rect.heading), std::sin(shape.rect.heading));
  const Vec2 e2(-e1.y(), e1.x());
  for (const double side : {-1.0, 1.0}) {
    for (double d = 0.5 * shape.rect.length + step; d <= 0.5 * shape.rect.length + reach + 1e-9; d += step) {
      for (const double lateral : {-offset, 0.0, offset}) {
        const Vec2 xy = shape.rect.center + side * d * e1 + lateral * e2;
        for (double z = shape.bottom_z; z <= shape.top_z + 1e-9; z += step) {
          const Vec3 p = T_world_work * Vec3(xy.x(), xy.y(), z);
          if (memory.is_background(p)) return true;
          if (any_static) {
            // Long-lived and seen in this sweep: the trail a long boat leaves along its own axis
            // stays long-lived for a while, but the water there returns nothing now.
            const auto age = memory.voxel(p);
            if (age && age->long_lived && age->last_seen + 1 == memory.sweeps()) return true;
          }
        }
      }
    }
  }
  return false;
}

}  // namespace

void ClassicalDetectorConfig::validate() const {
  validate_nested(ground, "ground");
  validate_nested(background, "background");
  validate_nested(clustering, "clustering");
  validate_nested(box, "box");
  validate_nested(classifier, "classifier");
  require(std::isfinite(max_range) && max_range > 0.0, "max_range", "must be finite and > 0");
  require(std::isfinite(max_point_height) && max_point_height > 0.0, "max_point_height", "must be finite and > 0");
  require(std::isfinite(max_object_extent) && max_object_extent > 0.0, "max_object_extent", "must be finite and > 0");
  require(std::isfinite(continuation_length) && continuation_length >= 0.0, "continuation_length", "must be finite and >= 0");
  require(std::isfinite(continuation_offset) && continuation_offset >= 0.0, "continuation_offset", "must be finite and >= 0");
  require(std::isfinite(continuation_max_width) && continuation_max_width >= 0.0, "continuation_max_width", "must be finite and >= 0");
  require(std::isfinite(max_static_fraction) && max_static_fraction >= 0.0, "max_static_fraction", "must be finite and >= 0");
  require(std::isfinite(min_score), "min_score", "must be finite");
}

ClassicalDetectorConfig classical_detector_preset(std::string_view name) {
  ClassicalDetectorConfig c;
  if (name == "urban") return c;
  if (name == "harbour") {
    // Water returns almost nothing and is flat: the ground is the water plane (no slope between
    // rings), so the hulls at the waterline and the quay tops are not fitted as ground.
    c.ground.sensor_height = 2.0;
    c.ground.max_slope = 0.0;
    c.ground.max_step = 0.4;
    c.ground.distance_threshold = 0.1;  // low hulls far away show one scan line just above the water
    c.level_with_pose = true;
    // A VLP-16 sees a boat 30 m away with one or two scan lines, from 2 m above the water.
    c.classifier.boat.max_clearance = 2.5;
    c.classifier.boat.min_height = 0.3;
    // Quay walls between moored boats and pier faces: pieces up to 2 m wide in line with
    // static voxels. 1 m left 12 false boat tracks in 30 s
    // of the simulated harbour, 2 m leaves 7 (docs/detection.md, "Tracks in the harbour").
    c.continuation_length = 20.0;
    c.continuation_offset = 0.3;
    c.continuation_max_width = 2.0;
    c.continuation_static = true;
    // max_static_fraction stays off: 0.8 cuts the false boat tracks on piers by about 40 % but
    // drops most moored boats (Boat recall 0.571 -> 0.294; docs/detection.md, "Tracks in the
    // harbour"). Opt in with --set detector.max_static_fraction=0.8.
    c.classifier.water_level = -2.0;
    c.classifier.car.enabled = false;
    c.classifier.pedestrian.enabled = false;
    c.classifier.cyclist.enabled = false;
    c.classifier.boat.enabled = true;
    c.max_point_height = 6.0;
    c.max_range = 80.0;
    return c;
  }
  throw ConfigError("preset", "unknown detector preset '" + std::string(name) + "' (urban|harbour)");
}

ClassicalDetector::ClassicalDetector(const ClassicalDetectorConfig& config)
    : config_(config), ground_((config.validate(), config.ground)), memory_(config.background) {}

void ClassicalDetector::reset() {
  memory_.clear();
  frame_ = 0;
}

DetectionResult ClassicalDetector::detect(const PointCloud& sweep_lidar, const std::optional<SE3>& T_world_lidar) {
  if (T_world_lidar && !T_world_lidar->matrix().allFinite()) {
    throw std::invalid_argument("ClassicalDetector::detect: T_world_lidar is not finite");
  }
  Stopwatch total;
  Stopwatch stage;
  DetectionResult out;
  const std::size_t n = sweep_lidar.size();

  // Working frame (levelled when asked and possible).
  const bool level = config_.level_with_pose && T_world_lidar.has_value();
  const SO3 R_work_lidar = level ? levelling_rotation(*T_world_lidar) : SO3();
  std::vector<Vec3> work;
  if (level) {
    work.resize(n);
    for (std::size_t i = 0; i < n; ++i) work[i] = R_work_lidar * sweep_lidar.points[i];
  }
  const std::span<const Vec3> pts = level ? std::span<const Vec3>(work) : std::span<const Vec3>(sweep_lidar.points);

  GroundSegmentation ground = ground_.segment(pts);
  out.ground = std::move(ground.ground);
  out.background.assign(n, 0);
  out.timing.ground = stage.lap();

  // Non-ground points in range; the memory sees them at every height.
  const double r2_max = config_.max_range * config_.max_range;
  std::vector<std::uint32_t> above;  // non-ground, inside the zones, in range
  above.reserve(n / 2);
  for (std::size_t i = 0; i < n; ++i) {
    if (out.ground[i] || !std::isfinite(ground.height[i])) continue;
    if (pts[i].head<2>().squaredNorm() > r2_max) continue;
    above.push_back(static_cast<std::uint32_t>(i));
  }
  std::vector<Vec3> above_world;
  const bool use_memory = config_.use_background && T_world_lidar.has_value();
  if (use_memory) {
    above_world.resize(above.size());
    for (std::size_t j = 0; j < above.size(); ++j) above_world[j] = *T_world_lidar * sweep_lidar.points[above[j]];
    memory_.update(above_world, T_world_lidar->translation());
    const std::vector<std::uint8_t> bg = memory_.background(above_world);
    for (std::size_t j = 0; j < above.size(); ++j) out.background[above[j]] = bg[j];
  }
  out.timing.background = stage.lap();

  // Candidates: not background, not above max_point_height.
  std::vector<std::uint32_t> cand;        // index into the sweep
  std::vector<std::uint32_t> cand_above;  // index into `above`
  std::vector<Vec3> cand_pts;
  cand.reserve(above.size());
  cand_pts.reserve(above.size());
  for (std::size_t j = 0; j < above.size(); ++j) {
    const std::uint32_t i = above[j];
    if (ground.height[i] > config_.max_point_height) continue;
    if (out.background[i] && config_.background_fraction <= 0.0) continue;
    cand.push_back(i);
    cand_above.push_back(static_cast<std::uint32_t>(j));
    cand_pts.push_back(pts[i]);
  }
  out.num_candidates = cand.size();
  const std::vector<Cluster> clusters = euclidean_clusters(cand_pts, config_.clustering);
  out.num_clusters = clusters.size();
  out.timing.clustering = stage.lap();

  // Boxes and classes.
  const SE3 T_lidar_work(R_work_lidar.inverse(), Vec3::Zero());
  const SE3 T_world_work = use_memory ? *T_world_lidar * T_lidar_work : SE3();
  std::vector<Vec3> cpts;
  std::vector<float> cheights;
  std::vector<Vec3> cworld;
  for (const Cluster& cluster : clusters) {
    cpts.clear();
    cheights.clear();
    Vec2 lo = cand_pts[cluster.front()].head<2>();
    Vec2 hi = lo;
    std::size_t num_background = 0;
    for (const std::size_t k : cluster) {
      num_background += out.background[cand[k]];
      cpts.push_back(cand_pts[k]);
      cheights.push_back(ground.height[cand[k]]);
      lo = lo.cwiseMin(cand_pts[k].head<2>());
      hi = hi.cwiseMax(cand_pts[k].head<2>());
    }
    if (config_.background_fraction > 0.0 &&
        static_cast<double>(num_background) >= config_.background_fraction * static_cast<double>(cluster.size())) {
      ++out.num_background_clusters;
      continue;
    }
    if ((hi - lo).maxCoeff() > config_.max_object_extent) {
      ++out.num_structures;
      if (use_memory && config_.mark_structure) {
        cworld.clear();
        for (const std::size_t k : cluster) cworld.push_back(above_world[cand_above[k]]);
        memory_.mark_structure(cworld);
      }
      continue;
    }
    if (!config_.keep_unknown && !could_be_object(cpts, cheights, lo, hi, config_.classifier)) continue;
    const ClusterShape shape = cluster_shape(cpts, cheights, config_.box);
    const Classification c = classify(shape, config_.classifier);
    if (c.cls == ObjectClass::Unknown && !config_.keep_unknown) continue;
    if (c.cls != ObjectClass::Unknown && c.score < config_.min_score) continue;
    if (c.cls != ObjectClass::Unknown && use_memory && config_.continuation_length > 0.0 &&
        shape.rect.width <= config_.continuation_max_width &&
        continues_background(shape, T_world_work, memory_, config_.continuation_length, config_.continuation_offset,
                             config_.continuation_static)) {
      ++out.num_wall_pieces;
      continue;
    }
    if (c.cls != ObjectClass::Unknown && use_memory && config_.max_static_fraction < 1.0) {
      std::size_t num_static = 0;
      for (const std::size_t k : cluster) {
        const auto age = memory_.voxel(above_world[cand_above[k]]);
        num_static += age && age->long_lived;
      }
      if (static_cast<double>(num_static) > config_.max_static_fraction * static_cast<double>(cluster.size())) {
        ++out.num_static;
        continue;
      }
    }
    Object3D obj;
    obj.frame = frame_;
    obj.id = -1;
    obj.cls = c.cls;
    obj.score = c.score;
    obj.box = level ? c.box.transformed(T_lidar_work) : c.box;
    out.objects.push_back(obj);
  }
  out.timing.boxes = stage.lap();
  out.timing.total = total.elapsed();
  ++frame_;
  return out;
}

}  // namespace liotrack
