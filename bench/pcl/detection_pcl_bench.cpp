// The detector's clustering step against pcl::EuclideanClusterExtraction on the same points:
// the non-ground points of 16 KITTI 0000 sweeps (frames 0, 10, ..., 150) that the detector
// clusters (GroundSegmenter with the urban preset, within 60 m, at most 3 m above the ground),
// bird's-eye (z set to 0 for PCL), tolerance 0.5 m, clusters of at least 5 points.
//   ninja -C build -j2 detection_pcl_bench
//   LIOTRACK_KITTI_DIR=... build/bench/detection_pcl_bench --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true   (one line)
#include <benchmark/benchmark.h>

#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "liotrack/detection/ground_segmentation.hpp"
#include "liotrack/cloud/clustering.hpp"

namespace {

using namespace liotrack;

std::filesystem::path velodyne_dir() {
  const char* env = std::getenv("LIOTRACK_KITTI_DIR");
  const std::filesystem::path dir =
      env && *env ? std::filesystem::path(env)
                  : std::filesystem::path(__FILE__).parent_path() / "../../../shared/data/kitti-tracking";
  return dir / "training/velodyne/0000";
}

std::vector<Vec3> read_sweep(int frame) {
  char name[16];
  std::snprintf(name, sizeof(name), "%06d.bin", frame);
  std::ifstream in(velodyne_dir() / name, std::ios::binary);
  std::vector<Vec3> out;
  float rec[4];
  while (in.read(reinterpret_cast<char*>(rec), sizeof(rec))) {
    if (rec[0] != 0.0f || rec[1] != 0.0f || rec[2] != 0.0f) out.emplace_back(rec[0], rec[1], rec[2]);
  }
  return out;
}

// As ClassicalDetector selects them with classical_detector_preset("urban").
const std::vector<std::vector<Vec3>>& candidates() {
  static const std::vector<std::vector<Vec3>> all = [] {
    GroundSegmenter segmenter(GroundSegmentationConfig{});
    std::vector<std::vector<Vec3>> out;
    for (int k = 0; k < 16; ++k) {
      const std::vector<Vec3> pts = read_sweep(10 * k);
      const GroundSegmentation g = segmenter.segment(pts);
      std::vector<Vec3> sel;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        if (g.ground[i] || !std::isfinite(g.height[i]) || g.height[i] > 3.0) continue;
        if (pts[i].head<2>().norm() > 60.0) continue;
        sel.push_back(pts[i]);
      }
      out.push_back(std::move(sel));
    }
    return out;
  }();
  return all;
}

void BM_OursBev(benchmark::State& state) {
  ClusteringConfig c;
  c.tolerance = 0.5;
  c.min_cluster_size = 5;
  c.space = ClusterSpace::Xy;
  std::size_t k = 0;
  double clusters = 0.0;
  for (auto _ : state) {
    const auto out = euclidean_clusters(candidates()[k++ % 16], c);
    clusters += static_cast<double>(out.size());
  }
  state.counters["clusters"] = benchmark::Counter(clusters, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_OursBev)->Unit(benchmark::kMillisecond);

void BM_PclBev(benchmark::State& state) {
  std::vector<pcl::PointCloud<pcl::PointXYZ>::Ptr> clouds;
  for (const auto& pts : candidates()) {
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (const Vec3& p : pts) cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f));
    clouds.push_back(cloud);
  }
  std::size_t k = 0;
  double clusters = 0.0;
  for (auto _ : state) {
    const auto& cloud = clouds[k++ % 16];
    auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
    tree->setInputCloud(cloud);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(0.5);
    ec.setMinClusterSize(5);
    ec.setMaxClusterSize(std::numeric_limits<int>::max());
    ec.setSearchMethod(tree);
    ec.setInputCloud(cloud);
    std::vector<pcl::PointIndices> out;
    ec.extract(out);
    clusters += static_cast<double>(out.size());
  }
  state.counters["clusters"] = benchmark::Counter(clusters, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_PclBev)->Unit(benchmark::kMillisecond);

// Clusters of both over the 16 sweeps (once): the same partition but for pairs within float
// rounding of the tolerance (docs/cloud.md), so the counts should agree.
void BM_ClusterCounts(benchmark::State& state) {
  ClusteringConfig c;
  c.tolerance = 0.5;
  c.min_cluster_size = 5;
  c.space = ClusterSpace::Xy;
  double ours = 0.0;
  double pcl_count = 0.0;
  double same_sizes = 0.0;
  for (auto _ : state) {
    ours = pcl_count = same_sizes = 0.0;
    for (const auto& pts : candidates()) {
      const auto a = euclidean_clusters(pts, c);
      auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
      for (const Vec3& p : pts) cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f));
      auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
      tree->setInputCloud(cloud);
      pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
      ec.setClusterTolerance(0.5);
      ec.setMinClusterSize(5);
      ec.setMaxClusterSize(std::numeric_limits<int>::max());
      ec.setSearchMethod(tree);
      ec.setInputCloud(cloud);
      std::vector<pcl::PointIndices> b;
      ec.extract(b);
      ours += static_cast<double>(a.size());
      pcl_count += static_cast<double>(b.size());
      std::vector<std::size_t> sa;
      std::vector<std::size_t> sb;
      for (const auto& x : a) sa.push_back(x.size());
      for (const auto& x : b) sb.push_back(x.indices.size());
      std::sort(sa.begin(), sa.end());
      std::sort(sb.begin(), sb.end());
      same_sizes += sa == sb ? 1.0 : 0.0;
    }
  }
  state.counters["ours"] = ours;
  state.counters["pcl"] = pcl_count;
  state.counters["sweeps_with_equal_sizes"] = same_sizes;
}
BENCHMARK(BM_ClusterCounts)->Iterations(1)->Repetitions(1)->Unit(benchmark::kMillisecond);

void BM_PointsPerSweep(benchmark::State& state) {
  double n = 0.0;
  for (const auto& pts : candidates()) n += static_cast<double>(pts.size());
  for (auto _ : state) benchmark::DoNotOptimize(n);
  state.counters["points"] = n / 16.0;
}
BENCHMARK(BM_PointsPerSweep);

}  // namespace

BENCHMARK_MAIN();
