// The fusion on the real KITTI tracking sequence 0000 with the label_02 2D boxes as the camera
// detections: fused bird's-eye centres against the labelled 3D boxes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "liotrack/eval/error_stats.hpp"
#include "liotrack/fusion/fusion_run.hpp"
#include "liotrack/io/kitti_dataset.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

// label_02 2D boxes as detections (DontCare excluded), with the label's track id.
class LabelBoxesDataset : public Dataset {
 public:
  explicit LabelBoxesDataset(const KittiTrackingDataset& base) : base_(base) {}
  [[nodiscard]] const DatasetInfo& info() const override { return base_.info(); }
  [[nodiscard]] const Calibration& calibration() const override { return base_.calibration(); }
  [[nodiscard]] Frame frame(std::size_t i) const override {
    Frame f = base_.frame(i);
    for (const Object3D& o : f.objects_gt) {
      if (o.cls == ObjectClass::DontCare || !o.image_box) continue;
      Detection2D d;
      d.image_id = static_cast<int>(i);
      d.bbox = *o.image_box;
      d.category = std::string(to_string(o.cls));
      d.track_id = o.id;
      f.detections_2d.push_back(d);
    }
    return f;
  }

 private:
  const KittiTrackingDataset& base_;
};

struct ErrorSample {
  ObjectClass cls;
  double range;  // m, sensor to the labelled centre
  double error;  // m, bird's-eye centre error
};

bool evaluated(ObjectClass c) {
  return c == ObjectClass::Car || c == ObjectClass::Van || c == ObjectClass::Cyclist || c == ObjectClass::Pedestrian;
}

// Every reported obstacle updated by a label box this frame is compared with that label's box.
std::vector<ErrorSample> errors_against_labels(const Dataset& data, const FusionResult& result, double max_range) {
  std::vector<ErrorSample> out;
  for (const ObstacleFrame& of : result.frames) {
    const Frame f = data.frame(of.frame_index);
    const SE3 T_lidar_inertial = of.T_inertial_lidar.inverse();
    for (const Obstacle& o : of.obstacles) {
      if (o.label_track_id < 0) continue;
      for (const Object3D& gt : f.objects_gt) {
        if (gt.id != o.label_track_id || !evaluated(gt.cls)) continue;
        const double range = gt.box.center.head<2>().norm();
        if (range > max_range) continue;
        // The fused centre into the LiDAR frame at the height of the labelled centre.
        const Vec3 gt_inertial = of.T_inertial_lidar * gt.box.center;
        const Vec3 p_lidar = T_lidar_inertial * Vec3(o.position.x(), o.position.y(), gt_inertial.z());
        out.push_back({gt.cls, range, (p_lidar.head<2>() - gt.box.center.head<2>()).norm()});
      }
    }
  }
  return out;
}

// Labelled objects of the evaluated classes within max_range, per class (what could be scored).
std::map<ObjectClass, std::size_t> labelled(const Dataset& data, double max_range) {
  std::map<ObjectClass, std::size_t> n;
  for (std::size_t i = 0; i < data.size(); ++i) {
    for (const Object3D& gt : data.frame(i).objects_gt) {
      if (evaluated(gt.cls) && gt.box.center.head<2>().norm() <= max_range) ++n[gt.cls];
    }
  }
  return n;
}

void print_table(const std::string& title, const std::vector<ErrorSample>& errs,
                 const std::map<ObjectClass, std::size_t>& labels) {
  std::printf("%s: %zu samples, median %.3f m\n", title.c_str(), errs.size(), [&] {
    std::vector<double> e;
    for (const auto& s : errs) e.push_back(s.error);
    return compute_error_stats(e).median;
  }());
  for (const ObjectClass c : {ObjectClass::Car, ObjectClass::Van, ObjectClass::Cyclist, ObjectClass::Pedestrian}) {
    std::vector<double> e;
    for (const auto& s : errs) {
      if (s.cls == c) e.push_back(s.error);
    }
    const auto it = labels.find(c);
    std::printf("  %-10s n=%4zu of %4zu labelled, median %.3f m\n", std::string(to_string(c)).c_str(), e.size(),
                it == labels.end() ? std::size_t{0} : it->second, compute_error_stats(e).median);
  }
  for (double lo = 0.0; lo < 40.0; lo += 10.0) {
    std::vector<double> e;
    for (const auto& s : errs) {
      if (s.range >= lo && s.range < lo + 10.0) e.push_back(s.error);
    }
    std::printf("  range %2.0f-%2.0f m n=%4zu median %.3f m\n", lo, lo + 10.0, e.size(), compute_error_stats(e).median);
  }
}

