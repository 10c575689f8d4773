#include "run_output.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "common.hpp"
#include "config_binding.hpp"
#include "liotrack/core/stopwatch.hpp"
#include "liotrack/io/box_projection.hpp"
#include "liotrack/io/pcd.hpp"
#include "liotrack/io/trajectory_io.hpp"
#include "liotrack/odometry/lio_odometry.hpp"
#include "liotrack/pipeline/lio_track.hpp"
#include "liotrack/report/process_stats.hpp"
#include "liotrack/report/report_writer.hpp"
#include "liotrack/report/timing.hpp"
#include "liotrack/tracking/tracker.hpp"
#include "progress.hpp"
#include "table.hpp"
#include "track_output.hpp"

namespace liotrack::cli {

TrackerConfig classical_tracker_config() {
  TrackerConfig c = TrackerConfig::preset(TrackerMethod::LioTrack);
  c.high_score = 0.3;
  return c;
}

namespace {

void write_text_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw InputError(path.string(), "cannot write the file");
  out << text;
}

void write_timing_csv(const std::filesystem::path& path, const std::vector<std::vector<std::pair<std::string, double>>>& rows) {
  std::ofstream out(path);
  if (!out) throw InputError(path.string(), "cannot write the file");
  if (rows.empty()) return;
  out << "frame";
  for (const auto& [name, v] : rows.front()) out << ',' << name << "_ms";
  out << '\n';
  char buf[32];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    out << i;
    for (const auto& [name, v] : rows[i]) {
      std::snprintf(buf, sizeof(buf), ",%.3f", 1e3 * v);
      out << buf;
    }
    out << '\n';
  }
}

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (const double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

/// report::quantile (numpy's linear method; the median at q = 0.5), 0 for no values.
double quantile(const std::vector<double>& v, double q) { return v.empty() ? 0.0 : report::quantile(v, q); }

InputKind track_input_kind(const DatasetInfo& info) {
  return info.has_point_labels ? InputKind::Simulator : InputKind::Kitti;
}

}  // namespace

