#include "eval_kitti.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <ctime>

#include "liotrack/core/stopwatch.hpp"
#include "liotrack/core/errors.hpp"
#include "liotrack/io/coco_json.hpp"
#include "liotrack/io/kitti_dataset.hpp"
#include "liotrack/odometry/lio_odometry.hpp"
#include "liotrack/report/timing.hpp"
#include "liotrack/tracking/tracker_config.hpp"

namespace liotrack::cli {

namespace {

/// CPU seconds of the process (all threads; the runs here use one): fairer than wall time on a
/// machine shared with builds.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// report::quantile (numpy's linear method; the median at q = 0.5), NaN for no values.
double quantile_of(const std::vector<double>& v, double q) { return v.empty() ? kEvalNaN : report::quantile(v, q); }
double median_of(const std::vector<double>& v) { return quantile_of(v, 0.5); }

}  // namespace

FrameSubsetDataset::FrameSubsetDataset(const Dataset& base, std::vector<std::size_t> keep)
    : base_(base), keep_(std::move(keep)), info_(base.info()) {
  for (std::size_t k = 0; k < keep_.size(); ++k) {
    if (keep_[k] >= base_.size() || (k > 0 && keep_[k] <= keep_[k - 1])) {
      throw std::invalid_argument("FrameSubsetDataset: frame indices must increase and be < " +
                                  std::to_string(base_.size()));
    }
  }
  info_.num_frames = keep_.size();
}

Frame FrameSubsetDataset::frame(std::size_t i) const {
  if (i >= keep_.size()) throw std::out_of_range("FrameSubsetDataset::frame: " + std::to_string(i));
  Frame f = base_.frame(keep_[i]);
  // The IMU and GNSS of the dropped frames before this one arrive with it.
  const std::size_t first = i == 0 ? 0 : keep_[i - 1] + 1;
  std::vector<ImuSample> imu;
  std::vector<GnssFix> gnss;
  for (std::size_t j = first; j < keep_[i]; ++j) {
    const Frame d = base_.frame(j);
    imu.insert(imu.end(), d.imu.begin(), d.imu.end());
    gnss.insert(gnss.end(), d.gnss.begin(), d.gnss.end());
  }
  if (!imu.empty()) {
    imu.insert(imu.end(), f.imu.begin(), f.imu.end());
    f.imu = std::move(imu);
  }
  if (!gnss.empty()) {
    gnss.insert(gnss.end(), f.gnss.begin(), f.gnss.end());
    f.gnss = std::move(gnss);
  }
  return f;
}

std::vector<std::size_t> frames_without_drops(std::size_t n, int places, int length) {
  if (places < 0 || length < 0) throw std::invalid_argument("frames_without_drops: negative count");
  std::vector<char> dropped(n, 0);
  for (int k = 0; k < places; ++k) {
    const std::size_t start = n * static_cast<std::size_t>(k + 1) / static_cast<std::size_t>(places + 1);
    for (std::size_t j = start; j < std::min(n, start + static_cast<std::size_t>(length)); ++j) dropped[j] = 1;
  }
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < n; ++i)
    if (!dropped[i]) keep.push_back(i);
  return keep;
}

