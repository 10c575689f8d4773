#include "liotrack/sim/sequence_writer.hpp"

#include <atomic>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <charconv>
#include <cstdio>
#include <fstream>
#include <functional>
#include <stdexcept>

#include "liotrack/core/stopwatch.hpp"
#include "liotrack/io/coco_json.hpp"
#include "liotrack/io/kitti_calib.hpp"
#include "liotrack/io/kitti_detections.hpp"
#include "liotrack/io/kitti_label.hpp"
#include "liotrack/io/pcd.hpp"
#include "liotrack/io/sim_layout.hpp"
#include "liotrack/io/trajectory_io.hpp"
#include "liotrack/sim/preview.hpp"

namespace liotrack {

namespace fs = std::filesystem;

namespace {

std::string text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return {buf, r.ptr};
}

/// fields() visitor that prints every value (nested configs as "parent.child").
struct Echo {
  std::vector<std::pair<std::string, std::string>>& out;
  std::string prefix;

  static std::string str(bool v) { return v ? "true" : "false"; }
  static std::string str(int v) { return std::to_string(v); }
  static std::string str(std::size_t v) { return std::to_string(v); }
  static std::string str(double v) { return text(v); }
  static std::string str(const std::string& v) { return v; }
  static std::string str(const std::vector<double>& v) {
    std::string s;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (k) s.push_back(' ');
      s.append(text(v[k]));
    }
    return s;
  }
  static std::string str(const Vec3& v) { return str(std::vector<double>{v.x(), v.y(), v.z()}); }

  template <class T>
  void operator()(const char* name, T& value, const char* /*help*/) {
    if constexpr (requires(Echo& e) { value.fields(e); }) {
      Echo nested{out, prefix + name + "."};
      value.fields(nested);
    } else {
      out.emplace_back(prefix + name, str(value));
    }
  }
  template <class T, class Table>
  void operator()(const char* name, T& value, const char* /*help*/, const Table& names) {
    for (const auto& [k, n] : names) {
      if (k == value) out.emplace_back(prefix + name, std::string(n));
    }
  }
};

std::string pcd_name(std::size_t i) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06zu.pcd", i);
  return buf;
}

struct GroundTruth {
  const ScenarioConfig& config;
  const DatasetInfo& info;
  const Calibration& calibration;
  Trajectory gt_lidar;
  Trajectory gt_imu;
  const std::vector<ImuSample>& imu;
  const std::vector<ImuBias>& imu_bias;
  const std::vector<GnssFix>& gnss;
};

