#include "liotrack/pipeline/lio_track_eval.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "liotrack/report/figure.hpp"

namespace liotrack {

namespace {

bool road_user(ObjectClass c) {
  return c == ObjectClass::Car || c == ObjectClass::Van || c == ObjectClass::Truck ||
         c == ObjectClass::Pedestrian || c == ObjectClass::Cyclist;
}

// The data set with labels from the boxes of the moving objects.
class LabelledView final : public Dataset {
 public:
  LabelledView(const Dataset& base, std::set<int> moving, double margin)
      : base_(base), moving_(std::move(moving)), margin_(margin) {
    info_ = base_.info();
    info_.has_point_labels = true;
  }
  [[nodiscard]] const DatasetInfo& info() const override { return info_; }
  [[nodiscard]] const Calibration& calibration() const override { return base_.calibration(); }
  [[nodiscard]] Frame frame(std::size_t i) const override {
    Frame f = base_.frame(i);
    f.cloud.label.assign(f.cloud.size(), kStaticLabel);
    if (const auto& cam = base_.calibration().camera) {  // labels cover the camera image only
      for (std::size_t j = 0; j < f.cloud.size(); ++j) {
        const auto px = cam->project(cam->T_cam_lidar * f.cloud.points[j]);
        if (!px || px->x() < 0.0 || px->y() < 0.0 || px->x() >= cam->width || px->y() >= cam->height) {
          f.cloud.label[j] = kUnlabelled;
        }
      }
    }
    for (const Object3D& o : f.objects_gt) {
      if (o.id < 0 || !moving_.count(o.id)) continue;
      for (std::size_t j = 0; j < f.cloud.size(); ++j) {
        if (o.box.contains(f.cloud.points[j], margin_)) f.cloud.label[j] = o.id + 1;
      }
    }
    return f;
  }

 private:
  const Dataset& base_;
  std::set<int> moving_;
  double margin_;
  DatasetInfo info_;
};

}  // namespace

std::set<int> moving_object_ids(const Dataset& dataset, double min_span) {
  std::map<int, Vec3> first;
  std::set<int> moving;
  for (std::size_t i = 0; i < dataset.size(); ++i) {
    const Frame f = dataset.frame(i);
    if (!f.T_world_lidar_gt) continue;
    for (const Object3D& o : f.objects_gt) {
      if (o.id < 0 || !road_user(o.cls)) continue;
      const Vec3 c = *f.T_world_lidar_gt * o.box.center;
      const auto [it, fresh] = first.emplace(o.id, c);
      if (!fresh && (c - it->second).norm() >= min_span) moving.insert(o.id);
    }
  }
  return moving;
}

std::shared_ptr<const Dataset> label_moving_objects(const Dataset& dataset, double min_span, double margin) {
  return std::make_shared<LabelledView>(dataset, moving_object_ids(dataset, min_span), margin);
}

StaticConsistency static_object_consistency(const Dataset& dataset, const Trajectory& estimate, double max_span) {
  struct Seen {
    std::vector<Vec3> ref;
    std::vector<Vec3> est;
  };
  std::map<int, Seen> cars;
  for (std::size_t i = 0; i < dataset.size(); ++i) {
    const Frame f = dataset.frame(i);
    const auto T_est = estimate.at(f.stamp);
    if (!f.T_world_lidar_gt || !T_est) continue;
    for (const Object3D& o : f.objects_gt) {
      if (o.id < 0 || (o.cls != ObjectClass::Car && o.cls != ObjectClass::Van)) continue;
      cars[o.id].ref.push_back(*f.T_world_lidar_gt * o.box.center);
      cars[o.id].est.push_back(*T_est * o.box.center);
    }
  }
  std::vector<double> rms;
  for (const auto& [id, s] : cars) {
    if (s.ref.size() < 5) continue;
    double span = 0.0;
    for (const Vec3& a : s.ref) {
      for (const Vec3& b : s.ref) span = std::max(span, (a - b).norm());
    }
    if (span >= max_span) continue;
    Vec3 m = Vec3::Zero();
    for (const Vec3& c : s.est) m += c;
    m /= static_cast<double>(s.est.size());
    double e = 0.0;
    for (const Vec3& c : s.est) e += (c - m).squaredNorm();
    rms.push_back(std::sqrt(e / static_cast<double>(s.est.size())));
  }
  StaticConsistency out;
  out.num_tracks = rms.size();
  if (rms.empty()) return out;
  std::sort(rms.begin(), rms.end());
  const std::size_t n = rms.size();
  out.median_rms = n % 2 ? rms[n / 2] : 0.5 * (rms[n / 2 - 1] + rms[n / 2]);
  return out;
}

void write_map_cleaning_figure(const LioTrackResult& result, const std::filesystem::path& path, double radius) {
  const Vec3 origin = result.trajectory.empty() ? Vec3::Zero() : result.trajectory[0].T_world_body.translation();
  const auto near = [&](const Vec3& p) { return (p - origin).head<2>().norm() <= radius; };
  const bool labels = result.map.has_label();
  report::ScatterSeries stat{{}, {}, report::Color::gray(0.35), 1.0, false, "static"};
  report::ScatterSeries dyn{{}, {}, report::Color{0.85, 0.1, 0.1}, 1.5, false, "dynamic (labels)"};
  for (std::size_t i = 0; i < result.map.size(); ++i) {
    const Vec3& p = result.map.points[i];
    if (!near(p)) continue;
    (labels && result.map.label[i] > kStaticLabel ? dyn : stat).xy.push_back(p.head<2>());
  }
  report::LineSeries ego{{}, report::Color{0.1, 0.3, 0.9}, 1.5, false, "ego"};
  for (const StampedPose& s : result.trajectory) {
    if (near(s.T_world_body.translation())) ego.xy.push_back(s.T_world_body.translation().head<2>());
  }
  const auto axes = [&](report::Figure& f) {
    f.set_equal_aspect(true);
    f.set_x_range(origin.x() - radius, origin.x() + radius);
    f.set_y_range(origin.y() - radius, origin.y() + radius);
  };
  report::Figure before("Map before cleaning", "x (m)", "y (m)");
  axes(before);
  before.add(stat);
  before.add(dyn);
  before.add(ego);
  before.save(path, 900, 900);

  report::ScatterSeries kept{{}, {}, report::Color::gray(0.35), 1.0, false, "static map"};
  report::ScatterSeries gone{{}, {}, report::Color{1.0, 0.55, 0.55}, 1.0, false, "removed"};
  for (const Vec3& p : result.static_map.points) {
    if (near(p)) kept.xy.push_back(p.head<2>());
  }
  for (const Vec3& p : result.removed_points.points) {
    if (near(p)) gone.xy.push_back(p.head<2>());
  }
  report::Figure after("Map after cleaning (corridors, free space)", "x (m)", "y (m)");
  axes(after);
  after.add(gone);
  after.add(kept);
  after.add(ego);
  std::filesystem::path after_path = path;
  after_path.replace_filename(path.stem().string() + "_after" + path.extension().string());
  after.save(after_path, 900, 900);
}

}  // namespace liotrack