ParkedCarResult parked_car_consistency(const std::vector<std::vector<Object3D>>& labels_lidar,
                                       const std::vector<std::optional<SE3>>& T_world_lidar, double max_span) {
  std::map<int, std::vector<Vec3>> centres;
  for (std::size_t f = 0; f < labels_lidar.size() && f < T_world_lidar.size(); ++f) {
    if (!T_world_lidar[f]) continue;
    for (const Object3D& o : labels_lidar[f]) {
      if (o.id < 0 || (o.cls != ObjectClass::Car && o.cls != ObjectClass::Van)) continue;
      centres[o.id].push_back(*T_world_lidar[f] * o.box.center);
    }
  }
  std::vector<double> rms;
  std::vector<std::pair<int, double>> per_track;
  for (const auto& [id, c] : centres) {
    if (c.size() < 2) continue;
    double span = 0.0;  // brute force: the largest pairwise distance
    for (std::size_t a = 0; a < c.size(); ++a)
      for (std::size_t b = a + 1; b < c.size(); ++b) span = std::max(span, (c[a] - c[b]).norm());
    if (span >= max_span) continue;
    Vec3 mean = Vec3::Zero();
    for (const Vec3& p : c) mean += p;
    mean /= static_cast<double>(c.size());
    double sq = 0.0;
    for (const Vec3& p : c) sq += (p - mean).squaredNorm();
    rms.push_back(std::sqrt(sq / static_cast<double>(c.size())));
    per_track.emplace_back(id, rms.back());
  }
  ParkedCarResult r;
  r.per_track = std::move(per_track);
  r.tracks = rms.size();
  r.median_rms = median_of(rms);
  return r;
}

OdometryEval evaluate_odometry(const std::string& name, const Dataset& dataset, const OdometryConfig& config,
                               const WarningSink& warnings, const std::vector<std::optional<SE3>>* scanner_gt) {
  OdometryEval e;
  e.name = name;
  LioOdometry odometry(config, dataset.calibration(), warnings);
  std::vector<double> ms, cpu_ms;
  std::vector<std::vector<Object3D>> labels;
  std::vector<std::optional<SE3>> poses;
  std::optional<SE3> T_est_gt;
  std::size_t lio = 0;
  for (std::size_t i = 0; i < dataset.size(); ++i) {
    const Frame frame = dataset.frame(i);
    const double cpu0 = cpu_seconds();
    const OdometryStep step = odometry.process(frame);
    cpu_ms.push_back(1e3 * (cpu_seconds() - cpu0));
    ms.push_back(1e3 * step.timing.total);
    lio += step.lio ? 1 : 0;
    // The labels of this frame go to the world with the pose of this frame's sweep, the one
    // trajectory() holds at the frame's stamp; a skipped sweep has none (OdometryStep then
    // repeats the previous sweep's pose, which is not this frame's).
    labels.push_back(frame.objects_gt);
    if (step.status == OdometryStatus::Skipped) {
      poses.emplace_back(std::nullopt);
    } else {
      poses.emplace_back(step.T_world_lidar);
    }
    if (frame.T_world_lidar_gt) {
      if (!T_est_gt) T_est_gt = step.T_world_lidar * frame.T_world_lidar_gt->inverse();
      if (e.reference.empty() || frame.stamp > e.reference.poses().back().t) {
        e.reference.push_back(frame.stamp, *T_est_gt * *frame.T_world_lidar_gt);
      }
    }
    // RPE does not depend on the reference's world, so these stay in the OXTS world.
    if (scanner_gt && frame.index < scanner_gt->size() && (*scanner_gt)[frame.index] &&
        (e.reference_scanner.empty() || frame.stamp > e.reference_scanner.poses().back().t)) {
      e.reference_scanner.push_back(frame.stamp, *(*scanner_gt)[frame.index]);
    }
  }
  e.sweeps = dataset.size();
  e.lio_fraction = e.sweeps ? static_cast<double>(lio) / static_cast<double>(e.sweeps) : 0.0;
  e.estimate = odometry.trajectory();
  e.map = odometry.map_cloud();
  e.median_ms = median_of(ms);
  e.p95_ms = quantile_of(ms, 0.95);
  e.cpu_median_ms = median_of(cpu_ms);
  e.cpu_p95_ms = quantile_of(cpu_ms, 0.95);
  e.parked = parked_car_consistency(labels, poses);
  if (e.reference.size() >= 2) {
    ApeConfig ape;
    ape.alignment = Alignment::SE3;
    e.ape = evaluate_ape(e.reference, e.estimate, ape);
    RpeConfig rpe;
    e.rpe1 = evaluate_rpe(e.reference, e.estimate, rpe);
    rpe.delta = 10.0;
    if (e.reference.size() > 10) e.rpe10 = evaluate_rpe(e.reference, e.estimate, rpe);
    e.drift = evaluate_end_drift(e.reference, e.estimate);
  }
  if (e.reference_scanner.size() > 10) {
    RpeConfig rpe;
    e.rpe1_scanner = evaluate_rpe(e.reference_scanner, e.estimate, rpe);
    rpe.delta = 10.0;
    e.rpe10_scanner = evaluate_rpe(e.reference_scanner, e.estimate, rpe);
  }
  return e;
}

