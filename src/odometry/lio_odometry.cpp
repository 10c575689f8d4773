#include "liotrack/odometry/lio_odometry.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "liotrack/cloud/voxel_downsample.hpp"
#include "liotrack/core/stopwatch.hpp"
#include "liotrack/odometry/gnss_reference.hpp"
#include "liotrack/odometry/imu_factors.hpp"
#include "liotrack/odometry/imu_initializer.hpp"
#include "liotrack/odometry/lidar_factors.hpp"
#include "liotrack/odometry/marginalization.hpp"
#include "liotrack/odometry/motion_factors.hpp"

namespace liotrack {

std::string LioOdometry::state_block(std::size_t k, const char* part) {
  std::string name = "x";
  name.append(std::to_string(k)).append("/").append(part);
  return name;
}

namespace {

struct WindowState {
  std::size_t index = 0;
  double t = 0.0;
  bool keyframe = false;
  std::optional<ImuPreintegration> pre;  // LIO: from the previous window state
  FactorId imu_factor = 0;
  double imu_end = 0.0;  // last IMU sample time when `pre` was integrated (s)
};

enum class Phase : std::uint8_t { LidarOnly, Lio };

// A Gaussian prior x (-) x0 ~ N(0, diag(sigma^2)) on blocks, as a MarginalizationPrior with
// H = diag(1 / sigma^2) and b = 0.
std::shared_ptr<MarginalizationPrior> gaussian_prior(std::vector<PriorBlock> blocks,
                                                     const Eigen::VectorXd& sigmas) {
  const Eigen::VectorXd info = sigmas.array().square().inverse();
  return std::make_shared<MarginalizationPrior>(std::move(blocks), Eigen::MatrixXd(info.asDiagonal()),
                                                Eigen::VectorXd::Zero(sigmas.size()));
}

PriorBlock pose_prior_block(const SE3& T) {
  PriorBlock b{BlockKind::Pose, 6, std::vector<double>(7)};
  write_pose(T, b.x0.data());
  return b;
}
PriorBlock vector_prior_block(const Eigen::VectorXd& v) {
  return {BlockKind::Vector, static_cast<int>(v.size()), std::vector<double>(v.data(), v.data() + v.size())};
}

}  // namespace

struct LioOdometry::Impl {
  OdometryConfig cfg;
  Calibration calib;
  WarningSink sink;
  VoxelHashMap map;
  Registration registration;
  Registration fine_registration;  // the coarse-to-fine stage (fine_registration_voxel > 0)
  Smoother smoother;
  ImuBuffer imu;
  Trajectory trajectory;
  WindowHook hook;
  PointFilter point_filter;

  Phase phase = Phase::LidarOnly;
  std::deque<WindowState> window;
  bool have_last = false;
  double last_stamp = 0.0;
  SE3 last_T_wl;
  Vec6 last_twist = Vec6::Zero();  // LiDAR frame [v; w]
  Vec3 gravity = Vec3::Zero();
  SE3 T_body_lidar;                // LIO: IMU <- LiDAR
  std::vector<StampedPose> init_history;  // LiDAR poses while LiDAR-only, for IMU init
  double last_init_warning = -1e300;
  bool warned_no_time = false;
  bool warned_gnss_attitude = false;
  bool warned_gnss_offset = false;
  bool warned_dense_fallback = false;
  bool imu_seen = false;
  std::optional<double> first_lidar_stamp;
  GnssReference gnss;
  SE3 last_correction;  // T_world_map of the newest state (identity without GNSS)
  OdometryStep* step = nullptr;
  struct Bootstrap {  // the first sweep, kept raw until a motion estimate exists
    std::size_t index;
    std::vector<Vec3> raw;
    std::vector<float> times;
    double t_min;
    double t_max;
  };
  std::optional<Bootstrap> boot;
  double model_sse = 0.0;  // adaptive kernel: sum of squared prediction errors
  int model_samples = 0;

  Impl(const OdometryConfig& c, const Calibration& cal, WarningSink s)
      : cfg(c), calib(cal), sink(std::move(s)), map(c.map), registration(with_threads(c)),
        fine_registration(fine_config(c)), smoother(solver_config(c)) {
    T_body_lidar = calib.T_lidar_imu.inverse();
  }
  static RegistrationConfig with_threads(const OdometryConfig& c) {
    RegistrationConfig r = c.registration;
    r.num_threads = c.num_threads;
    return r;
  }
  static RegistrationConfig fine_config(const OdometryConfig& c) {
    RegistrationConfig r = with_threads(c);
    r.max_iterations = c.fine_iterations;
    return r;
  }
  static SmootherConfig solver_config(const OdometryConfig& c) {
    SmootherConfig s = c.smoother;
    s.num_threads = c.num_threads;
    return s;
  }

  void warn(const std::string& msg) {
    if (step) step->warnings.push_back(msg);
    liotrack::warn(sink, msg);
  }

  [[nodiscard]] bool lio_wanted() const { return cfg.mode != OdometryMode::LidarOnly; }
  [[nodiscard]] SE3 body_lidar() const { return phase == Phase::Lio ? T_body_lidar : SE3(); }

