#include "track_input.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/kitti_calib.hpp"
#include "liotrack/io/kitti_detections.hpp"
#include "liotrack/io/kitti_label.hpp"
#include "liotrack/io/sim_layout.hpp"
#include "liotrack/io/trajectory_io.hpp"
#include "liotrack/sim/detector_model.hpp"
#include "liotrack/sim/simulator.hpp"

namespace liotrack::cli {

namespace fs = std::filesystem;

namespace {

bool dataset_poses(const std::string& v) { return v == "oxts" || v == "gt"; }

std::string sim_name(const ScenarioConfig& c) {
  return std::string(to_string(c.scene)) + "-" + std::to_string(c.seed);
}

}  // namespace

void to_detector_classes(std::vector<std::vector<Object3D>>& gt) {
  for (auto& frame : gt) {
    for (Object3D& o : frame) {
      if (const auto c = DetectorModel::detected_class(o.cls)) o.cls = *c;
    }
  }
}

std::size_t pose_file_columns(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "cannot open the file");
  std::string line;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream s(line);
    std::size_t n = 0;
    std::string tok;
    while (s >> tok) ++n;
    return n;
  }
  throw InputError(path.string(), "the file has no poses");
}

void attach_pose_file(TrackInput& input, const fs::path& file, double max_time_diff, const WarningSink& warnings) {
  const std::size_t cols = pose_file_columns(file);
  const std::size_t n = input.frames();
  input.T_world_lidar.assign(n, std::nullopt);
  input.poses_source = file.string();
  std::size_t missing = 0;
  if (cols == 12) {
    const std::vector<SE3> poses = read_kitti_poses(file);
    for (std::size_t i = 0; i < n; ++i) {
      if (i < poses.size()) input.T_world_lidar[i] = poses[i];
      else ++missing;
    }
    if (poses.size() > n) {
      warn(warnings, file.string() + ": " + std::to_string(poses.size() - n) + " poses beyond the last frame ignored");
    }
  } else if (cols == 8) {
    const Trajectory traj = read_tum(file);
    for (std::size_t i = 0; i < n; ++i) {
      const double t = input.stamps[i];
      const auto it = std::lower_bound(traj.begin(), traj.end(), t,
                                       [](const StampedPose& p, double s) { return p.t < s; });
      // The nearest pose decides whether the frame has one; inside the trajectory it is
      // interpolated to the stamp, just outside (within max_time_diff) the end pose is used.
      const StampedPose* near = nullptr;
      if (it != traj.end()) near = &*it;
      if (it != traj.begin() && (!near || t - std::prev(it)->t < near->t - t)) near = &*std::prev(it);
      if (!near || std::abs(near->t - t) > max_time_diff) {
        ++missing;
        continue;
      }
      input.T_world_lidar[i] = traj.at(t).value_or(near->T_world_body);
    }
  } else {
    throw InputError(file.string(), 1,
                     "expected 8 columns (TUM: t x y z qx qy qz qw) or 12 (KITTI: 3x4 pose), found " +
                         std::to_string(cols));
  }
  if (missing == n) throw InputError(file.string(), "no pose matches a frame of " + input.name);
  if (missing > 0) {
    warn(warnings, file.string() + ": " + std::to_string(missing) + " of " + std::to_string(n) +
                       " frames have no pose within " + std::to_string(max_time_diff) + " s; the tracker coasts there");
  }
}

TrackInput load_kitti_input(const fs::path& root, const std::string& sequence, KittiDatasetConfig config,
                            const PoseSource& poses, const WarningSink& warnings) {
  config.detections = KittiDetectionSource::PointRcnn;
  const KittiTrackingDataset ds(root, sequence, config, warnings);
  TrackInput in;
  in.name = sequence;
  in.kind = InputKind::Kitti;
  in.camera = ds.calibration().camera;
  if (!ds.info().has_detections) {
    throw InputError((root / "detections").string(), "no PointRCNN detections for sequence " + sequence);
  }
  const std::size_t n = ds.size();
  const bool want_poses = dataset_poses(poses.value);
  if (want_poses && !ds.info().has_gt_poses) {
    throw InputError((root / config.split / "oxts" / (sequence + ".txt")).string(),
                     "no OXTS poses for sequence " + sequence + " (use --poses none or a file)");
  }
  for (std::size_t i = 0; i < n; ++i) {
    Frame f = ds.frame(i);
    in.stamps.push_back(f.stamp);
    in.detections.push_back(std::move(f.detections));
    if (want_poses) in.T_world_lidar.push_back(f.T_world_lidar_gt);
    if (ds.info().has_gt_objects) in.gt.push_back(std::move(f.objects_gt));
  }
  if (want_poses) in.poses_source = "oxts";
  else if (poses.value != "none") attach_pose_file(in, poses.value, poses.max_time_diff, warnings);
  return in;
}