double speed_consistency_rms(const Trajectory& traj, const std::vector<double>& speeds,
                             const std::vector<double>& stamps) {
  const std::size_t n = std::min({traj.size(), speeds.size(), stamps.size()});
  double sq = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double d = (traj[i + 1].T_world_body.translation() - traj[i].T_world_body.translation()).norm();
    const double ref = 0.5 * (speeds[i] + speeds[i + 1]) * (stamps[i + 1] - stamps[i]);
    sq += (d - ref) * (d - ref);
    ++count;
  }
  return count ? std::sqrt(sq / static_cast<double>(count)) : kEvalNaN;
}

TrackingEval evaluate_tracking(const std::filesystem::path& root, const std::vector<std::string>& sequences,
                               std::size_t max_frames, const std::string& poses, const Trajectory* lio_poses,
                               const WarningSink& warnings, KittiTimestamps stamps) {
  TrackingEval out;
  out.poses = poses;
  out.sequences = sequences;
  KittiDatasetConfig kc;
  kc.max_frames = max_frames;
  kc.timestamps = stamps;
  const TrackEvalConfig eval;
  const MotConfig mot = eval.mot_for(InputKind::Kitti);
  const TrackerConfig tracker = TrackerConfig::kitti_pointrcnn(TrackerMethod::LioTrack);
  std::vector<MotSequence> all;
  for (const std::string& seq : sequences) {
    PoseSource ps;
    ps.value = poses == "oxts" ? "oxts" : "none";
    TrackInput in = load_kitti_input(root, seq, kc, ps, warnings);
    if (poses == "lio") {
      if (lio_poses == nullptr || lio_poses->size() != in.frames()) {
        throw std::invalid_argument("evaluate_tracking: the LIO poses need one pose per frame of " + seq);
      }
      in.T_world_lidar.clear();
      for (const auto& p : *lio_poses) in.T_world_lidar.emplace_back(p.T_world_body);
      in.poses_source = "lio";
    }
    const TrackRun run = run_tracker(in, tracker, warnings);
    out.tracks_world.push_back(run.tracks_world);
    if (!in.has_gt()) {
      out.per_sequence.emplace_back();
      continue;
    }
    MotSequence ms = mot_sequence(in, run, mot, eval.sim_max_occlusion);
    out.per_sequence.emplace_back(evaluate_mot(std::span<const MotSequence>(&ms, 1), mot, warnings));
    all.push_back(std::move(ms));
  }
  if (!all.empty()) out.combined = evaluate_mot(all, mot, warnings);
  return out;
}

std::vector<Detection2D> kitti_image_boxes(const KittiTrackingDataset& data, bool labels) {
  std::vector<Detection2D> out;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const Frame f = data.frame(i);
    for (const Object3D& o : labels ? f.objects_gt : f.detections) {
      if (o.cls == ObjectClass::DontCare || !o.image_box) continue;
      Detection2D d;
      d.image_id = static_cast<int>(i);
      d.bbox = *o.image_box;
      d.score = o.score;
      // KITTI tracking's "Person" is a sitting person; "Person" in COCO would read back as
      // any person (Pedestrian).
      d.category = std::string(to_string(o.cls == ObjectClass::Person ? ObjectClass::PersonSitting : o.cls));
      d.track_id = labels ? o.id : -1;
      out.push_back(d);
    }
  }
  return out;
}

