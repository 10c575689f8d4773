// The classical detector on real HDL-64E sweeps (KITTI tracking 0000), single thread.
//   ninja -C build -j2 detection_bench
//   LIOTRACK_KITTI_DIR=/work/shared/data/kitti-tracking build/bench/detection_bench
//       --benchmark_repetitions=5 --benchmark_report_aggregates_only=true   (one line)
// Each iteration processes one sweep, cycling through 16 sweeps spread over the sequence
// (frames 0, 10, ..., 150). Detect = ground + clustering + boxes (no pose, so no memory);
// DetectWithMemory feeds the 154 sweeps in order with the OXTS poses (the memory's update and
// lookups included); the stage benchmarks time one stage on the same sweeps.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "liotrack/detection/classical_detector.hpp"
#include "liotrack/io/kitti_dataset.hpp"

namespace {

using namespace liotrack;

std::filesystem::path kitti_dir() {
  const char* env = std::getenv("LIOTRACK_KITTI_DIR");
  return env && *env ? std::filesystem::path(env)
                     : std::filesystem::path(__FILE__).parent_path() / "../../shared/data/kitti-tracking";
}

const std::vector<Frame>& frames() {
  static const std::vector<Frame> all = [] {
    std::vector<Frame> out;
    const KittiTrackingDataset data(kitti_dir(), "0000");
    for (std::size_t f = 0; f < data.size(); ++f) out.push_back(data.frame(f));
    return out;
  }();
  return all;
}

const Frame& sweep(std::size_t k) { return frames()[(10 * k) % 160 % frames().size()]; }

void BM_Detect(benchmark::State& state) {
  ClassicalDetector detector(classical_detector_preset("urban"));
  std::size_t k = 0;
  double objects = 0.0;
  for (auto _ : state) {
    const DetectionResult r = detector.detect(sweep(k++).cloud);
    objects += static_cast<double>(r.objects.size());
    benchmark::DoNotOptimize(r.objects.data());
  }
  state.counters["objects"] = benchmark::Counter(objects, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_Detect)->Unit(benchmark::kMillisecond);

void BM_DetectWithMemory(benchmark::State& state) {
  ClassicalDetector detector(classical_detector_preset("urban"));
  std::size_t k = 0;
  for (auto _ : state) {
    const Frame& f = frames()[k++ % frames().size()];
    if (k % frames().size() == 1) detector.reset();  // a new stream each pass
    const DetectionResult r = detector.detect(f.cloud, f.T_world_lidar_gt);
    benchmark::DoNotOptimize(r.objects.data());
  }
}
BENCHMARK(BM_DetectWithMemory)->Unit(benchmark::kMillisecond);

void BM_GroundSegmentation(benchmark::State& state) {
  GroundSegmenter segmenter(GroundSegmentationConfig{});
  std::size_t k = 0;
  for (auto _ : state) {
    const GroundSegmentation g = segmenter.segment(sweep(k++).cloud.points);
    benchmark::DoNotOptimize(g.ground.data());
  }
}
BENCHMARK(BM_GroundSegmentation)->Unit(benchmark::kMillisecond);

// The points the detector clusters (non-ground, within 60 m, at most 3 m above the ground), as
// in bench/pcl/detection_pcl_bench.cpp.
const std::vector<std::vector<Vec3>>& candidates() {
  static const std::vector<std::vector<Vec3>> all = [] {
    const ClassicalDetectorConfig c = classical_detector_preset("urban");
    GroundSegmenter segmenter(c.ground);
    std::vector<std::vector<Vec3>> out;
    for (std::size_t k = 0; k < 16; ++k) {
      const PointCloud& cloud = sweep(k).cloud;
      const GroundSegmentation g = segmenter.segment(cloud.points);
      std::vector<Vec3> pts;
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (g.ground[i] || !std::isfinite(g.height[i]) || g.height[i] > c.max_point_height) continue;
        if (cloud.points[i].head<2>().norm() > c.max_range) continue;
        pts.push_back(cloud.points[i]);
      }
      out.push_back(std::move(pts));
    }
    return out;
  }();
  return all;
}

void BM_Clustering(benchmark::State& state) {
  const ClusteringConfig c = classical_detector_preset("urban").clustering;
  std::size_t k = 0;
  double points = 0.0;
  for (auto _ : state) {
    const auto& pts = candidates()[k++ % 16];
    points += static_cast<double>(pts.size());
    const auto clusters = euclidean_clusters(pts, c);
    benchmark::DoNotOptimize(clusters.data());
  }
  state.counters["points"] = benchmark::Counter(points, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_Clustering)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
