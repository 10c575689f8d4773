// `liotrack eval kitti`: the real-data table of docs/benchmarks.md ("Real KITTI data") in one
// command: odometry on sequence 0000 in three modes (stamps i * 0.1 s and raw stamps, de-skew
// check, dropped sweeps), tracking on the ten sequences with OXTS, LIO and no poses, and the
// camera-LiDAR obstacle tracker on the same sequence with real telemetry (`liotrack fuse
// --kitti`'s code, eval_kitti.hpp). Writes eval_kitti.json, tables.md and report/ (docs/kitti.md).
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>

#include "commands.hpp"
#include "common.hpp"
#include "eval_kitti.hpp"
#include "liotrack/io/kitti_dataset.hpp"
#include "liotrack/io/timestamps.hpp"
#include "liotrack/report/report_writer.hpp"
#include "table.hpp"

namespace liotrack::cli {

/// Options of `eval kitti` reachable from YAML / --set.
struct EvalKittiConfig {
  OdometryConfig odometry = odometry_preset("kitti");  ///< every mode starts from this (mode, use_gnss set per row)
  int drop_places = 5;          ///< runs of dropped sweeps in the stress variant
  int drop_length = 3;          ///< sweeps per run
  double parked_max_span = 3.0; ///< m, a labelled car whose world centres span less is parked
  /// m/s^2/sqrt(Hz): extra LIO rows with this accelerometer noise. The `kitti` preset has 1.0
  /// (it covers the 10 Hz packets' stamp jitter, docs/kitti.md); the default 0.02 here is the
  /// preset before 2026-12-14, so the rows show what the change does; 0 = no rows
  double jitter_accel_noise = 0.02;
  FusionRunConfig fusion = FusionRunConfig::kitti();  ///< the obstacle tracker (`fuse --kitti`'s preset); poses set per row
  ObstacleEvalConfig fusion_evaluation = kitti_obstacle_evaluation();  ///< its scoring (40 m, four classes)

