// Odometry benchmarks: per-sweep time on the real KITTI sweeps (median and p95, every stage,
// file reading excluded), accuracy on KITTI 0000 and on the simulator, peak memory, and a
// long simulated run whose memory must stay flat.
//   LIOTRACK_KITTI_DIR=/work/shared/data/kitti-tracking build/bench/odometry_bench
//   build/bench/odometry_bench --benchmark_filter=Kitti
// Each benchmark runs a whole sequence once (Iterations(1)); the numbers are in the counters.
// docs/odometry.md lists the results on this machine.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include "liotrack/geometry/alignment.hpp"
#include "liotrack/io/kitti_dataset.hpp"
#include "liotrack/odometry/lio_odometry.hpp"
#include "liotrack/sim/scenario_config.hpp"
#include "liotrack/sim/sim_dataset.hpp"
#include "liotrack/sim/simulator.hpp"

namespace {

namespace fs = std::filesystem;
using namespace liotrack;

fs::path kitti_dir() {
  const char* env = std::getenv("LIOTRACK_KITTI_DIR");
  return env && *env ? fs::path(env) : fs::path("/work/shared/data/kitti-tracking");
}

// Peak resident memory of the process (Linux: VmHWM; reset through clear_refs). Run one
// benchmark per process (--benchmark_filter) for a clean number.
void reset_peak_rss() { std::ofstream("/proc/self/clear_refs") << "5"; }
double peak_rss_mb() {
  std::ifstream f("/proc/self/status");
  std::string key;
  while (f >> key) {
    if (key == "VmHWM:") {
      double kb = 0;
      f >> kb;
      return kb / 1024.0;
    }
    f.ignore(1 << 12, '\n');
  }
  return 0.0;
}
double rss_mb() {
  std::ifstream f("/proc/self/status");
  std::string key;
  while (f >> key) {
    if (key == "VmRSS:") {
      double kb = 0;
      f >> kb;
      return kb / 1024.0;
    }
    f.ignore(1 << 12, '\n');
  }
  return 0.0;
}

// Metrics computed here (the benchmark links only odometry, io and sim; liotrack::eval has
// the general versions with the same definitions).
struct Metrics {
  double rpe_m = 0.0;         // RMSE of the frame-to-frame translation error
  double rpe_deg = 0.0;
  double ape_m = 0.0;         // RMSE after a rigid (Umeyama) alignment of the positions
  double ape_origin_m = 0.0;  // RMSE after aligning the first poses
  double kitti_pct = -1.0;    // KITTI odometry translation error over 100..800 m (-1: too short)
};
Metrics metrics(const std::vector<SE3>& ref, const std::vector<SE3>& est) {
  Metrics m;
  const std::size_t n = ref.size();
  double st = 0.0, sr = 0.0;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const SE3 E = (ref[k].inverse() * ref[k + 1]).inverse() * (est[k].inverse() * est[k + 1]);
    st += E.translation().squaredNorm();
    sr += std::pow(E.so3().log().norm() * 180.0 / 3.141592653589793, 2);
  }
  m.rpe_m = std::sqrt(st / static_cast<double>(n - 1));
  m.rpe_deg = std::sqrt(sr / static_cast<double>(n - 1));
  std::vector<Vec3> a, b;
  for (std::size_t k = 0; k < n; ++k) {
    a.push_back(est[k].translation());
    b.push_back(ref[k].translation());
  }
  const AlignmentResult al = align_se3(a, b);
  m.ape_m = al.rmse;
  const SE3 T0 = ref[0] * est[0].inverse();
  double so = 0.0;
  for (std::size_t k = 0; k < n; ++k) so += ((T0 * est[k]).translation() - ref[k].translation()).squaredNorm();
  m.ape_origin_m = std::sqrt(so / static_cast<double>(n));
  // KITTI devkit: every 10th start frame, lengths 100..800 m of reference path.
  std::vector<double> dist(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) dist[k] = dist[k - 1] + (ref[k].translation() - ref[k - 1].translation()).norm();
  double sum = 0.0;
  int count = 0;
  for (std::size_t f = 0; f < n; f += 10) {
    for (double L = 100.0; L <= 800.0; L += 100.0) {
      std::size_t l = f;
      while (l < n && dist[l] <= dist[f] + L) ++l;
      if (l >= n) continue;
      const SE3 E = (est[f].inverse() * est[l]).inverse() * (ref[f].inverse() * ref[l]);
      sum += E.translation().norm() / L;
      ++count;
    }
  }
  if (count > 0) m.kitti_pct = 100.0 * sum / count;
  return m;
}