FusionRunConfig kitti_config(PoseSource poses) {
  FusionRunConfig cfg;
  cfg.poses = poses;
  cfg.mount_from_calibration = true;
  cfg.tracker.ground.method = GroundMethod::PlaneFit;
  cfg.tracker.ground.sensor_height = 1.73;
  cfg.tracker.ground.margin = 0.25;
  cfg.tracker.ground.max_height = 3.0;
  return cfg;
}

TEST(KittiFusion, Sequence0000LabelBoxesMedianCentreError) {
  LIOTRACK_REQUIRE_KITTI(dir);
  const KittiTrackingDataset kitti(dir, "0000");
  const LabelBoxesDataset data(kitti);
  std::size_t warnings = 0;
  const FusionResult result = track_obstacles(data, kitti_config(PoseSource::GroundTruth),
                                              [&](const std::string&) { ++warnings; });
  ASSERT_EQ(result.frames.size(), data.size());
  const auto errs = errors_against_labels(data, result, 40.0);
  print_table("KITTI 0000, label boxes, OXTS poses", errs, labelled(data, 40.0));
  std::vector<double> e;
  for (const auto& s : errs) e.push_back(s.error);
  ASSERT_GT(e.size(), 500u);
  const double med = compute_error_stats(e).median;
  RecordProperty("median_bev_centre_error_m", std::to_string(med));
  EXPECT_LE(med, 0.6);
}

}  // namespace
}  // namespace liotrack

namespace liotrack {
namespace {

// What each part buys on the same data (printed; the seed-like baseline must be worse).
TEST(KittiFusion, AblationsAgainstTheSeedLikePipeline) {
  LIOTRACK_REQUIRE_KITTI(dir);
  const KittiTrackingDataset kitti(dir, "0000");
  const LabelBoxesDataset data(kitti);
  const auto labels = labelled(data, 40.0);
  auto run = [&](const std::string& name, const FusionRunConfig& cfg) {
    const auto errs = errors_against_labels(data, track_obstacles(data, cfg), 40.0);
    print_table(name, errs, labels);
    std::vector<double> e;
    for (const auto& s : errs) e.push_back(s.error);
    return compute_error_stats(e).median;
  };
  const FusionRunConfig ours = kitti_config(PoseSource::GroundTruth);
  FusionRunConfig seed = ours;  // PCA box, most points, no completion, no object-motion compensation
  seed.tracker.measurement.fit = RectFit::Pca;
  seed.tracker.measurement.choice = ClusterChoice::MostPoints;
  seed.tracker.measurement.complete_hidden_extent = false;
  seed.tracker.compensate_object_motion = false;
  FusionRunConfig no_completion = ours;
  no_completion.tracker.measurement.complete_hidden_extent = false;
  FusionRunConfig telemetry = ours;
  telemetry.poses = PoseSource::Telemetry;
  FusionRunConfig no_comp = ours;
  no_comp.tracker.compensate_object_motion = false;
  FusionRunConfig single = ours;
  single.tracker.merger.num_sweeps = 1;
  const double m_ours = run("ours (OXTS poses)", ours);
  const double m_seed = run("seed-like: PCA, most points, no completion, no motion compensation", seed);
  const double m_nc = run("ours without hidden-extent completion", no_completion);
  const double m_tel = run("ours with telemetry poses (GNSS -> UTM -> NED)", telemetry);
  const double m_nocomp = run("ours, M = 2 without moving old points by the track velocity", no_comp);
  (void)run("ours, M = 1 (no merging)", single);
  EXPECT_LT(m_ours, m_seed);
  EXPECT_LT(m_ours, m_nc);
  EXPECT_LE(m_tel, 0.6);  // the telemetry route reaches the floor as well
  EXPECT_LT(m_ours, m_nocomp);
}

}  // namespace
}  // namespace liotrack
