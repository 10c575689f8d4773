// `liotrack fuse`: the camera-LiDAR obstacle tracker (fusion/) on a simulated sequence
// (--sim DIR) or a KITTI tracking sequence (--kitti DIR --sequence SSSS), with the platform
// poses from the telemetry (GNSS/OXTS -> UTM -> NED), the ground truth, a TUM file or none.
// Writes the obstacles (CSV, JSON), the platform trajectory (TUM), a top view of one frame's
// frustums and clusters, the report (seed 001 Figs. 8-12) and, with labels, the evaluation
// (table on stdout and summary.json).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "common.hpp"
#include "eval_kitti.hpp"
#include "liotrack/fusion/fusion_run.hpp"
#include "liotrack/fusion/obstacle_evaluation.hpp"
#include "liotrack/fusion/obstacle_io.hpp"
#include "liotrack/io/coco_json.hpp"
#include "liotrack/io/kitti_dataset.hpp"
#include "liotrack/io/sim_layout.hpp"
#include "liotrack/io/trajectory_io.hpp"
#include "liotrack/report/figure.hpp"
#include "liotrack/report/report_writer.hpp"
#include "table.hpp"

namespace liotrack::cli {

/// Everything of `fuse` reachable from YAML / --set (the preset follows the input: harbour for
/// --sim, kitti for --kitti).
struct FuseConfig {
  FusionRunConfig fusion;
  ObstacleEvalConfig evaluation;
  double pose_max_dt = 0.05;  ///< s, --poses FILE: largest |pose stamp - frame stamp|

  FuseConfig() : fusion(FusionRunConfig::harbour()) { evaluation.classes = {"Boat"}; }

