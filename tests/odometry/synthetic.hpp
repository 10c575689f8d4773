#pragma once
// Synthetic data for the odometry tests: an analytic trajectory with its exact IMU readings
// (analytic derivatives), a scene of planes and boxes, and a ray caster that scans it like a
// spinning multi-beam LiDAR during the motion (per-point times, so sweeps are skewed).

#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "liotrack/geometry/point_cloud.hpp"
#include "liotrack/io/dataset.hpp"
#include "liotrack/odometry/nav_state.hpp"

namespace liotrack::testing {

/// p(t) = p0 + v0 t + sum_a A_a sin(w_a t); roll, pitch, yaw = r0 + Ar sin(wr t), ... + yaw_rate t.
struct AnalyticTrajectory {
  Vec3 p0 = Vec3::Zero();
  Vec3 v0 = Vec3(5.0, 0.0, 0.0);
  Vec3 amp = Vec3(0.5, 1.0, 0.1);    ///< m
  Vec3 freq = Vec3(0.7, 0.5, 1.3);   ///< rad/s
  Vec3 rpy0 = Vec3(0.0, 0.0, 0.0);
  Vec3 rpy_amp = Vec3(0.05, 0.04, 0.3);  ///< rad
  Vec3 rpy_freq = Vec3(1.1, 0.9, 0.6);   ///< rad/s
  double yaw_rate = 0.0;                 ///< rad/s
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);

  [[nodiscard]] Vec3 position(double t) const {
    Vec3 p = p0 + v0 * t;
    for (int a = 0; a < 3; ++a) p[a] += amp[a] * std::sin(freq[a] * t);
    return p;
  }
  [[nodiscard]] Vec3 velocity(double t) const {
    Vec3 v = v0;
    for (int a = 0; a < 3; ++a) v[a] += amp[a] * freq[a] * std::cos(freq[a] * t);
    return v;
  }
  [[nodiscard]] Vec3 acceleration(double t) const {
    Vec3 acc;
    for (int a = 0; a < 3; ++a) acc[a] = -amp[a] * freq[a] * freq[a] * std::sin(freq[a] * t);
    return acc;
  }
  [[nodiscard]] Vec3 rpy(double t) const {
    Vec3 e;
    for (int a = 0; a < 3; ++a) e[a] = rpy0[a] + rpy_amp[a] * std::sin(rpy_freq[a] * t);
    e[2] += yaw_rate * t;
    return e;
  }
  [[nodiscard]] Vec3 rpy_rate(double t) const {
    Vec3 e;
    for (int a = 0; a < 3; ++a) e[a] = rpy_amp[a] * rpy_freq[a] * std::cos(rpy_freq[a] * t);
    e[2] += yaw_rate;
    return e;
  }
  [[nodiscard]] SO3 rotation(double t) const {
    const Vec3 e = rpy(t);
    return SO3::from_rpy(e[0], e[1], e[2]);
  }
  [[nodiscard]] SE3 pose(double t) const { return {rotation(t), position(t)}; }
  /// Body angular rate of R = Rz(y) Ry(p) Rx(r): w = [dr; 0; 0] + Rx^T [0; dp; 0] + Rx^T Ry^T [0; 0; dy].
  [[nodiscard]] Vec3 omega_body(double t) const {
    const Vec3 e = rpy(t);
    const Vec3 d = rpy_rate(t);
    const Mat3 RxT = SO3::rot_x(e[0]).matrix().transpose();
    const Mat3 RyT = SO3::rot_y(e[1]).matrix().transpose();
    return Vec3(d[0], 0, 0) + RxT * Vec3(0, d[1], 0) + RxT * RyT * Vec3(0, 0, d[2]);
  }
  [[nodiscard]] NavState state(double t) const {
    NavState s;
    s.t = t;
    s.T_world_body = pose(t);
    s.v_world = velocity(t);
    return s;
  }
  /// Exact IMU reading at t (specific force and rate, body frame), plus constant biases.
  [[nodiscard]] ImuSample imu(double t, const ImuBiasEstimate& bias = {}) const {
    const SO3 R = rotation(t);
    return {t, R.inverse() * (acceleration(t) - gravity) + bias.acc, omega_body(t) + bias.gyro};
  }
};

/// A scene of planes n^T x = d (bounded by boxes) and boxes, for ray casting.
struct Scene {
  struct Plane {
    Vec3 n;
    double d;
    Vec3 lo;  ///< the plane only exists inside [lo, hi]
    Vec3 hi;
  };
  std::vector<Plane> planes;
  std::vector<std::pair<Vec3, Vec3>> boxes;  ///< axis-aligned [lo, hi]

  /// Distance from x to the nearest surface (a plane inside its bounds or a box face).
  [[nodiscard]] double surface_distance(const Vec3& x) const {
    double best = 1e300;
    for (const Plane& p : planes) {
      const Vec3 q = x - (p.n.dot(x) - p.d) * p.n;  // projection onto the plane
      if ((q.array() < p.lo.array() - 1e-9).any() || (q.array() > p.hi.array() + 1e-9).any()) continue;
      best = std::min(best, std::abs(p.n.dot(x) - p.d));
    }
    for (const auto& [lo, hi] : boxes) {
      const Vec3 out = (lo - x).cwiseMax(x - hi).cwiseMax(Vec3::Zero());
      const double inside = std::min((x - lo).minCoeff(), (hi - x).minCoeff());
      best = std::min(best, out.norm() > 0 ? out.norm() : inside);
    }
    return best;
  }