  // --- window bookkeeping -------------------------------------------------------------
  void remove_state(const WindowState& s) {
    for (const char* part : {"pose", "vel", "bias", "twist", "corr"}) {
      const std::string n = state_block(s.index, part);
      if (smoother.has_block(n)) smoother.remove_block(n);
    }
  }
  void clear_window() {
    for (const WindowState& s : window) remove_state(s);
    window.clear();
  }
  // The longest stretch of the IMU interval [t0, t1] without samples, the end included when
  // the IMU lags behind t1 (its last reading is then held).
  [[nodiscard]] double imu_gap(double t0, double t1) const {
    return std::max(imu.max_gap(t0, t1), t1 - imu.back_time());
  }
  // The covariance factor of an interval with that gap: 1 up to max_imu_gap,
  // (1 + gap / max_imu_gap)^2 beyond.
  [[nodiscard]] double imu_gap_inflation(double t0, double t1) const {
    const double gap = imu_gap(t0, t1);
    if (gap <= cfg.max_imu_gap) return 1.0;
    const double s = 1.0 + gap / cfg.max_imu_gap;
    return s * s;
  }

  void replace_imu_factor(std::size_t i) {
    WindowState& s = window[i];
    const WindowState& prev = window[i - 1];
    smoother.remove_factor(s.imu_factor);
    s.imu_factor = smoother.add_factor(std::make_shared<ImuFactor>(*s.pre, gravity),
                                       {state_block(prev.index, "pose"), state_block(prev.index, "vel"),
                                        state_block(prev.index, "bias"), state_block(s.index, "pose"),
                                        state_block(s.index, "vel")});
  }

  // An IMU that lags the LiDAR (its sample after a sweep arrives with the next one, as with
  // KITTI's packets on the scanner's stamps) left the end of the newest state's interval on a
  // held reading. Once later samples are in, its preintegration is redone from the buffer over
  // the same interval, with the same bias and the gap inflation of the samples now known, and
  // its factor replaced.
  void refresh_newest_imu_factor() {
    if (window.size() < 2) return;
    WindowState& s = window.back();
    if (!s.pre || s.imu_end >= s.t - 1e-6 || imu.empty() || imu.back_time() <= s.imu_end) return;
    const WindowState& prev = window[window.size() - 2];
    if (imu.front_time() > prev.t) return;  // the start has left the buffer
    ImuPreintegration pre(cfg.imu, s.pre->bias());
    imu.integrate(pre, prev.t, s.t);
    if (const double f = imu_gap_inflation(prev.t, s.t); f != 1.0) pre.inflate_covariance(f);
    s.pre = std::move(pre);
    s.imu_end = imu.back_time();
    replace_imu_factor(window.size() - 1);
  }

  void marginalize_oldest() {
    const WindowState& s = window.front();
    std::vector<std::string> names;
    for (const char* part : {"pose", "vel", "bias", "twist", "corr"}) {
      const std::string n = state_block(s.index, part);
      if (smoother.has_block(n)) names.push_back(n);
    }
    smoother.marginalize(names);
    window.pop_front();
  }

  [[nodiscard]] NavState nav(const WindowState& s) const {
    NavState x;
    x.t = s.t;
    x.T_world_body = smoother.pose(state_block(s.index, "pose"));
    x.v_world = smoother.vector(state_block(s.index, "vel"));
    x.bias = ImuBiasEstimate::from_vector(smoother.vector(state_block(s.index, "bias")));
    return x;
  }
  [[nodiscard]] Vec6 twist(const WindowState& s) const { return smoother.vector(state_block(s.index, "twist")); }
  [[nodiscard]] SE3 lidar_pose(const WindowState& s) const {
    return smoother.pose(state_block(s.index, "pose")) * body_lidar();
  }

  // Adds a first state with a prior (a chain start: first sweep, IMU initialised, reset).
  void start_lio_chain(std::size_t k, double t, const NavState& x) {
    clear_window();
    phase = Phase::Lio;
    smoother.add_pose_block(state_block(k, "pose"), x.T_world_body);
    smoother.add_vector_block(state_block(k, "vel"), x.v_world);
    smoother.add_vector_block(state_block(k, "bias"), x.bias.vector());
    Eigen::VectorXd sig(15);
    sig << Vec3::Constant(0.05), Vec3::Constant(0.005), Vec3::Constant(cfg.prior_velocity_sigma),
        Vec3::Constant(cfg.prior_acc_bias_sigma), Vec3::Constant(cfg.prior_gyro_bias_sigma);
    smoother.add_factor(gaussian_prior({pose_prior_block(x.T_world_body), vector_prior_block(x.v_world),
                                        vector_prior_block(x.bias.vector())},
                                       sig),
                        {state_block(k, "pose"), state_block(k, "vel"), state_block(k, "bias")});
    WindowState s;
    s.index = k;
    s.t = t;
    s.keyframe = true;
    window.push_back(std::move(s));
  }
  void start_lidar_chain(std::size_t k, double t, const SE3& T_wl, const Vec6& xi, double pose_sigma,
                         double velocity_sigma = 2.0) {
    clear_window();
    phase = Phase::LidarOnly;
    smoother.add_pose_block(state_block(k, "pose"), T_wl);
    smoother.add_vector_block(state_block(k, "twist"), xi);
    Eigen::VectorXd sig(12);
    sig << Vec3::Constant(pose_sigma), Vec3::Constant(0.1 * pose_sigma), Vec3::Constant(velocity_sigma),
        Vec3::Constant(0.5);
    smoother.add_factor(gaussian_prior({pose_prior_block(T_wl), vector_prior_block(xi)}, sig),
                        {state_block(k, "pose"), state_block(k, "twist")});
    WindowState s;
    s.index = k;
    s.t = t;
    s.keyframe = true;
    window.push_back(std::move(s));
  }