RunOutcome execute_run(const Dataset& dataset, const RunConfig& config, const RunOptions& opts,
                       const WarningSink& warnings) {
  namespace fs = std::filesystem;
  fs::create_directories(opts.out);
  const DatasetInfo& info = dataset.info();
  const std::size_t n = dataset.size();
  if (n == 0) throw InputError(info.name, "the data set has no frames");

  bool use_dataset_detections = opts.detections == "dataset" || (opts.detections == "auto" && info.has_detections);
  const bool use_classical = opts.detections == "classical";
  if (opts.detections == "dataset" && !info.has_detections) {
    throw ConfigError("--detections", "the data set has no 3D detections (use classical or none)");
  }
  const bool tracking = use_dataset_detections || use_classical;

  OdometryConfig odometry_config = config.odometry;
  if (!opts.out_bag.empty()) odometry_config.output_deskewed = true;  // the bag's sweep topic
  // LIO-Track (seed 000): odometry, tracking, the joint ego-object graph and the corridors in
  // one estimator; joint.coupling none is plain LIO next to a stand-alone tracker.
  LioTrackConfig lt_config;
  lt_config.odometry = odometry_config;
  lt_config.tracker = config.tracking;
  lt_config.detections = use_classical ? DetectionSource::Classical
                         : tracking    ? DetectionSource::Dataset
                                       : DetectionSource::None;
  lt_config.detector = config.detector;
  lt_config.joint = config.joint;
  lt_config.corridor = config.corridor;
  lt_config.map = config.map;
  lt_config.free_space = config.free_space;
  lt_config.keep_removed = true;
  LioTrack lio_track(lt_config, dataset.calibration(), warnings);

  RunOutcome out;
  TrackInput track_input;
  track_input.name = opts.name;
  track_input.kind = track_input_kind(info);
  track_input.camera = dataset.calibration().camera;
  track_input.poses_source = "odometry";
  TrackRun track_run;
  track_run.world_frame = true;
  Trajectory gt_raw;  // T_gtworld_lidar of the frames that have it
  std::vector<std::vector<std::pair<std::string, double>>> timing_rows;
  report::TimingLog timing;
  std::vector<double> sweep_seconds;
  std::size_t lio_sweeps = 0;
  std::vector<double> objects_per_frame, coupled_per_frame;

#ifdef LIOTRACK_HAVE_ROSBAG
  // The results bag: base = the IMU when the data has one (the odometry's body), else the LiDAR.
  std::unique_ptr<RosbagOutput> bag;
  if (!opts.out_bag.empty()) {
    const SE3 T_base_lidar = info.has_imu ? dataset.calibration().T_lidar_imu.inverse() : SE3();
    bag = std::make_unique<RosbagOutput>(opts.out_bag, config.out_bag, T_base_lidar);
  }
#else
  if (!opts.out_bag.empty()) throw ConfigError("--out-bag", "this build has no ROS bag support (libroslz4-dev was not found)");
#endif

  Progress progress("run " + opts.name, n, opts.verbose);
  for (std::size_t i = 0; i < n; ++i) {
    const Frame frame = dataset.frame(i);
    Stopwatch clock;
    LioTrackStep lt_step = lio_track.process(frame);
    const OdometryStep& step = lt_step.odometry;
    lio_sweeps += step.lio ? 1 : 0;
    std::vector<std::pair<std::string, double>> row{
        {"preprocess", step.timing.preprocess}, {"deskew", step.timing.deskew},
        {"downsample", step.timing.downsample}, {"registration", step.timing.registration},
        {"optimization", lt_step.timing.solve}, {"map_update", step.timing.map_update},
        {"corridor", lt_step.timing.corridor}, {"labelled_map", lt_step.timing.map}};
    objects_per_frame.push_back(static_cast<double>(lt_step.num_objects));
    coupled_per_frame.push_back(static_cast<double>(lt_step.num_coupled));
    if (tracking) {
      const double det_s = lt_step.timing.detection;
      const double trk_s = lt_step.timing.tracking + lt_step.timing.joint;
      row.emplace_back("detection", det_s);
      row.emplace_back("tracking", lt_step.timing.tracking);
      row.emplace_back("joint", lt_step.timing.joint);
      std::vector<Object3D> lidar = std::move(lt_step.tracks_lidar);
      std::vector<Object3D> world = std::move(lt_step.tracks_world);
      for (auto* v : {&lidar, &world})
        for (auto& obj : *v) obj.frame = static_cast<int>(i);
      if (track_input.camera) {
        for (auto& obj : lidar) obj.image_box = project_box(obj.box, *track_input.camera);
      }
      track_run.tracks_lidar.push_back(std::move(lidar));
      track_run.tracks_world.push_back(world);
      track_run.frame_seconds.push_back(det_s + trk_s);
      track_input.detections.push_back(std::move(lt_step.detections));
      track_input.gt.push_back(frame.objects_gt);
    }
    const double total = clock.elapsed();
    row.emplace_back("total", total);
    sweep_seconds.push_back(total);
    for (const auto& [name, v] : row) timing.add(i, name, v);
    timing_rows.push_back(std::move(row));
#ifdef LIOTRACK_HAVE_ROSBAG
    if (bag) {
      bag->write_pose(frame.stamp, step.T_world_lidar, step.velocity);
      if (step.deskewed) bag->write_sweep(frame.stamp, *step.deskewed);
      if (tracking) bag->write_tracks(frame.stamp, track_run.tracks_world.back());
    }
#endif
    track_input.stamps.push_back(frame.stamp);
    track_input.T_world_lidar.emplace_back(step.T_world_lidar);
    if (frame.T_world_lidar_gt && (gt_raw.empty() || frame.stamp > gt_raw.poses().back().t)) {
      gt_raw.push_back(frame.stamp, *frame.T_world_lidar_gt);
    }
    progress.update(i + 1);
  }
  progress.finish();
  out.estimate = lio_track.odometry().trajectory();
  LioTrackResult lt_result;
  lio_track.finish(lt_result);
  // The ground truth in the estimate's world, anchored at the first pose of the final (smoothed)
  // trajectory: the window may have moved that pose since process() first reported it.
  Trajectory gt;
  if (!gt_raw.empty() && !out.estimate.empty()) {
    const auto anchor = std::find_if(out.estimate.begin(), out.estimate.end(),
                                     [&](const StampedPose& p) { return p.t >= gt_raw[0].t - 1e-6; });
    if (anchor != out.estimate.end()) {
      const SE3 T_est_gt = anchor->T_world_body * gt_raw[0].T_world_body.inverse();
      for (const StampedPose& p : gt_raw) gt.push_back(p.t, T_est_gt * p.T_world_body);
    }
  }

  // Files.
  write_tum(opts.out / "trajectory.tum", out.estimate);
  write_kitti_poses(opts.out / "trajectory_kitti.txt", out.estimate);
  // The data set's reference in the estimate's frame (anchored at its first pose), for
  // `liotrack eval traj` and other tools (evo).
  if (!gt.empty()) write_tum(opts.out / "ground_truth.tum", gt);
  {
    std::vector<double> times;
    for (const auto& p : out.estimate) times.push_back(p.t);
    write_times(opts.out / "times.txt", times);
  }
  write_timing_csv(opts.out / "timing.csv", timing_rows);
  // map.pcd: the static map (every accumulated point that no corridor removed); without the
  // labelled map (map.enabled false), the odometry's local map.
  const bool have_map = !lt_result.map.empty();
  PointCloud odometry_map = have_map ? PointCloud{} : lio_track.odometry().map_cloud();
  const PointCloud& map = have_map ? lt_result.static_map : odometry_map;
  write_pcd(opts.out / "map.pcd", map);
  if (have_map && !lt_result.removed_points.empty()) write_pcd(opts.out / "removed_points.pcd", lt_result.removed_points);
#ifdef LIOTRACK_HAVE_ROSBAG
  if (bag) {
    if (!out.estimate.empty()) bag->write_map(out.estimate.poses().back().t, map);
    bag->close();
  }
#endif

  FlatMetrics& m = out.metrics;
  m.push_back({"frames", static_cast<double>(n)});
  m.push_back({"lio_fraction", static_cast<double>(lio_sweeps) / static_cast<double>(n)});
  out.median_sweep_ms = 1e3 * quantile(sweep_seconds, 0.5);
  m.push_back({"time.sweep_ms.median", out.median_sweep_ms});
  m.push_back({"time.sweep_ms.p95", 1e3 * quantile(sweep_seconds, 0.95)});
  m.push_back({"path_length_m", out.estimate.path_length()});

  std::string summary;
  char line[256];
  std::snprintf(line, sizeof(line), "%s: %zu sweeps, %s, path %.1f m, %.1f ms median per sweep (p95 %.1f ms)\n",
                opts.name.c_str(), n, lio_sweeps > n / 2 ? "LiDAR-inertial" : "LiDAR-only", out.estimate.path_length(),
                out.median_sweep_ms, 1e3 * quantile(sweep_seconds, 0.95));
  summary += line;

  report::RunReport& rep = out.report;
  rep.title = opts.title.empty() ? "liotrack run " + opts.name : opts.title;
  rep.command_line = command_line();
  rep.config_yaml = dump_yaml(config);
  rep.version = LIOTRACK_VERSION " (" LIOTRACK_GIT_DESCRIBE ")";
  rep.trajectory.estimate = out.estimate;
  if (have_map) {
    // Map cleaning (seed 000, Sec. III-C) against the data set's point labels.
    // Only the filters that ran (a mode that is off would read as "nothing removed").
    const LioTrackConfig& lc = lio_track.config();
    const bool online = lc.corridors_online() || lc.free_space_online();
    const bool offline = lc.corridors_offline() || lc.free_space_offline();
    if (lt_result.map.has_label() && (online || offline)) {
      if (online) flatten(map_cleaning(lt_result, CleaningMode::Online), "map_cleaning.online", m);
      if (offline) flatten(map_cleaning(lt_result, CleaningMode::Offline), "map_cleaning.offline", m);
      if (lc.corridors_offline() && lc.free_space_offline()) {
        flatten(map_cleaning(lt_result, CleaningMode::OfflineCorridors), "map_cleaning.offline_corridors", m);
      }
      flatten(map_cleaning(lt_result, CleaningMode::Both), "map_cleaning.both", m);
      flatten(map_cleaning(lt_result, CleaningMode::Both), "", rep.map.metrics);
    }
    // The clouds move into the report (lt_result is not used below): no copies of the map.
    rep.map.before = std::move(lt_result.map);
    rep.map.after = std::move(lt_result.static_map);
  } else {
    rep.map.before = std::move(odometry_map);
  }
  m.push_back({"objects_per_sweep.mean", mean(objects_per_frame)});
  m.push_back({"coupled_per_sweep.mean", mean(coupled_per_frame)});
  rep.timing = timing;

  if (gt.size() >= 2) {
    out.ground_truth = gt;
    ApeConfig ape_cfg;
    ape_cfg.alignment = Alignment::SE3;
    try {
      out.ape = evaluate_ape(gt, out.estimate, ape_cfg);
    } catch (const std::invalid_argument& e) {
      // A trajectory whose positions are collinear or coincident (a vessel holding station, a
      // straight line) does not determine an SE(3) fit: APE against the first pose instead.
      if (warnings) warnings("APE: " + std::string(e.what()) + "; reported with the ground truth anchored at the first pose");
      ape_cfg.alignment = Alignment::None;
      out.ape = evaluate_ape(gt, out.estimate, ape_cfg);
    }
    RpeConfig rpe_cfg;
    out.rpe = evaluate_rpe(gt, out.estimate, rpe_cfg);
    const KittiOdometryResult kitti = evaluate_kitti_odometry(gt, out.estimate, config.kitti_odometry);
    const EndDriftResult drift = evaluate_end_drift(gt, out.estimate);
    flatten(*out.ape, "ape", m);
    m.push_back({"ape.se3_aligned", ape_cfg.alignment == Alignment::SE3 ? 1.0 : 0.0});
    // Also without alignment (the ground truth is anchored at the first pose): on a near-straight
    // path the SE(3) fit of the positions leaves the roll about the path axis to noise, which
    // shows as a constant rotation error; this one does not have that problem.
    ApeConfig origin_cfg;
    origin_cfg.alignment = Alignment::None;
    flatten(evaluate_ape(gt, out.estimate, origin_cfg), "ape_origin", m);
    flatten(*out.rpe, "rpe", m);
    flatten(kitti, "kitti", m);
    flatten(drift, "end_drift", m);
    rep.trajectory.ground_truth = gt;
    rep.trajectory.ape = out.ape;
    rep.trajectory.rpe = out.rpe;
    if (kitti.has_segments()) rep.trajectory.kitti = kitti;
    std::snprintf(line, sizeof(line),
                  "  trajectory: APE %.3f m RMSE (%s), RPE %.4f m / %.4f deg per frame, "
                  "KITTI error %s %%, end drift %.2f %%\n",
                  out.ape->translation.rmse,
                  ape_cfg.alignment == Alignment::SE3 ? "SE(3)-aligned" : "anchored at the first pose", out.rpe->translation.rmse, out.rpe->rotation.rmse,
                  kitti.has_segments() ? fmt_num(kitti.translation_percent, 3).c_str() : "-", drift.percent);
    summary += line;
  }

  if (tracking) {
    out.tracks_world = track_run.tracks_world;
    const fs::path tdir = opts.out / "tracks";
    fs::create_directories(tdir);
    if (track_input.camera) write_tracks_kitti(tdir / (opts.name + ".txt"), track_run, *track_input.camera);
    write_tracks_csv(tdir / (opts.name + ".csv"), track_input, track_run);
    write_index_map(tdir / "index_map", track_input, track_run, 1000, 800);
    bool has_gt = false;
    for (const auto& g : track_input.gt) has_gt = has_gt || !g.empty();
    if (!has_gt) track_input.gt.clear();
    if (track_input.kind == InputKind::Simulator) to_detector_classes(track_input.gt);
    const SequenceMetrics sm = evaluate_run(track_input, track_run, config.tracking_eval, warnings);
    out.mot = sm;
    flatten(sm.reference_free, "reference_free", m);
    rep.tracking.tracks = track_run.tracks_world;
    rep.tracking.frame_times = track_input.stamps;
    report::MetricsTable rf{"Reference-free tracking metrics (seed 000, Table III)", {}, {}};
    FlatMetrics rfm;
    flatten(sm.reference_free, "", rfm);
    rf.rows.push_back({"liotrack", rfm});
    rep.tracking.tables.push_back(rf);
    if (sm.mot) {
      flatten(*sm.mot, "mot", m);
      FlatMetrics mm;
      flatten(*sm.mot, "", mm);
      rep.tracking.tables.push_back({"MOT metrics against the labels", {{"liotrack", mm}}, {}});
      for (const auto& c : summarize(*sm.mot)) {
        if (c.gt_objects == 0) continue;
        std::snprintf(line, sizeof(line), "  tracking %-10s HOTA %5.1f  MOTA %6.1f  IDSW %3zu  IDF1 %5.1f  sAMOTA %5.1f\n",
                      c.cls.c_str(), 100 * c.hota, 100 * c.mota, c.id_switches, 100 * c.idf1, 100 * c.samota);
        summary += line;
      }
    } else {
      std::size_t ids = 0;
      for (const auto& f : track_run.tracks_world)
        for (const auto& o : f) ids = std::max<std::size_t>(ids, static_cast<std::size_t>(o.id + 1));
      std::snprintf(line, sizeof(line), "  tracking: %zu track ids (no labels to evaluate against)\n", ids);
      summary += line;
    }
  }

  if (const auto peak = report::peak_memory_bytes()) {
    rep.peak_memory_bytes = *peak;
    m.push_back({"peak_memory_mb", static_cast<double>(*peak) / (1024.0 * 1024.0)});
  }
  write_text_file(opts.out / "metrics.json", to_json(m));
  if (opts.report) {
    report::write_report(rep, opts.out / "report", {}, warnings);
    summary += "  report: " + (opts.out / "report" / "index.html").string() + "\n";
  }
  out.summary = summary;
  return out;
}

}  // namespace liotrack::cli
