#pragma once
// The simulator's on-disk layout (docs/simulator.md), read as a Dataset like any recording:
//
//   meta.json                 scene, seed, frame count, rates, what is present, config echo
//   calib.txt                 KITTI calibration (P2, R0_rect = I, Tr_velo_to_cam, Tr_imu_to_velo)
//   times.txt                 frame stamps (s), one a line (stamp = end of the sweep)
//   velodyne/NNNNNN.pcd       binary PCD: x y z intensity time ring label semantic
//   imu.csv                   t,ax,ay,az,gx,gy,gz (IMU frame, m/s^2, rad/s)
//   gnss.csv                  t,lat,lon,alt,std_e,std_n,std_u,roll,pitch,yaw,std_roll,std_pitch,
//                             std_yaw,convention,ve,vn,vu (deg, m, rad, enu|ned, m/s)
//   detections_lidar.csv      3D detections, LiDAR frame (objects CSV, id = -1)
//   detections/<Class>/0000.txt  the same in the AB3DMOT format (Car, Pedestrian, Cyclist)
//   detections_2d.json        COCO-style results, image_id = frame index
//   gt/poses_lidar.tum        T_world_lidar at the frame stamps
//   gt/poses_imu.tum          T_world_imu at the IMU samples
//   gt/objects_lidar.csv      ground-truth objects, LiDAR frame at the stamp
//   gt/label_02.txt           the same in KITTI label_02 format (when there is a camera)
//   gt/imu_bias.csv           t,bax,bay,baz,bgx,bgy,bgz (true IMU biases)
//   preview.png               top view of one sweep
//
// Objects CSV: frame,id,class,x,y,z,l,w,h,yaw,score,vx,vy,vz,truncation,occlusion,alpha,
// x1,y1,x2,y2 (box centre and size in m, yaw rad; the image box empty when there is none).

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "liotrack/core/warnings.hpp"
#include "liotrack/io/dataset.hpp"
#include "liotrack/io/sensor_data.hpp"

namespace liotrack {

struct SimLayoutMeta {
  std::string name;
  std::string scene;
  std::uint64_t seed = 0;
  std::size_t num_frames = 0;
  double lidar_rate = 10.0;    ///< Hz
  double imu_rate = 0.0;       ///< Hz, 0 without IMU
  double gnss_rate = 0.0;      ///< Hz, 0 without GNSS
  std::string lidar_model;
  bool has_detections = false;
  bool has_detections_2d = false;
  bool has_camera = false;
  int image_width = 0;         ///< px
  int image_height = 0;        ///< px
  std::vector<std::pair<std::string, std::string>> config;  ///< every scenario field, as text
};

void write_sim_meta(const std::filesystem::path& path, const SimLayoutMeta& meta);
/// InputError for a missing file, bad JSON (naming the line) or a missing/mistyped field.
[[nodiscard]] SimLayoutMeta read_sim_meta(const std::filesystem::path& path);

void write_imu_csv(const std::filesystem::path& path, const std::vector<ImuSample>& samples);
/// InputError naming line and field for a wrong column count, a non-finite value or a time
/// that does not increase.
[[nodiscard]] std::vector<ImuSample> read_imu_csv(const std::filesystem::path& path);

void write_gnss_csv(const std::filesystem::path& path, const std::vector<GnssFix>& fixes);
[[nodiscard]] std::vector<GnssFix> read_gnss_csv(const std::filesystem::path& path);

void write_objects_csv(const std::filesystem::path& path, const std::vector<Object3D>& objects);
[[nodiscard]] std::vector<Object3D> read_objects_csv(const std::filesystem::path& path);

/// Reads a simulator output folder. The small files are read (and checked) by the
/// constructor; frame(i) reads the sweep's PCD.
class SimLayoutDataset : public Dataset {
 public:
  explicit SimLayoutDataset(const std::filesystem::path& dir, const WarningSink& warnings = {});
  [[nodiscard]] const DatasetInfo& info() const override { return info_; }
  [[nodiscard]] const Calibration& calibration() const override { return calibration_; }
  [[nodiscard]] Frame frame(std::size_t i) const override;
  [[nodiscard]] const SimLayoutMeta& meta() const { return meta_; }

 private:
  std::filesystem::path dir_;
  WarningSink warnings_;  ///< for the sweeps, read frame by frame
  SimLayoutMeta meta_;
  DatasetInfo info_;
  Calibration calibration_;
  std::vector<double> stamps_;
  std::vector<ImuSample> imu_;
  std::vector<GnssFix> gnss_;
  std::vector<std::optional<SE3>> poses_;
  std::vector<std::vector<Object3D>> objects_;
  std::vector<std::vector<Object3D>> detections_;
  std::vector<std::vector<Detection2D>> detections_2d_;
};

}  // namespace liotrack