  void add_lidar_factor(std::size_t k, const RegistrationResult& reg) {
    if (cfg.lidar_factor == LidarFactorKind::Points && !reg.correspondences.empty()) {
      smoother.add_factor(std::make_shared<PointToPlaneFactor>(
                              reg.correspondences, body_lidar(),
                              cfg.registration.point_sigma / std::sqrt(cfg.lidar_information_scale)),
                          {state_block(k, "pose")});
    } else {
      smoother.add_factor(std::make_shared<LidarPoseFactor>(reg.T_world_lidar,
                                                            cfg.lidar_information_scale * reg.information,
                                                            body_lidar()),
                          {state_block(k, "pose")});
    }
  }

  // The fine stage of coarse to fine: the pose from fine_iterations more iterations on the
  // sweep at fine_registration_voxel; the information and point weights keep the coarse
  // stage's total (so the LiDAR's weight against the motion prior does not grow with the
  // number of points). A failed fine stage keeps the coarse result.
  void refine(RegistrationResult& reg, const std::vector<Vec3>& frame_pts, double kernel, bool keep) {
    const std::vector<Vec3> fine = voxel_downsample(std::span<const Vec3>(frame_pts), cfg.fine_registration_voxel);
    RegistrationResult f = fine_registration.align(fine, map, reg.T_world_lidar, keep, kernel);
    if (f.num_correspondences < static_cast<std::size_t>(cfg.registration.min_correspondences) ||
        !f.T_world_lidar.translation().allFinite()) {
      return;
    }
    reg.T_world_lidar = f.T_world_lidar;
    reg.rms = f.rms;
    if (keep) {
      const double scale = static_cast<double>(reg.correspondences.size()) /
                           static_cast<double>(std::max<std::size_t>(f.correspondences.size(), 1));
      for (PlaneCorrespondence& c : f.correspondences) c.weight *= scale;
      reg.correspondences = std::move(f.correspondences);
    }
  }

  // --- GNSS ---------------------------------------------------------------------------
  // The fixes of this sweep in ENU (those within gnss_max_time_offset of the stamp).
  std::vector<GnssMeasurement> gnss_fixes(const Frame& f) {
    std::vector<GnssMeasurement> out;
    if (!cfg.use_gnss) return out;
    for (const GnssFix& fix : f.gnss) {
      std::string why;
      auto m = gnss.measure(fix, cfg.gnss_std_scale, &why);
      if (!m) {
        warn(why);
        continue;
      }
      if (std::abs(fix.t - f.stamp) <= cfg.gnss_max_time_offset) {
        out.push_back(*m);
      } else if (!warned_gnss_offset) {
        std::ostringstream os;
        os << "GNSS fix at t=" << fix.t << " s is " << std::abs(fix.t - f.stamp) << " s from its sweep's stamp "
           << f.stamp << " s, more than gnss_max_time_offset (" << cfg.gnss_max_time_offset
           << " s): not used (further such fixes are not reported)";
        warn(os.str());
        warned_gnss_offset = true;
      }
    }
    return out;
  }
  [[nodiscard]] Vec3 lever_body() const {
    return phase == Phase::Lio ? cfg.gnss_lever_arm : Vec3(calib.T_lidar_imu * cfg.gnss_lever_arm);
  }
  // Once the world is aligned to ENU, every state carries a correction C_k = T_world_map (the
  // map stays where the LiDAR put it; GNSS moves the output), a random walk from state to state.
  void add_gnss_factors(std::size_t k, const std::vector<GnssMeasurement>& fixes) {
    if (!gnss.aligned()) return;
    const std::string c = state_block(k, "corr");
    const std::string pc = window.size() >= 2 ? state_block(window[window.size() - 2].index, "corr") : "";
    if (!pc.empty() && smoother.has_block(pc)) {
      smoother.add_pose_block(c, smoother.pose(pc));
      const double dt = window.back().t - window[window.size() - 2].t;
      Vec6 sig;
      sig << Vec3::Constant(cfg.gnss_correction_walk * std::sqrt(dt)),
          Vec3::Constant(cfg.gnss_correction_walk_rotation * std::sqrt(dt));
      // Anchored at the state's map pose: the walk is what the correction does to the vehicle.
      smoother.add_factor(std::make_shared<PoseBetweenFactor>(SE3(), sig, smoother.pose(state_block(k, "pose"))),
                          {pc, c});
    } else {
      smoother.add_pose_block(c, last_correction);
      Eigen::VectorXd sig(6);
      sig << Vec3::Constant(1.0), Vec3::Constant(0.01);
      smoother.add_factor(gaussian_prior({pose_prior_block(last_correction)}, sig), {c});
    }
    for (const GnssMeasurement& m : fixes) {
      smoother.add_factor(std::make_shared<GnssPositionFactor>(gnss.position_world(m), gnss.covariance_world(m),
                                                               lever_body(), true),
                          {state_block(k, "pose"), c}, Loss{LossKind::Huber, cfg.gnss_huber});
    }
  }
  // The world is aligned to ENU after the solve of the first sweep with an attituded fix.
  // The LiDAR's velocity (LiDAR frame) from the fix nearest the stamp that has a velocity and
  // an attitude: v_lidar = R_lidar_imu R_enu_imu^T v_enu (the lever-arm term w x l is left out).
  std::optional<Vec3> gnss_start_velocity(const Frame& f) const {
    if (!cfg.gnss_initial_velocity || !lio_wanted()) return std::nullopt;
    const GnssFix* best = nullptr;
    for (const GnssFix& fix : f.gnss) {
      if (!fix.velocity_enu || !fix.rpy || !fix.velocity_enu->allFinite() || !fix.rpy->allFinite()) continue;
      if (std::abs(fix.t - f.stamp) > cfg.gnss_max_time_offset) continue;
      if (!best || std::abs(fix.t - f.stamp) < std::abs(best->t - f.stamp)) best = &fix;
    }
    if (!best) return std::nullopt;
    return Vec3(calib.T_lidar_imu.so3() * (fix_attitude_enu(*best).inverse() * *best->velocity_enu));
  }