WriteSummary write_all(const GroundTruth& gt, std::size_t n, const std::function<Frame(std::size_t)>& render,
                       const fs::path& dir, const WarningSink& warnings, const ProgressSink& progress) {
  std::atomic<std::size_t> done{0};
  Stopwatch clock;
  fs::create_directories(dir / "velodyne");
  fs::create_directories(dir / "gt");
  const std::size_t preview_frame = n / 2;
  std::vector<std::vector<Object3D>> objects(n);
  std::vector<std::vector<Object3D>> detections(n);
  std::vector<std::vector<Detection2D>> detections_2d(n);
  std::vector<std::size_t> points(n, 0);
  Frame preview;
  tbb::task_arena arena(gt.config.threads > 0 ? gt.config.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const auto& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) {
        Frame f = render(i);
        write_pcd(dir / "velodyne" / pcd_name(i), f.cloud);
        points[i] = f.cloud.size();
        objects[i] = std::move(f.objects_gt);
        detections[i] = std::move(f.detections);
        detections_2d[i] = std::move(f.detections_2d);
        if (i == preview_frame) {
          preview = std::move(f);
          preview.objects_gt = objects[i];
        }
        report_progress(progress, ++done, n);
      }
    });
  });

  SimLayoutMeta meta;
  meta.name = gt.info.name;
  meta.scene = std::string(to_string(gt.config.scene));
  meta.seed = gt.config.seed;
  meta.num_frames = n;
  meta.lidar_rate = gt.config.rate;
  meta.imu_rate = gt.config.imu.enabled ? gt.config.imu.rate : 0.0;
  meta.gnss_rate = gt.config.gnss.enabled ? gt.config.gnss.rate : 0.0;
  meta.lidar_model = gt.config.lidar.model;
  meta.has_detections = gt.config.detector.enabled;
  meta.has_detections_2d = gt.config.camera.enabled;
  meta.has_camera = gt.calibration.camera.has_value();
  meta.image_width = meta.has_camera ? gt.calibration.camera->width : 0;
  meta.image_height = meta.has_camera ? gt.calibration.camera->height : 0;
  meta.config = config_echo(gt.config);
  write_sim_meta(dir / "meta.json", meta);

  KittiCalib calib;
  calib.Tr_imu_to_velo = se3_to_3x4(gt.calibration.T_lidar_imu);
  if (gt.calibration.camera) {
    const Camera& cam = *gt.calibration.camera;
    calib.P0 = calib.P1 = calib.P2 = calib.P3 = cam.P;
    calib.Tr_velo_to_cam = se3_to_3x4(cam.T_cam_lidar);
  }
  write_kitti_calib(dir / "calib.txt", calib);
  std::vector<double> stamps;
  for (const auto& p : gt.gt_lidar) stamps.push_back(p.t);
  write_times(dir / "times.txt", stamps);
  write_tum(dir / "gt" / "poses_lidar.tum", gt.gt_lidar);
  write_tum(dir / "gt" / "poses_imu.tum", gt.gt_imu);
  if (gt.config.imu.enabled) write_imu_csv(dir / "imu.csv", gt.imu);
  if (gt.config.gnss.enabled) write_gnss_csv(dir / "gnss.csv", gt.gnss);
  {
    std::ofstream bias(dir / "gt" / "imu_bias.csv");
    if (!bias) throw std::runtime_error((dir / "gt" / "imu_bias.csv").string() + ": cannot write");
    bias << "t,bax,bay,baz,bgx,bgy,bgz\n";
    for (const auto& b : gt.imu_bias) {
      bias << text(b.t) << ',' << text(b.acc.x()) << ',' << text(b.acc.y()) << ',' << text(b.acc.z()) << ','
           << text(b.gyro.x()) << ',' << text(b.gyro.y()) << ',' << text(b.gyro.z()) << '\n';
    }
  }
  std::vector<Object3D> all_objects;
  std::vector<Object3D> all_detections;
  std::vector<Detection2D> all_2d;
  for (std::size_t i = 0; i < n; ++i) {
    all_objects.insert(all_objects.end(), objects[i].begin(), objects[i].end());
    all_detections.insert(all_detections.end(), detections[i].begin(), detections[i].end());
    all_2d.insert(all_2d.end(), detections_2d[i].begin(), detections_2d[i].end());
  }
  write_objects_csv(dir / "gt" / "objects_lidar.csv", all_objects);
  if (gt.config.detector.enabled) write_objects_csv(dir / "detections_lidar.csv", all_detections);
  if (gt.config.camera.enabled) write_coco_detections(dir / "detections_2d.json", all_2d);
  if (gt.calibration.camera) {
    const Camera& cam = *gt.calibration.camera;
    std::vector<KittiLabel> labels;
    for (const auto& o : all_objects) labels.push_back(object_to_kitti_label(o, cam));
    write_kitti_labels(dir / "gt" / "label_02.txt", labels);
    if (gt.config.detector.enabled) {
      for (const ObjectClass cls : {ObjectClass::Car, ObjectClass::Pedestrian, ObjectClass::Cyclist}) {
        std::vector<Object3D> of_class;
        for (const auto& d : all_detections) {
          if (d.cls == cls) of_class.push_back(d);
        }
        const fs::path folder = dir / "detections" / std::string(to_string(cls));
        fs::create_directories(folder);
        write_kitti_detections(folder / "0000.txt", of_class, cam);
      }
    }
  } else {
    warn(warnings, "no camera: gt/label_02.txt and detections/<Class>/0000.txt are not written");
  }
  if (n > 0) write_preview_png(preview.cloud, preview.objects_gt, dir / "preview.png");
  WriteSummary s;
  s.frames = n;
  for (const auto p : points) s.points += p;
  s.seconds = clock.elapsed();
  return s;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> config_echo(const ScenarioConfig& config) {
  std::vector<std::pair<std::string, std::string>> out;
  ScenarioConfig copy = config;
  Echo e{out, ""};
  copy.fields(e);
  return out;
}

WriteSummary write_sequence(const Simulator& sim, const fs::path& dir, const WarningSink& warnings,
                            const ProgressSink& progress) {
  const GroundTruth gt{sim.config(), sim.info(), sim.calibration(), sim.gt_lidar_trajectory(),
                       sim.gt_imu_trajectory(), sim.imu(), sim.imu_bias(), sim.gnss()};
  return write_all(gt, sim.num_frames(), [&](std::size_t i) { return sim.frame(i); }, dir, warnings, progress);
}

WriteSummary write_sequence(const SimulatedSequence& seq, const fs::path& dir, const WarningSink& warnings) {
  const GroundTruth gt{seq.config, seq.info, seq.calibration, seq.gt_lidar, seq.gt_imu, seq.imu, seq.imu_bias, seq.gnss};
  return write_all(gt, seq.frames.size(), [&](std::size_t i) { return seq.frames[i]; }, dir, warnings, {});
}

}  // namespace liotrack