std::vector<Detection2D> kitti_coco_round_trip(const KittiTrackingDataset& data, bool labels,
                                               const std::filesystem::path& json, const WarningSink& warnings) {
  if (!data.calibration().camera) throw std::invalid_argument("kitti_coco_round_trip: the data set has no camera");
  write_coco_detections(json, kitti_image_boxes(data, labels));
  const Camera& cam = *data.calibration().camera;
  CocoReadOptions ro;
  ro.image_width = cam.width;
  ro.image_height = cam.height;
  return read_coco_detections(json, ro, warnings);
}

ObstacleEvalConfig kitti_obstacle_evaluation() {
  ObstacleEvalConfig c;
  c.max_range = 40.0;
  c.classes = {"Car", "Van", "Pedestrian", "Cyclist"};
  c.range_edges = {0.0, 10.0, 20.0, 30.0, 40.0};
  return c;
}

nlohmann::json obstacle_row_json(const ObstacleEvalRow& r) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"name", r.name},
          {"labelled", r.labelled},
          {"matched", r.matched},
          {"recall", r.recall()},
          {"objects", r.objects},
          {"tracked_objects", r.tracked_objects},
          {"obstacle_ids", r.obstacle_ids},
          {"id_switches", r.id_switches},
          {"centre_error_m", {{"median", num(r.centre_median)}, {"mean", num(r.centre_mean)}, {"p90", num(r.centre_p90)}}},
          {"heading_error_deg_median", num(r.heading_median * 180.0 / std::numbers::pi)},
          {"length_error_m_median", num(r.length_median)},
          {"width_error_m_median", num(r.width_median)}};
}

FusionEval evaluate_fusion_kitti(const std::filesystem::path& root, const std::string& sequence, std::size_t max_frames,
                                 const std::string& boxes, const std::string& poses, FusionRunConfig config,
                                 const ObstacleEvalConfig& evaluation, const std::filesystem::path& json_dir,
                                 const WarningSink& warnings) {
  if (boxes != "labels" && boxes != "pointrcnn") {
    throw std::invalid_argument("evaluate_fusion_kitti: boxes must be labels or pointrcnn, not '" + boxes + "'");
  }
  if (poses == "telemetry") {
    config.poses = liotrack::PoseSource::Telemetry;
  } else if (poses == "oxts") {
    config.poses = liotrack::PoseSource::GroundTruth;
  } else {
    throw std::invalid_argument("evaluate_fusion_kitti: poses must be telemetry or oxts, not '" + poses + "'");
  }
  KittiDatasetConfig kc;
  kc.max_frames = max_frames;
  if (boxes == "pointrcnn") kc.detections = KittiDetectionSource::PointRcnn;
  const KittiTrackingDataset data(root, sequence, kc, warnings);
  const std::vector<Detection2D> read =
      kitti_coco_round_trip(data, boxes == "labels", json_dir / ("boxes_" + boxes + ".json"), warnings);
  const DetectionIndex index(read);
  FusionEval e;
  e.boxes = boxes;
  e.poses = poses;
  e.boxes_read = read.size();
  e.run = track_and_evaluate(data, config, evaluation, warnings, &index);
  const std::size_t n = e.run.result.frames.size();
  e.ms_per_frame = n ? 1e3 * e.run.result.total_timing.total() / static_cast<double>(n) : 0.0;
  return e;
}

double heading_change_deg(const std::filesystem::path& root, const std::string& sequence, std::size_t max_frames) {
  const auto packets = read_oxts_tracking(root / "training" / "oxts" / (sequence + ".txt"));
  const std::size_t n = max_frames ? std::min(max_frames, packets.size()) : packets.size();
  double total = 0.0;
  for (std::size_t i = 1; i < n; ++i) total += std::abs(wrap_angle(packets[i].yaw - packets[i - 1].yaw));
  return total * 180.0 / std::numbers::pi;
}

}  // namespace liotrack::cli
