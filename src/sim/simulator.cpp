#include "liotrack/sim/simulator.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "liotrack/sim/world_builder.hpp"
#include "sim_random.hpp"

namespace liotrack {

namespace {


int occlusion_level(double visible) {
  if (visible >= 0.8) return 0;
  if (visible >= 0.4) return 1;
  if (visible > 0.0) return 2;
  return 3;
}

template <class T>
std::vector<T> in_interval(const std::vector<T>& v, double t0, double t1) {
  // Samples with t0 < t <= t1 (v sorted by t).
  auto lo = std::upper_bound(v.begin(), v.end(), t0, [](double t, const T& s) { return t < s.t; });
  auto hi = std::upper_bound(v.begin(), v.end(), t1, [](double t, const T& s) { return t < s.t; });
  return {lo, hi};
}

int arena_threads(int threads) { return threads > 0 ? threads : tbb::task_arena::automatic; }

}  // namespace

struct Simulator::Models {
  LidarModel lidar;
  ImuModel imu;
  GnssModel gnss;
  CameraModel camera;
  DetectorModel detector;
};

Simulator::Simulator(ScenarioConfig config) : config_(std::move(config)) {
  config_.validate();
  world_ = build_world(config_);
  T_imu_lidar_ = config_.T_lidar_imu().inverse();
  models_ = std::make_unique<Models>(Models{LidarModel(config_.lidar), ImuModel(config_.imu), GnssModel(config_.gnss),
                                           CameraModel(config_.camera), DetectorModel(config_.detector)});
  info_.name = "sim-" + std::string(to_string(config_.scene));
  info_.num_frames = config_.num_frames();
  info_.lidar_rate = config_.rate;
  info_.has_lidar = true;
  info_.has_imu = config_.imu.enabled;
  info_.has_gnss = config_.gnss.enabled;
  info_.has_detections = config_.detector.enabled;
  info_.has_detections_2d = config_.camera.enabled;
  info_.has_gt_poses = true;
  info_.has_gt_objects = true;
  info_.has_point_labels = true;
  calibration_.T_lidar_imu = config_.T_lidar_imu();
  if (config_.camera.enabled) calibration_.camera = models_->camera.camera();

  const double t_end = stamp(info_.num_frames == 0 ? 0 : info_.num_frames - 1);
  if (config_.imu.enabled) {
    imu_ = models_->imu.generate(world_.ego, 0.0, t_end, stream_seed(config_.seed, "imu"), &imu_bias_);
  }
  if (config_.gnss.enabled) gnss_ = models_->gnss.generate(world_.ego, 0.0, t_end, stream_seed(config_.seed, "gnss"));

  // Persistent heading confusion of some parked cars: a two-state Markov chain per car.
  flips_.assign(world_.actors.size(), {});
  std::mt19937_64 rng(stream_seed(config_.seed, "detector_flip"));
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (auto& a : world_.actors) {
    const bool eligible = a.parked && (a.cls == ObjectClass::Car || a.cls == ObjectClass::Van);
    const double u = uni(rng);
    const bool flip0 = uni(rng) < 0.5;
    a.persistent_flip = eligible && u < config_.detector.persistent_flip_fraction;
    if (!a.persistent_flip) continue;
    auto& chain = flips_[static_cast<std::size_t>(a.id - 1)];
    chain.resize(info_.num_frames);
    bool state = flip0;
    for (std::size_t i = 0; i < info_.num_frames; ++i) {
      chain[i] = state;
      state = models_->detector.next_flip_state(state, rng);
    }
  }
}

Simulator::~Simulator() = default;

double Simulator::sweep_begin(std::size_t i) const { return static_cast<double>(i) / config_.rate; }
double Simulator::stamp(std::size_t i) const { return static_cast<double>(i + 1) / config_.rate; }

bool Simulator::persistent_flip(int actor_id, std::size_t frame) const {
  if (actor_id < 1 || static_cast<std::size_t>(actor_id) > flips_.size()) return false;
  const auto& chain = flips_[static_cast<std::size_t>(actor_id - 1)];
  return frame < chain.size() && chain[frame];
}

Frame Simulator::frame(std::size_t i) const {
  if (i >= info_.num_frames) {
    throw std::out_of_range("Simulator::frame: index " + std::to_string(i) + " >= " + std::to_string(info_.num_frames));
  }
  const double period = 1.0 / config_.rate;
  const double t0 = sweep_begin(i);
  const double ts = stamp(i);
  const double t_cam = t0 + 0.5 * period;
  Frame f;
  f.index = i;
  f.stamp = ts;
  {
    tbb::task_arena arena(arena_threads(config_.threads));
    arena.execute([&] {
      f.cloud = models_->lidar.render(
          world_, [this](double t) { return T_world_lidar(t); }, t0, period, ts,
          stream_seed(stream_seed(config_.seed, "lidar"), static_cast<std::uint64_t>(i)));
    });
  }
  const double t_prev = i == 0 ? -1e9 : stamp(i - 1);
  f.imu = in_interval(imu_, t_prev, ts);
  f.gnss = in_interval(gnss_, t_prev, ts);
  const SE3 T_wl = T_world_lidar(ts);
  const SE3 T_lw = T_wl.inverse();
  f.T_world_lidar_gt = T_wl;

  // Camera truths at the image time.
  const SE3 T_wl_cam = T_world_lidar(t_cam);
  const SE3 T_lw_cam = T_wl_cam.inverse();
  const Vec3 cam_origin = (T_wl_cam * models_->camera.T_lidar_cam()).translation();
  const std::vector<PosedActor> dyn_cam = world_.dynamic_at(t_cam);
  std::vector<CameraTruth> cam_truths;
  if (config_.camera.enabled) {
    for (const auto& a : world_.actors) {
      const ActorState s = a.state(t_cam, world_.scene);
      if (!s.active) continue;
      const Box3 box_l = a.box(s).transformed(T_lw_cam);
      if (box_l.center.norm() > config_.gt_range) continue;
      const auto proj = models_->camera.project(box_l);
      if (!proj) continue;
      CameraTruth c;
      c.id = a.id;
      c.cls = a.cls;
      c.box = proj->second;
      const double area = proj->first.area();
      c.truncation = area > 0.0 ? std::clamp(1.0 - proj->second.area() / area, 0.0, 1.0) : 1.0;
      c.visible = world_.visible_fraction(cam_origin, a, s, dyn_cam);
      c.distance = (a.box(s).center - cam_origin).norm();
      cam_truths.push_back(c);
    }
    std::mt19937_64 rng(stream_seed(stream_seed(config_.seed, "camera"), static_cast<std::uint64_t>(i)));
    f.detections_2d = models_->camera.detect(cam_truths, static_cast<int>(i), rng);
  }

  // Ground-truth objects at the stamp and the detector's view of them.
  const std::vector<PosedActor> dyn = world_.dynamic_at(ts);
  std::vector<DetectorTruth> det_truths;
  const Vec3 o = T_wl.translation();
  for (const auto& a : world_.actors) {
    const ActorState s = a.state(ts, world_.scene);
    if (!s.active) continue;
    const Box3 box_l = a.box(s).transformed(T_lw);
    const double dist = box_l.center.norm();
    if (dist > config_.gt_range) continue;
    const double visible = world_.visible_fraction(o, a, s, dyn);
    Object3D g;
    g.frame = static_cast<int>(i);
    g.id = a.id;
    g.cls = a.cls;
    g.box = box_l;
    g.score = 1.0;
    g.velocity = T_lw.so3() * s.velocity;
    const auto cam = std::find_if(cam_truths.begin(), cam_truths.end(), [&](const CameraTruth& c) { return c.id == a.id; });
    if (cam != cam_truths.end()) {
      g.image_box = cam->box;
      g.truncation = cam->truncation;
      g.occlusion = occlusion_level(cam->visible);
      const Vec3 c_cam = models_->camera.camera().T_cam_lidar * box_l.center;
      const double rotation_y = wrap_angle(-box_l.yaw - 0.5 * kPi);
      g.alpha = wrap_angle(rotation_y - std::atan2(c_cam.x(), c_cam.z()));
    } else {
      g.truncation = 1.0;
      g.occlusion = occlusion_level(visible);
    }
    f.objects_gt.push_back(g);
    if (!config_.detector.enabled || dist > config_.detector.max_range) continue;
    // When the beam crossed the object (azimuth at the stamp, clockwise from behind).
    const double az = std::atan2(box_l.center.y(), box_l.center.x());
    const double frac = std::clamp((kPi - az) / (2.0 * kPi), 0.0, 1.0);
    const ActorState s_obs = a.state(t0 + frac * period, world_.scene);
    DetectorTruth d;
    d.id = a.id;
    d.cls = a.cls;
    d.box = (s_obs.active ? a.box(s_obs) : a.box(s)).transformed(T_lw);
    d.distance = dist;
    d.visible = visible;
    if (a.persistent_flip) d.persistent_flip = persistent_flip(a.id, i);
    det_truths.push_back(d);
  }
  if (config_.detector.enabled) {
    std::vector<ObjectClass> fp_classes;
    if (config_.scene == SceneKind::Harbour) {
      fp_classes = {ObjectClass::Boat, ObjectClass::Boat, ObjectClass::Buoy};
    } else {
      fp_classes = {ObjectClass::Car, ObjectClass::Car, ObjectClass::Pedestrian, ObjectClass::Cyclist};
    }
    std::mt19937_64 rng(stream_seed(stream_seed(config_.seed, "detector"), static_cast<std::uint64_t>(i)));
    const double ground_z = (T_lw * Vec3(o.x(), o.y(), world_.scene.surface_height(o.x(), o.y()))).z();
    f.detections = models_->detector.detect(det_truths, static_cast<int>(i), fp_classes, ground_z, rng);
  }
  return f;
}

Trajectory Simulator::gt_lidar_trajectory() const {
  Trajectory t;
  for (std::size_t i = 0; i < info_.num_frames; ++i) t.push_back(stamp(i), T_world_lidar(stamp(i)));
  return t;
}

Trajectory Simulator::gt_imu_trajectory() const {
  Trajectory t;
  if (!imu_bias_.empty()) {
    for (const auto& b : imu_bias_) t.push_back(b.t, T_world_imu(b.t));
  } else {
    const double dt = 0.01;
    for (double s = 0.0; s <= stamp(info_.num_frames - 1) + 1e-9; s += dt) t.push_back(s, T_world_imu(s));
  }
  return t;
}

SimulatedSequence simulate(const ScenarioConfig& config) {
  const Simulator sim(config);
  SimulatedSequence out;
  out.config = sim.config();
  out.info = sim.info();
  out.calibration = sim.calibration();
  out.frames.resize(sim.num_frames());
  tbb::task_arena arena(arena_threads(config.threads));
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.frames.size(), 1), [&](const auto& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) out.frames[i] = sim.frame(i);
    });
  });
  out.gt_lidar = sim.gt_lidar_trajectory();
  out.gt_imu = sim.gt_imu_trajectory();
  out.imu = sim.imu();
  out.imu_bias = sim.imu_bias();
  out.gnss = sim.gnss();
  return out;
}

}  // namespace liotrack
