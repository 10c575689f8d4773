// LIO-Track evaluation and timing (docs/benchmarks.md, "LIO-Track (joint graph and corridors)").
//
// Google Benchmark (per-sweep time on KITTI 0000 with the PointRCNN detections, medians in the
// counters, file reading excluded):
//   LIOTRACK_KITTI_DIR=/work/shared/data/kitti-tracking build/bench/pipeline_bench
//     --benchmark_filter='BM_KittiLioTrack/coupling:2'   (one line)
// Evaluation tables (accuracy, tracking, map cleaning; one line per mode):
//   build/bench/pipeline_bench --eval sim intersection [frames] [modes]   modes e.g. none,loose,full
//   build/bench/pipeline_bench --eval kitti [modes]
//   build/bench/pipeline_bench --figure sim intersection frames out.png  (Fig. 4 style before/after)
// Environment (parameter studies, sim): LIOTRACK_CORRIDOR_MARGIN, LIOTRACK_CORRIDOR_EXTRAPOLATION,
// LIOTRACK_CORRIDOR_K, LIOTRACK_REPORT_ESKF, LIOTRACK_NO_FEEDBACK, and (sim and KITTI)
// LIOTRACK_NO_ESKF_PRIOR, LIOTRACK_REGISTRATION_ALL (0/1: corridor.registration_all_tracks),
// LIOTRACK_NO_FREE_SPACE (free_space.enabled false), LIOTRACK_MAP_GROUND_MARGIN (m);
// LIOTRACK_DYNAMIC_SHARE prints
// the dynamic-point share of the sweeps; LIOTRACK_CLEANING_DETAIL the map points per label and
// how far the missed ones lie outside the corridors.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "liotrack/eval/mot_metrics.hpp"
#include "liotrack/eval/trajectory_metrics.hpp"
#include "liotrack/io/kitti_dataset.hpp"
#include "liotrack/mapping/free_space_filter.hpp"
#include "liotrack/pipeline/lio_track.hpp"
#include "liotrack/pipeline/lio_track_eval.hpp"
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

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

CouplingMode parse_mode(const std::string& s) {
  if (s == "none" || s == "plain") return CouplingMode::None;
  if (s == "loose") return CouplingMode::Loose;
  return CouplingMode::Full;
}

// "plain" = none without corridors (plain LIO + stand-alone tracker); "none" = none with
// corridors; "loose", "full" with corridors; a "-nofilter" suffix turns the online filter off.
LioTrackConfig mode_config(LioTrackConfig base, const std::string& mode) {
  const bool nofilter = mode.find("-nofilter") != std::string::npos;
  const std::string m = mode.substr(0, mode.find('-'));
  base.joint.coupling = parse_mode(m);
  if (m == "plain" || nofilter) base.corridor.online = false;
  return base;
}

struct Row {
  std::string mode;
  double ape = 0.0;
  double ape_rot = 0.0;
  double rpe = 0.0;
  double hota = -1.0;
  double mota = -1.0;
  int idsw = 0;
  MapCleaningResult online;
  MapCleaningResult offline;
  double static_consistency = -1.0;
  double t_total = 0.0;
  double t_odom = 0.0;
  double t_solve = 0.0;
  double t_track = 0.0;
  double t_joint = 0.0;
  double t_corridor = 0.0;
  double objects = 0.0;
  double coupled = 0.0;
};