  template <class V>
  void fields(V& v) {
    v("odometry", odometry, "odometry base config (preset kitti)");
    v("drop_places", drop_places, "runs of dropped sweeps (stress variant)");
    v("drop_length", drop_length, "consecutive sweeps dropped per run");
    v("parked_max_span", parked_max_span, "m, world span below which a labelled car is parked");
    v("jitter_accel_noise", jitter_accel_noise, "m/s^2/sqrt(Hz), accelerometer noise of the extra LIO rows, 0 = none");
    v("fusion", fusion, "camera-LiDAR obstacle tracker (preset kitti; poses set per row)");
    v("fusion_evaluation", fusion_evaluation, "scoring of the obstacles against the labelled boxes");
  }
  void validate() const {
    odometry.validate();
    require(drop_places >= 0, "drop_places", "must be >= 0");
    require(drop_length >= 1, "drop_length", "must be >= 1");
    require(parked_max_span > 0.0, "parked_max_span", "must be > 0");
    require(jitter_accel_noise >= 0.0, "jitter_accel_noise", "must be >= 0");
    fusion.validate();
    fusion_evaluation.validate();
  }
};

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::vector<std::string> kAllSequences{"0000", "0002", "0003", "0004", "0005",
                                             "0007", "0009", "0011", "0017", "0020"};

/// A number of the JSON, NaN for null (NaN is written as null).
double jnum(const json& j) { return j.is_number() ? j.get<double>() : kEvalNaN; }

json odometry_json(const OdometryEval& e) {
  return json{{"sweeps", e.sweeps},
              {"lio_fraction", e.lio_fraction},
              {"ape_m", e.ape.translation.rmse},
              {"ape_deg", e.ape.rotation.rmse},
              {"rpe1_m", e.rpe1.translation.rmse},
              {"rpe1_deg", e.rpe1.rotation.rmse},
              {"rpe10_m", e.rpe10.translation.rmse},
              {"rpe10_deg", e.rpe10.rotation.rmse},
              {"end_drift_percent", e.drift.percent},
              {"end_drift_m", e.drift.translation},
              {"path_m", e.estimate.path_length()},
              {"parked_m", e.parked.median_rms},
              {"scanner_reference", {{"rpe1_m", e.rpe1_scanner.translation.rmse},
                                     {"rpe1_deg", e.rpe1_scanner.rotation.rmse},
                                     {"rpe10_m", e.rpe10_scanner.translation.rmse},
                                     {"rpe10_deg", e.rpe10_scanner.rotation.rmse}}},
              {"parked_tracks", e.parked.tracks},
              {"time_median_ms", e.median_ms},
              {"time_p95_ms", e.p95_ms},
              {"cpu_median_ms", e.cpu_median_ms},
              {"cpu_p95_ms", e.cpu_p95_ms}};
}

std::vector<std::string> odometry_row(const std::string& key, const OdometryEval& e) {
  return {key,
          std::to_string(e.sweeps),
          fmt_num(e.ape.translation.rmse, 3),
          fmt_num(e.rpe1.translation.rmse, 4),
          fmt_num(e.rpe1.rotation.rmse, 4),
          fmt_num(e.rpe10.translation.rmse, 3),
          fmt_num(e.rpe10.rotation.rmse, 3),
          fmt_num(e.drift.percent, 2),
          fmt_num(e.parked.median_rms, 3),
          fmt_num(e.median_ms, 1) + " / " + fmt_num(e.p95_ms, 1),
          fmt_num(e.cpu_median_ms, 1) + " / " + fmt_num(e.cpu_p95_ms, 1)};
}

std::string markdown(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  auto line = [](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (const auto& c : cells) s += " " + c + " |";
    return s + "\n";
  };
  std::string out = line(header) + "|";
  for (std::size_t i = 0; i < header.size(); ++i) out += "---|";
  out += "\n";
  for (const auto& r : rows) out += line(r);
  return out;
}

json mot_json(const MotResult& r) {
  json j = json::object();
  for (const ClassSummary& c : summarize(r)) {
    j[c.cls] = json{{"hota", c.hota}, {"mota", c.mota}, {"idf1", c.idf1}, {"samota", c.samota},
                    {"id_switches", c.id_switches}, {"gt_objects", c.gt_objects}};
  }
  return j;
}

/// One row of the fusion table: the figures of docs/benchmarks.md, "Camera-LiDAR fusion".
std::vector<std::string> fusion_row(const FusionEval& f) {
  const ObstacleEvalRow& a = f.run.evaluation.all;
  return {f.boxes,
          f.poses,
          std::to_string(a.labelled),
          fmt_num(100.0 * a.recall(), 1),
          std::to_string(a.tracked_objects) + " / " + std::to_string(a.objects),
          std::to_string(a.obstacle_ids) + " / " + std::to_string(a.id_switches),
          std::to_string(f.run.evaluation.reported_ids),
          fmt_num(a.centre_median, 3) + " (" + fmt_num(a.centre_p90, 3) + ")",
          fmt_num(a.length_median, 2) + " / " + fmt_num(a.width_median, 2),
          fmt_num(a.heading_median * 180.0 / std::numbers::pi, 1),
          fmt_num(f.ms_per_frame, 1)};
}

json fusion_json(const FusionEval& f) {
  const ObstacleEvaluation& ev = f.run.evaluation;
  json j{{"boxes", f.boxes},
         {"poses", f.poses},
         {"boxes_read", f.boxes_read},
         {"frames", f.run.result.frames.size()},
         {"skipped_frames", f.run.result.skipped_frames},
         {"obstacle_ids", f.run.result.histories.size()},
         {"reported_ids", ev.reported_ids},
         {"ms_per_frame", f.ms_per_frame},
         {"all", obstacle_row_json(ev.all)}};
  for (const auto& r : ev.by_class) j["by_class"].push_back(obstacle_row_json(r));
  for (const auto& r : ev.by_range) j["by_range"].push_back(obstacle_row_json(r));
  return j;
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw InputError(path.string(), "cannot write the file");
  out << text;
}

}  // namespace