TrackInput load_sim_input(const fs::path& dir, const PoseSource& poses, const WarningSink& warnings) {
  // The constructor checks every small file (meta, times, calib, IMU, GNSS, objects, poses);
  // the sweeps are not needed here, so the frames are not read (that would load each PCD).
  const SimLayoutDataset ds(dir, warnings);
  TrackInput in;
  in.name = dir.filename().empty() ? dir.parent_path().filename().string() : dir.filename().string();
  in.kind = InputKind::Simulator;
  in.camera = ds.calibration().camera;
  const std::size_t n = ds.size();
  in.stamps = read_times(dir / "times.txt");
  if (!ds.info().has_detections) throw InputError((dir / "meta.json").string(), "the sequence has no 3D detections");
  in.detections = group_by_frame(read_objects_csv(dir / "detections_lidar.csv"), n);
  if (in.detections.size() > n) {
    throw InputError((dir / "detections_lidar.csv").string(), "has detections of frames beyond num_frames");
  }
  if (ds.info().has_gt_objects) {
    in.gt = group_by_frame(read_objects_csv(dir / "gt" / "objects_lidar.csv"), n);
    in.gt.resize(n);
    to_detector_classes(in.gt);
  }
  if (dataset_poses(poses.value)) {
    if (!ds.info().has_gt_poses) {
      throw InputError((dir / "gt" / "poses_lidar.tum").string(), "missing (use --poses none or a file)");
    }
    attach_pose_file(in, dir / "gt" / "poses_lidar.tum", poses.max_time_diff, warnings);
    in.poses_source = "gt";
  } else if (poses.value != "none") {
    attach_pose_file(in, poses.value, poses.max_time_diff, warnings);
  }
  return in;
}

TrackInput simulate_input(ScenarioConfig scenario, const PoseSource& poses, bool cheap_lidar) {
  if (cheap_lidar) {
    scenario.lidar.beams = 2;
    scenario.lidar.elevations = {-10.0, 0.0};
    scenario.lidar.azimuth_steps = 90;
  }
  const Simulator sim(scenario);
  TrackInput in;
  in.name = sim_name(scenario);
  in.kind = InputKind::Simulator;
  in.camera = sim.calibration().camera;
  const bool want_poses = dataset_poses(poses.value);
  for (std::size_t i = 0; i < sim.num_frames(); ++i) {
    Frame f = sim.frame(i);
    in.stamps.push_back(f.stamp);
    in.detections.push_back(std::move(f.detections));
    in.gt.push_back(std::move(f.objects_gt));
    if (want_poses) in.T_world_lidar.push_back(f.T_world_lidar_gt);
  }
  to_detector_classes(in.gt);
  if (want_poses) in.poses_source = "gt";
  else if (poses.value != "none") throw ConfigError("--poses", "a pose file cannot be used with --sim-scene");
  return in;
}

TrackInput load_detections_input(const fs::path& detections, const fs::path& calib, const fs::path& labels,
                                 double frame_period, const PoseSource& poses, const WarningSink& warnings) {
  const Calibration c = to_calibration(read_kitti_calib(calib));
  TrackInput in;
  in.name = detections.stem().string();
  in.kind = InputKind::Detections;
  in.camera = c.camera;
  in.detections = group_by_frame(read_kitti_detections(detections, *c.camera));
  std::size_t n = in.detections.size();
  if (!labels.empty()) {
    in.kind = InputKind::Kitti;
    in.gt = kitti_labels_by_frame(read_kitti_labels(labels), *c.camera, n);
    n = std::max(n, in.gt.size());
    in.gt.resize(n);
    in.detections.resize(n);
  }
  if (n == 0) throw InputError(detections.string(), "the file has no detections");
  for (std::size_t i = 0; i < n; ++i) in.stamps.push_back(frame_period * static_cast<double>(i));
  if (!dataset_poses(poses.value) && poses.value != "none") {
    attach_pose_file(in, poses.value, poses.max_time_diff, warnings);
  }
  return in;
}

}  // namespace liotrack::cli