Row evaluate(const Dataset& data, const LioTrackConfig& cfg, const std::string& mode, bool kitti,
             const std::set<int>& moving_ids) {
  Row row;
  row.mode = mode;
  const LioTrackResult r = run_lio_track(data, cfg);
  // Ground truth, moved into the estimate's world (first pose).
  Trajectory gt;
  std::vector<std::vector<Object3D>> gt_objects;
  std::vector<double> gt_stamps;
  std::vector<std::map<int, Vec3>> gt_centres;  // per frame: id -> world centre
  for (std::size_t i = 0; i < data.size(); ++i) {
    const Frame f = data.frame(i);
    if (f.T_world_lidar_gt) gt.push_back(f.stamp, *f.T_world_lidar_gt);
    gt_objects.push_back(f.objects_gt);
    gt_stamps.push_back(f.stamp);
    auto& c = gt_centres.emplace_back();
    if (f.T_world_lidar_gt) {
      for (const auto& o : f.objects_gt) c[o.id] = *f.T_world_lidar_gt * o.box.center;
    }
  }
  ApeConfig ac;
  ac.alignment = Alignment::SE3;
  const ApeResult ape = evaluate_ape(gt, r.trajectory, ac);
  row.ape = ape.translation.rmse;
  row.ape_rot = ape.rotation.rmse;
  row.rpe = evaluate_rpe(gt, r.trajectory).translation.rmse;
  // MOT against the labels.
  if (!r.tracks_lidar.empty()) {
    MotSequence seq;
    for (std::size_t i = 0; i < r.tracks_lidar.size(); ++i) {
      MotFrame mf;
      for (Object3D o : gt_objects[i]) {
        if (o.cls == ObjectClass::Van || o.cls == ObjectClass::Truck) o.cls = ObjectClass::Car;
        if (o.occlusion > 2) continue;
        if (kitti && o.cls != ObjectClass::Car && o.cls != ObjectClass::Pedestrian && o.cls != ObjectClass::Cyclist) {
          continue;
        }
        mf.gt.push_back(o);
      }
      mf.tracks = r.tracks_lidar[i];
      seq.push_back(std::move(mf));
    }
    // KITTI: AB3DMOT's 3D IoU >= 0.25 without the image-box rules (the tracks have no image
    // boxes); ground truth with occlusion > 2 and DontCare left out above.
    MotConfig mc = kitti ? MotConfig::kitti_3d() : MotConfig::simulator();
    mc.kitti.enabled = false;
    mc.classes = {"Car"};
    mc.amota = false;
    const MotResult mot = evaluate_mot(std::span<const MotSequence>(&seq, 1), mc);
    row.hota = mot.classes[0].trackeval.hota.hota;
    row.mota = mot.classes[0].clear.mota;
    row.idsw = static_cast<int>(mot.classes[0].clear.id_switches);
  }
  if (r.map.has_label()) {
    row.online = map_cleaning(r, CleaningMode::Online);
    if (!r.removed_offline.empty()) row.offline = map_cleaning(r, CleaningMode::Offline);
  }
  if (std::getenv("LIOTRACK_CLEANING_DETAIL") && r.map.has_label() && !r.removed_offline.empty()) {
    // Per labelled object: map points, removed online / offline, class and distance at first sight.
    if (!r.removed_free_space.empty()) {
      std::size_t fs_static = 0;
      std::size_t fs_dynamic = 0;
      std::size_t fs_unlabelled = 0;
      for (std::size_t i = 0; i < r.map.size(); ++i) {
        if (!r.removed_free_space[i]) continue;
        if (r.map.label[i] == kUnlabelled) {
          ++fs_unlabelled;
          continue;
        }
        ++(r.map.label[i] == kStaticLabel ? fs_static : fs_dynamic);
      }
      std::printf("free space (offline, beyond the corridors): %zu dynamic, %zu static, %zu unlabelled points removed\n",
                  fs_dynamic, fs_static, fs_unlabelled);
      // The static ones by semantic class, range from the sensor at capture and height above the ground.
      const GroundHeightGrid ground(r.map.points, cfg.free_space.ground_cell, cfg.free_space.ground_percentile);
      std::size_t fov_in = 0;
      std::map<int, std::array<std::size_t, 8>> by;  // semantic -> range < 10, 20, 40, >= 40 m; height < 0.5, 1, 2, >= 2 m
      for (std::size_t i = 0; i < r.map.size(); ++i) {
        if (!r.removed_free_space[i] || r.map.label[i] != kStaticLabel) continue;
        auto& h = by[r.map.has_semantic() ? static_cast<int>(r.map.semantic[i]) : -1];
        const auto T = r.trajectory.at(r.map_times[i]);
        const double range = T ? (r.map.points[i] - T->translation()).norm() : -1.0;
        const double z = r.map.points[i].z() - ground.height(r.map.points[i]);
        ++h[range < 10 ? 0 : range < 20 ? 1 : range < 40 ? 2 : 3];
        if (T) {  // within the camera's field of view (KITTI: labels only there)?
          const Vec3 q = T->inverse() * r.map.points[i];
          fov_in += std::abs(std::atan2(q.y(), q.x())) < 0.25 * std::numbers::pi && q.x() > 0.0;
        }
        ++h[z < 0.5 ? 4 : z < 1 ? 5 : z < 2 ? 6 : 7];
      }
      std::printf("  free space static: %zu within +-45 deg of the LiDAR's x axis\n", fov_in);
      for (const auto& [sem, h] : by) {
        std::printf("  free space static semantic %d: range <10 %zu, <20 %zu, <40 %zu, >=40 %zu; height <0.5 %zu, <1 %zu, <2 %zu, >=2 %zu\n",
                    sem, h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7]);
      }
    }
    std::map<int, std::array<std::size_t, 3>> per;
    for (std::size_t i = 0; i < r.map.size(); ++i) {
      if (r.map.label[i] <= kStaticLabel) continue;
      auto& c = per[r.map.label[i]];
      ++c[0];
      c[1] += r.removed_online[i];
      c[2] += r.removed_offline[i];
    }
    std::map<int, std::string> cls;
    std::map<int, std::pair<Vec3, double>> span;  // first world centre, largest distance from it
    std::map<int, double> nearest;                // closest approach to the sensor, m
    std::map<int, double> moved_at;               // s, first time 1 m from the first centre
    for (std::size_t i = 0; i < gt_objects.size(); ++i) {
      const Frame f = data.frame(i);
      for (const auto& o : gt_objects[i]) {
        cls.emplace(o.id, std::string(to_string(o.cls)));
        if (!f.T_world_lidar_gt) continue;
        const Vec3 c = *f.T_world_lidar_gt * o.box.center;
        auto it = span.try_emplace(o.id, c, 0.0).first;
        it->second.second = std::max(it->second.second, (c - it->second.first).norm());
        auto n = nearest.try_emplace(o.id, 1e9).first;
        n->second = std::min(n->second, o.box.center.norm());
        if (it->second.second >= 1.0) moved_at.try_emplace(o.id, f.stamp);
      }
    }
    // Online, what could be known: a point whose object had not moved 1 m from where it was
    // first seen by the time the map's latency check saw the point (capture + map_latency) is a
    // stop before motion; no causal filter can know it (simulator ids are the labels).
    if (!kitti) {
      std::size_t knowable = 0;
      std::size_t knowable_removed = 0;
      std::size_t before_motion = 0;
      std::size_t before_motion_removed = 0;
      const double latency = cfg.corridor.map_latency;
      for (std::size_t i = 0; i < r.map.size(); ++i) {
        if (r.map.label[i] <= kStaticLabel) continue;
        const auto m = moved_at.find(r.map.label[i]);
        const bool known = m != moved_at.end() && m->second <= r.map_times[i] + latency;
        ++(known ? knowable : before_motion);
        (known ? knowable_removed : before_motion_removed) += r.removed_online[i];
      }
      std::printf("online: %zu dynamic points after their object's first 1 m of motion (+ latency), %.4f removed; "
                  "%zu before it, %.4f removed\n",
                  knowable, knowable ? static_cast<double>(knowable_removed) / static_cast<double>(knowable) : 0.0,
                  before_motion,
                  before_motion ? static_cast<double>(before_motion_removed) / static_cast<double>(before_motion) : 0.0);
      // The knowable online misses: what the offline filters did with them, whether their object
      // moved at the time (ground-truth centre speed over +-1 frame > 0.5 m/s), range at capture.
      std::array<std::size_t, 3> fate{};    // removed offline by the corridors, by free space, kept
      std::array<std::size_t, 2> motion{};  // moving, standing
      std::array<std::size_t, 3> range{};   // < 20, < 40, >= 40 m
      std::map<int, std::size_t> by_label;
      // LIOTRACK_MISS_CSV=file: label, t, range, moving, fate (0 corridors, 1 free space, 2 kept), speed.
      std::FILE* miss_csv = std::getenv("LIOTRACK_MISS_CSV") ? std::fopen(std::getenv("LIOTRACK_MISS_CSV"), "w") : nullptr;
      for (std::size_t i = 0; i < r.map.size(); ++i) {
        if (r.map.label[i] <= kStaticLabel || r.removed_online[i]) continue;
        const auto m = moved_at.find(r.map.label[i]);
        if (m == moved_at.end() || m->second > r.map_times[i] + latency) continue;
        ++fate[!r.removed_offline[i] ? 2 : (!r.removed_free_space.empty() && r.removed_free_space[i]) ? 1 : 0];
        ++by_label[r.map.label[i]];
        const double t = r.map_times[i];
        const std::size_t k = static_cast<std::size_t>(
            std::max<std::ptrdiff_t>(0, std::upper_bound(gt_stamps.begin(), gt_stamps.end(), t) - gt_stamps.begin() - 1));
        const auto centre = [&](std::size_t j) -> std::optional<Vec3> {
          const auto it = gt_centres[j].find(r.map.label[i]);
          if (it == gt_centres[j].end()) return std::nullopt;
          return it->second;
        };
        const std::size_t a = k > 0 ? k - 1 : k;
        const std::size_t b = std::min(k + 1, gt_stamps.size() - 1);
        const auto ca = centre(a);
        const auto cb = centre(b);
        const double dt = gt_stamps[b] - gt_stamps[a];
        const bool moving = ca && cb && dt > 0 && (*cb - *ca).norm() / dt > 0.5;
        ++motion[moving ? 0 : 1];
        const auto T = r.trajectory.at(t);
        const double rg = T ? (r.map.points[i] - T->translation()).norm() : 0.0;
        ++range[rg < 20 ? 0 : rg < 40 ? 1 : 2];
        if (miss_csv) {
          std::fprintf(miss_csv, "%d,%.3f,%.2f,%d,%d,%.3f\n", r.map.label[i], t, rg, moving ? 1 : 0,
                       !r.removed_offline[i] ? 2 : (!r.removed_free_space.empty() && r.removed_free_space[i]) ? 1 : 0,
                       ca && cb && dt > 0 ? (*cb - *ca).norm() / dt : -1.0);
        }
      }
      if (miss_csv) std::fclose(miss_csv);
      // LIOTRACK_CORRIDOR_CSV=file: id, moving updates, t, world x, y, yaw, length (every corridor
      // point), then gt rows: -label, 0, t, x, y (ground-truth centres of the dynamic labels).
      if (const char* path = std::getenv("LIOTRACK_CORRIDOR_CSV")) {
        if (std::FILE* out = std::fopen(path, "w")) {
          for (const ObjectCorridor& c : r.corridors) {
            for (const CorridorPoint& p : c.points) {
              const Vec3 x = p.T_world_obj.translation();
              const Mat3 R = p.T_world_obj.rotation();
              std::fprintf(out, "%d,%d,%.3f,%.2f,%.2f,%.3f,%.2f\n", c.id, c.moving_updates, p.t, x.x(), x.y(),
                           std::atan2(R(1, 0), R(0, 0)), p.box.size.x());
            }
          }
          for (std::size_t j = 0; j < gt_stamps.size(); ++j) {
            const auto T_est = r.trajectory.at(gt_stamps[j]);
            const auto T_gt = gt.at(gt_stamps[j]);
            if (!T_est || !T_gt) continue;
            for (const auto& [id, x_gt] : gt_centres[j]) {
              const Vec3 x = *T_est * (T_gt->inverse() * x_gt);  // in the estimate's world
              std::fprintf(out, "%d,0,%.3f,%.2f,%.2f,0,0\n", -id, gt_stamps[j], x.x(), x.y());
            }
          }
          std::fclose(out);
        }
      }
      std::printf("online misses (knowable): offline corridors %zu, offline free space %zu, kept %zu; object moving %zu, "
                  "standing %zu; range <20 %zu, <40 %zu, >=40 %zu\n",
                  fate[0], fate[1], fate[2], motion[0], motion[1], range[0], range[1], range[2]);
      for (const auto& [label, n] : by_label) {
        if (n >= 200) std::printf("  online misses label %d: %zu\n", label, n);
      }
    }
    // Missed dynamic points (offline): how far outside the nearest dynamic corridor box at their time.
    {
      std::array<std::size_t, 5> hist{};  // excess < 0.25, < 0.5, < 1, < 3 m, no corridor at that time
      std::array<std::size_t, 5> hist_standing{};  // the same against the standing (not dynamic) corridors
      std::map<int, std::size_t> in_standing;      // label -> missed points within 0.5 m of a standing box
      const std::vector<ObjectCorridor> stitched = stitch_corridors(r.corridors, cfg.corridor);
      for (std::size_t i = 0; i < r.map.size(); ++i) {
        if (r.map.label[i] <= kStaticLabel || r.removed_offline[i]) continue;
        const double t = r.map_times[i];
        double best = 1e9;
        double best_standing = 1e9;
        for (const ObjectCorridor& c : stitched) {
          const bool dyn = c.moving_updates > cfg.corridor.k_steps;
          for (std::size_t j = 0; j + 1 < c.points.size(); ++j) {
            if (c.points[j].t > t || c.points[j + 1].t < t) continue;
            const double s = (t - c.points[j].t) / std::max(1e-9, c.points[j + 1].t - c.points[j].t);
            const SE3 T = c.points[j].T_world_obj.interpolate_decoupled(c.points[j + 1].T_world_obj, s);
            const Vec3 q = (T.inverse() * r.map.points[i]).cwiseAbs() - 0.5 * c.points[j].box.size;
            (dyn ? best : best_standing) = std::min(dyn ? best : best_standing, q.cwiseMax(0.0).norm());
          }
        }
        if (best >= 3.0) {
          ++hist_standing[best_standing < 0.25 ? 0 : best_standing < 0.5 ? 1 : best_standing < 1.0 ? 2 : best_standing < 3.0 ? 3 : 4];
          if (best_standing < 0.5) ++in_standing[r.map.label[i]];
        }
      }
      std::printf("missed offline without a dynamic corridor, against standing ones: <0.25 %zu, <0.5 %zu, <1 %zu, <3 %zu, none %zu\n",
                  hist_standing[0], hist_standing[1], hist_standing[2], hist_standing[3], hist_standing[4]);
      for (const auto& [label, n] : in_standing) std::printf("  label %d: %zu missed points in a standing box\n", label, n);
      for (std::size_t i = 0; i < r.map.size(); ++i) {
        if (r.map.label[i] <= kStaticLabel || r.removed_offline[i]) continue;
        const double t = r.map_times[i];
        double best = 1e9;
        for (const ObjectCorridor& c : r.corridors) {
          if (c.moving_updates <= cfg.corridor.k_steps) continue;
          for (std::size_t j = 0; j + 1 < c.points.size(); ++j) {
            if (c.points[j].t > t || c.points[j + 1].t < t) continue;
            const double s = (t - c.points[j].t) / std::max(1e-9, c.points[j + 1].t - c.points[j].t);
            const SE3 T = c.points[j].T_world_obj.interpolate_decoupled(c.points[j + 1].T_world_obj, s);
            const Vec3 q = (T.inverse() * r.map.points[i]).cwiseAbs() - 0.5 * c.points[j].box.size;
            best = std::min(best, q.cwiseMax(0.0).norm());
          }
        }
        ++hist[best < 0.25 ? 0 : best < 0.5 ? 1 : best < 1.0 ? 2 : best < 3.0 ? 3 : 4];
      }
      std::printf("missed offline: excess <0.25 %zu, <0.5 %zu, <1 %zu, <3 %zu, none %zu\n", hist[0], hist[1], hist[2],
                  hist[3], hist[4]);
    }
    if (r.map.has_semantic()) {
      // Static points removed (online, offline): by semantic class, the preservation rate's losses.
      std::map<int, std::array<std::size_t, 3>> lost;  // semantic -> static points, removed online, offline
      for (std::size_t i = 0; i < r.map.size(); ++i) {
        if (r.map.label[i] != kStaticLabel) continue;
        auto& c = lost[static_cast<int>(r.map.semantic[i])];
        ++c[0];
        c[1] += r.removed_online[i];
        c[2] += r.removed_offline[i];
      }
      for (const auto& [sem, c] : lost) {
        std::printf("static semantic %d: %zu points, removed online %zu, offline %zu\n", sem, c[0], c[1], c[2]);
      }
    }
    for (const auto& [label, c] : per) {
      const int id = kitti ? label - 1 : label;  // label_moving_objects: id + 1; simulator: the id
      std::printf("label %d (%s): %zu points, online %zu, offline %zu, gt span %.1f m, nearest %.1f m\n", label,
                  cls.count(id) ? cls[id].c_str() : "?", c[0], c[1], c[2], span.count(id) ? span[id].second : -1.0,
                  nearest.count(id) ? nearest[id] : -1.0);
    }
  }
  if (kitti) row.static_consistency = static_object_consistency(data, r.trajectory, 3.0).median_rms;
  (void)moving_ids;
  std::vector<double> tt, to, ts, tk, tj, tc, no, nc;
  for (std::size_t i = 0; i < r.timing.size(); ++i) {
    const LioTrackTiming& t = r.timing[i];
    tt.push_back(1e3 * (t.total - t.map));
    to.push_back(1e3 * t.odometry);
    ts.push_back(1e3 * t.solve);
    tk.push_back(1e3 * t.tracking);
    tj.push_back(1e3 * t.joint);
    tc.push_back(1e3 * t.corridor);
    no.push_back(r.num_objects[i]);
    nc.push_back(r.num_coupled[i]);
  }
  row.t_total = median(tt);
  row.t_odom = median(to);
  row.t_solve = median(ts);
  row.t_track = median(tk);
  row.t_joint = median(tj);
  row.t_corridor = median(tc);
  double so = 0, sc = 0;
  for (std::size_t i = 0; i < no.size(); ++i) {
    so += no[i];
    sc += nc[i];
  }
  row.objects = no.empty() ? 0.0 : so / no.size();
  row.coupled = nc.empty() ? 0.0 : sc / nc.size();
  return row;
}

