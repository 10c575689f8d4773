#include "demo.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <numbers>
#include <fstream>

#include "common.hpp"
#include "liotrack/report/report_writer.hpp"
#include "liotrack/sim/sim_dataset.hpp"
#include "liotrack/sim/simulator.hpp"
#include "progress.hpp"
#include "table.hpp"

namespace liotrack::cli {

namespace {

double per_frame_ms(const FusionResult& r) {
  return r.frames.empty() ? 0.0 : 1e3 * r.total_timing.total() / static_cast<double>(r.frames.size());
}

void append_obstacle_metrics(const ObstacleEvaluation& ev, const FusionResult& r, FlatMetrics& m) {
  const ObstacleEvalRow& a = ev.all;
  m.push_back({"harbour.frames", static_cast<double>(r.frames.size())});
  m.push_back({"harbour.skipped_frames", static_cast<double>(r.skipped_frames)});
  m.push_back({"harbour.labelled", static_cast<double>(a.labelled)});
  m.push_back({"harbour.recall", a.recall()});
  m.push_back({"harbour.objects", static_cast<double>(a.objects)});
  m.push_back({"harbour.tracked_objects", static_cast<double>(a.tracked_objects)});
  m.push_back({"harbour.id_switches", static_cast<double>(a.id_switches)});
  m.push_back({"harbour.centre_error_m.median", a.centre_median});
  m.push_back({"harbour.centre_error_m.p90", a.centre_p90});
  m.push_back({"harbour.heading_error_deg.median", a.heading_median * 180.0 / std::numbers::pi});
  m.push_back({"harbour.length_error_m.median", a.length_median});
  m.push_back({"harbour.width_error_m.median", a.width_median});
  m.push_back({"harbour.false_moving_reports", static_cast<double>(ev.false_moving_reports)});
  m.push_back({"harbour.reported_ids", static_cast<double>(ev.reported_ids)});
  m.push_back({"harbour.ms_per_frame", per_frame_ms(r)});
}

void add_obstacle_rows(const ObstacleEvaluation& ev, const FusionResult& r, TextTable& t) {
  const ObstacleEvalRow& a = ev.all;
  t.rows.push_back({"harbour", "sweeps", std::to_string(r.frames.size())});
  t.rows.push_back({"obstacles", "labelled boat samples found [%]", fmt_num(100.0 * a.recall(), 1)});
  t.rows.push_back({"", "objects tracked / labelled", std::to_string(a.tracked_objects) + " / " + std::to_string(a.objects)});
  t.rows.push_back({"", "centre error median / p90 [m]", fmt_num(a.centre_median, 2) + " / " + fmt_num(a.centre_p90, 2)});
  t.rows.push_back({"", "length / width error median [m]", fmt_num(a.length_median, 2) + " / " + fmt_num(a.width_median, 2)});
  t.rows.push_back({"", "ID switches, false moving reports",
                    std::to_string(a.id_switches) + ", " + std::to_string(ev.false_moving_reports)});
  t.rows.push_back({"timing", "per harbour sweep [ms]", fmt_num(per_frame_ms(r), 1)});
}

void add_obstacle_report(const ObstacleEvaluation& ev, const FusionResult& r, report::RunReport& rep) {
  report::ObstacleData& od = rep.obstacles;
  od.frame = "harbour inertial frame (NED from telemetry)";
  for (const auto& [id, h] : r.histories) {
    report::ObstacleSeries s;
    s.id = id;
    for (const auto& x : h.samples) {
      s.samples.push_back({x.t, x.position.x(), x.position.y(), x.heading, x.width, x.length});
    }
    od.obstacles.push_back(std::move(s));
  }
  for (const StampedPose& p : r.platform) {
    const Mat3 R = p.T_world_body.rotation().matrix();
    od.platform.push_back({p.t, p.T_world_body.translation().x(), p.T_world_body.translation().y(), std::atan2(R(1, 0), R(0, 0))});
  }
  report::Table tab{"Harbour obstacles against the simulator's boxes (seed 001), by class and range",
                    {"rows", "labelled", "found [%]", "objects tracked", "ID switches", "centre median [m]",
                     "centre p90 [m]", "heading median [deg]", "length err [m]", "width err [m]"},
                    {}};
  auto add = [&](const ObstacleEvalRow& row) {
    if (row.labelled == 0) return;
    tab.rows.push_back({row.name, std::to_string(row.labelled), fmt_num(100.0 * row.recall(), 1),
                        std::to_string(row.tracked_objects) + " / " + std::to_string(row.objects),
                        std::to_string(row.id_switches), fmt_num(row.centre_median, 2), fmt_num(row.centre_p90, 2),
                        fmt_num(row.heading_median * 180.0 / std::numbers::pi, 1), fmt_num(row.length_median, 2),
                        fmt_num(row.width_median, 2)});
  };
  add(ev.all);
  for (const auto& row : ev.by_class) add(row);
  for (const auto& row : ev.by_range) add(row);
  rep.tables.push_back(std::move(tab));
}

double value(const FlatMetrics& m, const std::string& name) {
  for (const auto& nv : m) {
    if (nv.name == name) return nv.value;
  }
  return std::nan("");
}

}  // namespace

DemoConfig demo_config(const DemoOptions& opts) {
  DemoConfig c;
  c.drive.input.sim = scenario_preset(parse_scene(opts.scene, "--scene"));
  c.drive.input.sim.seed = opts.seed;
  if (set_duration(c.drive.input.sim, static_cast<double>(opts.frames) / c.drive.input.sim.rate)) {
    spdlog::warn("demo: --frames {}: the intersection's wait is shortened to {} s (half the sequence)", opts.frames,
                 c.drive.input.sim.ego_stop_duration);
  }
  c.drive.odometry = odometry_preset("default");
  c.drive.kitti_odometry.lengths = {10, 20, 50, 100};  // short simulated drives
  c.harbour.seed = opts.seed;
  if (opts.harbour_frames > 0) c.harbour.duration = static_cast<double>(opts.harbour_frames) / c.harbour.rate;
  return c;
}

DemoOutcome run_demo(const DemoConfig& config, const DemoOptions& opts, const WarningSink& warnings) {
  namespace fs = std::filesystem;
  const fs::path out = opts.out;
  fs::create_directories(out);
  DemoOutcome result;
  FlatMetrics& m = result.metrics;

  // 1. The driving scene through odometry and tracking.
  spdlog::info("demo: simulating {} ({} sweeps) and running LIO-Track on it", opts.scene,
               config.drive.input.sim.num_frames());
  const auto sim = std::make_shared<Simulator>(config.drive.input.sim);
  const SimDataset drive_data(sim);
  RunOptions ro;
  ro.name = opts.scene;
  ro.out = out / opts.scene;
  ro.detections = "dataset";
  ro.report = false;
  ro.verbose = opts.verbose;
  RunOutcome drive = execute_run(drive_data, config.drive, ro, warnings);
  for (const auto& nv : drive.metrics) m.push_back({"drive." + nv.name, nv.value});

  TextTable t{{"part", "metric", "value"}, {}};
  t.rows.push_back({opts.scene, "sweeps", std::to_string(drive_data.size())});
  t.rows.push_back({"odometry",
                    value(drive.metrics, "ape.se3_aligned") == 1.0 ? "APE translation RMSE [m] (SE(3)-aligned)"
                                                                   : "APE translation RMSE [m] (no SE(3) fit)",
                    fmt_num(value(drive.metrics, "ape.translation_m.rmse"), 3)});
  t.rows.push_back({"", "APE anchored at the first pose [m / deg]",
                    fmt_num(value(drive.metrics, "ape_origin.translation_m.rmse"), 3) + " / " +
                        fmt_num(value(drive.metrics, "ape_origin.rotation_deg.rmse"), 3)});
  t.rows.push_back({"", "RPE per sweep [m / deg]", fmt_num(value(drive.metrics, "rpe.translation_m.rmse"), 4) + " / " +
                                                       fmt_num(value(drive.metrics, "rpe.rotation_deg.rmse"), 4)});
  t.rows.push_back({"", "KITTI odometry error [%]", fmt_num(value(drive.metrics, "kitti.translation_percent"), 3)});
  if (drive.mot && drive.mot->mot) {
    for (const auto& c : summarize(*drive.mot->mot)) {
      if (c.gt_objects == 0) continue;
      t.rows.push_back({"tracking", c.cls + " HOTA / MOTA / IDSW",
                        fmt_num(100 * c.hota, 1) + " / " + fmt_num(100 * c.mota, 1) + " / " + std::to_string(c.id_switches)});
    }
  }
  if (!std::isnan(value(drive.metrics, "map_cleaning.both.rejection_rate"))) {
    const auto pct = [&](const char* name) { return fmt_num(100.0 * value(drive.metrics, name), 1); };
    t.rows.push_back({"map", "dynamic points removed, online / offline [%]",
                      pct("map_cleaning.online.rejection_rate") + " / " + pct("map_cleaning.offline.rejection_rate")});
    t.rows.push_back({"", "static points kept, online / offline [%]",
                      pct("map_cleaning.online.preservation_rate") + " / " + pct("map_cleaning.offline.preservation_rate")});
  }
  t.rows.push_back({"joint", "objects / tightly coupled per sweep",
                    fmt_num(value(drive.metrics, "objects_per_sweep.mean"), 1) + " / " +
                        fmt_num(value(drive.metrics, "coupled_per_sweep.mean"), 1)});
  t.rows.push_back({"timing", "per sweep, median [ms]", fmt_num(drive.median_sweep_ms, 1)});
  report::RunReport rep = drive.report;

  // 2. The harbour through the camera-LiDAR obstacle tracker (seed 001), scored against the
  //    simulator's boxes.
  if (opts.harbour_frames > 0) {
    spdlog::info("demo: simulating the harbour ({} sweeps) and tracking obstacles", config.harbour.num_frames());
    const SimDataset harbour_data(std::make_shared<Simulator>(config.harbour));
    std::vector<std::vector<Object3D>> labels;
    labels.reserve(harbour_data.size());
    Progress progress("harbour", harbour_data.size(), opts.verbose);
    const FusionResult fused = track_obstacles(
        harbour_data, config.fusion, warnings, nullptr, [&](const Frame& f, const ObstacleFrame&, const ObstacleTracker*) {
          labels.push_back(f.objects_gt);
          progress.update(labels.size());
        });
    progress.finish();
    const ObstacleEvaluation ev = evaluate_obstacles(fused.frames, labels, config.obstacle_eval);
    append_obstacle_metrics(ev, fused, m);
    add_obstacle_rows(ev, fused, t);
    add_obstacle_report(ev, fused, rep);
  }

  // 3. The report: trajectory, tracks, map and timing of the drive; the harbour's obstacles.
  rep.title = "liotrack demo: " + opts.scene + " (" + std::to_string(drive_data.size()) + " sweeps)";
  rep.config_yaml = dump_yaml(config);
  report::write_report(rep, out / "report", {}, warnings);

  {
    std::ofstream js(out / "summary.json");
    if (!js) throw InputError((out / "summary.json").string(), "cannot write the file");
    js << to_json(m);
  }
  result.summary = "liotrack demo\n" + t.render() + "report: " + (out / "report" / "index.html").string() +
                   "\nnumbers: " + (out / "summary.json").string() + "\n";
  return result;
}

}  // namespace liotrack::cli