// CPU seconds of the process (all threads): robust to other processes on a shared machine.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Parked-car consistency (the data README's test of the OXTS poses): every labelled car or van
// seen in >= 10 frames is moved into the world with the poses; a car whose centres spread by
// less than 0.5 m RMS with the reference poses is parked; the result is the median over the
// parked cars of the RMS spread of their world centres with the given poses.
struct Sighting {
  std::size_t frame;
  Vec3 center_lidar;
};
double parked_car_rms(const std::map<int, std::vector<Sighting>>& cars, const std::vector<SE3>& poses,
                      const std::vector<SE3>& ref) {
  const auto spread = [](const std::vector<Vec3>& c) {
    Vec3 m = Vec3::Zero();
    for (const Vec3& x : c) m += x;
    m /= static_cast<double>(c.size());
    double s = 0.0;
    for (const Vec3& x : c) s += (x - m).squaredNorm();
    return std::sqrt(s / static_cast<double>(c.size()));
  };
  std::vector<double> rms;
  for (const auto& [id, seen] : cars) {
    if (seen.size() < 10) continue;
    std::vector<Vec3> a, b;
    for (const Sighting& s : seen) {
      a.push_back(ref[s.frame] * s.center_lidar);
      b.push_back(poses[s.frame] * s.center_lidar);
    }
    if (spread(a) < 0.5) rms.push_back(spread(b));
  }
  if (rms.empty()) return -1.0;
  std::sort(rms.begin(), rms.end());
  return rms[rms.size() / 2];
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

// Runs the odometry over a data set, reading each frame outside the timed part (the step's
// own timing excludes it anyway), and fills the counters.
void run_and_report(benchmark::State& state, const Dataset& data, OdometryConfig cfg, bool kitti_metrics) {
  std::vector<double> total, cpu, desk, reg, opt, map;
  std::vector<SE3> est;
  std::vector<SE3> ref;
  std::map<int, std::vector<Sighting>> cars;
  std::size_t warnings = 0;
  double peak = 0.0;
  for (auto _ : state) {
    total.clear();
    cpu.clear();
    est.clear();
    ref.clear();
    cars.clear();
    reset_peak_rss();
    const double base = rss_mb();
    LioOdometry odom(cfg, data.calibration(), [&](const std::string&) { ++warnings; });
    for (std::size_t i = 0; i < data.size(); ++i) {
      state.PauseTiming();
      const Frame f = data.frame(i);
      state.ResumeTiming();
      const double c0 = cpu_seconds();
      const OdometryStep s = odom.process(f);
      const double c1 = cpu_seconds();
      state.PauseTiming();
      if (s.status != OdometryStatus::Skipped) {
        total.push_back(s.timing.total);
        cpu.push_back(c1 - c0);
        desk.push_back(s.timing.preprocess + s.timing.deskew + s.timing.downsample);
        reg.push_back(s.timing.registration);
        opt.push_back(s.timing.optimization);
        map.push_back(s.timing.map_update);
        if (f.T_world_lidar_gt) {
          for (const Object3D& o : f.objects_gt) {
            if (o.id >= 0 && (o.cls == ObjectClass::Car || o.cls == ObjectClass::Van)) {
              cars[o.id].push_back({ref.size(), o.box.center});
            }
          }
          ref.push_back(*f.T_world_lidar_gt);
          est.push_back(s.T_world_lidar);
        }
      }
      state.ResumeTiming();
    }
    peak = peak_rss_mb();
    (void)base;
    state.counters["map_MB"] = static_cast<double>(odom.map().memory_bytes()) / (1 << 20);
  }
  state.counters["median_ms"] = 1e3 * quantile(total, 0.5);
  state.counters["p95_ms"] = 1e3 * quantile(total, 0.95);
  state.counters["cpu_median_ms"] = 1e3 * quantile(cpu, 0.5);
  state.counters["cpu_p95_ms"] = 1e3 * quantile(cpu, 0.95);
  state.counters["prep_ms"] = 1e3 * quantile(desk, 0.5);
  state.counters["reg_ms"] = 1e3 * quantile(reg, 0.5);
  state.counters["opt_ms"] = 1e3 * quantile(opt, 0.5);
  state.counters["map_ms"] = 1e3 * quantile(map, 0.5);
  state.counters["peak_rss_MB"] = peak;
  state.counters["warnings"] = static_cast<double>(warnings);
  if (ref.size() > 3 && ref.size() == est.size()) {
    const Metrics m = metrics(ref, est);
    state.counters["rpe_m"] = m.rpe_m;
    state.counters["rpe_deg"] = m.rpe_deg;
    state.counters["ape_m"] = m.ape_m;
    state.counters["ape_origin_m"] = m.ape_origin_m;
    if (kitti_metrics && m.kitti_pct >= 0.0) state.counters["kitti_pct"] = m.kitti_pct;
    if (!cars.empty()) {
      state.counters["parked_rms_m"] = parked_car_rms(cars, est, ref);
      state.counters["parked_rms_ref_m"] = parked_car_rms(cars, ref, ref);
    }
  }
}

// KITTI tracking 0000: args = {mode (0 LiDAR-only, 1 LIO, 2 LIO + GNSS), threads}.
// The raw drive of sequence 0000: the same sweeps and OXTS packets with their true stamps
// (the tracking layout stamps frames i * 0.1 s; the scanner turns at ~9.7 Hz). Null (and the
// benchmark skipped) without the data.
std::unique_ptr<KittiRawDataset> raw_0000(benchmark::State& state) {
  const fs::path dir = kitti_dir();
  if (!fs::is_directory(dir / "training" / "velodyne" / "0000")) {
    state.SkipWithError("KITTI data not found (set LIOTRACK_KITTI_DIR)");
    return nullptr;
  }
  KittiRawConfig rc;
  rc.calib_file = (dir / "training" / "calib" / "0000.txt").string();
  rc.velodyne_dir = (dir / "training" / "velodyne" / "0000").string();
  rc.label_file = (dir / "training" / "label_02" / "0000.txt").string();
  return std::make_unique<KittiRawDataset>(dir / "raw" / "2011_09_26" / "2011_09_26_drive_0005_sync", rc);
}

void BM_KittiOdometry(benchmark::State& state) {
  const std::unique_ptr<KittiRawDataset> data = raw_0000(state);
  if (!data) return;
  OdometryConfig cfg = odometry_preset("kitti");
  cfg.mode = state.range(0) == 0 ? OdometryMode::LidarOnly : OdometryMode::Lio;
  cfg.use_gnss = state.range(0) == 2;
  cfg.num_threads = static_cast<int>(state.range(1));
  run_and_report(state, *data, cfg, false);
}
BENCHMARK(BM_KittiOdometry)
    ->ArgsProduct({{0, 1, 2}, {1, 2}})
    ->ArgNames({"mode", "threads"})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

// The cost of the kitti preset's registration (docs/kitti.md): LiDAR-only, one thread, on the
// raw drive of 0000; arg 0 = the registration before 2026-12-15's sixth session (5 neighbours,
// no thickness weights, no fine stage), 1 = the preset. Compare the two in one process, e.g.
//   --benchmark_filter=BM_KittiRegistration --benchmark_repetitions=3
//   --benchmark_enable_random_interleaving=true
void BM_KittiRegistration(benchmark::State& state) {
  const std::unique_ptr<KittiRawDataset> data = raw_0000(state);
  if (!data) return;
  OdometryConfig cfg = odometry_preset("kitti");
  cfg.mode = OdometryMode::LidarOnly;
  if (state.range(0) == 0) {
    cfg.registration.max_neighbors = 0;
    cfg.registration.plane_thickness = 0.0;
    cfg.fine_registration_voxel = 0.0;
  }
  run_and_report(state, *data, cfg, false);
}
BENCHMARK(BM_KittiRegistration)->Arg(0)->Arg(1)->ArgName("preset")->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// The simulator's urban scene: args = {aggressive, LIO (1) or LiDAR-only (0)}; 600 frames of
// an HDL-64E (the task's benchmark), rendered before timing.
void BM_SimUrban(benchmark::State& state) {
  ScenarioConfig sc = scenario_preset(SceneKind::Urban);
  sc.duration = 60.0;
  sc.aggressive = state.range(0) != 0;
  sc.lidar = lidar_preset("hdl64");
  const auto sim = std::make_shared<const Simulator>(sc);
  const SimDataset data(sim);
  OdometryConfig cfg = odometry_preset("default");
  cfg.mode = state.range(1) != 0 ? OdometryMode::Lio : OdometryMode::LidarOnly;
  run_and_report(state, data, cfg, true);
}
BENCHMARK(BM_SimUrban)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"aggressive", "lio"})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

