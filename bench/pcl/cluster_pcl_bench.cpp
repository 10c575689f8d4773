// pcl::EuclideanClusterExtraction (with pcl::search::KdTree) vs liotrack's euclidean_clusters
// on the same points of a real KITTI sweep, and pcl::VoxelGrid vs voxel_downsample.
//   ./build/bench/cluster_pcl_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Both timings include building the search structure. Point sets as in cloud_bench: set 0 =
// forward wedge of the non-ground points (~5k), set 1 = non-ground points (z > -1.5 m, ~48k).
#include <benchmark/benchmark.h>

#include <pcl/filters/voxel_grid.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "liotrack/cloud/clustering.hpp"
#include "liotrack/cloud/voxel_downsample.hpp"
#include "liotrack/pcl/conversions.hpp"

namespace {

using namespace liotrack;

std::filesystem::path sweep_path() {
  const char* env = std::getenv("LIOTRACK_KITTI_DIR");
  const std::filesystem::path dir =
      env && *env ? std::filesystem::path(env)
                  : std::filesystem::path(__FILE__).parent_path() / "../../../shared/data/kitti-tracking";
  return dir / "training/velodyne/0000/000000.bin";
}

const std::vector<Vec3>& sweep() {
  static const std::vector<Vec3> pts = [] {
    std::ifstream in(sweep_path(), std::ios::binary);
    std::vector<Vec3> out;
    float rec[4];
    while (in.read(reinterpret_cast<char*>(rec), sizeof(rec))) out.emplace_back(rec[0], rec[1], rec[2]);
    return out;
  }();
  return pts;
}

const std::vector<Vec3>& point_set(std::int64_t which) {
  static const std::vector<Vec3> non_ground = [] {
    std::vector<Vec3> out;
    for (const auto& p : sweep()) {
      if (p.z() > -1.5) out.push_back(p);
    }
    return out;
  }();
  static const std::vector<Vec3> frustum = [] {
    std::vector<Vec3> out;
    for (const auto& p : non_ground) {
      if (p.x() > 2.0 && std::abs(p.y()) < 0.45 * p.x()) out.push_back(p);
    }
    return out;
  }();
  return which == 0 ? frustum : non_ground;
}

bool have_sweep(benchmark::State& state) {
  if (!sweep().empty()) return true;
  state.SkipWithError(("KITTI sweep not found: " + sweep_path().string()).c_str());
  return false;
}

// range(0): point set; range(1): 0 = 3D, 1 = bird's-eye (z set to 0 for PCL).
void BM_PclEuclideanClusters(benchmark::State& state) {
  if (!have_sweep(state)) return;
  const auto& pts = point_set(state.range(0));
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(to_pcl_xyz(pts));
  if (state.range(1) == 1) {
    for (auto& p : *cloud) p.z = 0.0F;
  }
  std::size_t n = 0;
  for (auto _ : state) {
    auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
    tree->setInputCloud(cloud);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(0.5);
    ec.setMinClusterSize(5);
    ec.setMaxClusterSize(1000000);
    ec.setSearchMethod(tree);
    ec.setInputCloud(cloud);
    std::vector<pcl::PointIndices> clusters;
    ec.extract(clusters);
    n = clusters.size();
    benchmark::DoNotOptimize(clusters.data());
  }
  state.counters["points"] = static_cast<double>(pts.size());
  state.counters["clusters"] = static_cast<double>(n);
}
BENCHMARK(BM_PclEuclideanClusters)->ArgsProduct({{0, 1}, {0, 1}})->ArgNames({"set", "xy"})->Unit(benchmark::kMillisecond);

void BM_OursEuclideanClusters(benchmark::State& state) {
  if (!have_sweep(state)) return;
  const auto& pts = point_set(state.range(0));
  ClusteringConfig c;
  c.tolerance = 0.5;
  c.min_cluster_size = 5;
  c.max_cluster_size = 1000000;
  c.space = state.range(1) == 1 ? ClusterSpace::Xy : ClusterSpace::Xyz;
  std::size_t n = 0;
  for (auto _ : state) {
    auto clusters = euclidean_clusters(pts, c);
    n = clusters.size();
    benchmark::DoNotOptimize(clusters.data());
  }
  state.counters["points"] = static_cast<double>(pts.size());
  state.counters["clusters"] = static_cast<double>(n);
}
BENCHMARK(BM_OursEuclideanClusters)->ArgsProduct({{0, 1}, {0, 1}})->ArgNames({"set", "xy"})->Unit(benchmark::kMillisecond);

// The whole sweep, 0.5 m voxels: PCL averages each voxel, so compare with VoxelSelect::Centroid.
void BM_PclVoxelGrid(benchmark::State& state) {
  if (!have_sweep(state)) return;
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(to_pcl_xyz(sweep()));
  std::size_t n = 0;
  for (auto _ : state) {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setLeafSize(0.5F, 0.5F, 0.5F);
    grid.setInputCloud(cloud);
    pcl::PointCloud<pcl::PointXYZ> out;
    grid.filter(out);
    n = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["points_out"] = static_cast<double>(n);
}
BENCHMARK(BM_PclVoxelGrid)->Unit(benchmark::kMillisecond);

void BM_OursVoxelCentroid(benchmark::State& state) {
  if (!have_sweep(state)) return;
  std::size_t n = 0;
  for (auto _ : state) {
    auto out = voxel_downsample(std::span<const Vec3>(sweep()), 0.5, VoxelSelect::Centroid);
    n = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["points_out"] = static_cast<double>(n);
}
BENCHMARK(BM_OursVoxelCentroid)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