void print_header() {
  std::printf(
      "| mode | APE m | APE deg | RPE m | HOTA Car | MOTA | IDSW | online PR / RR | offline PR / RR | static m | "
      "ms total / odom / solve / track / joint / corridor | objects / coupled |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
}
void print_row(const Row& r) {
  std::printf(
      "| %s | %.4f | %.3f | %.4f | %.3f | %.3f | %d | %.4f / %.4f | %.4f / %.4f | %.3f | %.1f / %.1f / %.1f / %.2f / "
      "%.2f / %.2f | %.1f / %.1f |\n",
      r.mode.c_str(), r.ape, r.ape_rot, r.rpe, r.hota, r.mota, r.idsw, r.online.preservation_rate,
      r.online.rejection_rate, r.offline.preservation_rate, r.offline.rejection_rate, r.static_consistency, r.t_total,
      r.t_odom, r.t_solve, r.t_track, r.t_joint, r.t_corridor, r.objects, r.coupled);
  std::fflush(stdout);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

ScenarioConfig scene_config(const std::string& scene, double frames) {
  ScenarioConfig sc = scenario_preset(scene == "urban" ? SceneKind::Urban : SceneKind::Intersection);
  sc.lidar = lidar_preset("hdl64");
  sc.duration = frames / sc.rate;
  // Short runs (tests): the ego still waits among the crossing traffic for most of the run.
  if (sc.scene == SceneKind::Intersection) sc.ego_stop_duration = std::min(sc.ego_stop_duration, 0.6 * sc.duration);
  // Scene overrides for studies: LIOTRACK_SIM_SEED, LIOTRACK_SIM_DENSITY, LIOTRACK_SIM_SETBACK=min,max (m).
  if (const char* v = std::getenv("LIOTRACK_SIM_SEED")) sc.seed = static_cast<std::size_t>(std::atoll(v));
  if (const char* v = std::getenv("LIOTRACK_SIM_DENSITY")) sc.traffic_density = std::atof(v);
  if (const char* v = std::getenv("LIOTRACK_SIM_SETBACK")) {
    sc.building_setback_min = std::atof(v);
    if (const char* comma = std::strchr(v, ',')) sc.building_setback_max = std::atof(comma + 1);
  }
  return sc;
}

// The dynamic-point share of the sweeps (label != 0), median and during the ego's stop.
void print_dynamic_share(const Simulator& sim, std::size_t step) {
  std::vector<double> share;
  std::vector<double> near;
  for (std::size_t i = 0; i < sim.num_frames(); i += step) {
    const Frame f = sim.frame(i);
    std::size_t dyn = 0, close = 0, close_dyn = 0;
    for (std::size_t j = 0; j < f.cloud.size(); ++j) {
      const bool d = f.cloud.label[j] > kStaticLabel;
      dyn += d;
      if (f.cloud.points[j].head<2>().norm() < 30.0) {
        ++close;
        close_dyn += d;
      }
    }
    share.push_back(static_cast<double>(dyn) / std::max<std::size_t>(1, f.cloud.size()));
    near.push_back(static_cast<double>(close_dyn) / std::max<std::size_t>(1, close));
    std::printf("frame %zu t=%.1f speed? dyn share %.3f (within 30 m %.3f), gt objects %zu\n", i, f.stamp,
                share.back(), near.back(), f.objects_gt.size());
  }
  std::printf("dynamic share: median %.3f, max %.3f; within 30 m: median %.3f, max %.3f\n", median(share),
              *std::max_element(share.begin(), share.end()), median(near),
              *std::max_element(near.begin(), near.end()));
}

int run_eval(int argc, char** argv) {
  const std::string what = argv[2];
  if (what == "sim") {
    const std::string scene = argc > 3 ? argv[3] : "intersection";
    const double frames = argc > 4 ? std::atof(argv[4]) : 600;
    const auto modes = split(argc > 5 ? argv[5] : "plain,none,loose,full");
    const auto sim = std::make_shared<const Simulator>(scene_config(scene, frames));
    if (std::getenv("LIOTRACK_DYNAMIC_SHARE")) print_dynamic_share(*sim, 10);
    const SimDataset data(sim);
    LioTrackConfig base;
    base.odometry = odometry_preset("default");
    base.tracker = TrackerConfig::kitti_pointrcnn(TrackerMethod::LioTrack);  // as `liotrack run` (RunConfig)
    // Corridor overrides for parameter studies (docs/benchmarks.md).
    if (const char* m = std::getenv("LIOTRACK_CORRIDOR_MARGIN")) base.corridor.margin = std::atof(m);
    if (const char* e = std::getenv("LIOTRACK_CORRIDOR_EXTRAPOLATION")) base.corridor.max_extrapolation = std::atof(e);
    if (const char* k = std::getenv("LIOTRACK_CORRIDOR_K")) base.corridor.k_steps = std::atoi(k);
    if (std::getenv("LIOTRACK_REPORT_ESKF")) base.joint.report_optimized = false;
    if (std::getenv("LIOTRACK_NO_FEEDBACK")) base.joint.velocity_feedback = false;
    if (std::getenv("LIOTRACK_NO_ESKF_PRIOR")) base.joint.eskf_prior = false;
    if (const char* a = std::getenv("LIOTRACK_REGISTRATION_ALL")) base.corridor.registration_all_tracks = std::atoi(a) != 0;
    if (std::getenv("LIOTRACK_NO_FREE_SPACE")) base.free_space.enabled = false;
    if (const char* g = std::getenv("LIOTRACK_MAP_GROUND_MARGIN")) base.corridor.map_ground_margin = std::atof(g);
    std::printf("sim %s, %zu frames, HDL-64E\n", scene.c_str(), data.size());
    print_header();
    for (const auto& m : modes) print_row(evaluate(data, mode_config(base, m), m, false, {}));
    return 0;
  }
  KittiDatasetConfig kc;
  kc.detections = KittiDetectionSource::PointRcnn;
  const KittiTrackingDataset data(kitti_dir(), "0000", kc);
  const auto labelled = label_moving_objects(data, 3.0, 0.2);
  LioTrackConfig base;
  base.odometry = odometry_preset("kitti");
  base.tracker = TrackerConfig::kitti_pointrcnn(TrackerMethod::LioTrack);
  if (std::getenv("LIOTRACK_NO_ESKF_PRIOR")) base.joint.eskf_prior = false;
  if (const char* a = std::getenv("LIOTRACK_REGISTRATION_ALL")) base.corridor.registration_all_tracks = std::atoi(a) != 0;
  if (std::getenv("LIOTRACK_NO_FREE_SPACE")) base.free_space.enabled = false;
  if (const char* g = std::getenv("LIOTRACK_MAP_GROUND_MARGIN")) base.corridor.map_ground_margin = std::atof(g);
  const auto modes = split(argc > 3 ? argv[3] : "plain,none,loose,full");
  std::printf("KITTI 0000, %zu frames, PointRCNN\n", data.size());
  print_header();
  for (const auto& m : modes) print_row(evaluate(*labelled, mode_config(base, m), m, true, {}));
  return 0;
}

int run_figure(int argc, char** argv) {
  const std::string scene = argc > 3 ? argv[3] : "intersection";
  const double frames = argc > 4 ? std::atof(argv[4]) : 300;
  const std::string out = argc > 5 ? argv[5] : "lio_track_map.png";
  const auto sim = std::make_shared<const Simulator>(scene_config(scene, frames));
  const SimDataset data(sim);
  LioTrackConfig cfg;
  cfg.odometry = odometry_preset("default");
  const LioTrackResult r = run_lio_track(data, cfg);
  write_map_cleaning_figure(r, out, 40.0);
  std::printf("wrote %s (%zu map points, %zu removed)\n", out.c_str(), r.map.size(), r.removed_points.size());
  return 0;
}

// Per-sweep time of LIO-Track on KITTI 0000 (PointRCNN), by coupling mode (0 none = plain LIO
// with the stand-alone tracker, no corridor filter; 1 loose; 2 full, both with corridors).
void BM_KittiLioTrack(benchmark::State& state) {
  KittiDatasetConfig kc;
  kc.detections = KittiDetectionSource::PointRcnn;
  const KittiTrackingDataset data(kitti_dir(), "0000", kc);
  std::vector<Frame> frames;
  for (std::size_t i = 0; i < data.size(); ++i) frames.push_back(data.frame(i));
  LioTrackConfig cfg;
  cfg.odometry = odometry_preset("kitti");
  cfg.tracker = TrackerConfig::kitti_pointrcnn(TrackerMethod::LioTrack);
  cfg.joint.coupling = static_cast<CouplingMode>(state.range(0));
  cfg.corridor.online = state.range(0) != 0;
  cfg.map.enabled = false;
  for (auto _ : state) {
    LioTrack lt(cfg, data.calibration());
    std::vector<double> total, odom, solve, joint, objects, coupled;
    for (const Frame& f : frames) {
      const LioTrackStep s = lt.process(f);
      total.push_back(1e3 * s.timing.total);
      odom.push_back(1e3 * s.timing.odometry);
      solve.push_back(1e3 * s.timing.solve);
      joint.push_back(1e3 * (s.timing.joint + s.timing.tracking + s.timing.corridor));
      objects.push_back(s.num_objects);
      coupled.push_back(s.num_coupled);
    }
    state.counters["median_total_ms"] = median(total);
    state.counters["median_odometry_ms"] = median(odom);
    state.counters["median_solve_ms"] = median(solve);
    state.counters["median_tracking_joint_corridor_ms"] = median(joint);
    state.counters["median_objects"] = median(objects);
    state.counters["median_coupled"] = median(coupled);
  }
}
BENCHMARK(BM_KittiLioTrack)->DenseRange(0, 2)->ArgName("coupling")->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 3 && std::string(argv[1]) == "--eval") return run_eval(argc, argv);
  if (argc >= 3 && std::string(argv[1]) == "--figure") return run_figure(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