  void align_gnss(std::size_t k, const std::vector<GnssMeasurement>& fixes) {
    if (gnss.aligned() || fixes.empty()) return;
    const SE3 T_world_body = smoother.pose(state_block(k, "pose"));
    const SE3 T_world_imu = phase == Phase::Lio ? T_world_body : T_world_body * calib.T_lidar_imu;
    if (!gnss.align(fixes.front(), T_world_imu, cfg.gnss_lever_arm) && !warned_gnss_attitude) {
      warn("GNSS fixes carry no attitude: the world frame cannot be aligned to ENU, GNSS is not used");
      warned_gnss_attitude = true;
    }
  }

  OdometryStep process(const Frame& f);
  void try_imu_init(std::size_t k, const RegistrationResult* reg);
};

// The per-sweep flow. Each stage is a component; this function only wires them.
OdometryStep LioOdometry::Impl::process(const Frame& f) {
  OdometryStep out;
  step = &out;
  Stopwatch total;
  Stopwatch lap;
  out.index = f.index;
  out.stamp = f.stamp;
  const std::size_t k = f.index;

  // 1. Time checks: a sweep that is not after the previous one is skipped.
  if (!std::isfinite(f.stamp) || (have_last && !(f.stamp > last_stamp))) {
    std::ostringstream os;
    os.precision(17);
    os << "sweep " << k << ": stamp " << f.stamp << " s is not after the previous sweep (" << last_stamp
       << " s); skipped";
    warn(os.str());
    out.status = OdometryStatus::Skipped;
    out.T_world_lidar = last_T_wl;
    step = nullptr;
    return out;
  }
  if (have_last && f.stamp - last_stamp > cfg.max_sweep_gap) {
    std::ostringstream os;
    os << "sweep " << k << ": " << f.stamp - last_stamp << " s since the previous sweep (more than "
       << cfg.max_sweep_gap << " s): the motion prediction is uncertain";
    warn(os.str());
  }
  if (!first_lidar_stamp) first_lidar_stamp = f.stamp;
  for (const ImuSample& s : f.imu) {
    if (auto why = imu.push(s)) warn(*why);
  }
  if (!imu.empty() && !imu_seen && lio_wanted()) {
    imu_seen = true;
    if (imu.front_time() > *first_lidar_stamp + cfg.max_imu_gap) {
      std::ostringstream os;
      os << "IMU data starts at t=" << imu.front_time() << " s, " << imu.front_time() - *first_lidar_stamp
         << " s after the first sweep: the sweeps before were tracked LiDAR-only";
      warn(os.str());
    }
  }

  // 2. Preprocess: finite points within range, per-point times.
  f.cloud.check_consistent();
  std::vector<std::size_t> keep;
  keep.reserve(f.cloud.size());
  std::size_t non_finite = 0;
  const double r2min = cfg.min_range * cfg.min_range;
  const double r2max = cfg.max_range * cfg.max_range;
  for (std::size_t i = 0; i < f.cloud.size(); ++i) {
    const Vec3& p = f.cloud.points[i];
    if (!p.allFinite() || (f.cloud.has_time() && !std::isfinite(f.cloud.time[i]))) {
      ++non_finite;
      continue;
    }
    const double r2 = p.squaredNorm();
    if (r2 >= r2min && r2 <= r2max) keep.push_back(i);
  }
  if (non_finite > 0) {
    warn("sweep " + std::to_string(k) + ": " + std::to_string(non_finite) + " points with NaN/inf dropped");
  }
  PointCloud sweep = f.cloud.select(keep);
  out.num_points = sweep.size();
  std::vector<float> times;
  if (cfg.deskew.enabled) {
    const bool data_time = sweep.has_time() && cfg.deskew.time_source != PointTimeSource::Azimuth;
    if (data_time) {
      times = sweep.time;
    } else if (cfg.deskew.time_source == PointTimeSource::Data) {
      if (!warned_no_time) warn("sweeps have no per-point times (deskew.time_source = data): not de-skewed");
      warned_no_time = true;
    } else {
      times = azimuth_times(sweep.points, cfg.deskew);
    }
  }
  out.timing.preprocess = lap.lap();

  // 3. IMU availability in LIO; fall back to LiDAR-only when it stopped.
  if (phase == Phase::Lio && (imu.empty() || f.stamp - imu.back_time() > cfg.imu_timeout)) {
    std::ostringstream os;
    os << "sweep " << k << ": no IMU data since t=" << (imu.empty() ? 0.0 : imu.back_time())
       << " s: tracking LiDAR-only until the IMU returns (then it is initialised again)";
    warn(os.str());
    const std::size_t last_index = window.back().index;
    const double last_t = window.back().t;
    const SE3 T_wl = lidar_pose(window.back());
    start_lidar_chain(last_index, last_t, T_wl, last_twist, 0.01);
    init_history.clear();
  }

  // 4. Prediction and de-skew.
  SE3 T_pred_wl = last_T_wl;
  std::optional<ImuPreintegration> pre_step;
  NavState x_pred;
  SweepMotion motion;
  double t_min = 0.0;
  double t_max = 0.0;
  for (float t : times) {
    t_min = std::min(t_min, static_cast<double>(t));
    t_max = std::max(t_max, static_cast<double>(t));
  }
  if (phase == Phase::Lio) {
    refresh_newest_imu_factor();
    const WindowState& newest = window.back();
    const NavState xn = nav(newest);
    pre_step.emplace(cfg.imu, xn.bias);
    imu.integrate(*pre_step, newest.t, f.stamp);
    if (const double gap = imu_gap(newest.t, f.stamp); gap > cfg.max_imu_gap) {
      std::ostringstream os;
      os << "sweep " << k << ": IMU gap of " << gap << " s before t=" << f.stamp
         << " s: its readings are interpolated across and the factor is weakened";
      warn(os.str());
      pre_step->inflate_covariance(imu_gap_inflation(newest.t, f.stamp));
    }
    x_pred = pre_step->predict(xn, gravity);
    T_pred_wl = x_pred.T_world_body * T_body_lidar;
    if (!times.empty()) {
      motion = SweepMotion::from_imu(imu, f.stamp, x_pred, gravity, T_body_lidar, t_min, t_max,
                                     cfg.deskew.table_size);
    }
  } else if (!window.empty()) {
    const WindowState& newest = window.back();
    const Vec6 xi = twist(newest);
    T_pred_wl = lidar_pose(newest) * SE3::exp((f.stamp - newest.t) * xi);
    if (!times.empty()) motion = SweepMotion::constant_twist(xi, t_min, t_max, cfg.deskew.table_size);
  }
  std::vector<Vec3> raw_points;
  if (!times.empty()) {
    raw_points = sweep.points;
    motion.apply(sweep.points, times);
  }
  if (point_filter) {
    // Points of other components' choosing (dynamic objects) leave before registration and
    // map insertion.
    const std::vector<std::uint8_t> keep_flags = point_filter(sweep, f.stamp, T_pred_wl);
    if (!keep_flags.empty()) {
      if (keep_flags.size() != sweep.size()) {
        throw std::logic_error("LioOdometry: the point filter returned " + std::to_string(keep_flags.size()) +
                               " flags for " + std::to_string(sweep.size()) + " points");
      }
      std::vector<std::size_t> kept;
      kept.reserve(sweep.size());
      for (std::size_t i = 0; i < sweep.size(); ++i) {
        if (keep_flags[i] != 0) kept.push_back(i);
      }
      if (kept.size() != sweep.size()) {
        out.num_filtered_points = sweep.size() - kept.size();
        sweep = sweep.select(kept);
        const auto pick = [&kept](auto& v) {
          if (v.empty()) return;
          std::remove_reference_t<decltype(v)> w;
          w.reserve(kept.size());
          for (std::size_t i : kept) w.push_back(v[i]);
          v = std::move(w);
        };
        pick(times);
        pick(raw_points);
      }
    }
  }
  out.timing.deskew = lap.lap();

  // 5. Downsample (KISS-ICP: a finer grid for the map, a coarser one for registration). The
  // map points keep their raw positions and times: they are de-skewed again with the
  // optimised motion before they enter the map.
  const std::vector<std::size_t> map_idx = voxel_downsample_indices(sweep.points, cfg.map_voxel);
  std::vector<Vec3> frame_pts;
  std::vector<Vec3> frame_raw;
  std::vector<float> frame_times;
  frame_pts.reserve(map_idx.size());
  for (std::size_t i : map_idx) frame_pts.push_back(sweep.points[i]);
  if (!times.empty()) {
    frame_raw.reserve(map_idx.size());
    frame_times.reserve(map_idx.size());
    for (std::size_t i : map_idx) {
      frame_raw.push_back(raw_points[i]);
      frame_times.push_back(times[i]);
    }
  }
  const std::vector<Vec3> source = voxel_downsample(std::span<const Vec3>(frame_pts), cfg.registration_voxel);
  out.num_registration_points = source.size();
  out.timing.downsample = lap.lap();

  // 6. Registration.
  RegistrationResult reg;
  bool registered = false;
  // An empty map (first sweep, or every sweep so far empty) is started from this sweep; a
  // LiDAR-only chain without any LiDAR factor so far is restarted here.
  const bool map_empty = map.empty();
  const bool first = map_empty && (window.empty() || phase == Phase::LidarOnly);
  if (first && static_cast<int>(source.size()) < cfg.min_points) {
    warn("sweep " + std::to_string(k) + ": only " + std::to_string(source.size()) +
         " points after downsampling (min_points " + std::to_string(cfg.min_points) +
         "): the map starts with a later sweep");
  }
  if (!first) {
    if (static_cast<int>(source.size()) < cfg.min_points) {
      warn("sweep " + std::to_string(k) + ": only " + std::to_string(source.size()) +
           " points after downsampling (min_points " + std::to_string(cfg.min_points) +
           "): not registered, pose predicted");
    } else if (map_empty) {
      warn("sweep " + std::to_string(k) + ": the map is empty: the sweep starts it at the predicted pose");
    } else {
      const double sigma = model_samples > 0 ? std::sqrt(model_sse / model_samples) : cfg.initial_model_error;
      const double kernel = std::clamp(sigma / 3.0, cfg.registration.kernel_scale, 1.0);
      const bool keep = cfg.lidar_factor == LidarFactorKind::Points;
      reg = registration.align(source, map, T_pred_wl, keep, kernel);
      registered = reg.num_correspondences >= static_cast<std::size_t>(cfg.registration.min_correspondences) &&
                   reg.T_world_lidar.translation().allFinite();
      if (registered && cfg.fine_registration_voxel > 0.0) refine(reg, frame_pts, kernel, keep);
      if (!registered) {
        warn("sweep " + std::to_string(k) + ": registration failed (" + std::to_string(reg.num_correspondences) +
             " correspondences): pose predicted");
      }
      if (registered) {
        // KISS-ICP's model error: translation plus rotation at a 30 m lever arm.
        const SE3 dev = T_pred_wl.inverse() * reg.T_world_lidar;
        const double err = dev.translation().norm() + 2.0 * 30.0 * std::sin(0.5 * dev.so3().log().norm());
        const double moved = (reg.T_world_lidar.translation() - last_T_wl.translation()).norm();
        if (moved > cfg.min_motion) {
          model_sse += err * err;
          ++model_samples;
        }
      }
      out.num_correspondences = reg.num_correspondences;
      out.registration_rms = reg.rms;
      out.degenerate = reg.degenerate();
      if (registered && reg.degenerate()) {
        warn("sweep " + std::to_string(k) + ": registration is degenerate in " +
             std::to_string(reg.degenerate_directions) + " direction(s); the motion prior holds them");
      }
    }
  }
  out.timing.registration = lap.lap();

  // 7. The window: drop the newest state when it is not a keyframe (merging its IMU interval
  // into the new one), or marginalise the oldest when full; then add this sweep's state.
  const std::vector<GnssMeasurement> fixes = gnss_fixes(f);
  if (first) {
    Vec6 xi0 = Vec6::Zero();
    double v_sigma = 2.0;
    if (const std::optional<Vec3> v0 = gnss_start_velocity(f)) {
      xi0.head<3>() = *v0;
      v_sigma = cfg.gnss_velocity_sigma;
      std::ostringstream os;
      os << "sweep " << k << ": starting at " << v0->norm() << " m/s, the velocity of the GNSS/INS fix";
      warn(os.str());
    }
    start_lidar_chain(k, f.stamp, window.empty() ? SE3() : T_pred_wl, xi0, 1e-3, v_sigma);
    add_gnss_factors(k, fixes);
  } else {
    std::optional<ImuPreintegration> pre_total = pre_step;
    if (!window.back().keyframe) {
      if (pre_total && window.back().pre) {
        ImuPreintegration merged = *window.back().pre;
        merged.append(*pre_total);
        pre_total = std::move(merged);
      }
      remove_state(window.back());
      window.pop_back();
    } else if (static_cast<int>(window.size()) >= cfg.window_size) {
      marginalize_oldest();
    }
    const WindowState& prev = window.back();
    WindowState s;
    s.index = k;
    s.t = f.stamp;
    const SE3 T_init_wl = registered ? reg.T_world_lidar : T_pred_wl;
    if (phase == Phase::Lio) {
      smoother.add_pose_block(state_block(k, "pose"), T_init_wl * T_body_lidar.inverse());
      smoother.add_vector_block(state_block(k, "vel"), x_pred.v_world);
      smoother.add_vector_block(state_block(k, "bias"), smoother.vector(state_block(prev.index, "bias")));
      s.imu_factor = smoother.add_factor(std::make_shared<ImuFactor>(*pre_total, gravity),
                                         {state_block(prev.index, "pose"), state_block(prev.index, "vel"),
                                          state_block(prev.index, "bias"), state_block(k, "pose"),
                                          state_block(k, "vel")});
      smoother.add_factor(std::make_shared<BiasRandomWalkFactor>(pre_total->delta_t(), cfg.imu),
                          {state_block(prev.index, "bias"), state_block(k, "bias")});
      s.pre = std::move(pre_total);
      s.imu_end = imu.back_time();  // the samples of this sweep are all in since the prediction
    } else {
      smoother.add_pose_block(state_block(k, "pose"), T_init_wl);
      smoother.add_vector_block(state_block(k, "twist"), twist(prev));
      smoother.add_factor(std::make_shared<ConstantVelocityFactor>(f.stamp - prev.t, cfg.cv_acc_sigma,
                                                                   cfg.cv_angacc_sigma),
                          {state_block(prev.index, "pose"), state_block(prev.index, "twist"),
                           state_block(k, "pose"), state_block(k, "twist")});
    }
    window.push_back(std::move(s));
    if (registered) add_lidar_factor(k, reg);
    add_gnss_factors(k, fixes);
  }
  if (hook) hook(smoother, k);
  const SolveSummary summary = smoother.solve();
  if (!summary.usable) warn("sweep " + std::to_string(k) + ": the window solve failed; estimate kept");
  if (summary.dense_fallback && !warned_dense_fallback) {
    warn("the sparse linear solver was asked for, but this Ceres has no sparse library: solving dense");
    warned_dense_fallback = true;
  }
  align_gnss(k, fixes);

  // 8. Read the estimate; sanity checks; keyframe decision; bias re-integration.
  WindowState& cur = window.back();
  SE3 T_wl = lidar_pose(cur);
  Vec3 v_world;
  if (phase == Phase::Lio) {
    const NavState x = nav(cur);
    const Vec3 w = imu.empty() ? Vec3::Zero() : Vec3(imu.at(f.stamp).gyro - x.bias.gyro);
    v_world = x.v_world + x.T_world_body.so3() * w.cross(T_body_lidar.translation());
    out.bias = x.bias;
    last_twist << T_wl.so3().inverse() * v_world, T_body_lidar.so3().inverse() * w;
  } else {
    const Vec6 xi = twist(cur);
    v_world = T_wl.so3() * xi.head<3>();
    last_twist = xi;
  }
  if (!T_wl.translation().allFinite() || !v_world.allFinite() || v_world.norm() > cfg.max_speed) {
    std::ostringstream os;
    os << "sweep " << k << ": the estimate diverged (speed " << v_world.norm()
       << " m/s); the window is reset at the registered pose";
    warn(os.str());
    const SE3 T_reset = registered ? reg.T_world_lidar : last_T_wl;
    start_lidar_chain(k, f.stamp, T_reset, Vec6::Zero(), 0.01);
    init_history.clear();
    T_wl = T_reset;
    v_world.setZero();
    last_twist.setZero();
    out.bias = ImuBiasEstimate{};
  }
  if (window.size() == 1 || map_empty) {
    window.back().keyframe = true;  // a chain start, or the sweep that starts the map
  } else {
    const WindowState& kf = window[window.size() - 2];
    const SE3 rel = lidar_pose(kf).inverse() * T_wl;
    window.back().keyframe = rel.translation().norm() >= cfg.keyframes.distance ||
                             rel.so3().log().norm() >= cfg.keyframes.angle ||
                             f.stamp - kf.t >= cfg.keyframes.max_interval;
  }
  if (phase == Phase::Lio) {
    for (std::size_t i = 1; i < window.size(); ++i) {
      WindowState& s = window[i];
      if (!s.pre) continue;
      const ImuBiasEstimate b = ImuBiasEstimate::from_vector(smoother.vector(state_block(window[i - 1].index, "bias")));
      if ((b.acc - s.pre->bias().acc).norm() > cfg.reintegrate_acc_bias ||
          (b.gyro - s.pre->bias().gyro).norm() > cfg.reintegrate_gyro_bias) {
        s.pre->reintegrate(b);
        // Re-integration starts from a zero covariance: the gap inflation goes on again (while
        // the buffer still holds the interval).
        if (imu.front_time() <= window[i - 1].t) {
          if (const double f = imu_gap_inflation(window[i - 1].t, s.t); f != 1.0) s.pre->inflate_covariance(f);
        }
        replace_imu_factor(i);
      }
    }
  }
  out.is_keyframe = window.back().keyframe;
  out.timing.optimization = lap.lap();

  // 9. Map update with the optimised pose and motion. The first sweep entered the map before
  // any motion was known: once the second one is registered it is replaced, de-skewed with
  // the first state's estimated twist.
  const auto insert = [&](std::vector<Vec3> pts, const SE3& T) {
    for (Vec3& p : pts) p = T * p;
    map.update(pts, T.translation());
  };
  if (!frame_times.empty() && window.size() >= 1) {
    const WindowState& cw = window.back();
    const SweepMotion final_motion =
        phase == Phase::Lio
            ? SweepMotion::from_imu(imu, f.stamp, nav(cw), gravity, T_body_lidar, t_min, t_max, cfg.deskew.table_size)
            : SweepMotion::constant_twist(twist(cw), t_min, t_max, cfg.deskew.table_size);
    frame_pts = frame_raw;
    final_motion.apply(frame_pts, frame_times);
  }
  if (boot && registered && phase == Phase::LidarOnly && smoother.has_block(state_block(boot->index, "twist"))) {
    std::vector<Vec3> pts = boot->raw;
    SweepMotion::constant_twist(smoother.vector(state_block(boot->index, "twist")), boot->t_min, boot->t_max,
                                cfg.deskew.table_size)
        .apply(pts, boot->times);
    map.clear();
    insert(std::move(pts), smoother.pose(state_block(boot->index, "pose")));
    boot.reset();
  } else if (!map_empty) {
    boot.reset();
  }
  if ((registered || map_empty) && (cfg.map_update == MapUpdate::EverySweep || out.is_keyframe || map_empty)) {
    insert(frame_pts, T_wl);
  }
  if (map_empty && !frame_times.empty() && !map.empty()) {
    boot = Bootstrap{k, std::move(frame_raw), std::move(frame_times), t_min, t_max};
  }
  out.timing.map_update = lap.lap();

  // 10. IMU initialisation once enough LiDAR-only sweeps are covered by IMU data.
  if (smoother.has_block(state_block(k, "corr"))) last_correction = smoother.pose(state_block(k, "corr"));
  out.T_world_lidar = last_correction * T_wl;
  out.velocity = v_world;
  out.lio = phase == Phase::Lio;
  out.status = (registered || first) ? OdometryStatus::Tracking : OdometryStatus::Degraded;
  if (phase == Phase::LidarOnly && lio_wanted()) {
    if (!imu.empty()) {
      if (registered || first) init_history.push_back({f.stamp, T_wl});
      try_imu_init(k, registered ? &reg : nullptr);
    }
    if (phase == Phase::LidarOnly && out.status == OdometryStatus::Tracking) out.status = OdometryStatus::Initializing;
  }
  if (cfg.output_deskewed) out.deskewed = std::move(sweep);
  double keep_from = window.front().t;
  if (!init_history.empty()) keep_from = std::min(keep_from, init_history.front().t);
  imu.discard_before(keep_from - 1.0);

  have_last = true;
  last_stamp = f.stamp;
  last_T_wl = T_wl;
  trajectory.push_back(f.stamp, out.T_world_lidar);
  out.timing.total = total.elapsed();
  step = nullptr;
  return out;
}

void LioOdometry::Impl::try_imu_init(std::size_t k, const RegistrationResult* reg) {
  // Only the poses covered by IMU data count.
  while (!init_history.empty() && init_history.front().t < imu.front_time()) {
    init_history.erase(init_history.begin());
  }
  if (init_history.size() < 5 || init_history.back().t - init_history.front().t < cfg.init_duration) return;
  if (imu.back_time() < init_history.back().t - cfg.max_imu_gap) return;
  // Keep the most recent init_duration (plus one sweep) of poses.
  while (init_history.size() > 5 && init_history.back().t - init_history[1].t >= cfg.init_duration) {
    init_history.erase(init_history.begin());
  }
  const double t0 = init_history.front().t;
  const double t1 = init_history.back().t;
  double motion = 0.0;
  for (const StampedPose& p : init_history) {
    motion = std::max(motion, (p.T_world_body.translation() - init_history.front().T_world_body.translation()).norm());
  }
  const ImuStillness still = imu_stillness(imu, t0, t1);
  std::vector<StampedPose> body;
  for (const StampedPose& p : init_history) body.push_back({p.t, p.T_world_body * T_body_lidar.inverse()});
  ImuInitResult init;
  if (motion < cfg.static_max_motion && still.gyro_std < cfg.static_max_gyro_std &&
      still.acc_std < cfg.static_max_acc_std) {
    init = static_imu_init(imu, t0, t1, body.back().T_world_body.so3(), cfg.imu.gravity);
    init.velocities.assign(body.size(), Vec3::Zero());
  } else {
    init = dynamic_imu_init(body, imu, cfg.imu, cfg.init_gravity_tolerance, cfg.init_max_residual);
  }
  if (!init.success) {
    if (t1 - last_init_warning >= cfg.init_duration) {
      warn("sweep " + std::to_string(k) + ": IMU initialisation not yet possible: " + init.reason);
      last_init_warning = t1;
    }
    return;
  }
  gravity = init.gravity_world;
  NavState x;
  x.t = t1;
  x.T_world_body = body.back().T_world_body;
  x.v_world = init.velocities.back();
  x.bias = init.bias;
  start_lio_chain(k, t1, x);
  if (reg) add_lidar_factor(k, *reg);
  std::ostringstream os;
  os << "IMU initialised at sweep " << k << " (" << (init.static_start ? "static" : "dynamic")
     << " start, |g| error " << init.gravity_norm_error << " m/s^2, residual " << init.residual_rms
     << " m/s, gyro bias " << init.bias.gyro.norm()
     << " rad/s)";
  warn(os.str());
  init_history.clear();
}

LioOdometry::LioOdometry(const OdometryConfig& config, const Calibration& calibration, WarningSink warnings) {
  config.validate();
  impl_ = std::make_unique<Impl>(config, calibration, std::move(warnings));
}
LioOdometry::~LioOdometry() = default;
LioOdometry::LioOdometry(LioOdometry&&) noexcept = default;
LioOdometry& LioOdometry::operator=(LioOdometry&&) noexcept = default;

OdometryStep LioOdometry::process(const Frame& frame) { return impl_->process(frame); }
const VoxelHashMap& LioOdometry::map() const { return impl_->map; }
PointCloud LioOdometry::map_cloud() const { return impl_->map.point_cloud(); }
const Trajectory& LioOdometry::trajectory() const { return impl_->trajectory; }
Vec3 LioOdometry::gravity_world() const { return impl_->gravity; }
Smoother& LioOdometry::smoother() { return impl_->smoother; }
const OdometryConfig& LioOdometry::config() const { return impl_->cfg; }
void LioOdometry::set_window_hook(WindowHook hook) { impl_->hook = std::move(hook); }
void LioOdometry::set_point_filter(PointFilter filter) { impl_->point_filter = std::move(filter); }

Trajectory run_odometry(const Dataset& dataset, const OdometryConfig& config, const WarningSink& warnings,
                        std::vector<OdometryStep>* steps) {
  OdometryConfig cfg = config;
  if (!dataset.info().has_imu) cfg.mode = OdometryMode::LidarOnly;
  LioOdometry odom(cfg, dataset.calibration(), warnings);
  for (std::size_t i = 0; i < dataset.size(); ++i) {
    OdometryStep s = odom.process(dataset.frame(i));
    if (steps) steps->push_back(std::move(s));
  }
  return odom.trajectory();
}

}  // namespace liotrack