  /// The boxes within `range` of `c` (a smaller scene to cast many rays against).
  [[nodiscard]] Scene near(const Vec3& c, double range) const {
    Scene s;
    s.planes = planes;
    for (const auto& b : boxes) {
      const Vec3 out = (b.first - c).cwiseMax(c - b.second).cwiseMax(Vec3::Zero());
      if (out.norm() <= range) s.boxes.push_back(b);
    }
    return s;
  }

  /// First hit of the ray o + s u, s in (0.5, max_range]; nullopt for no hit.
  [[nodiscard]] std::optional<double> cast(const Vec3& o, const Vec3& u, double max_range) const {
    double best = max_range;
    bool hit = false;
    for (const Plane& p : planes) {
      const double den = p.n.dot(u);
      if (std::abs(den) < 1e-9) continue;
      const double s = (p.d - p.n.dot(o)) / den;
      if (s <= 0.5 || s >= best) continue;
      const Vec3 x = o + s * u;
      if ((x.array() < p.lo.array() - 1e-9).any() || (x.array() > p.hi.array() + 1e-9).any()) continue;
      best = s;
      hit = true;
    }
    for (const auto& [lo, hi] : boxes) {  // slab test
      double t0 = 0.5;
      double t1 = best;
      bool ok = true;
      for (int a = 0; a < 3 && ok; ++a) {
        if (std::abs(u[a]) < 1e-12) {
          ok = o[a] >= lo[a] && o[a] <= hi[a];
          continue;
        }
        double ta = (lo[a] - o[a]) / u[a];
        double tb = (hi[a] - o[a]) / u[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        ok = t0 <= t1;
      }
      if (ok && t0 > 0.5 && t0 < best) {
        best = t0;
        hit = true;
      }
    }
    if (!hit) return std::nullopt;
    return best;
  }
};

/// A street: ground, two facades with recesses, boxes (parked cars, poles) along it.
inline Scene street_scene(double length = 400.0) {
  Scene s;
  const double L = length;
  s.planes.push_back({Vec3::UnitZ(), -1.8, Vec3(-L, -L, -2.0), Vec3(L, L, -1.6)});  // ground z=-1.8
  s.planes.push_back({Vec3::UnitY(), 9.0, Vec3(-L, 8.9, -2), Vec3(L, 9.1, 12)});    // left facade
  s.planes.push_back({Vec3::UnitY(), -10.0, Vec3(-L, -10.1, -2), Vec3(L, -9.9, 12)});
  for (double x = -L; x < L; x += 13.0) {
    // Facade details: boxes sticking out of the walls, cars, poles.
    s.boxes.push_back({Vec3(x, 7.5, -1.8), Vec3(x + 2.0, 9.0, 3.0 + std::fmod(std::abs(x), 5.0))});
    s.boxes.push_back({Vec3(x + 6.0, -10.0, -1.8), Vec3(x + 9.0, -8.7, 1.0 + std::fmod(std::abs(x), 7.0))});
    s.boxes.push_back({Vec3(x + 3.0, 5.0, -1.8), Vec3(x + 7.4, 6.8, -0.3)});
    s.boxes.push_back({Vec3(x + 9.0, -6.5, -1.8), Vec3(x + 9.3, -6.2, 3.0)});
  }
  return s;
}

/// A long featureless corridor along x: only walls, floor and ceiling (degenerate along x).
inline Scene corridor_scene() {
  Scene s;
  const double L = 1000.0;
  s.planes.push_back({Vec3::UnitZ(), -1.5, Vec3(-L, -3, -1.6), Vec3(L, 3, -1.4)});
  s.planes.push_back({Vec3::UnitZ(), 2.0, Vec3(-L, -3, 1.9), Vec3(L, 3, 2.1)});
  s.planes.push_back({Vec3::UnitY(), 2.5, Vec3(-L, 2.4, -2), Vec3(L, 2.6, 3)});
  s.planes.push_back({Vec3::UnitY(), -2.5, Vec3(-L, -2.6, -2), Vec3(L, -2.4, 3)});
  return s;
}

struct LidarModel {
  int rings = 32;
  int columns = 900;            ///< firings per revolution
  double min_elevation = -0.40; ///< rad
  double max_elevation = 0.10;  ///< rad
  double period = 0.1;          ///< s, one revolution (clockwise, like a Velodyne)
  double max_range = 80.0;      ///< m
};

/// One sweep centred on `stamp`: column c fires at stamp + (c / columns - 0.5) period with
/// azimuth decreasing from +pi (clockwise), so the forward direction is scanned at `stamp`
/// (the KITTI convention). Points are in the LiDAR frame at their firing time; cloud.time
/// holds the offset to the stamp. T_world_lidar(t) is the sensor pose at time t.
template <class PoseFn>
PointCloud cast_sweep(const Scene& full_scene, const LidarModel& lidar, double stamp, PoseFn T_world_lidar,
                      bool with_time = true) {
  const Scene scene = full_scene.near(T_world_lidar(stamp).translation(), lidar.max_range + 5.0);
  PointCloud cloud;
  for (int c = 0; c < lidar.columns; ++c) {
    const double frac = (c + 0.5) / lidar.columns;
    const double dt = (frac - 0.5) * lidar.period;
    const double azimuth = std::numbers::pi - 2.0 * std::numbers::pi * frac;
    const SE3 T = T_world_lidar(stamp + dt);
    for (int r = 0; r < lidar.rings; ++r) {
      const double el = lidar.min_elevation +
                        (lidar.max_elevation - lidar.min_elevation) * r / std::max(1, lidar.rings - 1);
      const Vec3 u_l(std::cos(el) * std::cos(azimuth), std::cos(el) * std::sin(azimuth), std::sin(el));
      const Vec3 u_w = T.so3() * u_l;
      const auto s = scene.cast(T.translation(), u_w, lidar.max_range);
      if (!s) continue;
      cloud.points.push_back(*s * u_l);
      if (with_time) cloud.time.push_back(static_cast<float>(dt));
    }
  }
  return cloud;
}

/// A simulated drive: sweeps (per-point times, skewed by the motion), IMU samples at
/// imu_rate (exact readings of the analytic trajectory plus constant biases), ground truth.
struct SequenceSpec {
  AnalyticTrajectory trajectory;          ///< of the body (IMU)
  SE3 T_body_lidar = SE3(SO3(), Vec3(0.2, 0.0, 0.5));
  Scene scene = street_scene(600.0);
  LidarModel lidar;
  int frames = 60;
  double lidar_rate = 10.0;  ///< Hz
  double imu_rate = 200.0;   ///< Hz (0: no IMU)
  double t0 = 0.5;           ///< s, first stamp
  ImuBiasEstimate bias;
};

inline std::vector<Frame> make_sequence(const SequenceSpec& spec) {
  std::vector<Frame> frames;
  const auto lidar_pose = [&](double t) { return spec.trajectory.pose(t) * spec.T_body_lidar; };
  double prev = spec.t0 - 1.0 / spec.lidar_rate;
  for (int i = 0; i < spec.frames; ++i) {
    Frame f;
    f.index = static_cast<std::size_t>(i);
    f.stamp = spec.t0 + i / spec.lidar_rate;
    f.cloud = cast_sweep(spec.scene, spec.lidar, f.stamp, lidar_pose);
    if (spec.imu_rate > 0.0) {
      const double dt = 1.0 / spec.imu_rate;
      for (double t = std::ceil(prev / dt - 1e-9) * dt; t <= f.stamp + 1e-9; t += dt) {
        if (t > prev + 1e-9) f.imu.push_back(spec.trajectory.imu(t, spec.bias));
      }
    }
    f.T_world_lidar_gt = lidar_pose(f.stamp);
    frames.push_back(std::move(f));
    prev = f.stamp;
  }
  return frames;
}

/// Frame-to-frame errors of an estimate against the frames' ground truth.
struct FrameErrors {
  double trans_rmse = 0.0;  ///< m
  double rot_rmse = 0.0;    ///< rad
  double trans_max = 0.0;
};
inline FrameErrors frame_errors(const std::vector<Frame>& frames, const std::vector<SE3>& est,
                                std::size_t from = 0) {
  FrameErrors e;
  double st = 0.0;
  double sr = 0.0;
  int n = 0;
  for (std::size_t k = from; k + 1 < est.size(); ++k) {
    const SE3 dg = frames[k].T_world_lidar_gt->inverse() * *frames[k + 1].T_world_lidar_gt;
    const SE3 E = dg.inverse() * (est[k].inverse() * est[k + 1]);
    st += E.translation().squaredNorm();
    sr += E.so3().log().squaredNorm();
    e.trans_max = std::max(e.trans_max, E.translation().norm());
    ++n;
  }
  e.trans_rmse = std::sqrt(st / std::max(1, n));
  e.rot_rmse = std::sqrt(sr / std::max(1, n));
  return e;
}

/// A data set built in memory (frames precomputed), for the pipeline tests.
class MemoryDataset final : public Dataset {
 public:
  MemoryDataset(DatasetInfo info, Calibration calib, std::vector<Frame> frames)
      : info_(std::move(info)), calib_(std::move(calib)), frames_(std::move(frames)) {
    info_.num_frames = frames_.size();
  }
  [[nodiscard]] const DatasetInfo& info() const override { return info_; }
  [[nodiscard]] const Calibration& calibration() const override { return calib_; }
  [[nodiscard]] Frame frame(std::size_t i) const override { return frames_.at(i); }

 private:
  DatasetInfo info_;
  Calibration calib_;
  std::vector<Frame> frames_;
};

}  // namespace liotrack::testing
