#pragma once
// A synthetic run with every part of a RunReport filled from known geometry, shared by the
// report tests and the browser test's generator (sample_report_main.cpp). The metrics are
// computed by liotrack::eval on the synthetic data, so they are real numbers of that data.
//
//   ego:       a 60 m x 30 m loop, 200 poses at 10 Hz; the estimate drifts 1 cm per pose in y
//   tracks:    5 cars on straight lines; id 3 pauses for frames 40-44 (fragmented)
//   map:       a ground grid, two walls, and the swept points of the moving cars (labelled)
//   obstacles: 2 boats whose width/length first grow then shrink (seed 001, Fig. 11-12)

#include <cmath>
#include <random>

#include "liotrack/eval/reference_free.hpp"
#include "liotrack/eval/trajectory_metrics.hpp"
#include "liotrack/report/run_data.hpp"

namespace liotrack::report::testing {

inline Vec3 loop_position(double s) {  // s in [0, 1): a stadium-like loop
  const double a = 2.0 * M_PI * s;
  return {30.0 * std::cos(a), 15.0 * std::sin(a), 0.02 * std::sin(3 * a)};
}

inline RunReport make_sample_report(std::size_t frames = 200) {
  RunReport r;
  r.title = "Synthetic sample run";
  r.command_line = "liotrack demo --out sample";
  r.config_yaml = "odometry:\n  voxel_size: 0.5\ntracking:\n  ndd: true\n";
  r.version = "v0.1.0-test";
  r.notes.push_back("Synthetic data for the report tests.");

  Trajectory gt, est;
  for (std::size_t i = 0; i < frames; ++i) {
    const double t = 100.0 + 0.1 * static_cast<double>(i);
    const double s = static_cast<double>(i) / static_cast<double>(frames);
    const Vec3 p = loop_position(s);
    const double yaw = 2.0 * M_PI * s + M_PI / 2;
    gt.push_back(t, SE3::from_xyz_yaw(p, yaw));
    est.push_back(t, SE3::from_xyz_yaw(p + Vec3(0.0, 0.01 * static_cast<double>(i), 0.0), yaw + 0.001 * i));
  }
  r.trajectory.ground_truth = gt;
  r.trajectory.estimate = est;
  r.trajectory.ape = evaluate_ape(gt, est);
  r.trajectory.rpe = evaluate_rpe(gt, est);
  KittiOdometryConfig kc;
  kc.lengths = {10.0, 20.0, 40.0};
  kc.step = 5;
  r.trajectory.kitti = evaluate_kitti_odometry(gt, est, kc);
  flatten(evaluate_end_drift(gt, est), "end_drift", r.trajectory.metrics);

  // Tracks in the world frame.
  r.tracking.tracks.resize(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    r.tracking.frame_times.push_back(gt[f].t);
    for (int id = 1; id <= 5; ++id) {
      if (id == 3 && f >= 40 && f < 45) continue;
      Object3D o;
      o.frame = static_cast<int>(f);
      o.id = id;
      o.cls = id == 5 ? ObjectClass::Pedestrian : ObjectClass::Car;
      const double y0 = -12.0 + 6.0 * id;
      o.box.center = Vec3(-25.0 + 0.25 * static_cast<double>(f) * (0.6 + 0.1 * id), y0, 0.8);
      o.box.size = id == 5 ? Vec3(0.8, 0.7, 1.7) : Vec3(4.2, 1.8, 1.6);
      o.box.yaw = 0.0;
      r.tracking.tracks[f].push_back(o);
    }
  }
  ReferenceFreeResult rf = evaluate_reference_free(r.tracking.tracks, r.tracking.tracks);
  MetricsTable ablation{.caption = "Reference-free metrics (seed 000, Table III)"};
  FlatMetrics full;
  flatten(rf, "", full);
  ablation.rows.push_back({"ESKF + NDD", full});
  std::vector<std::vector<Object3D>> thinned = r.tracking.tracks;
  for (std::size_t f = 0; f < thinned.size(); f += 7) thinned[f].clear();
  FlatMetrics without;
  flatten(evaluate_reference_free(thinned, r.tracking.tracks), "", without);
  ablation.rows.push_back({"no ESKF, no NDD", without});
  r.tracking.tables.push_back(ablation);

  // Map: ground grid, two walls, and the cars' swept points (label = id).
  PointCloud before;
  for (double x = -40; x <= 40; x += 0.5) {
    for (double y = -25; y <= 25; y += 0.5) {
      before.points.emplace_back(x, y, 0.01 * x);
      before.label.push_back(kStaticLabel);
    }
  }
  for (double x = -40; x <= 40; x += 0.2) {
    for (double z = 0; z <= 3; z += 0.25) {
      for (const double y : {-24.0, 24.0}) {
        before.points.emplace_back(x, y, z);
        before.label.push_back(kStaticLabel);
      }
    }
  }
  PointCloud after = before;
  for (std::size_t f = 0; f < frames; f += 4) {
    for (const Object3D& o : r.tracking.tracks[f]) {
      for (int k = 0; k < 20; ++k) {
        before.points.push_back(o.box.center + Vec3(0.1 * (k % 5) - 0.2, 0.2 * (k / 5) - 0.3, 0.1 * k - 1.0 + 0.8));
        before.label.push_back(o.id);
      }
    }
  }
  r.map.before = before;
  r.map.after = after;
  r.map.metrics.push_back({"preservation_rate", 1.0});
  r.map.metrics.push_back({"rejection_rate", 1.0});

  // Obstacles (seed 001): two boats crossing in front of the platform.
  r.obstacles.frame = "ENU";
  for (std::size_t i = 0; i < 120; ++i) {
    const double t = 50.0 + 0.1 * static_cast<double>(i);
    r.obstacles.platform.push_back({t, 0.05 * static_cast<double>(i), 0.0, 0.0});
  }
  for (int id = 7; id <= 8; ++id) {
    ObstacleSeries s{.id = id};
    for (std::size_t i = 10; i < 110; ++i) {
      const double t = 50.0 + 0.1 * static_cast<double>(i);
      const double u = static_cast<double>(i - 10) / 100.0;
      const double grow = (id == 7 ? 1.0 : 0.7) * std::sin(M_PI * u);  // small, growing, peak, shrinking
      s.samples.push_back({t, 20.0 - 30.0 * u, id == 7 ? 15.0 : -10.0 + 5 * u, M_PI, 0.5 + 2.0 * grow,
                           1.0 + 5.0 * grow});
    }
    r.obstacles.obstacles.push_back(s);
  }

  // Timing: three stages, the last one every other frame.
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(0.8, 1.2);
  for (std::size_t f = 0; f < frames; ++f) {
    r.timing.add(f, "deskew", 0.002 * u(gen));
    r.timing.add(f, "registration", 0.020 * u(gen));
    if (f % 2 == 0) r.timing.add(f, "tracking", 0.005 * u(gen));
  }
  r.peak_memory_bytes = 123456789;
  r.tables.push_back({"Data", {"sequence", "frames"}, {{"synthetic", std::to_string(frames)}}});
  return r;
}

}  // namespace liotrack::report::testing
