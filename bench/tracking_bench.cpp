// Tracking alone on KITTI-like detection streams (target: >= 5000 frames/s on one core), on
// the real PointRCNN detections of KITTI 0000, and the hot parts (assignment, ESKF).
//
//   ninja -C build-track -j2 tracking_bench
//   LIOTRACK_KITTI_DIR=/work/shared/data/kitti-tracking ./build-track/bench/tracking_bench
//       --benchmark_repetitions=10 --benchmark_report_aggregates_only=true   (one line)
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <random>

#include "liotrack/io/kitti_calib.hpp"
#include "liotrack/io/kitti_detections.hpp"
#include "liotrack/io/kitti_oxts.hpp"
#include "liotrack/core/assignment.hpp"
#include "liotrack/tracking/tracker.hpp"

namespace liotrack {
namespace {


struct Stream {
  std::vector<std::vector<Object3D>> detections;
  std::vector<std::optional<SE3>> poses;
  std::vector<double> stamps;
  double mean_detections = 0.0;
};

// A KITTI-like stream: the ego drives at 10 m/s; 10 cars, 3 pedestrians and 2 cyclists move on
// straight or curved paths (some parked) around it; each is detected within 50 m with 0.15 m
// noise, 10 % misses and 10 % heading flips; about 1.5 false positives a frame. Objects that
// fall behind are respawned ahead, so the stream stays at ~15 detections a frame.
Stream synthetic_stream(int frames, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  struct Mover {
    ObjectClass cls;
    Vec3 size;
    SE3 T;
    Vec6 xi;
  };
  const auto spawn = [&](ObjectClass cls, double ego_x) {
    Mover m;
    m.cls = cls;
    const bool car = cls == ObjectClass::Car;
    m.size = car ? Vec3(4.2 + 0.6 * u(gen), 1.7 + 0.2 * u(gen), 1.5)
                 : (cls == ObjectClass::Pedestrian ? Vec3(0.8, 0.6, 1.7) : Vec3(1.8, 0.6, 1.7));
    m.T = SE3::from_xyz_yaw(Vec3(ego_x + 5.0 + 40.0 * u(gen), -20.0 + 40.0 * u(gen), 0.8), 2 * kPi * u(gen));
    const double speed = car ? (u(gen) < 0.3 ? 0.0 : 15.0 * u(gen)) : (cls == ObjectClass::Pedestrian ? 1.4 : 5.0);
    m.xi << speed, 0, 0, 0, 0, 0.2 * (u(gen) - 0.5);
    return m;
  };
  std::vector<Mover> movers;
  for (int i = 0; i < 10; ++i) movers.push_back(spawn(ObjectClass::Car, 0.0));
  for (int i = 0; i < 3; ++i) movers.push_back(spawn(ObjectClass::Pedestrian, 0.0));
  for (int i = 0; i < 2; ++i) movers.push_back(spawn(ObjectClass::Cyclist, 0.0));
  Stream s;
  double count = 0.0;
  for (int k = 0; k < frames; ++k) {
    const double t = 0.1 * k;
    const SE3 T_world_lidar = SE3::from_xyz_yaw(Vec3(10.0 * t, 0.0, 1.7), 0.0);
    const SE3 T_lidar_world = T_world_lidar.inverse();
    std::vector<Object3D> dets;
    for (Mover& m : movers) {
      if (k > 0) m.T = m.T * SE3::exp(m.xi * 0.1);
      if ((T_lidar_world * m.T.translation()).x() < -10.0) m = spawn(m.cls, 10.0 * t);
      const Vec3 c = T_lidar_world * m.T.translation();
      if (c.head<2>().norm() > 50.0 || u(gen) < 0.1) continue;
      Object3D d;
      d.cls = m.cls;
      d.box.center = c + Vec3(0.15 * n(gen), 0.15 * n(gen), 0.05 * n(gen));
      d.box.size = m.size;
      d.box.yaw = wrap_angle(m.T.so3().yaw() + 0.04 * n(gen) + (u(gen) < 0.1 ? kPi : 0.0));
      d.score = 2.0 + 8.0 * u(gen);
      dets.push_back(d);
    }
    for (int f = 0; f < 3; ++f) {
      if (u(gen) > 0.5) continue;
      Object3D d;
      d.cls = ObjectClass::Car;
      d.box.center = Vec3(50.0 * u(gen), -20.0 + 40.0 * u(gen), -0.8);
      d.box.size = Vec3(2.0 + 2.0 * u(gen), 1.0 + 0.8 * u(gen), 1.4);
      d.box.yaw = 2 * kPi * u(gen);
      d.score = 3.0 * u(gen);
      dets.push_back(d);
    }
    count += static_cast<double>(dets.size());
    s.detections.push_back(std::move(dets));
    s.poses.emplace_back(T_world_lidar);
    s.stamps.push_back(t);
  }
  s.mean_detections = count / frames;
  return s;
}

std::optional<Stream> kitti_stream(const std::string& seq) {
  const char* env = std::getenv("LIOTRACK_KITTI_DIR");
  const std::filesystem::path root = env ? env : "/work/shared/data/kitti-tracking";
  if (!std::filesystem::exists(root / "training/calib" / (seq + ".txt"))) return std::nullopt;
  const Calibration calib = to_calibration(read_kitti_calib(root / "training/calib" / (seq + ".txt")));
  std::vector<Object3D> all;
  for (const char* cls : {"Car", "Pedestrian", "Cyclist"}) {
    const auto d = read_kitti_detections(root / "detections" / (std::string("pointrcnn_") + cls) / (seq + ".txt"),
                                         *calib.camera);
    all.insert(all.end(), d.begin(), d.end());
  }
  const auto T_world_imu = oxts_to_poses(read_oxts_tracking(root / "training/oxts" / (seq + ".txt")));
  Stream s;
  s.detections = group_by_frame(all, T_world_imu.size());
  for (std::size_t i = 0; i < T_world_imu.size(); ++i) {
    s.poses.emplace_back(T_world_imu[i] * calib.T_lidar_imu.inverse());
    s.stamps.push_back(0.1 * static_cast<double>(i));
  }
  s.mean_detections = static_cast<double>(all.size()) / static_cast<double>(s.detections.size());
  return s;
}

void run_tracker(benchmark::State& state, const Stream& s, TrackerMethod method, bool world) {
  const TrackerConfig cfg = TrackerConfig::preset(method);
  std::optional<Tracker> tracker(std::in_place, cfg);
  std::size_t k = 0;
  double t0 = 0.0;  // stamps keep increasing over repeated passes
  std::size_t tracks = 0;
  for (auto _ : state) {
    if (k == s.detections.size()) {
      k = 0;
      t0 += s.stamps.back() + 1.0;
      state.PauseTiming();
      tracker.emplace(cfg);
      state.ResumeTiming();
    }
    const TrackerStep step =
        tracker->update(t0 + s.stamps[k], s.detections[k], world ? s.poses[k] : std::nullopt);
    tracks += step.objects.size();
    benchmark::DoNotOptimize(step.objects.data());
    ++k;
  }
  state.SetItemsProcessed(state.iterations());  // items = frames
  state.counters["detections/frame"] = s.mean_detections;
  state.counters["tracks/frame"] = static_cast<double>(tracks) / static_cast<double>(state.iterations());
}

void BM_TrackSynthetic(benchmark::State& state) {
  static const Stream s = synthetic_stream(2000, 42);
  run_tracker(state, s, static_cast<TrackerMethod>(state.range(0)), true);
  state.SetLabel(std::string(kTrackerMethodNames[state.range(0)].second));
}
BENCHMARK(BM_TrackSynthetic)->DenseRange(0, 4);

void BM_TrackKitti0000(benchmark::State& state) {
  static const std::optional<Stream> s = kitti_stream("0000");
  if (!s) {
    state.SkipWithError("KITTI data not found (LIOTRACK_KITTI_DIR)");
    return;
  }
  run_tracker(state, *s, static_cast<TrackerMethod>(state.range(0)), state.range(1) != 0);
  state.SetLabel(std::string(kTrackerMethodNames[state.range(0)].second) +
                 (state.range(1) ? " world" : " lidar"));
}
BENCHMARK(BM_TrackKitti0000)->Args({0, 1})->Args({0, 0})->Args({4, 1});

void BM_Assignment(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937_64 gen(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd c(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) c(i, j) = u(gen) < 0.7 ? kForbidden : u(gen);
  }
  for (auto _ : state) benchmark::DoNotOptimize(solve_assignment(c).total_cost);
}
BENCHMARK(BM_Assignment)->Arg(5)->Arg(10)->Arg(20)->Arg(50);

void BM_EskfPredictUpdate(benchmark::State& state) {
  EskfConfig cfg;
  const Mat6 V = cfg.observation_covariance(SO3());
  ObjectEskf f(cfg, SE3::from_xyz_yaw(Vec3(10, 2, 0), 0.3), V);
  int k = 0;
  for (auto _ : state) {
    f.predict(0.1);
    f.update(SE3::from_xyz_yaw(Vec3(10 + 0.5 * ++k, 2, 0), 0.3), V);
    benchmark::DoNotOptimize(f.covariance().data());
  }
}
BENCHMARK(BM_EskfPredictUpdate);

}  // namespace
}  // namespace liotrack

BENCHMARK_MAIN();
