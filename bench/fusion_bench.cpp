// Camera-LiDAR obstacle tracking per frame on real KITTI sweeps (sequence 0000, HDL-64E,
// ~123k points) with the label_02 2D boxes as detections (DontCare boxes included, so frame
// 138 has 14 boxes). Data: env LIOTRACK_KITTI_DIR, else ../shared/data/kitti-tracking beside
// the checkout. One thread.
//
//   build-*/bench/fusion_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>

#include "liotrack/fusion/fusion_run.hpp"
#include "liotrack/io/kitti_dataset.hpp"

namespace liotrack {
namespace {

std::filesystem::path kitti_root() {
  if (const char* env = std::getenv("LIOTRACK_KITTI_DIR"); env && *env) return env;
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "shared" / "data" / "kitti-tracking";
}

struct Data {
  std::unique_ptr<KittiTrackingDataset> kitti;
  std::vector<Frame> frames;  // 120..153 with label boxes as detections
};

Frame with_label_boxes(Frame f) {
  for (const Object3D& o : f.objects_gt) {
    if (!o.image_box) continue;
    Detection2D d;
    d.image_id = static_cast<int>(f.index);
    d.bbox = *o.image_box;
    d.category = std::string(to_string(o.cls));
    d.track_id = o.id;
    f.detections_2d.push_back(d);
  }
  return f;
}

const Data* data() {
  static std::optional<Data> d;
  if (!d) {
    d.emplace();
    const auto root = kitti_root();
    if (!std::filesystem::is_directory(root / "training" / "velodyne" / "0000")) return nullptr;
    d->kitti = std::make_unique<KittiTrackingDataset>(root, "0000");
    for (std::size_t i = 120; i < d->kitti->size(); ++i) d->frames.push_back(with_label_boxes(d->kitti->frame(i)));
  }
  return d->kitti ? &*d : nullptr;
}

ObstacleTrackerConfig kitti_tracker_config() {
  ObstacleTrackerConfig c;
  c.inertial_z_up = true;
  c.ground.method = GroundMethod::PlaneFit;
  c.ground.sensor_height = 1.73;
  c.ground.margin = 0.25;
  c.ground.max_height = 3.0;
  return c;
}

const Frame& frame_at(const Data& d, std::size_t index) { return d.frames[index - 120]; }

// One frame (138: 14 boxes, ~123k points) after frames 134-137, i.e. with M = 2 merged sweeps
// and live tracks: frustum selection + clustering + tracking.
void BM_FusionFrame138(benchmark::State& state) {
  const Data* d = data();
  if (!d) {
    state.SkipWithError("KITTI data not found");
    return;
  }
  const Camera cam = *d->kitti->calibration().camera;
  const Frame& cur = frame_at(*d, 138);
  double boxes = 0.0;
  FusionTiming sum;
  for (auto _ : state) {
    state.PauseTiming();
    ObstacleTracker tracker(cam, kitti_tracker_config());
    for (std::size_t i = 134; i < 138; ++i) (void)tracker.process(frame_at(*d, i), *frame_at(*d, i).T_world_lidar_gt);
    state.ResumeTiming();
    const ObstacleFrame of = tracker.process(cur, *cur.T_world_lidar_gt);
    benchmark::DoNotOptimize(of.obstacles.data());
    boxes = static_cast<double>(of.num_detections);
    sum.frustum += of.timing.frustum;
    sum.clustering += of.timing.clustering;
    sum.tracking += of.timing.tracking;
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["frustum_ms"] = 1e3 * sum.frustum / it;
  state.counters["cluster_ms"] = 1e3 * sum.clustering / it;
  state.counters["track_ms"] = 1e3 * sum.tracking / it;
  state.counters["points"] = static_cast<double>(cur.cloud.size());
  state.counters["boxes"] = boxes;
}
BENCHMARK(BM_FusionFrame138)->Unit(benchmark::kMillisecond);

// The last 34 frames of the sequence (8-14 boxes each) in a row; time per frame.
void BM_FusionSequenceTail(benchmark::State& state) {
  const Data* d = data();
  if (!d) {
    state.SkipWithError("KITTI data not found");
    return;
  }
  const Camera cam = *d->kitti->calibration().camera;
  for (auto _ : state) {
    ObstacleTracker tracker(cam, kitti_tracker_config());
    for (const Frame& f : d->frames) {
      const ObstacleFrame of = tracker.process(f, *f.T_world_lidar_gt);
      benchmark::DoNotOptimize(of.obstacles.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(d->frames.size()));
}
BENCHMARK(BM_FusionSequenceTail)->Unit(benchmark::kMillisecond);

// The frustum selection of 14 boxes on the full sweep, alone.
void BM_FrustumSelect14(benchmark::State& state) {
  const Data* d = data();
  if (!d) {
    state.SkipWithError("KITTI data not found");
    return;
  }
  const Camera cam = *d->kitti->calibration().camera;
  const Frame& cur = frame_at(*d, 138);
  std::vector<Box2> boxes;
  for (const Detection2D& det : cur.detections_2d) boxes.push_back(det.bbox);
  for (auto _ : state) {
    const FrustumSet set(boxes, cam);
    const auto sel = set.select(cur.cloud.points);
    benchmark::DoNotOptimize(sel.data());
  }
  state.counters["boxes"] = static_cast<double>(boxes.size());
}
BENCHMARK(BM_FrustumSelect14)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace liotrack

BENCHMARK_MAIN();
