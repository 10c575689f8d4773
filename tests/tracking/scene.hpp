#pragma once
// Synthetic tracking scenes for the tracker tests: ground-truth objects with known ids moving
// in the world, seen from an ego vehicle with known poses, turned into noisy LiDAR-frame
// detections (misses, 180-degree flips, false positives), and an ID-switch counter that
// compares tracker output with the truth.

#include <cmath>
#include <functional>
#include <algorithm>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "liotrack/io/object.hpp"
#include "liotrack/core/assignment.hpp"

namespace liotrack::testing {

struct TruthObject {
  int id = 0;
  ObjectClass cls = ObjectClass::Car;
  Vec3 size{4.5, 1.8, 1.5};
  /// World pose at time t (s), or nullopt when the object is not in the scene.
  std::function<std::optional<SE3>(double)> pose;
  double miss_probability = 0.0;  ///< per frame
  /// Whether the detection at frame k is turned by pi (the detector's flip).
  std::function<bool(int)> flipped = [](int) { return false; };
  std::vector<int> occluded_frames;  ///< frames with no detection at all
  /// Optional change of the detected box at frame k (e.g. a partly hidden object whose box
  /// covers only its visible part), applied before the noise.
  std::function<void(int, Box3&)> distort;
};

struct SceneFrame {
  double t = 0.0;
  SE3 T_world_lidar;
  std::vector<Object3D> detections;  ///< LiDAR frame
  std::vector<Object3D> truth;       ///< world frame, with ids (only objects in the scene)
};

struct NoiseModel {
  double sigma_xy = 0.15;   ///< m
  double sigma_z = 0.05;    ///< m
  double sigma_yaw = 0.04;  ///< rad
  double sigma_size = 0.08; ///< m
};

/// A planar pose: position and heading.
inline SE3 planar(double x, double y, double yaw, double z = 0.8) {
  return SE3::from_xyz_yaw(Vec3(x, y, z), yaw);
}

inline Box3 box_at(const SE3& T, const Vec3& size) {
  Box3 b;
  b.center = T.translation();
  b.size = size;
  b.yaw = T.so3().yaw();
  return b;
}

/// Renders the scene: detections of every visible object (noisy, flipped, missed), plus the
/// false positives `fp(k, rng)` adds (world frame boxes).
inline std::vector<SceneFrame> render(
    const std::vector<TruthObject>& objects, int frames, double dt,
    const std::function<SE3(double)>& ego, const NoiseModel& noise, std::mt19937_64& gen,
    const std::function<std::vector<Object3D>(int, std::mt19937_64&)>& fp = {}) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<SceneFrame> out;
  for (int k = 0; k < frames; ++k) {
    SceneFrame f;
    f.t = k * dt;
    f.T_world_lidar = ego(f.t);
    const SE3 T_lidar_world = f.T_world_lidar.inverse();
    for (const TruthObject& o : objects) {
      const auto T = o.pose(f.t);
      if (!T) continue;
      Object3D gt;
      gt.frame = k;
      gt.id = o.id;
      gt.cls = o.cls;
      gt.box = box_at(*T, o.size);
      f.truth.push_back(gt);
      const bool occluded =
          std::find(o.occluded_frames.begin(), o.occluded_frames.end(), k) != o.occluded_frames.end();
      if (occluded || u(gen) < o.miss_probability) continue;
      Box3 b = gt.box;
      if (o.distort) o.distort(k, b);
      b.center += Vec3(noise.sigma_xy * n(gen), noise.sigma_xy * n(gen), noise.sigma_z * n(gen));
      b.yaw = wrap_angle(b.yaw + noise.sigma_yaw * n(gen) + (o.flipped(k) ? std::numbers::pi : 0.0));
      b.size += Vec3(n(gen), n(gen), n(gen)) * noise.sigma_size;
      Object3D d;
      d.frame = k;
      d.cls = o.cls;
      d.box = b.transformed(T_lidar_world);
      d.score = 5.0 + 3.0 * u(gen);
      f.detections.push_back(d);
    }
    if (fp) {
      for (Object3D d : fp(k, gen)) {
        d.frame = k;
        d.box = d.box.transformed(T_lidar_world);
        f.detections.push_back(d);
      }
    }
    std::shuffle(f.detections.begin(), f.detections.end(), gen);
    out.push_back(std::move(f));
  }
  return out;
}

/// CLEAR-MOT style identity bookkeeping: per frame, truth and reported tracks (both world frame)
/// are matched by bird's-eye centre distance <= max_distance (optimal assignment); an ID switch
/// is a truth object matched to a different track id than at its previous match.
struct IdentityCount {
  int switches = 0;
  int matches = 0;
  int misses = 0;  ///< truth objects without a track (after the warm-up)
  std::map<int, std::vector<int>> ids_of_truth;  ///< distinct track ids per truth id, in order
};

inline IdentityCount count_identities(const std::vector<std::vector<Object3D>>& truth,
                                      const std::vector<std::vector<Object3D>>& tracks,
                                      double max_distance, int warmup_frames) {
  IdentityCount c;
  std::map<int, int> last;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const auto& gt = truth[k];
    const auto& tr = tracks[k];
    Eigen::MatrixXd cost(gt.size(), tr.size());
    for (std::size_t i = 0; i < gt.size(); ++i) {
      for (std::size_t j = 0; j < tr.size(); ++j) {
        const double d = (gt[i].box.center - tr[j].box.center).head<2>().norm();
        cost(i, j) = d <= max_distance && gt[i].cls == tr[j].cls ? d : kForbidden;
      }
    }
    const Assignment a = solve_assignment(cost);
    for (std::size_t i = 0; i < gt.size(); ++i) {
      const int j = a.col_of_row[i];
      if (j < 0) {
        if (static_cast<int>(k) >= warmup_frames) ++c.misses;
        continue;
      }
      ++c.matches;
      const int gid = gt[i].id;
      const int tid = tr[j].id;
      auto it = last.find(gid);
      if (it != last.end() && it->second != tid) ++c.switches;
      last[gid] = tid;
      auto& ids = c.ids_of_truth[gid];
      if (ids.empty() || ids.back() != tid) ids.push_back(tid);
    }
  }
  return c;
}

}  // namespace liotrack::testing