void register_eval_kitti(CLI::App& parent) {
  struct Opts {
    CommonOptions common;
    std::string data, out;
    std::vector<std::string> sequences;
    std::string odometry_sequence = "0000";
    std::size_t frames = 0;
    bool no_tracking = false, no_fusion = false, no_report = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = parent.add_subcommand("kitti", "the real-data table: odometry modes on 0000, tracking with OXTS/LIO/no poses");
  cmd->add_option("--data", o->data, "KITTI tracking root (…/kitti-tracking)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out", o->out, "output folder")->required()->check(output_folder());
  cmd->add_option("--sequences", o->sequences, "tracking sequences (default: the ten of the data README)")
      ->delimiter(',');
  cmd->add_option("--odometry-sequence", o->odometry_sequence, "sequence with LiDAR sweeps")->capture_default_str();
  cmd->add_option("--frames", o->frames, "use the first N frames of every sequence (0 = all)")->check(CLI::Range(0, 1000000));
  cmd->add_flag("--no-tracking", o->no_tracking, "no tracking rows");
  cmd->add_flag("--no-fusion", o->no_fusion, "no camera-LiDAR fusion rows");
  cmd->add_flag("--no-report", o->no_report, "skip the HTML report");
  add_common_options(*cmd, o->common);
  add_config_help<EvalKittiConfig>(*cmd);
  cmd->callback([o] {
    setup_logging(o->common);
    EvalKittiConfig cfg;
    if (!resolve_config(cfg, o->common)) return;
    const auto warnings = log_warnings("eval kitti");
    const fs::path root = o->data;
    const fs::path out_dir = o->out;
    const std::string seq = o->odometry_sequence;
    // The tracking sequences' files, checked before the odometry's minutes, not after them.
    if (!o->no_tracking) {
      for (const std::string& s : o->sequences.empty() ? kAllSequences : o->sequences) {
        std::vector<fs::path> need = {root / "training" / "calib" / (s + ".txt"), root / "training" / "label_02" / (s + ".txt"),
                                      root / "training" / "oxts" / (s + ".txt")};
        for (const char* c : {"Car", "Pedestrian", "Cyclist"}) {
          need.push_back(root / "detections" / (std::string("pointrcnn_") + c) / (s + ".txt"));
        }
        for (const fs::path& f : need) {
          if (!fs::is_regular_file(f)) throw InputError(f.string(), "missing (tracking sequence " + s + ")");
        }
      }
    }
    fs::create_directories(out_dir);

    json J;
    J["data"] = root.string();
    J["odometry_sequence"] = seq;
    J["frames"] = o->frames;
    std::string md;

    // ---- Odometry.
    KittiDatasetConfig kc;
    kc.max_frames = o->frames;
    const KittiTrackingDataset tracking_ds(root, seq, kc, warnings);
    if (!tracking_ds.info().has_lidar) throw InputError((root / "training/velodyne" / seq).string(), "no sweeps");
    // The same sequence stamped with its raw drive's OXTS packet times (KittiTimestamps::Raw).
    std::unique_ptr<KittiTrackingDataset> raw_ds;
    std::unique_ptr<KittiTrackingDataset> scanner_ds;  // sweeps on the scanner's steady stamps
    std::vector<double> raw_stamps;
    // The OXTS poses at the scanner's time of each sweep (docs/kitti.md, "The reference's timing").
    std::vector<std::optional<SE3>> scanner_gt;
    const std::string drive = kitti_raw_drive(seq);
    if (const fs::path ts = root / "raw" / drive / "oxts" / "timestamps.txt"; !drive.empty() && fs::is_regular_file(ts)) {
      KittiDatasetConfig rc = kc;
      rc.timestamps = KittiTimestamps::Raw;
      raw_ds = std::make_unique<KittiTrackingDataset>(root, seq, rc, warnings);
      rc.timestamps = KittiTimestamps::Scanner;
      scanner_ds = std::make_unique<KittiTrackingDataset>(root, seq, rc, warnings);
      const auto t = read_kitti_timestamps(ts);
      std::vector<double> all;
      for (const auto& ti : t) all.push_back(ti.seconds_since(t[0]));
      for (std::size_t i = 0; i < std::min(t.size(), raw_ds->size()); ++i) raw_stamps.push_back(all[i]);
      Trajectory oxts_packets;
      for (std::size_t i = 0; i < raw_stamps.size() && i < raw_ds->imu_poses().size(); ++i) {
        oxts_packets.push_back(raw_stamps[i], raw_ds->imu_poses()[i] * raw_ds->calibration().T_lidar_imu.inverse());
      }
      for (double s : steady_stamps(all, raw_stamps.size())) scanner_gt.push_back(oxts_packets.at(s));
    } else {
      spdlog::warn("eval kitti: no raw drive of sequence {} under {}: rows with raw stamps skipped", seq,
                   (root / "raw").string());
    }
    const Dataset& primary = raw_ds ? static_cast<const Dataset&>(*raw_ds) : tracking_ds;
    const std::string primary_stamps = raw_ds ? "raw stamps" : "stamps i x 0.1 s";

    auto mode_cfg = [&](OdometryMode mode, bool gnss) {
      OdometryConfig c = cfg.odometry;
      c.mode = mode;
      c.use_gnss = gnss;
      // The modes without GNSS use none of it, not even the OXTS velocity for the start.
      c.gnss_initial_velocity = c.gnss_initial_velocity && gnss;
      c.num_threads = 1;
      return c;
    };
    struct Case {
      std::string key, label;
      const Dataset* ds;
      OdometryConfig config;
      bool full;  // every frame (speed check, tracking poses)
    };
    std::vector<Case> cases;
    const std::vector<std::pair<std::string, const Dataset*>> stamp_sets =
        raw_ds ? std::vector<std::pair<std::string, const Dataset*>>{{"tracking_stamps", &tracking_ds}, {"raw_stamps", raw_ds.get()}}
               : std::vector<std::pair<std::string, const Dataset*>>{{"tracking_stamps", &tracking_ds}};
    for (const auto& [sk, ds] : stamp_sets) {
      const std::string sl = sk == "raw_stamps" ? "raw stamps" : "stamps i x 0.1 s";
      cases.push_back({"lidar_only/" + sk, "LiDAR-only, " + sl, ds, mode_cfg(OdometryMode::LidarOnly, false), true});
      cases.push_back({"lio/" + sk, "LIO, " + sl, ds, mode_cfg(OdometryMode::Lio, false), true});
      cases.push_back({"lio_gnss/" + sk, "LIO + GNSS, " + sl, ds, mode_cfg(OdometryMode::Lio, true), true});
    }
    // The sweeps on the scanner's steady stamps, the IMU at its packet stamps.
    if (scanner_ds) {
      cases.push_back({"lidar_only/scanner_stamps", "LiDAR-only, scanner stamps", scanner_ds.get(),
                       mode_cfg(OdometryMode::LidarOnly, false), false});
      cases.push_back({"lio/scanner_stamps", "LIO, scanner stamps", scanner_ds.get(), mode_cfg(OdometryMode::Lio, false), false});
    }
    // De-skew check: per-point times derived from the azimuth, de-skew on.
    KittiDatasetConfig kc_time = kc;
    kc_time.derive_point_time = true;
    const KittiTrackingDataset timed_ds(root, seq, kc_time, {});
    std::unique_ptr<KittiTrackingDataset> timed_raw;
    if (raw_ds) {
      kc_time.timestamps = KittiTimestamps::Raw;
      timed_raw = std::make_unique<KittiTrackingDataset>(root, seq, kc_time, WarningSink{});
    }
    {
      OdometryConfig c = mode_cfg(OdometryMode::LidarOnly, false);
      c.deskew.enabled = true;
      const Dataset* ds = timed_raw ? static_cast<const Dataset*>(timed_raw.get()) : &timed_ds;
      cases.push_back({"lidar_only_deskew/primary", "LiDAR-only, de-skew on, " + primary_stamps, ds, c, false});
    }
    // Dropped sweeps.
    const std::vector<std::size_t> keep = frames_without_drops(primary.size(), cfg.drop_places, cfg.drop_length);
    const FrameSubsetDataset dropped(primary, keep);
    cases.push_back({"lidar_only/dropped", "LiDAR-only, dropped sweeps, " + primary_stamps, &dropped,
                     mode_cfg(OdometryMode::LidarOnly, false), false});
    cases.push_back({"lio/dropped", "LIO, dropped sweeps, " + primary_stamps, &dropped, mode_cfg(OdometryMode::Lio, false), false});
    cases.push_back({"lio_gnss/dropped", "LIO + GNSS, dropped sweeps, " + primary_stamps, &dropped,
                     mode_cfg(OdometryMode::Lio, true), false});

    if (cfg.jitter_accel_noise > 0.0) {
      OdometryConfig c = mode_cfg(OdometryMode::Lio, false);
      c.imu.accel_noise = cfg.jitter_accel_noise;
      const std::string an = "LIO, accel_noise " + fmt_num(cfg.jitter_accel_noise, 2) + ", ";
      cases.push_back({"lio_jitter/primary", an + primary_stamps, &primary, c, false});
      cases.push_back({"lio_jitter/dropped", an + "dropped sweeps, " + primary_stamps, &dropped, c, false});
    }
    std::map<std::string, OdometryEval> evals;
    std::vector<std::vector<std::string>> rows;
    std::vector<std::vector<std::string>> scanner_rows;
    std::vector<double> speeds;
    for (const auto& p : tracking_ds.oxts()) speeds.push_back(std::sqrt(p.vf * p.vf + p.vl * p.vl + p.vu * p.vu));
    speeds.resize(std::min(speeds.size(), tracking_ds.size()));
    std::vector<double> mean_period_stamps;
    if (!raw_stamps.empty()) {
      const std::size_t n = std::min(raw_stamps.size(), speeds.size());
      const double period = n > 1 ? (raw_stamps[n - 1] - raw_stamps[0]) / static_cast<double>(n - 1) : 0.1;
      for (std::size_t i = 0; i < n; ++i) mean_period_stamps.push_back(static_cast<double>(i) * period);
      J["raw_mean_period_s"] = period;
    }
    json speed_j = json::object();
    auto add_speed = [&](const std::string& key, const Trajectory& t) {
      json s;
      if (!raw_stamps.empty()) {
        s["packet_stamps_m"] = speed_consistency_rms(t, speeds, raw_stamps);
        s["mean_period_m"] = speed_consistency_rms(t, speeds, mean_period_stamps);
      }
      std::vector<double> tenth;
      for (std::size_t i = 0; i < speeds.size(); ++i) tenth.push_back(0.1 * static_cast<double>(i));
      s["period_0_1_m"] = speed_consistency_rms(t, speeds, tenth);
      speed_j[key] = s;
    };
    for (const Case& c : cases) {
      spdlog::info("eval kitti: odometry {} ({} sweeps)", c.label, c.ds->size());
      // The scanner-time reference is about timing: the rows stamped i x 0.1 s (whose
      // intervals are wrong anyway) are not scored against it.
      const bool period_stamps = c.key.ends_with("tracking_stamps") || !raw_ds;
      OdometryEval e = evaluate_odometry(c.label, *c.ds, c.config, warnings, period_stamps ? nullptr : &scanner_gt);
      J["odometry"][c.key] = odometry_json(e);
      J["odometry"][c.key]["label"] = c.label;
      rows.push_back(odometry_row(c.label, e));
      if (!e.reference_scanner.empty()) {
        scanner_rows.push_back({c.label, fmt_num(e.rpe1_scanner.translation.rmse, 4), fmt_num(e.rpe1_scanner.rotation.rmse, 4),
                                fmt_num(e.rpe10_scanner.translation.rmse, 3), fmt_num(e.rpe10_scanner.rotation.rmse, 3),
                                fmt_num(e.rpe1.translation.rmse, 4), fmt_num(e.rpe1.rotation.rmse, 4)});
      }
      if (c.full) add_speed(c.key, e.estimate);
      evals.emplace(c.key, std::move(e));
    }
    // The reference's own figures: parked cars with the OXTS poses, its speed consistency.
    {
      std::vector<std::vector<Object3D>> labels;
      std::vector<std::optional<SE3>> poses;
      Trajectory oxts_traj;
      for (std::size_t i = 0; i < tracking_ds.size(); ++i) {
        const Frame f = tracking_ds.frame(i);
        labels.push_back(f.objects_gt);
        poses.push_back(f.T_world_lidar_gt);
        if (f.T_world_lidar_gt) oxts_traj.push_back(f.stamp, *f.T_world_lidar_gt);
      }
      const ParkedCarResult pr = parked_car_consistency(labels, poses, cfg.parked_max_span);
      J["oxts_reference"] = json{{"parked_m", pr.median_rms}, {"parked_tracks", pr.tracks}, {"path_m", oxts_traj.path_length()}};
      add_speed("oxts_poses", oxts_traj);
    }
    J["speed_consistency"] = speed_j;
    J["dropped_frames"] = primary.size() - keep.size();

    const std::vector<std::string> odo_header{"mode", "sweeps", "APE m", "RPE/1 m", "RPE/1 deg", "RPE/10 m",
                                              "RPE/10 deg", "end drift %", "parked m", "wall ms median / p95",
                                              "CPU ms median / p95"};
    md += "## Odometry on KITTI " + seq + " (against the OXTS poses; APE SE(3)-aligned; 1 thread)\n\n";
    md += markdown(odo_header, rows);
    md += "\nOXTS poses themselves: parked-car consistency " + fmt_num(jnum(J["oxts_reference"]["parked_m"]), 3) +
          " m over " + std::to_string(J["oxts_reference"]["parked_tracks"].get<std::size_t>()) + " parked cars.\n\n";
    {
      std::vector<std::vector<std::string>> srows;
      for (const auto& [k, v] : speed_j.items()) {
        auto g = [&](const char* f) { return v.contains(f) ? fmt_num(jnum(v[f]), 4) : std::string("-"); };
        srows.push_back({k, g("packet_stamps_m"), g("mean_period_m"), g("period_0_1_m")});
      }
      md += "Per-frame travelled distance against the OXTS speed x period (RMS, m):\n\n";
      md += markdown({"trajectory", "packet stamps", "mean measured period", "0.1 s"}, srows) + "\n";
    }
    if (!scanner_rows.empty()) {
      md += "RPE against the OXTS poses at the scanner's times (the packet poses interpolated to the sweeps' steady "
            "stamps; the packets are up to 8 ms off them):\n\n";
      md += markdown({"mode", "RPE/1 m", "RPE/1 deg", "RPE/10 m", "RPE/10 deg", "RPE/1 m, packet poses",
                      "RPE/1 deg, packet poses"},
                     scanner_rows) +
            "\n";
    }

    // Floors of the issue (evaluated on the primary stamps).
    const std::string pk = raw_ds ? "raw_stamps" : "tracking_stamps";
    auto& lo = evals.at("lidar_only/" + pk);
    auto& li = evals.at("lio/" + pk);
    auto& lg = evals.at("lio_gnss/" + pk);
    auto check = [&](const std::string& name, double v, double floor, bool pass) {
      J["checks"][name] = json{{"value", v}, {"floor", floor}, {"pass", pass}};
    };
    check("lidar_only_rpe1_m", lo.rpe1.translation.rmse, 0.035, lo.rpe1.translation.rmse <= 0.035);
    check("lidar_only_rpe1_deg", lo.rpe1.rotation.rmse, 0.07, lo.rpe1.rotation.rmse <= 0.07);
    check("lidar_only_parked_m", lo.parked.median_rms, 0.15, lo.parked.median_rms <= 0.15);
    check("lidar_only_median_ms", lo.median_ms, 30.0, lo.median_ms <= 30.0);
    check("lidar_only_cpu_median_ms", lo.cpu_median_ms, 30.0, lo.cpu_median_ms <= 30.0);
    // "LIO at least as good as LiDAR-only on every figure and better in the dropped-sweep
    // variant": every column of the table, <= on the full run and < with dropped sweeps.
    using Column = double (*)(const OdometryEval&);
    const std::vector<std::pair<std::string, Column>> columns{
        {"ape_m", [](const OdometryEval& e) { return e.ape.translation.rmse; }},
        {"rpe1_m", [](const OdometryEval& e) { return e.rpe1.translation.rmse; }},
        {"rpe1_deg", [](const OdometryEval& e) { return e.rpe1.rotation.rmse; }},
        {"rpe10_m", [](const OdometryEval& e) { return e.rpe10.translation.rmse; }},
        {"rpe10_deg", [](const OdometryEval& e) { return e.rpe10.rotation.rmse; }},
        {"end_drift_percent", [](const OdometryEval& e) { return e.drift.percent; }},
        {"parked_m", [](const OdometryEval& e) { return e.parked.median_rms; }}};
    const auto& dlo = evals.at("lidar_only/dropped");
    const auto& dli = evals.at("lio/dropped");
    for (const auto& [name, column] : columns) {
      check("lio_" + name + "_vs_lidar_only", column(li), column(lo), column(li) <= column(lo));
      check("dropped_lio_" + name + "_vs_lidar_only", column(dli), column(dlo), column(dli) < column(dlo));
    }
    check("lio_gnss_ape_m", lg.ape.translation.rmse, 0.5, lg.ape.translation.rmse <= 0.5);
    {
      std::vector<std::vector<std::string>> crows;
      for (const auto& [k, v] : J["checks"].items()) {
        crows.push_back({k, fmt_num(jnum(v["value"]), 4), fmt_num(jnum(v["floor"]), 4),
                         v["pass"].get<bool>() ? "met" : "**not met**"});
      }
      md += "Floors (" + primary_stamps + "):\n\n" + markdown({"figure", "value", "floor / compared with", "status"}, crows) + "\n";
    }

    // ---- Tracking.
    report::RunReport rep;
    rep.title = "liotrack eval kitti";
    rep.command_line = command_line();
    rep.config_yaml = dump_yaml(cfg);
    rep.version = LIOTRACK_VERSION " (" LIOTRACK_GIT_DESCRIBE ")";
    rep.trajectory.estimate = li.estimate;
    rep.trajectory.ground_truth = li.reference;
    rep.trajectory.ape = li.ape;
    rep.trajectory.rpe = li.rpe1;
    rep.map.before = li.map;
    rep.notes.push_back("Trajectory, errors and map: LIO, " + primary_stamps + ", sequence " + seq + ".");
    rep.tables.push_back({"Odometry on KITTI " + seq, odo_header, rows});

    if (!o->no_tracking) {
      const std::vector<std::string> seqs = o->sequences.empty() ? kAllSequences : o->sequences;
      std::vector<TrackingEval> tev;
      for (const std::string p : {"oxts", "none"}) {
        spdlog::info("eval kitti: tracking {} sequences, poses {}", seqs.size(), p);
        tev.push_back(evaluate_tracking(root, seqs, o->frames, p, nullptr, warnings));
      }
      if (std::find(seqs.begin(), seqs.end(), seq) != seqs.end()) {
        spdlog::info("eval kitti: tracking {} with LIO poses", seq);
        tev.push_back(evaluate_tracking(root, {seq}, o->frames, "lio", &li.estimate, warnings));
        TrackingEval oxts_one = evaluate_tracking(root, {seq}, o->frames, "oxts", nullptr, warnings);
        oxts_one.poses = "oxts_" + seq;
        TrackingEval none_one = evaluate_tracking(root, {seq}, o->frames, "none", nullptr, warnings);
        none_one.poses = "none_" + seq;
        rep.tracking.tracks = tev.back().tracks_world.front();  // in the LIO world, like the map
        tev.push_back(std::move(oxts_one));
        tev.push_back(std::move(none_one));
        if (raw_ds) {  // the tracker with the packet stamps (its prediction steps) instead of 0.1 s
          TrackingEval raw_one = evaluate_tracking(root, {seq}, o->frames, "oxts", nullptr, warnings, KittiTimestamps::Raw);
          raw_one.poses = "oxts_raw_stamps_" + seq;
          tev.push_back(std::move(raw_one));
        }
      }
      std::vector<std::vector<std::string>> trows;
      for (const TrackingEval& t : tev) {
        const std::string name = t.poses == "lio" ? "lio_" + seq : t.poses;
        json tj;
        tj["sequences"] = t.sequences;
        if (t.combined) tj["combined"] = mot_json(*t.combined);
        for (std::size_t s = 0; s < t.sequences.size(); ++s) {
          if (t.per_sequence[s]) tj["per_sequence"][t.sequences[s]] = mot_json(*t.per_sequence[s]);
        }
        J["tracking"][name] = tj;
        if (!t.combined) continue;
        for (const ClassSummary& c : summarize(*t.combined)) {
          if (c.gt_objects == 0) continue;
          trows.push_back({name, c.cls, fmt_pct(c.hota, 1), fmt_pct(c.mota, 1), fmt_pct(c.idf1, 1), fmt_pct(c.samota, 1),
                           std::to_string(c.id_switches)});
        }
      }
      const std::vector<std::string> th{"poses (sequences)", "class", "HOTA", "MOTA", "IDF1", "sAMOTA", "IDSW"};
      md += "## Tracking (PointRCNN detections, liotrack tracker, KITTI 2D rules)\n\n";
      md += "oxts/none: sequences " + [&] {
        std::string s;
        for (const auto& q : seqs) s += (s.empty() ? "" : " ") + q;
        return s;
      }() + "\n\n";
      md += markdown(th, trows) + "\n";
      rep.tables.push_back({"Tracking", th, trows});
      // Per sequence: HOTA with OXTS poses vs none, and how much the ego car turns.
      std::vector<std::vector<std::string>> prows;
      for (std::size_t s = 0; s < seqs.size(); ++s) {
        const double turn = heading_change_deg(root, seqs[s], o->frames);
        J["heading_change_deg"][seqs[s]] = turn;
        if (!tev[0].per_sequence[s] || !tev[1].per_sequence[s]) continue;
        const auto a = summarize(*tev[0].per_sequence[s]);
        const auto b = summarize(*tev[1].per_sequence[s]);
        for (std::size_t c = 0; c < a.size() && c < b.size(); ++c) {
          if (a[c].gt_objects == 0) continue;
          prows.push_back({seqs[s], fmt_num(turn, 0), a[c].cls, fmt_pct(a[c].hota, 1), fmt_pct(b[c].hota, 1),
                           fmt_pct(a[c].mota, 1), fmt_pct(b[c].mota, 1)});
        }
      }
      const std::vector<std::string> ph{"sequence", "heading change deg", "class", "HOTA oxts", "HOTA none",
                                        "MOTA oxts", "MOTA none"};
      md += "Per sequence (world frame with OXTS poses against the sensor frame):\n\n" + markdown(ph, prows) + "\n";
      rep.tables.push_back({"Tracking per sequence", ph, prows});
    }

    // ---- Camera-LiDAR fusion on the odometry sequence: `liotrack fuse --kitti` with the label_02
    // 2D boxes and the PointRCNN ones (each written to COCO JSON and read back), with the
    // telemetry (OXTS lat/lon/alt + attitude -> UTM -> NED) and with the OXTS poses.
    if (!o->no_fusion) {
      const fs::path box_dir = out_dir / "fusion";
      fs::create_directories(box_dir);
      std::vector<std::vector<std::string>> frows;
      for (const std::string boxes : {"labels", "pointrcnn"}) {
        for (const std::string poses : {"telemetry", "oxts"}) {
          spdlog::info("eval kitti: fusion {}, boxes {}, poses {}", seq, boxes, poses);
          FusionEval f = evaluate_fusion_kitti(root, seq, o->frames, boxes, poses, cfg.fusion, cfg.fusion_evaluation,
                                               box_dir, warnings);
          J["fusion"][boxes + "/" + poses] = fusion_json(f);
          frows.push_back(fusion_row(f));
          if (boxes == "labels" && poses == "telemetry") {  // the report's obstacle figures
            rep.obstacles.frame = "NED (telemetry)";
            for (const auto& [id, h] : f.run.result.histories) {
              report::ObstacleSeries s;
              s.id = id;
              for (const auto& x : h.samples) {
                s.samples.push_back({x.t, x.position.x(), x.position.y(), x.heading, x.width, x.length});
              }
              rep.obstacles.obstacles.push_back(std::move(s));
            }
            for (const StampedPose& p : f.run.result.platform.poses()) {
              const Mat3 R = p.T_world_body.rotation().matrix();
              rep.obstacles.platform.push_back({p.t, p.T_world_body.translation().x(), p.T_world_body.translation().y(),
                                                std::atan2(R(1, 0), R(0, 0))});
            }
          }
        }
      }
      const std::vector<std::string> fh{"boxes", "poses", "samples", "found %", "objects tracked", "ids / id switches",
                                        "obstacle ids", "centre median (p90) m", "length / width error median m",
                                        "heading median deg", "ms/frame"};
      md += "## Camera-LiDAR fusion on KITTI " + seq + " (objects within " +
            fmt_num(cfg.fusion_evaluation.max_range, 0) + " m; M = " +
            std::to_string(cfg.fusion.tracker.merger.num_sweeps) + " sweeps)\n\n" + markdown(fh, frows) + "\n";
      rep.tables.push_back({"Camera-LiDAR fusion on KITTI " + seq, fh, frows});
    }

    write_file(out_dir / "eval_kitti.json", J.dump(2));
    write_file(out_dir / "tables.md", md);
    std::fputs(md.c_str(), stdout);
    if (!o->no_report) {
      report::write_report(rep, out_dir / "report", {}, warnings);
      std::printf("report: %s\n", (out_dir / "report" / "index.html").string().c_str());
    }
  });
}

}  // namespace liotrack::cli