  template <class V>
  void fields(V& v) {
    v("fusion", fusion, "camera-LiDAR obstacle tracker (docs/fusion.md)");
    v("evaluation", evaluation, "scoring against the labelled boxes");
    v("pose_max_dt", pose_max_dt, "s, --poses FILE: largest pose-to-frame time difference");
  }
  void validate() const {
    fusion.validate();
    evaluation.validate();
    require(std::isfinite(pose_max_dt) && pose_max_dt > 0.0, "pose_max_dt", "must be > 0 s");
  }
};

namespace {

namespace fs = std::filesystem;

FuseConfig preset(bool kitti) {
  FuseConfig c;
  if (kitti) {
    c.fusion = FusionRunConfig::kitti();
    c.evaluation = kitti_obstacle_evaluation();
  }
  return c;
}

// The nearest pose of a TUM trajectory within max_dt of the frame's stamp.
FramePoseLookup tum_lookup(const Trajectory& traj, double max_dt) {
  return [&traj, max_dt](const Frame& f) -> std::optional<SE3> {
    const auto& p = traj.poses();
    const auto it = std::lower_bound(p.begin(), p.end(), f.stamp, [](const StampedPose& s, double t) { return s.t < t; });
    const StampedPose* best = nullptr;
    if (it != p.end()) best = &*it;
    if (it != p.begin() && (!best || f.stamp - std::prev(it)->t < best->t - f.stamp)) best = &*std::prev(it);
    if (!best || std::abs(best->t - f.stamp) > max_dt) return std::nullopt;
    return best->T_world_body;
  };
}

std::vector<Vec2> rect_corners(const Vec2& c, double heading, double length, double width) {
  const Vec2 u(std::cos(heading), std::sin(heading));
  const Vec2 v(-u.y(), u.x());
  return {c + 0.5 * length * u + 0.5 * width * v, c - 0.5 * length * u + 0.5 * width * v,
          c - 0.5 * length * u - 0.5 * width * v, c + 0.5 * length * u - 0.5 * width * v};
}

// One frame kept for the overlay figure: the frame with the most measurements.
struct OverlayFrame {
  std::size_t index = 0;
  SE3 T_inertial_lidar;
  std::vector<ObstacleMeasurement> measurements;
  std::vector<Obstacle> obstacles;
  std::vector<Box2> boxes;  // the detections of the measurements, in order
};

void save_overlay(const OverlayFrame& o, const Camera& cam, const fs::path& path) {
  report::Figure fig("frame " + std::to_string(o.index) + ": frustums of the 2D boxes, chosen clusters, obstacles",
                     "x [m]", "y [m]");
  fig.set_equal_aspect(true);
  const SE3 T_inertial_cam = o.T_inertial_lidar * cam.T_cam_lidar.inverse();
  const Vec2 c = T_inertial_cam.translation().head<2>();
  const Mat3 M_inv = cam.P.leftCols<3>().inverse();
  report::PolygonSeries frusta{{}, report::Color::gray(0.6), report::Color::gray(0.6, 0.15), 0.5, "box frustums"};
  double reach = 20.0;
  for (const ObstacleMeasurement& m : o.measurements) reach = std::max(reach, 1.3 * m.range);
  for (const Box2& b : o.boxes) {
    std::vector<Vec2> poly{c};
    for (const double u : {b.x1, b.x2}) {
      const Vec3 d = T_inertial_cam.so3() * (M_inv * Vec3(u, 0.5 * (b.y1 + b.y2), 1.0));
      if (d.head<2>().norm() < 1e-9) continue;
      poly.push_back(c + reach * d.head<2>().normalized());
    }
    if (poly.size() == 3) frusta.polygons.push_back(poly);
  }
  fig.add(std::move(frusta));
  for (std::size_t i = 0; i < o.measurements.size(); ++i) {
    const ObstacleMeasurement& m = o.measurements[i];
    report::ScatterSeries s{m.points, {}, report::Color::categorical(static_cast<std::int64_t>(i)), 3.0, false,
                            i == 0 ? "chosen clusters" : ""};
    fig.add(std::move(s));
  }
  report::PolygonSeries obs{{}, {0.8, 0.1, 0.1, 1.0}, std::nullopt, 1.5, "obstacles"};
  for (const Obstacle& b : o.obstacles) obs.polygons.push_back(rect_corners(b.position, b.heading, b.length, b.width));
  fig.add(std::move(obs));
  fig.add(report::ScatterSeries{{c}, {}, {0.0, 0.0, 0.0, 1.0}, 8.0, true, "camera"});
  fig.save(path);
}

void add_rows(const ObstacleEvaluation& ev, std::vector<std::vector<std::string>>& rows) {
  auto add = [&](const ObstacleEvalRow& r) {
    if (r.labelled == 0) return;
    rows.push_back({r.name, std::to_string(r.labelled), fmt_num(100.0 * r.recall(), 1),
                    std::to_string(r.tracked_objects) + "/" + std::to_string(r.objects), std::to_string(r.obstacle_ids),
                    std::to_string(r.id_switches), fmt_num(r.centre_median, 3), fmt_num(r.centre_p90, 3),
                    fmt_num(r.heading_median * 180.0 / std::numbers::pi, 2), fmt_num(r.length_median, 2),
                    fmt_num(r.width_median, 2)});
  };
  add(ev.all);
  add(ev.moving);
  for (const auto& r : ev.by_class) add(r);
  for (const auto& r : ev.by_range) add(r);
}

}  // namespace

void register_fuse(CLI::App& app) {
  struct Opts {
    CommonOptions common;
    std::string sim;
    std::string kitti;
    std::string sequence = "0000";
    std::string boxes;  // "": the data set's own (--sim: detections_2d.json, --kitti: labels)
    std::string poses = "telemetry";
    std::string out;
    bool report = true;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand("fuse", "camera-LiDAR obstacle tracking (2D boxes + LiDAR clusters, seed 001)");
  auto* sim = cmd->add_option("--sim", o->sim, "simulated sequence folder (liotrack sim; detections_2d.json, gnss.csv)");
  auto* kitti = cmd->add_option("--kitti", o->kitti, "KITTI tracking root (training/{velodyne,label_02,calib,oxts})");
  sim->excludes(kitti);
  cmd->add_option("--sequence", o->sequence, "KITTI sequence")->capture_default_str();
  cmd->add_option("--boxes", o->boxes,
                  "2D boxes: labels (KITTI label_02, written to COCO JSON and read back; the default with --kitti) | "
                  "pointrcnn (KITTI) | FILE.json (COCO; with --sim it replaces detections_2d.json)");
  cmd->add_option("--poses", o->poses, "telemetry (GNSS/OXTS -> UTM -> NED) | oxts (ground truth) | none | FILE (TUM)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "output folder")->required()->check(output_folder());
  cmd->add_flag("!--no-report", o->report, "skip the HTML report");
  add_common_options(*cmd, o->common);
  add_config_help<FuseConfig>(*cmd);
  cmd->callback([o] {
    setup_logging(o->common);
    if (o->sim.empty() == o->kitti.empty()) throw CLI::ValidationError("fuse", "give exactly one of --sim or --kitti");
    const bool is_kitti = !o->kitti.empty();
    FuseConfig cfg = preset(is_kitti);
    if (!resolve_config(cfg, o->common)) return;
    cfg.validate();
    const WarningSink warn = log_warnings("fuse");
    const fs::path out = o->out;
    fs::create_directories(out);

    // Input and 2D boxes.
    std::unique_ptr<Dataset> data;
    std::optional<DetectionIndex> index;
    if (is_kitti) {
      KittiDatasetConfig kc;
      if (o->boxes == "pointrcnn") kc.detections = KittiDetectionSource::PointRcnn;
      auto k = std::make_unique<KittiTrackingDataset>(o->kitti, o->sequence, kc, warn);
      if (o->boxes.empty()) o->boxes = "labels";
      if (o->boxes == "labels" || o->boxes == "pointrcnn") {  // written to COCO JSON and read back
        index.emplace(kitti_coco_round_trip(*k, o->boxes == "labels", out / ("boxes_" + o->boxes + ".json"), warn));
      } else {
        const Camera& cam = *k->calibration().camera;
        CocoReadOptions ro;
        ro.image_width = cam.width;
        ro.image_height = cam.height;
        index.emplace(boxes_within_frames(read_coco_detections(o->boxes, ro, warn), k->size(), o->boxes, warn));
      }
      data = std::move(k);
    } else {
      data = std::make_unique<SimLayoutDataset>(o->sim, warn);
      if (o->boxes == "labels" || o->boxes == "pointrcnn") {
        throw CLI::ValidationError("--boxes", o->boxes + " needs --kitti (--sim uses detections_2d.json or FILE.json)");
      }
      if (!o->boxes.empty()) {
        index.emplace(boxes_within_frames(read_coco_detections(o->boxes, {}, warn), data->size(), o->boxes, warn));
      }
    }
    if (!data->calibration().camera) throw InputError(is_kitti ? o->kitti : o->sim, "the data set has no camera");

    // Poses and the run; the observer keeps the labels and the overlay frame.
    std::optional<Trajectory> tum;
    if (o->poses == "telemetry") {
      cfg.fusion.poses = liotrack::PoseSource::Telemetry;
    } else if (o->poses == "oxts" || o->poses == "ground_truth") {
      cfg.fusion.poses = liotrack::PoseSource::GroundTruth;
    } else if (o->poses == "none") {
      cfg.fusion.poses = liotrack::PoseSource::Sensor;
    } else {
      tum = read_tum(o->poses);
    }
    std::vector<std::vector<Object3D>> labels;
    OverlayFrame overlay;
    const DetectionIndex* det = index ? &*index : nullptr;
    const FusionFrameObserver observer = [&](const Frame& f, const ObstacleFrame& of, const ObstacleTracker* tr) {
      labels.push_back(f.objects_gt);
      if (!tr || tr->last_measurements().size() <= overlay.measurements.size()) return;
      overlay.index = f.index;
      overlay.T_inertial_lidar = of.T_inertial_lidar;
      overlay.measurements = tr->last_measurements();
      overlay.obstacles = of.obstacles;
      overlay.boxes.clear();
      const std::vector<Detection2D> dets = det ? det->for_frame(f.index, f.stamp) : f.detections_2d;
      for (const ObstacleMeasurement& m : overlay.measurements) {
        if (m.detection_index >= 0 && static_cast<std::size_t>(m.detection_index) < dets.size()) {
          overlay.boxes.push_back(dets[static_cast<std::size_t>(m.detection_index)].bbox);
        }
      }
    };
    const FusionResult r = tum ? track_obstacles(*data, tum_lookup(*tum, cfg.pose_max_dt), cfg.fusion, warn, det, observer)
                               : track_obstacles(*data, cfg.fusion, warn, det, observer);

    // Outputs.
    write_obstacles_csv(out / "obstacles.csv", r.frames);
    write_obstacles_json(out / "obstacles.json", r.frames, r.histories, r.platform);
    write_tum(out / "platform.tum", r.platform);
    if (!overlay.measurements.empty()) save_overlay(overlay, *data->calibration().camera, out / "overlay.png");
    const double ms = r.frames.empty() ? 0.0 : 1e3 * r.total_timing.total() / static_cast<double>(r.frames.size());
    nlohmann::json summary = {{"frames", r.frames.size()},
                              {"skipped_frames", r.skipped_frames},
                              {"obstacle_ids", r.histories.size()},
                              {"ms_per_frame", ms},
                              {"poses", o->poses},
                              {"boxes", o->boxes}};
    const bool has_labels = data->info().has_gt_objects;
    // The moving test needs label velocities (the simulator's; KITTI's label_02 has none).
    const bool label_velocity = std::any_of(labels.begin(), labels.end(), [](const std::vector<Object3D>& v) {
      return std::any_of(v.begin(), v.end(), [](const Object3D& g) { return g.velocity.squaredNorm() > 0.0; });
    });
    std::optional<ObstacleEvaluation> ev;
    if (has_labels) {
      ev = evaluate_obstacles(r.frames, labels, cfg.evaluation);
      nlohmann::json e = {{"all", obstacle_row_json(ev->all)},
                          {"moving", obstacle_row_json(ev->moving)},
                          {"label_velocity", label_velocity},
                          {"reported", ev->reported},
                          {"reported_ids", ev->reported_ids},
                          {"unmatched_reports", ev->unmatched_reports}};
      if (label_velocity) {
        e["false_moving_reports"] = ev->false_moving_reports;
        e["false_moving_ids"] = ev->false_moving_ids;
        e["false_moving_coasting"] = ev->false_moving_coasting;
        e["misplaced_moving_reports"] = ev->misplaced_moving_reports;
      }
      for (const auto& row : ev->by_class) e["by_class"].push_back(obstacle_row_json(row));
      for (const auto& row : ev->by_range) e["by_range"].push_back(obstacle_row_json(row));
      summary["evaluation"] = e;
    }
    {
      std::ofstream js(out / "summary.json");
      if (!js) throw InputError((out / "summary.json").string(), "cannot write the file");
      js << summary.dump(2) << "\n";
    }
    const std::vector<std::string> header{"rows",      "labelled",        "found %",          "tracked/objects",
                                          "ids",       "ID switches",     "centre median m",  "centre p90 m",
                                          "heading median deg", "length err m", "width err m"};
    std::vector<std::vector<std::string>> rows;
    if (ev) add_rows(*ev, rows);
    if (o->report) {
      report::RunReport rep;
      rep.title = "liotrack fuse: " + (is_kitti ? "KITTI " + o->sequence : fs::path(o->sim).filename().string());
      rep.command_line = command_line();
      rep.config_yaml = dump_yaml(cfg);
      rep.version = LIOTRACK_GIT_DESCRIBE;
      rep.obstacles.frame = cfg.fusion.poses == liotrack::PoseSource::Telemetry ? "NED (telemetry)" : "world";
      for (const auto& [id, h] : r.histories) {
        report::ObstacleSeries s;
        s.id = id;
        for (const auto& x : h.samples) s.samples.push_back({x.t, x.position.x(), x.position.y(), x.heading, x.width, x.length});
        rep.obstacles.obstacles.push_back(std::move(s));
      }
      for (const StampedPose& p : r.platform.poses()) {
        const Mat3 R = p.T_world_body.rotation().matrix();
        rep.obstacles.platform.push_back(
            {p.t, p.T_world_body.translation().x(), p.T_world_body.translation().y(), std::atan2(R(1, 0), R(0, 0))});
      }
      if (ev) rep.tables.push_back({"Obstacles against the labelled boxes, by class and range", header, rows});
      report::write_report(rep, out / "report", {}, warn);
    }

    std::printf("fuse: %zu frames (%zu skipped), %zu obstacle ids, %.2f ms/frame\n", r.frames.size(), r.skipped_frames,
                r.histories.size(), ms);
    if (ev) {
      std::printf("%s", TextTable{header, rows}.render().c_str());
      if (label_velocity) {
        std::printf("false moving reports: %zu (ids %zu), coasting %zu; moving boats' tracks off their label: %zu\n",
                    ev->false_moving_reports, ev->false_moving_ids.size(), ev->false_moving_coasting,
                    ev->misplaced_moving_reports);
      } else {
        std::printf("false moving reports: n/a (the labels carry no velocity)\n");
      }
    }
    std::printf("outputs: %s\n", out.string().c_str());
  });
}

}  // namespace liotrack::cli