// A long run (3000 sweeps, 5 minutes at 10 m/s, HDL-64E): the map's bytes
// and the process RSS at every 500th sweep must not grow.
void BM_LongRunMemory(benchmark::State& state) {
  ScenarioConfig sc = scenario_preset(SceneKind::Urban);
  sc.duration = 300.0;
  sc.lidar = lidar_preset("hdl64");
  const auto sim = std::make_shared<const Simulator>(sc);
  OdometryConfig cfg = odometry_preset("default");
  cfg.mode = OdometryMode::Lio;
  for (auto _ : state) {
    LioOdometry odom(cfg, sim->calibration());
    std::vector<SE3> est;
    std::vector<SE3> ref;
    for (std::size_t i = 0; i < sim->num_frames(); ++i) {
      state.PauseTiming();
      const Frame f = sim->frame(i);
      state.ResumeTiming();
      est.push_back(odom.process(f).T_world_lidar);
      if (f.T_world_lidar_gt) ref.push_back(*f.T_world_lidar_gt);
      if ((i + 1) % 500 == 0) {
        const std::string n = std::to_string(i + 1);
        state.counters["map_MB@" + n] = static_cast<double>(odom.map().memory_bytes()) / (1 << 20);
        state.counters["rss_MB@" + n] = rss_mb();
        state.counters["voxels@" + n] = static_cast<double>(odom.map().num_voxels());
        state.counters["points@" + n] = static_cast<double>(odom.map().num_points());
      }
    }
    if (ref.size() == est.size() && ref.size() > 3) {
      const Metrics m = metrics(ref, est);
      state.counters["ape_m"] = m.ape_m;
      state.counters["kitti_pct"] = m.kitti_pct;
    }
  }
}
BENCHMARK(BM_LongRunMemory)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
